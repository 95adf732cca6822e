//! Particle set-up for sphkit, written against sphkit's public API only, as a user's crate
//! would be: lattices in any orientation, channels along any direction, walls along polylines,
//! body-fitted pipes, shapes by their signed distance (balls, boxes, tapered tubes, vessel
//! trees, closed STL surfaces, your own function) with their fill and wall layers, and the
//! lifecycle's inlets and outlets built from a segment or a disc.
//!
//! Generators return places (and, where particles stand for unequal volumes, the volume of
//! each, as a [`Sample`]); a [`Resolution`] (spacing, smoothing length, rest density) turns
//! them into particles. The inlets and outlets return particles directly, since their
//! statuses, groups and smoothing lengths belong together.
//!
//! A channel at 30° with a lifecycle inlet and outlet, started empty:
//!
//! ```
//! use sphkit::{LifeStatus, Particles, SimulationBuilder, Vector};
//! use sphkit_boundaries::{profiles, Inlet, Lifecycle, Outlet};
//! use sphkit_geometry::{Channel, Resolution};
//! use sphkit_kernels::QuinticSpline;
//! use sphkit_materials::NewtonianFluid;
//!
//! # fn main() -> sphkit::Result<()> {
//! let dx = 1.0 / 16.0;
//! let res = Resolution::<2>::new(dx, dx, 1.0)?;
//! let dir = Vector::<2>::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
//! let channel = Channel::new(Vector::<2>::zeros(), dir, 4.0, 1.0)?;
//! let velocity = profiles::parabolic_channel(channel.start(), dir, 0.5, 1.0)?;
//! let mut particles: Vec<_> = channel.walls(dx, 3, 3.0 * dx)?.iter().map(|s| res.wall(s.pos)).collect();
//! particles.extend(channel.inlet(dx)?.inlet(&res, 0, &QuinticSpline, &velocity));
//! particles.extend(channel.outlet(dx)?.outlet(&res, 1));
//! let lifecycle = Lifecycle::new()
//!     .inlet(0, Inlet::new("inlet", velocity, 1.0))
//!     .outlet(1, Outlet::new("outlet"));
//! let sim = SimulationBuilder::new(Particles::from_inits(particles)?, QuinticSpline)
//!     .material(NewtonianFluid::new(1.0, 10.0, 0.1)?)
//!     .boundary(lifecycle)
//!     .build()?;
//! assert_eq!(sim.particles().count_status(LifeStatus::NewBorn), 16);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{LifeStatus, ParticleInit, Result, SphError, Tensor, Vector};

mod channel;
pub mod mesh;
mod openings;
mod packing;
pub mod shapes;
mod walls;

pub use channel::Channel;
pub use openings::{Opening, KILLER_H};
pub use packing::{Packed, Packing};
pub use shapes::{fill, wall_shell, wall_sites, Ball, Cuboid, Implicit, Shape, TaperedTube, Union};
pub use walls::{polyline_wall, Side};

/// What turns places into particles: the spacing `dx` (each particle at a lattice site stands
/// for `dx^D`), the smoothing length `h` and the rest density `rho0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution<const D: usize> {
    /// Particle spacing.
    pub dx: f64,
    /// Smoothing length.
    pub h: f64,
    /// Rest density.
    pub rho0: f64,
}

impl<const D: usize> Resolution<D> {
    /// Spacing, smoothing length and rest density, each finite and positive.
    pub fn new(dx: f64, h: f64, rho0: f64) -> Result<Self> {
        positive("particle spacing", dx)?;
        positive("smoothing length", h)?;
        positive("rest density", rho0)?;
        Ok(Self { dx, h, rho0 })
    }

    /// Mass of a particle at a lattice site: `rho0 · dx^D`.
    pub fn mass(&self) -> f64 {
        self.rho0 * self.dx.powi(D as i32)
    }

    /// A fluid (adult) particle at rest at `pos`, of the lattice mass.
    pub fn fluid(&self, pos: Vector<D>) -> ParticleInit<D> {
        ParticleInit::new(pos, self.mass(), self.rho0, self.h)
    }

    /// A wall particle at `pos`, of the lattice mass.
    pub fn wall(&self, pos: Vector<D>) -> ParticleInit<D> {
        self.fluid(pos).with_status(LifeStatus::Wall)
    }

    /// A fluid particle for a sample: its mass `rho0` times the sample's volume.
    pub fn sample(&self, s: &Sample<D>) -> ParticleInit<D> {
        ParticleInit::new(s.pos, self.rho0 * s.volume, self.rho0, self.h)
    }
}

/// A particle's place and the volume it stands for (its mass is the density times it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const D: usize> {
    /// Position.
    pub pos: Vector<D>,
    /// Volume (area in 2D, length in 1D).
    pub volume: f64,
}

/// Refuses a value that is not finite and > 0, naming it.
pub(crate) fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SphError::param(name, v, "must be finite and > 0"))
    }
}

/// Refuses a point with a non-finite coordinate, naming it.
pub(crate) fn finite<const D: usize>(name: &str, v: &Vector<D>) -> Result<()> {
    match v.iter().find(|c| !c.is_finite()) {
        Some(&c) => Err(SphError::param(name, c, "must be finite")),
        None => Ok(()),
    }
}

/// The lattice of spacing `dx` filling the box `[0, extent)` of the frame whose origin is
/// `origin` and whose axes are the columns of `axes` (orthonormal; a rotation, or a reflection):
/// `origin + axes · p` for each cell-centred point `p` of [`sphkit::geometry::lattice`].
///
/// Refused with [`SphError::InvalidParameter`] for axes that are not orthonormal (to 1e-9), a
/// non-positive spacing or a negative or non-finite extent.
pub fn oriented_lattice<const D: usize>(
    origin: Vector<D>,
    axes: Tensor<D>,
    extent: Vector<D>,
    dx: f64,
) -> Result<Vec<Vector<D>>> {
    positive("lattice spacing", dx)?;
    let off = (axes.transpose() * axes - Tensor::<D>::identity()).abs().max();
    if off.is_nan() || off > 1e-9 {
        return Err(SphError::param("lattice axes (|AᵀA − I|)", off, "the axes must be orthonormal"));
    }
    if let Some(&e) = extent.iter().find(|e| !(e.is_finite() && **e >= 0.0)) {
        return Err(SphError::param("lattice extent", e, "must be finite and ≥ 0"));
    }
    finite("lattice origin", &origin)?;
    Ok(lattice(Vector::<D>::zeros(), extent, dx).into_iter().map(|p| origin + axes * p).collect())
}

/// A right-handed orthonormal frame whose first axis is `axis` (normalised): the columns
/// `(a, e2, e3)`, `e2` taken from the coordinate axis least aligned with `a`, so that a frame
/// along x is the identity.
pub fn frame(axis: Vector<3>) -> Result<Tensor<3>> {
    let l = axis.norm();
    positive("axis length", l)?;
    let a = axis / l;
    let k = (0..3).min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs())).unwrap_or(0);
    let mut helper = Vector::<3>::zeros();
    helper[k] = 1.0;
    let e2 = (helper - a * helper.dot(&a)).normalize();
    let e3 = a.cross(&e2);
    Ok(Tensor::<3>::from_columns(&[a, e2, e3]))
}

/// The particles of a straight pipe built body-fitted, in rings: its fluid and its wall.
#[derive(Debug, Clone, PartialEq)]
pub struct Pipe {
    /// The lumen's particles.
    pub fluid: Vec<Sample<3>>,
    /// The wall's particles, `layers` rings beyond the radius.
    pub wall: Vec<Sample<3>>,
    /// Radial spacing of the rings (`radius / rings`).
    pub dr: f64,
    /// Spacing of the layers along the axis (`length / layers`).
    pub dl: f64,
}

/// A pipe of `radius` and `length` from `start` along `axis`, built of concentric rings instead
/// of being cut from a Cartesian lattice, so that its wall is a smooth cylinder rather than a
/// staircase.
///
/// The lumen holds `n = round(radius/dx)` rings of radius `(k + ½) dr`, `dr = radius/n`, each with
/// the whole number of particles nearest to its circumference over `dr`, each particle standing
/// for its share of the annulus `k dr … (k+1) dr`; the wall holds `wall_layers` more rings beyond
/// `radius` in the same way, so that its surface is at `radius` exactly. Layers of rings are
/// `dl = length / round(length/dx)` apart along the axis, the first at `dl/2` (so that the pipe
/// fits a periodic box of that length), each turned by half a gap against the last so that
/// particles do not line up along the axis.
///
/// In a steady shear-thinning pipe flow at 12 across this took the profile error from 2.85 %
/// (Carreau) and 3.91 % (Casson) of the centreline velocity with the lattice-cut pipe to 1.27 %
/// and 1.36 % (`examples/non_newtonian_channel.rs`, `docs/validation.md`).
pub fn pipe_rings(
    start: Vector<3>,
    axis: Vector<3>,
    radius: f64,
    length: f64,
    dx: f64,
    wall_layers: usize,
) -> Result<Pipe> {
    positive("pipe radius", radius)?;
    positive("pipe length", length)?;
    positive("particle spacing", dx)?;
    finite("pipe start", &start)?;
    let e = frame(axis)?;
    let (a, e2, e3) = (e.column(0).into_owned(), e.column(1).into_owned(), e.column(2).into_owned());
    let rings = (radius / dx).round().max(1.0) as usize;
    let layers = (length / dx).round().max(1.0) as usize;
    let (dr, dl) = (radius / rings as f64, length / layers as f64);
    let mut pipe = Pipe { fluid: Vec::new(), wall: Vec::new(), dr, dl };
    for k in 0..rings + wall_layers {
        let r = (k as f64 + 0.5) * dr;
        let count = ((2.0 * PI * r / dr).round() as usize).max(1);
        let volume = 2.0 * PI * r * dr * dl / count as f64;
        for layer in 0..layers {
            let turn = if layer % 2 == 0 { 0.0 } else { 0.5 };
            for c in 0..count {
                let phi = 2.0 * PI * (c as f64 + turn) / count as f64;
                let pos = start + a * ((layer as f64 + 0.5) * dl) + (e2 * phi.cos() + e3 * phi.sin()) * r;
                let sample = Sample { pos, volume };
                if k < rings {
                    pipe.fluid.push(sample);
                } else {
                    pipe.wall.push(sample);
                }
            }
        }
    }
    Ok(pipe)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotated_lattice_keeps_its_spacing_and_refuses_skewed_axes() {
        let (c, s) = ((PI / 6.0).cos(), (PI / 6.0).sin());
        let axes = Tensor::<2>::new(c, -s, s, c);
        let pts = oriented_lattice(Vector::<2>::new(1.0, 2.0), axes, Vector::<2>::new(1.0, 0.5), 0.1).unwrap();
        assert_eq!(pts.len(), 50);
        // Every point's nearest neighbour is one spacing away; the first sits half a spacing
        // into the rotated box.
        for (i, p) in pts.iter().enumerate() {
            let nearest =
                pts.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, q)| (p - q).norm()).fold(f64::MAX, f64::min);
            assert!((nearest - 0.1).abs() < 1e-12, "{nearest}");
        }
        assert!((pts[0] - (Vector::<2>::new(1.0, 2.0) + axes * Vector::<2>::new(0.05, 0.05))).norm() < 1e-12);
        let skew = Tensor::<2>::new(1.0, 0.5, 0.0, 1.0);
        assert!(oriented_lattice(Vector::<2>::zeros(), skew, Vector::<2>::new(1.0, 1.0), 0.1).is_err());
        assert!(oriented_lattice(Vector::<2>::zeros(), axes, Vector::<2>::new(1.0, 1.0), 0.0).is_err());
    }

    #[test]
    fn a_frame_along_an_axis_is_right_handed_and_along_x_the_identity() {
        assert!((frame(Vector::<3>::new(2.0, 0.0, 0.0)).unwrap() - Tensor::<3>::identity()).norm() < 1e-15);
        let f = frame(Vector::<3>::new(1.0, 2.0, -2.0)).unwrap();
        assert!((f.transpose() * f - Tensor::<3>::identity()).norm() < 1e-12);
        assert!((f.determinant() - 1.0).abs() < 1e-12);
        assert!((f.column(0) - Vector::<3>::new(1.0, 2.0, -2.0) / 3.0).norm() < 1e-15);
        assert!(frame(Vector::<3>::zeros()).is_err());
    }

    #[test]
    fn a_ring_pipe_fills_its_lumen_and_its_wall_starts_at_the_radius() {
        let (start, axis) = (Vector::<3>::new(0.3, -1.0, 2.0), Vector::<3>::new(0.0, 1.0, 1.0));
        let (radius, length, dx) = (0.5, 1.0, 0.1);
        let pipe = pipe_rings(start, axis, radius, length, dx, 3).unwrap();
        let a = axis.normalize();
        let radial = |p: &Vector<3>| {
            let d = p - start;
            (d - a * d.dot(&a)).norm()
        };
        // The lumen's volume, to rounding; every wall particle one of three rings beyond R.
        let v: f64 = pipe.fluid.iter().map(|s| s.volume).sum();
        assert!((v / (PI * radius * radius * length) - 1.0).abs() < 1e-12, "{v}");
        assert!(pipe.fluid.iter().all(|s| radial(&s.pos) < radius));
        for s in &pipe.wall {
            let ring = (radial(&s.pos) - radius) / pipe.dr - 0.5;
            assert!((ring - ring.round()).abs() < 1e-9 && (0.0..=2.0).contains(&ring.round()), "{ring}");
        }
        let first = pipe.wall.iter().map(|s| radial(&s.pos)).fold(f64::MAX, f64::min);
        assert!((first - (radius + 0.5 * pipe.dr)).abs() < 1e-12);
        // Along the axis: layers dl apart from dl/2 to length − dl/2.
        let along: Vec<f64> = pipe.fluid.iter().map(|s| (s.pos - start).dot(&a)).collect();
        let (lo, hi) = along.iter().fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        assert!((lo - 0.5 * pipe.dl).abs() < 1e-12 && (hi - (length - 0.5 * pipe.dl)).abs() < 1e-12);
        assert!(pipe_rings(start, axis, -1.0, length, dx, 3).is_err());
        assert!(pipe_rings(start, Vector::<3>::zeros(), radius, length, dx, 3).is_err());
    }
}
