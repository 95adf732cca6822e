//! Inside/outside of each shape against the analytic shape it stands for, at points scattered
//! through and around it (a fixed sequence, so the test is repeatable), and the fill and wall
//! layers that the shapes give: the filled volume against the shape's, the wall layers at the
//! distances they claim.

use std::f64::consts::PI;
use std::sync::Arc;

use sphkit::Vector;
use sphkit_geometry::mesh::{triangulate_implicit, TriMesh};
use sphkit_geometry::{fill, wall_shell, Ball, Cuboid, Implicit, Shape, TaperedTube, Union};

/// Points of the additive recurrence with the plastic-number constants (low discrepancy),
/// spread over the box `lo … hi`.
fn scatter<const D: usize>(lo: Vector<D>, hi: Vector<D>, n: usize) -> Vec<Vector<D>> {
    let g: f64 = 1.324_717_957_244_746;
    let alpha: Vec<f64> = (1..=D).map(|k| 1.0 / g.powi(k as i32)).collect();
    (1..=n)
        .map(|i| Vector::<D>::from_fn(|k, _| lo[k] + (hi[k] - lo[k]) * (0.5 + alpha[k] * i as f64).fract()))
        .collect()
}

/// Every scattered point of the box around `shape` is inside exactly when `analytic` says so,
/// and its signed distance has the analytic value where one is given.
fn agrees<const D: usize>(shape: &dyn Shape<D>, analytic: impl Fn(&Vector<D>) -> (bool, Option<f64>), margin: f64) {
    let (lo, hi) = shape.bounds();
    let pts = scatter(lo.add_scalar(-margin), hi.add_scalar(margin), 4000);
    let (mut inside, mut outside) = (0, 0);
    for x in &pts {
        let (is_in, d) = analytic(x);
        assert_eq!(shape.contains(x), is_in, "at {x:?}: distance {}", shape.signed_distance(x));
        if let Some(d) = d {
            assert!((shape.signed_distance(x) - d).abs() < 1e-12, "at {x:?}: {} against {d}", shape.signed_distance(x));
        }
        if is_in {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    // The scatter must test both sides in earnest.
    assert!(inside > 400 && outside > 400, "{inside} inside, {outside} outside");
}

#[test]
fn balls_boxes_and_tubes_agree_with_their_analytic_shapes() {
    let c = Vector::<3>::new(0.2, -0.1, 0.4);
    let ball = Ball::new(c, 0.7).unwrap();
    agrees(&ball, |x| ((x - c).norm() < 0.7, Some((x - c).norm() - 0.7)), 0.3);
    let disc = Ball::new(Vector::<2>::new(1.0, 2.0), 0.5).unwrap();
    agrees(&disc, |x| ((x - Vector::<2>::new(1.0, 2.0)).norm() < 0.5, None), 0.2);

    let (lo, hi) = (Vector::<3>::new(-1.0, 0.0, 0.5), Vector::<3>::new(1.0, 0.5, 2.0));
    let cuboid = Cuboid::new(lo, hi).unwrap();
    agrees(&cuboid, |x| ((0..3).all(|k| x[k] > lo[k] && x[k] < hi[k]), None), 0.3);

    // A cone frustum along z from radius 0.5 at z = 0 to 0.25 at z = 2, capped by balls of
    // those radii about its ends.
    let (a, b) = (Vector::<3>::new(0.0, 0.0, 0.0), Vector::<3>::new(0.0, 0.0, 2.0));
    let tube = TaperedTube::new(a, b, 0.5, 0.25).unwrap();
    agrees(
        &tube,
        |x| {
            let rho = (x[0] * x[0] + x[1] * x[1]).sqrt();
            let inside = if x[2] <= 0.0 {
                (x - a).norm() < 0.5
            } else if x[2] >= 2.0 {
                (x - b).norm() < 0.25
            } else {
                rho < 0.5 - 0.125 * x[2]
            };
            (inside, None)
        },
        0.3,
    );
    assert!(Ball::new(c, 0.0).is_err() && TaperedTube::new(a, a, 0.5, 0.5).is_err());
    assert!(Cuboid::new(hi, lo).is_err() && Union::<3>::new(vec![]).is_err());
}

#[test]
fn a_vessel_tree_is_the_union_of_its_tubes() {
    // A Y: a parent along z and two daughters from its end, 20° and −25° off the axis.
    let j = Vector::<3>::new(0.0, 0.0, 4.0);
    let tilt = |deg: f64| Vector::<3>::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
    let segs = [
        (Vector::<3>::zeros(), j, 1.0, 1.0),
        (j, j + tilt(20.0) * 4.0, 0.9, 0.6),
        (j, j + tilt(-25.0) * 3.0, 0.6, 0.5),
    ];
    let tree = Union::vessel_tree(&segs).unwrap();
    let tubes: Vec<TaperedTube<3>> =
        segs.iter().map(|&(a, b, ra, rb)| TaperedTube::new(a, b, ra, rb).unwrap()).collect();
    agrees(&tree, |x| (tubes.iter().any(|t| t.contains(x)), None), 0.5);
    let (lo, hi) = tree.bounds();
    assert!((lo[2] + 1.0).abs() < 1e-12 && (hi[2] - (4.0 + 4.0 * 20f64.to_radians().cos() + 0.9)).abs() < 1e-12);
}

#[test]
fn a_closed_mesh_agrees_with_the_solid_it_was_triangulated_from() {
    // A ball of radius 1 triangulated at 0.05: inside the mesh wherever the ball is, except
    // within the chord error of the facets (about 0.001 at this spacing).
    let f = |x: &Vector<3>| x.norm() - 1.0;
    let tris = triangulate_implicit(f, Vector::<3>::repeat(-1.2), Vector::<3>::repeat(1.2), 0.05);
    let mesh = TriMesh::new(vec![("ball".into(), tris)]).unwrap();
    let pts = scatter(Vector::<3>::repeat(-1.3), Vector::<3>::repeat(1.3), 3000);
    let mut checked = 0;
    for x in &pts {
        let r = x.norm();
        if (r - 1.0).abs() > 0.01 {
            assert_eq!(mesh.contains(x), r < 1.0, "at radius {r}");
            let d = mesh.distance_within(x, 0.5);
            assert!((d - (r - 1.0)).abs() < 0.01 || (d.abs() >= 0.5 && (r - 1.0).abs() >= 0.49), "at radius {r}: {d}");
            checked += 1;
        }
    }
    assert!(checked > 2900);
    // The mesh as any other shape: filled at 0.05 it holds the ball's volume to 1 %.
    let n = fill(&mesh, Vector::<3>::zeros(), 0.05).unwrap().len();
    let v = n as f64 * 0.05f64.powi(3);
    assert!((v / (4.0 / 3.0 * PI) - 1.0).abs() < 0.01, "{v}");
}

#[test]
fn the_fill_holds_the_shapes_volume_and_the_wall_layers_lie_where_they_claim() {
    let dx = 0.02;
    // A disc of radius 0.5 on a lattice of 0.02: area within 0.5 % of π/4.
    let disc = Ball::new(Vector::<2>::new(0.013, -0.007), 0.5).unwrap();
    let inside = fill(&disc, Vector::<2>::zeros(), dx).unwrap();
    let area = inside.len() as f64 * dx * dx;
    assert!((area / (PI * 0.25) - 1.0).abs() < 0.005, "{area}");
    // Sites on the lattice aligned with the origin: at (i + ½) dx.
    for x in &inside {
        for k in 0..2 {
            let i = x[k] / dx - 0.5;
            assert!((i - i.round()).abs() < 1e-9);
        }
    }
    // Three wall layers: every site outside and within three spacings of the circle, the
    // annulus's area to 1 %, and no site of the lattice in that annulus left out.
    let wall = wall_shell(&disc, Vector::<2>::zeros(), dx, 3).unwrap();
    assert!(wall.iter().all(|x| (0.0..3.0 * dx).contains(&disc.signed_distance(x))));
    let annulus = PI * ((0.5 + 3.0 * dx).powi(2) - 0.25);
    assert!((wall.len() as f64 * dx * dx / annulus - 1.0).abs() < 0.01, "{}", wall.len());
    let all =
        fill(&Ball::new(Vector::<2>::new(0.013, -0.007), 0.5 + 3.0 * dx).unwrap(), Vector::<2>::zeros(), dx).unwrap();
    assert_eq!(all.len(), inside.len() + wall.len());
    // A user's own signed distance: the half-plane y < x inside a box.
    let wedge =
        Implicit::new(|x: &Vector<2>| (x[1] - x[0]) / 2f64.sqrt(), Vector::<2>::zeros(), Vector::<2>::repeat(1.0))
            .unwrap();
    let sites = fill(&wedge, Vector::<2>::zeros(), 0.1).unwrap();
    assert_eq!(sites.len(), 45);
    assert!(sites.iter().all(|x| x[1] < x[0]));
    let parts: Vec<Arc<dyn Shape<2>>> = vec![Arc::new(disc), Arc::new(wedge)];
    assert!(Union::new(parts).unwrap().contains(&Vector::<2>::new(0.9, 0.1)));
}
