//! Walls along a polyline (2D): layers of particles parallel to each segment, arcs around the
//! outer side of each bend, and the overlap on the inner side of a bend cut where the segments'
//! layers meet.

use sphkit::{Result, SphError, Vector};

use crate::Sample;

/// Which side of a polyline, looking along it from its first point, the wall lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// To the left (the direction turned by +90°).
    Left,
    /// To the right (the direction turned by −90°).
    Right,
}

impl Side {
    /// The unit normal towards this side of the direction `t` (a unit vector).
    pub fn normal(self, t: &Vector<2>) -> Vector<2> {
        match self {
            Side::Left => Vector::<2>::new(-t[1], t[0]),
            Side::Right => Vector::<2>::new(t[1], -t[0]),
        }
    }
}

fn distance_to_segment(x: &Vector<2>, a: &Vector<2>, b: &Vector<2>) -> f64 {
    let d = b - a;
    let t = ((x - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (x - (a + d * t)).norm()
}

/// Wall particles in `layers` layers of spacing `dx` on one `side` of the polyline `points`,
/// the polyline being the wall's surface (the fluid lies on the other side).
///
/// Along each segment of length `L` the particles are `L / round(L/dx)` apart, at half that from
/// the segment's ends, layer `k` at `(k + ½) dx` from the segment; each stands for its share of
/// its layer's strip. Where the polyline bends away from the wall, the gap between the
/// segments' layers is filled by arcs about the vertex (layer `k` at radius `(k + ½) dx`, the
/// whole number of particles nearest to its arc length over `dx`); where it bends towards the
/// wall, a particle is kept only where its own segment is the nearest (the layers meet on the
/// bisector) and not within `dx/2` of one already placed. Every particle thus lies at
/// `(k + ½) dx` from the polyline for one `k < layers`. The polyline is open: the wall ends with
/// its first and last segments (extend them past an inlet or outlet so that the wall covers the
/// kernel support there).
///
/// Refused for fewer than two points, non-finite or repeated points, a spacing that is not
/// finite and positive, or no layers.
pub fn polyline_wall(points: &[Vector<2>], side: Side, dx: f64, layers: usize) -> Result<Vec<Sample<2>>> {
    if points.len() < 2 {
        return Err(SphError::Empty("segments of a wall polyline (it needs two points or more)".into()));
    }
    if let Some(c) = points.iter().flat_map(|p| p.iter()).find(|c| !c.is_finite()) {
        return Err(SphError::param("wall polyline point", *c, "must be finite"));
    }
    crate::positive("wall spacing", dx)?;
    if layers == 0 {
        return Err(SphError::param("wall layers", 0.0, "must be at least 1"));
    }
    let segments: Vec<(Vector<2>, Vector<2>)> = points.windows(2).map(|w| (w[0], w[1])).collect();
    if let Some((a, b)) = segments.iter().find(|(a, b)| (b - a).norm() <= 1e-12 * dx) {
        return Err(SphError::param("wall polyline segment length", (b - a).norm(), "points must not repeat"));
    }
    let nearest_is = |x: &Vector<2>, j: usize| {
        let own = distance_to_segment(x, &segments[j].0, &segments[j].1);
        segments.iter().enumerate().all(|(i, (a, b))| {
            let d = distance_to_segment(x, a, b);
            i == j || d > own + 1e-9 * dx || (d >= own - 1e-9 * dx && j < i)
        })
    };
    // Particles can only crowd each other near a bend: only those are compared.
    let reach = (layers as f64 + 1.0) * dx;
    let bends: Vec<Vector<2>> = points[1..points.len() - 1].to_vec();
    let mut out: Vec<Sample<2>> = Vec::new();
    let mut crowded: Vec<Vector<2>> = Vec::new();
    let mut place = |s: Sample<2>, out: &mut Vec<Sample<2>>| {
        if bends.iter().any(|v| (s.pos - v).norm() < reach) {
            if crowded.iter().any(|q| (q - s.pos).norm() < 0.5 * dx) {
                return;
            }
            crowded.push(s.pos);
        }
        out.push(s);
    };
    for (j, (a, b)) in segments.iter().enumerate() {
        let len = (b - a).norm();
        let t = (b - a) / len;
        let w = side.normal(&t);
        if j > 0 {
            // The bend at `a`: the angle from the last segment's direction to this one's,
            // positive for a left turn.
            let (pa, _) = segments[j - 1];
            let t0 = (a - pa).normalize();
            let turn = (t0[0] * t[1] - t0[1] * t[0]).atan2(t0.dot(&t));
            let away = match side {
                Side::Left => turn < 0.0,
                Side::Right => turn > 0.0,
            };
            if away && turn.abs() > 1e-9 {
                let w0 = side.normal(&t0);
                let start = w0[1].atan2(w0[0]);
                for k in 0..layers {
                    let r = (k as f64 + 0.5) * dx;
                    let count = (turn.abs() * r / dx).round() as usize;
                    for c in 0..count {
                        let phi = start + turn * (c as f64 + 0.5) / count as f64;
                        let pos = a + Vector::<2>::new(phi.cos(), phi.sin()) * r;
                        place(Sample { pos, volume: turn.abs() * r * dx / count as f64 }, &mut out);
                    }
                }
            }
        }
        let n = ((len / dx).round() as usize).max(1);
        let ds = len / n as f64;
        for k in 0..layers {
            for i in 0..n {
                let pos = a + t * ((i as f64 + 0.5) * ds) + w * ((k as f64 + 0.5) * dx);
                if nearest_is(&pos, j) {
                    place(Sample { pos, volume: ds * dx }, &mut out);
                }
            }
        }
    }
    Ok(out)
}
