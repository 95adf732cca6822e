//! Neighbour search behind one trait: a cell-linked list (paper section 4.4), a k-d tree on kiddo,
//! and brute force for reference.
//!
//! **Pair rule.** Particles `i ≠ j` are neighbours when their (minimum-image) distance is below
//! `support · max(h_i, h_j)` and they are not both fixed boundary particles ([`stores_pair`]).
//! Taking the larger smoothing length makes the relation symmetric and guarantees that the list
//! contains every pair the solver can see, since the solver evaluates a pair with the mean
//! `h̄ = (h_i + h_j)/2 ≤ max(h_i, h_j)`. Boundaries that judge contact with one particle's own h
//! (a killer's small h, a mother's tuned h) filter the list further.
//!
//! The lists live in one flat table ([`NeighbourList`]: offsets and indices), rebuilt by every
//! search.

mod brute_force;
mod cell_list;
mod kd_tree;
mod table;

pub use brute_force::BruteForce;
pub use cell_list::CellList;
pub use kd_tree::KdTreeSearch;
pub use table::{NeighbourList, Neighbours};

use crate::boundary::PeriodicBox;
use crate::error::{Result, SphError};
use crate::particles::Particles;
use crate::status::LifeStatus;

/// Whether a particle of status `s` is a fixed boundary particle (a wall, a mother or a killer):
/// no step pass computes one of these from another, so pairs of two of them are neither searched
/// nor stored ([`stores_pair`]).
#[inline]
pub const fn is_fixed_boundary(s: LifeStatus) -> bool {
    matches!(s, LifeStatus::Wall | LifeStatus::Mother | LifeStatus::Killer)
}

/// Whether the neighbour table keeps the pair of particles with statuses `a` and `b`: every pair
/// but those of two fixed boundary particles. A wall dummy reads only fluid (its pressure and
/// velocity are extrapolated from the fluid), a mother or a killer only the new-borns or dying
/// particles it touches; the rest of the wall lattice around it would be most of the table (in a
/// vessel the wall dummies outnumber the blood) and no term would read it.
#[inline]
pub const fn stores_pair(a: LifeStatus, b: LifeStatus) -> bool {
    !(is_fixed_boundary(a) && is_fixed_boundary(b))
}

/// A neighbour search strategy.
pub trait NeighbourSearch<const D: usize>: Send + Sync {
    /// A short name for messages.
    fn name(&self) -> &str;

    /// Rebuilds `out` for the live particles following the pair rule of this module.
    fn search(
        &mut self,
        particles: &Particles<D>,
        support: f64,
        periodic: &PeriodicBox<D>,
        out: &mut NeighbourList,
    ) -> Result<()>;

    /// Live slots of `particles` (as they are at the last search) in the order of the cells of
    /// that search, if the method has cells; the solver uses it to sort the particle store for
    /// memory locality.
    fn cell_order(&mut self, _particles: &Particles<D>) -> Option<&[u32]> {
        None
    }
}

/// The pair rule: whether `i` and `j` are neighbours, given their minimum-image separation squared.
#[inline]
pub fn within_support(r2: f64, hi: f64, hj: f64, support: f64) -> bool {
    let rc = support * hi.max(hj);
    r2 < rc * rc
}

/// Calls `f` with every index combination `idx` with `idx[k] < lens[k]`, axis 0 fastest (the
/// odometer over candidate cells or periodic images).
#[inline]
pub(crate) fn for_each_index<const D: usize>(lens: [usize; D], mut f: impl FnMut(&[usize; D])) {
    let mut idx = [0usize; D];
    loop {
        f(&idx);
        let mut k = 0;
        loop {
            if k == D {
                return;
            }
            idx[k] += 1;
            if idx[k] < lens[k] {
                break;
            }
            idx[k] = 0;
            k += 1;
        }
    }
}

/// Checks that the periodic box is large enough for minimum-image separations with cut-off `rc`.
pub(crate) fn check_box<const D: usize>(periodic: &PeriodicBox<D>, rc: f64) -> Result<()> {
    for k in 0..D {
        if periodic.axes[k] && periodic.length(k) < 2.0 * rc {
            return Err(SphError::IncompatibleBoundary {
                boundary: "periodic".into(),
                reason: format!(
                    "box length {} along axis {k} is less than twice the interaction radius {rc}",
                    periodic.length(k)
                ),
            });
        }
    }
    Ok(())
}
