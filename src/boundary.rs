//! The boundary trait and the periodic box the engine applies.

use crate::dim::Vector;
use crate::error::{Result, SphError};
use crate::material::Material;
use crate::neighbour::NeighbourList;
use crate::particles::Particles;

/// Axes along which the domain wraps, with the box extent on each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicBox<const D: usize> {
    /// Lower corner (used on periodic axes only).
    pub min: Vector<D>,
    /// Upper corner (used on periodic axes only).
    pub max: Vector<D>,
    /// Which axes are periodic.
    pub axes: [bool; D],
}

impl<const D: usize> Default for PeriodicBox<D> {
    fn default() -> Self {
        Self::none()
    }
}

impl<const D: usize> PeriodicBox<D> {
    /// No periodic axis.
    pub fn none() -> Self {
        Self { min: Vector::zeros(), max: Vector::zeros(), axes: [false; D] }
    }

    /// Whether any axis is periodic.
    pub fn any(&self) -> bool {
        self.axes.iter().any(|&a| a)
    }

    /// Box length along axis `k`.
    pub fn length(&self, k: usize) -> f64 {
        self.max[k] - self.min[k]
    }

    /// Minimum-image separation: wraps `d` on periodic axes into `[−L/2, L/2]`.
    #[inline]
    pub fn min_image(&self, mut d: Vector<D>) -> Vector<D> {
        for k in 0..D {
            if self.axes[k] {
                let l = self.max[k] - self.min[k];
                d[k] -= l * (d[k] / l).round();
            }
        }
        d
    }

    /// Wraps a position into the box on periodic axes.
    #[inline]
    pub fn wrap(&self, mut x: Vector<D>) -> Vector<D> {
        for k in 0..D {
            if self.axes[k] {
                let l = self.max[k] - self.min[k];
                let mut y = x[k] - self.min[k];
                y -= l * (y / l).floor();
                // Rounding can land exactly on L; keep the half-open interval.
                if y >= l {
                    y -= l;
                }
                x[k] = self.min[k] + y;
            }
        }
        x
    }

    /// Combines two boxes; an axis declared periodic by both must have the same extent.
    pub fn merge(&self, other: &Self) -> Result<Self> {
        let mut out = *self;
        for k in 0..D {
            if other.axes[k] {
                if self.axes[k] && (self.min[k] != other.min[k] || self.max[k] != other.max[k]) {
                    return Err(SphError::IncompatibleBoundary {
                        boundary: "periodic".into(),
                        reason: format!("two boundaries declare axis {k} periodic with different extents"),
                    });
                }
                out.axes[k] = true;
                out.min[k] = other.min[k];
                out.max[k] = other.max[k];
            }
        }
        Ok(out)
    }
}

/// What a boundary hook may read and change during a step.
pub struct StepContext<'a, const D: usize> {
    /// The particle store: boundaries may change values, life status, spawn and delete.
    pub particles: &'a mut Particles<D>,
    /// Simulated time at this hook.
    pub time: f64,
    /// Current time step.
    pub dt: f64,
    /// Step counter (number of completed steps).
    pub step: u64,
    /// The periodic box in force.
    pub periodic: &'a PeriodicBox<D>,
    /// Kernel support radius in units of h.
    pub support: f64,
    /// The materials, indexed by each particle's material id: a boundary that sets a
    /// particle's pressure can give it the density its material's equation of state has for
    /// that pressure ([`Material::density`]), so that the density terms agree with it.
    pub materials: &'a [Box<dyn Material<D>>],
    /// Pressures this step's force pass gives walls and mothers (`(slot, p)`) instead of their
    /// extrapolation from the fluid (Adami et al. 2012), with the density their material's
    /// equation of state has for it: a pressure-driven inlet's mothers carry the inlet's
    /// pressure so. Read after [`Boundary::after_neighbour_search`] and emptied before it, so a
    /// boundary pushes its entries there each step; entries for other particles are ignored,
    /// and of several for one slot the last pushed holds.
    pub wall_pressures: &'a mut Vec<(usize, f64)>,
}

/// A boundary strategy: periodic axes, inflow/outflow, planes, …
///
/// The solver calls the hooks in this order in every step: [`Boundary::prescribe`] after the first
/// half kick, [`Boundary::after_drift`] after positions move (and periodic wrapping),
/// [`Boundary::after_neighbour_search`] once neighbour lists are fresh (if it spawns or deletes,
/// the solver searches again), then after the forces and the second half kick
/// [`Boundary::prescribe`] again. Several boundaries compose as a `Vec<Box<dyn Boundary<D>>>`,
/// called in order.
pub trait Boundary<const D: usize>: Send + Sync {
    /// A short name for messages.
    fn name(&self) -> &str;

    /// Axes this boundary makes periodic, if any. The engine then wraps positions and uses
    /// minimum-image separations on them.
    fn periodic(&self) -> Option<PeriodicBox<D>> {
        None
    }

    /// Checks that the boundary fits the initial particles; called once when the simulation is
    /// built. `support` is the kernel support radius in units of h.
    fn validate(&self, _particles: &Particles<D>, _support: f64) -> Result<()> {
        Ok(())
    }

    /// Called after positions are updated (and wrapped). May change status, spawn and delete.
    fn after_drift(&mut self, _ctx: &mut StepContext<'_, D>) -> Result<()> {
        Ok(())
    }

    /// Called with fresh neighbour lists. May change status and values, spawn and delete; the
    /// solver then brings the lists up to date for the spawned and deleted particles before
    /// computing forces (a particle moved here is not searched again).
    fn after_neighbour_search(&mut self, _ctx: &mut StepContext<'_, D>, _neighbours: &NeighbourList) -> Result<()> {
        Ok(())
    }

    /// Called after every velocity update: overwrite the velocities of particles whose velocity is
    /// prescribed (new-borns of an inlet, a moving wall, …).
    fn prescribe(&mut self, _particles: &mut Particles<D>, _time: f64) {}

    /// What identifies how this boundary is set up, as labelled parts (one per inlet, say),
    /// computed once from the initial particles when the simulation is built: its parameters
    /// and its prescriptions sampled where and when they act. A checkpoint is restored only into
    /// a simulation whose boundaries give the same parts, and a part that differs is named in the
    /// refusal, so that a run does not go on silently under another inlet profile. Closures
    /// cannot be compared, their values can: sample them. Defaults to nothing (a boundary whose
    /// set-up lives in the particles, which are fingerprinted anyway).
    fn fingerprint(&self, _particles: &Particles<D>) -> Vec<(String, Vec<u8>)> {
        Vec::new()
    }

    /// State the boundary carries from one step to the next (counters, a record of what it
    /// did), for [`crate::Simulation::write_checkpoint`]; [`crate::checkpoint::encode`] is the
    /// encoding the built-ins use. A boundary whose only state lives in the particle store keeps
    /// the default, which stores nothing.
    fn save_state(&self) -> Result<Vec<u8>> {
        Ok(Vec::new())
    }

    /// Takes back what [`Boundary::save_state`] stored, when a run goes on from a checkpoint.
    fn restore_state(&mut self, _state: &[u8]) -> Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_and_minimum_image_on_chosen_axes() {
        let pb = PeriodicBox::<3> {
            min: Vector::<3>::new(0.0, -1.0, 0.0),
            max: Vector::<3>::new(2.0, 1.0, 0.0),
            axes: [true, true, false],
        };
        let x = pb.wrap(Vector::<3>::new(2.5, -1.25, 7.0));
        assert!((x - Vector::<3>::new(0.5, 0.75, 7.0)).norm() < 1e-12);
        let d = pb.min_image(Vector::<3>::new(1.9, -1.5, 5.0));
        assert!((d - Vector::<3>::new(-0.1, 0.5, 5.0)).norm() < 1e-12);
        // Exactly on the upper face wraps to the lower one.
        assert_eq!(pb.wrap(Vector::<3>::new(2.0, 0.0, 0.0))[0], 0.0);
        let none = PeriodicBox::<1>::none();
        assert_eq!(none.wrap(Vector::<1>::new(-3.0)), Vector::<1>::new(-3.0));
    }

    #[test]
    fn merging_boxes_checks_extents() {
        let a = PeriodicBox::<2> { min: Vector::zeros(), max: Vector::<2>::new(1.0, 0.0), axes: [true, false] };
        let b = PeriodicBox::<2> { min: Vector::zeros(), max: Vector::<2>::new(0.0, 2.0), axes: [false, true] };
        let m = a.merge(&b).unwrap();
        assert_eq!(m.axes, [true, true]);
        assert_eq!(m.length(1), 2.0);
        let c = PeriodicBox::<2> { min: Vector::zeros(), max: Vector::<2>::new(3.0, 0.0), axes: [true, false] };
        assert!(a.merge(&c).is_err());
    }
}
