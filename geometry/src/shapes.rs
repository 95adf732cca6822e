//! Regions of space by their signed distance (negative inside, zero on the surface, positive
//! outside), and the lattice particles that fill them or lie in layers outside them.
//!
//! A vessel is the inside of a [`Shape`]: a ball, a box, a tapered tube along a centreline
//! segment, the union of several (a vessel tree: the carotid's CCA, ICA and ECA), a closed
//! surface mesh ([`crate::mesh::TriMesh`]) or any function the user writes ([`Implicit`]).
//! [`fill`] puts fluid on the lattice sites inside; [`wall_shell`] puts wall particles on the
//! sites within a number of layers outside.

use std::sync::Arc;

use sphkit::geometry::lattice;
use sphkit::{Result, SphError, Vector};

use crate::mesh::TriMesh;
use crate::{finite, positive};

/// A region of space given by a signed distance.
///
/// The distance need only be exact near the surface (within the wall layers): the tapered tube
/// and the union are exact in sign everywhere and exact in value where one part's surface is
/// nearest, which is what the fill and the wall layers use.
pub trait Shape<const D: usize>: Send + Sync {
    /// Signed distance of `x` from the surface: negative inside.
    fn signed_distance(&self, x: &Vector<D>) -> f64;

    /// A box `(lo, hi)` that holds the whole inside.
    fn bounds(&self) -> (Vector<D>, Vector<D>);

    /// The signed distance where its magnitude is below `reach`; beyond, any value of the
    /// right sign and a magnitude of at least `reach`. Shapes whose distance is costly far from
    /// their surface (a mesh) answer faster; the rest return [`Shape::signed_distance`].
    fn distance_within(&self, x: &Vector<D>, reach: f64) -> f64 {
        let _ = reach;
        self.signed_distance(x)
    }

    /// Whether `x` lies inside (strictly).
    fn contains(&self, x: &Vector<D>) -> bool {
        self.signed_distance(x) < 0.0
    }

    /// Outward unit normal at `x`: the gradient of the signed distance by central differences
    /// over `step` (zero where the gradient vanishes, as at a ball's centre).
    fn normal(&self, x: &Vector<D>, step: f64) -> Vector<D> {
        self.normal_within(x, step, f64::INFINITY)
    }

    /// [`Shape::normal`] from [`Shape::distance_within`] `reach`: for points within `reach` of
    /// the surface, at the cost of the bounded distance.
    fn normal_within(&self, x: &Vector<D>, step: f64, reach: f64) -> Vector<D> {
        let g = Vector::<D>::from_fn(|k, _| {
            let d = Vector::<D>::from_fn(|j, _| if j == k { step } else { 0.0 });
            self.distance_within(&(x + d), reach) - self.distance_within(&(x - d), reach)
        });
        let n = g.norm();
        if n > 0.0 {
            g / n
        } else {
            g
        }
    }
}

/// A disc (2D) or ball (3D).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball<const D: usize> {
    centre: Vector<D>,
    radius: f64,
}

impl<const D: usize> Ball<D> {
    /// The ball of `radius` about `centre`; refused for a non-finite centre or a radius that is
    /// not finite and positive.
    pub fn new(centre: Vector<D>, radius: f64) -> Result<Self> {
        finite("ball centre", &centre)?;
        positive("ball radius", radius)?;
        Ok(Self { centre, radius })
    }
}

impl<const D: usize> Shape<D> for Ball<D> {
    fn signed_distance(&self, x: &Vector<D>) -> f64 {
        (x - self.centre).norm() - self.radius
    }

    fn bounds(&self) -> (Vector<D>, Vector<D>) {
        (self.centre.add_scalar(-self.radius), self.centre.add_scalar(self.radius))
    }
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid<const D: usize> {
    lo: Vector<D>,
    hi: Vector<D>,
}

impl<const D: usize> Cuboid<D> {
    /// The box between the corners `lo` and `hi`; refused unless `lo < hi` on every axis.
    pub fn new(lo: Vector<D>, hi: Vector<D>) -> Result<Self> {
        finite("box corner", &lo)?;
        finite("box corner", &hi)?;
        if let Some(k) = (0..D).find(|&k| lo[k] >= hi[k]) {
            return Err(SphError::param("box extent", hi[k] - lo[k], "must be > 0 on every axis"));
        }
        Ok(Self { lo, hi })
    }
}

impl<const D: usize> Shape<D> for Cuboid<D> {
    fn signed_distance(&self, x: &Vector<D>) -> f64 {
        // Per axis, the distance past the nearer face (negative inside the slab).
        let q = Vector::<D>::from_fn(|k, _| (self.lo[k] - x[k]).max(x[k] - self.hi[k]));
        let outside = q.map(|c| c.max(0.0)).norm();
        outside + q.max().min(0.0)
    }

    fn bounds(&self) -> (Vector<D>, Vector<D>) {
        (self.lo, self.hi)
    }
}

/// A tube along the segment `a → b` whose radius varies linearly from `ra` at `a` to `rb` at
/// `b`, closed by round ends: the points whose distance from the segment (clamped to its ends)
/// is below the local radius. The union of such tubes is a vessel tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaperedTube<const D: usize> {
    /// Start of the centreline segment.
    pub a: Vector<D>,
    /// End of the centreline segment.
    pub b: Vector<D>,
    /// Radius at `a`.
    pub ra: f64,
    /// Radius at `b`.
    pub rb: f64,
}

impl<const D: usize> TaperedTube<D> {
    /// The tube from `a` (radius `ra`) to `b` (radius `rb`); refused for coincident ends or a
    /// radius that is not finite and positive.
    pub fn new(a: Vector<D>, b: Vector<D>, ra: f64, rb: f64) -> Result<Self> {
        finite("tube end", &a)?;
        finite("tube end", &b)?;
        positive("tube length", (b - a).norm())?;
        positive("tube radius", ra)?;
        positive("tube radius", rb)?;
        Ok(Self { a, b, ra, rb })
    }

    /// Where along the segment `x` projects (0 at `a`, 1 at `b`, clamped).
    pub fn along(&self, x: &Vector<D>) -> f64 {
        let d = self.b - self.a;
        ((x - self.a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
    }
}

impl<const D: usize> Shape<D> for TaperedTube<D> {
    fn signed_distance(&self, x: &Vector<D>) -> f64 {
        let t = self.along(x);
        (x - (self.a + (self.b - self.a) * t)).norm() - (self.ra + (self.rb - self.ra) * t)
    }

    fn bounds(&self) -> (Vector<D>, Vector<D>) {
        let r = self.ra.max(self.rb);
        (self.a.inf(&self.b).add_scalar(-r), self.a.sup(&self.b).add_scalar(r))
    }
}

/// The union of shapes: the smallest of their signed distances (exact in sign; exact in value
/// outside, and inside wherever one part's surface is nearest).
#[derive(Clone)]
pub struct Union<const D: usize> {
    parts: Vec<Arc<dyn Shape<D>>>,
}

impl<const D: usize> Union<D> {
    /// The union of `parts`; refused when there are none.
    pub fn new(parts: Vec<Arc<dyn Shape<D>>>) -> Result<Self> {
        if parts.is_empty() {
            return Err(SphError::Empty("parts of a union of shapes".into()));
        }
        Ok(Self { parts })
    }

    /// A vessel tree: the union of tapered tubes along centreline segments
    /// `(start, end, radius at start, radius at end)`.
    pub fn vessel_tree(segments: &[(Vector<D>, Vector<D>, f64, f64)]) -> Result<Self> {
        let parts = segments
            .iter()
            .map(|&(a, b, ra, rb)| TaperedTube::new(a, b, ra, rb).map(|t| Arc::new(t) as Arc<dyn Shape<D>>))
            .collect::<Result<Vec<_>>>()?;
        Self::new(parts)
    }

    /// The parts, in the order given.
    pub fn parts(&self) -> &[Arc<dyn Shape<D>>] {
        &self.parts
    }
}

impl<const D: usize> Shape<D> for Union<D> {
    fn signed_distance(&self, x: &Vector<D>) -> f64 {
        self.parts.iter().map(|s| s.signed_distance(x)).fold(f64::INFINITY, f64::min)
    }

    fn bounds(&self) -> (Vector<D>, Vector<D>) {
        self.parts
            .iter()
            .map(|s| s.bounds())
            .fold((Vector::<D>::repeat(f64::INFINITY), Vector::<D>::repeat(f64::NEG_INFINITY)), |(lo, hi), (l, h)| {
                (lo.inf(&l), hi.sup(&h))
            })
    }
}

/// A shape given by a user's signed-distance function and a box holding its inside.
pub struct Implicit<const D: usize, F> {
    f: F,
    lo: Vector<D>,
    hi: Vector<D>,
}

impl<const D: usize, F: Fn(&Vector<D>) -> f64 + Send + Sync> Implicit<D, F> {
    /// The shape `f(x) < 0` inside the box `lo … hi`.
    pub fn new(f: F, lo: Vector<D>, hi: Vector<D>) -> Result<Self> {
        Cuboid::new(lo, hi)?;
        Ok(Self { f, lo, hi })
    }
}

impl<const D: usize, F: Fn(&Vector<D>) -> f64 + Send + Sync> Shape<D> for Implicit<D, F> {
    fn signed_distance(&self, x: &Vector<D>) -> f64 {
        (self.f)(x)
    }

    fn bounds(&self) -> (Vector<D>, Vector<D>) {
        (self.lo, self.hi)
    }
}

/// A closed surface mesh as a shape: the distance to its nearest triangle (any patch, caps
/// included), negative inside.
impl Shape<3> for TriMesh {
    fn signed_distance(&self, x: &Vector<3>) -> f64 {
        let (lo, hi) = self.bounds();
        // Farther than any point of the mesh: the search always finds the nearest triangle.
        let reach = (hi - lo).norm() + (x - 0.5 * (lo + hi)).norm();
        self.distance_within(x, reach)
    }

    fn distance_within(&self, x: &Vector<3>, reach: f64) -> f64 {
        let d = self.nearest(x, reach, |_| true).map_or(reach, |(d, _)| d);
        if self.contains(x) {
            -d
        } else {
            d
        }
    }

    fn bounds(&self) -> (Vector<3>, Vector<3>) {
        TriMesh::bounds(self)
    }

    fn contains(&self, x: &Vector<3>) -> bool {
        TriMesh::contains(self, x)
    }
}

/// The sites of the lattice of spacing `dx` whose first site is at `origin + dx/2` (on every
/// axis, and so on in whole spacings both ways) that cover the box `lo … hi`.
fn sites<const D: usize>(origin: Vector<D>, lo: Vector<D>, hi: Vector<D>, dx: f64) -> Vec<Vector<D>> {
    let start = origin.zip_map(&lo, |o, l| o - ((o - l) / dx).ceil() * dx);
    let end = origin.zip_map(&hi, |o, h| o + ((h - o) / dx).ceil() * dx);
    lattice(start, end, dx)
}

/// The lattice sites inside `shape`: the cell-centred lattice of spacing `dx` aligned with
/// `origin` (its sites at `origin + (i + ½) dx` on every axis), cut by the signed distance.
/// Each site stands for the volume `dx^D`.
pub fn fill<const D: usize>(shape: &dyn Shape<D>, origin: Vector<D>, dx: f64) -> Result<Vec<Vector<D>>> {
    positive("lattice spacing", dx)?;
    finite("lattice origin", &origin)?;
    let (lo, hi) = shape.bounds();
    Ok(sites(origin, lo, hi, dx).into_iter().filter(|x| shape.contains(x)).collect())
}

/// The lattice sites (aligned as in [`fill`]) outside `shape` within `layers` spacings of its
/// surface: `0 ≤ d < layers · dx`. Wall particles for the fluid that [`fill`] puts inside.
pub fn wall_shell<const D: usize>(
    shape: &dyn Shape<D>,
    origin: Vector<D>,
    dx: f64,
    layers: usize,
) -> Result<Vec<Vector<D>>> {
    positive("lattice spacing", dx)?;
    finite("lattice origin", &origin)?;
    if layers == 0 {
        return Err(SphError::param("wall layers", 0.0, "must be at least 1"));
    }
    let thick = layers as f64 * dx;
    let (lo, hi) = shape.bounds();
    let (lo, hi) = (lo.add_scalar(-thick), hi.add_scalar(thick));
    Ok(sites(origin, lo, hi, dx)
        .into_iter()
        .filter(|x| {
            let d = shape.distance_within(x, 2.0 * thick);
            (0.0..thick).contains(&d)
        })
        .collect())
}

/// Wall-shear sites (`sphkit::WallSite`) on the surface of `shape` beside the given points
/// (typically the first layer of wall particles, `0 ≤ d < dx`): each point is moved along the
/// distance's gradient onto the surface, `x − d ∇d`, and the site's normal is `−∇d`, into the
/// fluid. `step` is the difference step of the gradient (a small fraction of the spacing). A
/// point farther than `reach` from the surface is refused: its projection would not be the
/// wall it stands for.
pub fn wall_sites<const D: usize>(
    shape: &dyn Shape<D>,
    points: &[Vector<D>],
    step: f64,
    reach: f64,
) -> Result<Vec<sphkit::WallSite<D>>> {
    positive("gradient step", step)?;
    positive("wall site reach", reach)?;
    points
        .iter()
        .map(|x| {
            finite("wall site point", x)?;
            let d = shape.distance_within(x, 2.0 * reach);
            if d.abs() > reach {
                return Err(SphError::param("wall site distance", d, format!("more than {reach} from the surface")));
            }
            let n = shape.normal_within(x, step, 2.0 * reach);
            sphkit::WallSite::new(x - n * d, -n)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_sites_lie_on_the_surface_with_the_normal_inwards() {
        let ball = Ball::<3>::new(Vector::<3>::zeros(), 1.0).unwrap();
        let pts: Vec<Vector<3>> = (0..50)
            .map(|k| {
                let (a, b) = (k as f64 * 0.37, k as f64 * 0.91);
                Vector::<3>::new(a.cos() * b.sin(), a.sin() * b.sin(), b.cos()) * (1.0 + 0.002 * k as f64)
            })
            .collect();
        let sites = wall_sites(&ball, &pts, 1e-4, 0.2).unwrap();
        for (s, x) in sites.iter().zip(&pts) {
            assert!((s.point.norm() - 1.0).abs() < 1e-6, "{}", s.point.norm());
            assert!((s.normal + x.normalize()).norm() < 1e-6, "{:?}", s.normal);
        }
        assert!(wall_sites(&ball, &[Vector::<3>::new(2.0, 0.0, 0.0)], 1e-4, 0.2).is_err());
    }

    #[test]
    fn a_box_has_the_exact_distance_inside_and_outside() {
        let b = Cuboid::new(Vector::<2>::new(0.0, 0.0), Vector::<2>::new(2.0, 1.0)).unwrap();
        assert!((b.signed_distance(&Vector::<2>::new(1.0, 0.5)) + 0.5).abs() < 1e-15);
        assert!((b.signed_distance(&Vector::<2>::new(3.0, 2.0)) - 2f64.sqrt()).abs() < 1e-15);
        assert!((b.signed_distance(&Vector::<2>::new(1.0, -0.25)) - 0.25).abs() < 1e-15);
        assert!(Cuboid::new(Vector::<2>::new(0.0, 0.0), Vector::<2>::new(0.0, 1.0)).is_err());
    }
}
