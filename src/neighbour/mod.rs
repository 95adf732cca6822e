//! Neighbour search behind one trait: a cell-linked list (paper section 4.4), a k-d tree on kiddo,
//! and brute force for reference.
//!
//! **Pair rule.** Particles `i ≠ j` are neighbours when their (minimum-image) distance is below
//! `support · max(h_i, h_j)`. Taking the larger smoothing length makes the relation symmetric and
//! guarantees that the list contains every pair the solver can see, since the solver evaluates a
//! pair with the mean `h̄ = (h_i + h_j)/2 ≤ max(h_i, h_j)`. Boundaries that judge contact with one
//! particle's own h (a killer's small h, a mother's tuned h) filter the list further.

mod brute_force;
mod cell_list;
mod kd_tree;

pub use brute_force::BruteForce;
pub use cell_list::CellList;
pub use kd_tree::KdTreeSearch;

use rayon::prelude::*;

use crate::boundary::PeriodicBox;
use crate::error::{Result, SphError};
use crate::particles::Particles;

/// Neighbour lists, one contiguous list per slot (empty for dead slots), each sorted by slot.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NeighbourList {
    lists: Vec<Vec<u32>>,
    generation: u64,
}

impl NeighbourList {
    /// An empty set of lists.
    pub fn new() -> Self {
        Self::default()
    }

    /// Neighbours of slot `i` (excluding `i` itself), in increasing slot order.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        self.lists.get(i).map(|l| l.as_slice()).unwrap_or(&[])
    }

    /// Number of slots covered.
    pub fn len(&self) -> usize {
        self.lists.len()
    }

    /// Whether no slot is covered.
    pub fn is_empty(&self) -> bool {
        self.lists.is_empty()
    }

    /// Total number of (directed) pairs.
    pub fn total_pairs(&self) -> usize {
        self.lists.iter().map(|l| l.len()).sum()
    }

    /// The [`Particles::generation`] the lists were built for.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Mutable access for search implementations: resizes to `n` slots, clearing every list but
    /// keeping their capacity (no allocation per step once warm).
    pub fn prepare(&mut self, n: usize, generation: u64) -> &mut [Vec<u32>] {
        self.lists.resize_with(n, Vec::new);
        for l in &mut self.lists {
            l.clear();
        }
        self.generation = generation;
        &mut self.lists
    }

    /// Brings the lists up to date after the slots in `changed` were deleted or spawned (a slot
    /// may be both: deleted and reused) while no other particle moved, giving exactly the lists
    /// a full search would. `was_alive[i]` tells whether slot `i` held a live particle when the
    /// lists were built (slots past its end did not exist). Each spawned particle is tested
    /// against every live slot, so this pays only for a few changes among many particles.
    pub(crate) fn update<const D: usize>(
        &mut self,
        particles: &Particles<D>,
        support: f64,
        periodic: &PeriodicBox<D>,
        changed: &[usize],
        was_alive: &[bool],
    ) {
        let n = particles.len();
        self.lists.resize_with(n, Vec::new);
        let (pos, h, alive) = (particles.pos(), particles.h(), particles.alive());
        replace_slots(
            &mut self.lists,
            changed,
            |r| was_alive.get(r).copied().unwrap_or(false),
            alive,
            |a, j| within_support(periodic.min_image(pos[a] - pos[j]).norm_squared(), h[a], h[j], support),
        );
        self.generation = particles.generation();
    }
}

/// Brings the lists of a symmetric pair relation up to date after the slots in `changed`
/// (ascending) were deleted or spawned (a slot may be both: deleted and reused): each slot that
/// held a particle (`was_alive`) leaves the lists its own list names, and each live one gets the
/// live slots `j` with `pair(a, j)`, tested against every slot, and joins their lists.
pub(crate) fn replace_slots(
    lists: &mut [Vec<u32>],
    changed: &[usize],
    was_alive: impl Fn(usize) -> bool,
    alive: &[bool],
    pair: impl Fn(usize, usize) -> bool + Sync,
) {
    for &r in changed {
        if !was_alive(r) {
            continue;
        }
        let old = std::mem::take(&mut lists[r]);
        for &j in &old {
            let list = &mut lists[j as usize];
            if let Ok(k) = list.binary_search(&(r as u32)) {
                list.remove(k);
            }
        }
    }
    let spawned: Vec<usize> = changed.iter().copied().filter(|&a| alive[a]).collect();
    let n = lists.len();
    let found: Vec<Vec<u32>> = spawned
        .par_iter()
        .map(|&a| (0..n).filter(|&j| j != a && alive[j] && pair(a, j)).map(|j| j as u32).collect())
        .collect();
    for (&a, list) in spawned.iter().zip(found) {
        for &j in &list {
            // A spawned neighbour's own list is complete already.
            if spawned.binary_search(&(j as usize)).is_err() {
                let other = &mut lists[j as usize];
                if let Err(k) = other.binary_search(&(a as u32)) {
                    other.insert(k, a as u32);
                }
            }
        }
        lists[a] = list;
    }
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

    /// Live slots in cell order from the last search, if the method has cells; the solver uses it
    /// to sort the particle store for memory locality.
    fn cell_order(&self) -> Option<&[usize]> {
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
