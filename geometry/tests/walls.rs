//! Walls along polylines: every particle at `(k + ½) dx` from the polyline, on the side asked
//! for, no two closer than half a spacing, no hole in any layer (each point of a layer's
//! offset curve within a spacing of a particle), at bends either way and in a channel at 30°.

use sphkit::Vector;
use sphkit_geometry::{polyline_wall, Channel, Sample, Side};

fn distance_to_polyline(x: &Vector<2>, pts: &[Vector<2>]) -> f64 {
    pts.windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let t = ((x - w[0]).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (x - (w[0] + d * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Checks a wall of `layers` layers along `pts` on `side`.
fn check(pts: &[Vector<2>], side: Side, dx: f64, layers: usize, wall: &[Sample<2>]) {
    for s in wall {
        let d = distance_to_polyline(&s.pos, pts) / dx - 0.5;
        assert!((d - d.round()).abs() < 1e-9 && (0.0..layers as f64).contains(&d.round()), "layer {d} at {:?}", s.pos);
    }
    for (i, a) in wall.iter().enumerate() {
        for b in &wall[i + 1..] {
            assert!((a.pos - b.pos).norm() >= 0.5 * dx - 1e-12, "{:?} and {:?}", a.pos, b.pos);
        }
    }
    // Walk each layer's offset curve: along each segment, then round each outer bend.
    for k in 0..layers {
        let off = (k as f64 + 0.5) * dx;
        for w in pts.windows(2) {
            let t = (w[1] - w[0]).normalize();
            let n = side.normal(&t);
            let len = (w[1] - w[0]).norm();
            for j in 0..=100 {
                let x = w[0] + t * (len * j as f64 / 100.0) + n * off;
                // Points of the offset line that another segment has cut off (inner bends) lie
                // closer to the polyline than the layer: they belong to no layer.
                if distance_to_polyline(&x, pts) < off - 1e-9 {
                    continue;
                }
                let near = wall.iter().map(|s| (s.pos - x).norm()).fold(f64::INFINITY, f64::min);
                assert!(near < dx, "hole of {near} in layer {k} at {x:?}");
            }
        }
    }
    // Round each vertex: the points of the layer's offset curve at `off` from the vertex
    // itself (the arcs of the outer bends), on the wall's side of the segment before or after.
    for k in 0..layers {
        let off = (k as f64 + 0.5) * dx;
        for (j, v) in pts.iter().enumerate().skip(1).take(pts.len() - 2) {
            let sides = [pts[j] - pts[j - 1], pts[j + 1] - pts[j]].map(|t| side.normal(&t.normalize()));
            for a in 0..360 {
                let phi = (a as f64).to_radians();
                let x = v + Vector::<2>::new(phi.cos(), phi.sin()) * off;
                let on_curve = (distance_to_polyline(&x, pts) - off).abs() < 1e-9;
                if on_curve && sides.iter().all(|n| (x - v).dot(n) > 0.0) {
                    let near = wall.iter().map(|s| (s.pos - x).norm()).fold(f64::INFINITY, f64::min);
                    assert!(near < dx, "hole of {near} in layer {k} round vertex {j}");
                }
            }
        }
    }
    // Volumes: the strips' areas along the straight parts are whole particles'.
    assert!(wall.iter().all(|s| s.volume > 0.3 * dx * dx && s.volume < 2.0 * dx * dx));
}

#[test]
fn walls_follow_a_polyline_round_its_bends_either_way() {
    let dx = 0.05;
    // A zig-zag: a left turn of 60°, then a right turn of 100°, then a straight run.
    let pts = [
        Vector::<2>::new(0.0, 0.0),
        Vector::<2>::new(1.0, 0.0),
        Vector::<2>::new(1.5, 0.866),
        Vector::<2>::new(2.4, 0.5),
        Vector::<2>::new(3.0, 0.5),
    ];
    for side in [Side::Left, Side::Right] {
        let wall = polyline_wall(&pts, side, dx, 3).unwrap();
        check(&pts, side, dx, 3, &wall);
        // On the side asked for: each particle on the normal's side of its nearest segment.
        for s in &wall {
            let (j, _) = pts
                .windows(2)
                .enumerate()
                .map(|(j, w)| (j, distance_to_polyline(&s.pos, w)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            let t = (pts[j + 1] - pts[j]).normalize();
            assert!((s.pos - pts[j]).dot(&side.normal(&t)) > -1e-9);
        }
    }
    // Refusals: one point, a repeated point, no layers, a bad spacing.
    assert!(polyline_wall(&pts[..1], Side::Left, dx, 3).is_err());
    assert!(polyline_wall(&[pts[0], pts[0], pts[1]], Side::Left, dx, 3).is_err());
    assert!(polyline_wall(&pts, Side::Left, dx, 0).is_err());
    assert!(polyline_wall(&pts, Side::Left, f64::NAN, 3).is_err());
}

#[test]
fn a_channel_at_thirty_degrees_has_straight_walls_and_its_fluid_between_them() {
    let dx = 1.0 / 16.0;
    let dir = Vector::<2>::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
    let channel = Channel::new(Vector::<2>::new(0.3, -0.2), dir, 4.0, 1.0).unwrap();
    let walls = channel.walls(dx, 3, 3.0 * dx).unwrap();
    // 64 + 6 columns, 3 layers, 2 sides.
    assert_eq!(walls.len(), 70 * 6);
    for s in &walls {
        let (along, across) = channel.to_channel(&s.pos);
        let k = (across.abs() - 0.5) / dx - 0.5;
        assert!((k - k.round()).abs() < 1e-9 && (0.0..3.0).contains(&k.round()));
        let i = along / dx + 2.5;
        assert!((i - i.round()).abs() < 1e-9 && (0.0..70.0).contains(&i.round()));
        assert!((s.volume - dx * dx).abs() < 1e-15);
    }
    let fluid = channel.fluid(dx, dx, channel.length()).unwrap();
    assert_eq!(fluid.len(), 63 * 16);
    assert!(fluid.iter().all(|x| {
        let (along, across) = channel.to_channel(x);
        across.abs() < 0.5 && along > dx && along < 4.0
    }));
}
