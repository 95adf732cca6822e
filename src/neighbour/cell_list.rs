use rayon::prelude::*;

use super::{
    check_box, for_each_index, is_fixed_boundary, stores_pair, within_support, NeighbourList, NeighbourSearch,
};
use crate::boundary::PeriodicBox;
use crate::error::{Result, SphError};
use crate::particles::Particles;

/// Cell-linked list (paper section 4.4): particles sorted by cell, each particle testing the
/// cells within one interaction radius of its own. Cells are half an interaction radius wide and
/// a particle tests the 5^D cells around it: in 3D that is 125 cells of volume `(rc/2)³`, 15.6 rc³
/// in all, against 27 rc³ for cells one radius wide, so 1.7 times fewer candidates per particle
/// (1.4 times in 2D). Positions and smoothing lengths are copied into cell order, and the five
/// cells of a row along the first axis are read as one run of memory.
///
/// [`NeighbourSearch::cell_order`] still orders particles by cells one interaction radius wide,
/// as before the cells were halved, so that the solver's re-sort of the store, and with it every
/// result, is bitwise what it was.
///
/// Cells are stored densely while their number is of the order of the particle count; a sparse
/// domain (a long thin vessel in a large bounding box, one stray particle far away) switches to a
/// sorted list of occupied cells looked up by binary search, so memory stays O(N).
///
/// **Skin (Verlet lists).** With a skin (the default, [`CellList::DEFAULT_SKIN`] of the
/// interaction radius), the cells are searched with the radius widened by the skin, and the
/// candidate lists are kept while no particle has moved more than half the skin since they were
/// built (particles spawned or deleted in between are inserted and removed, as the solver's own
/// update does). Each search then only filters the kept candidates by the pair rule at the
/// present positions: the lists are exactly those of a search from scratch, in the same order,
/// so results stay bitwise as without the skin, at a fraction of the cost while particles move
/// little per step. [`CellList::with_skin`]`(0.0)` searches from scratch every time.
#[derive(Debug, Clone)]
pub struct CellList<const D: usize> {
    /// Skin as a fraction of the interaction radius (0: no candidate lists kept).
    skin: f64,
    /// The kept candidate lists.
    verlet: Verlet<D>,
    /// Live slots sorted by cell key (`u32`, as the neighbour table's slots).
    sorted: Vec<u32>,
    /// Dense mode: start of each cell in `sorted` (length cells + 1). Empty in sparse mode.
    dense_start: Vec<u32>,
    /// Sparse mode: occupied keys and their starts in `sorted`.
    sparse_keys: Vec<u64>,
    sparse_start: Vec<u32>,
    /// (key, slot) scratch, kept to avoid an allocation per search.
    pairs: Vec<(u64, usize)>,
    /// Grid of cells one radius wide that [`NeighbourSearch::cell_order`] sorts by.
    order_grid: Option<Grid<D>>,
    /// That order (scratch of [`NeighbourSearch::cell_order`]) and its cells' starts.
    order: Vec<u32>,
    order_start: Vec<u32>,
}

impl<const D: usize> Default for CellList<D> {
    fn default() -> Self {
        Self::new()
    }
}

/// Candidate (Verlet) lists, kept in the rows of the neighbour table behind each slot's
/// neighbours: every pair whose reference positions lie within `radius`. A particle's reference
/// position is where it was when the lists were built (or when it was spawned), so a pair outside
/// them is still farther apart than `radius` minus the two displacements since.
#[derive(Debug, Clone, Default)]
struct Verlet<const D: usize> {
    /// Whether the lists describe the particles (false before the first build).
    built: bool,
    /// Marks the table that holds these candidates ([`NeighbourList`]'s owner).
    token: u64,
    /// Reference positions in single precision (8 bytes per particle less in 2D, 12 in 3D): the
    /// rounding is added to each displacement ([`displacement`]).
    reference: Vec<[f32; D]>,
    /// What each slot held at the last search, to find the slots spawned, deleted or turned into
    /// (or out of) fixed boundary particles since.
    slots: Vec<SlotTag>,
    radius: f64,
    periodic: Option<PeriodicBox<D>>,
    /// Times the lists were built from the cells.
    builds: u64,
    /// The slots changed since the last search (scratch).
    changed: Vec<usize>,
    /// A spawned particle's candidates (scratch).
    found: Vec<usize>,
    row: Vec<u32>,
}

/// What a slot held at a search: the lists of a slot whose tag changed are rebuilt. One word:
/// the particle's id (ids count up from 0 and stay far below 2^63) shifted left, and a low bit
/// that marks a fixed boundary particle, whose pairs with other such particles are not kept;
/// all ones for a dead slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct SlotTag(u64);

impl SlotTag {
    const DEAD: Self = Self(u64::MAX);

    fn of<const D: usize>(p: &Particles<D>, i: usize) -> Self {
        if p.alive()[i] {
            Self((p.id()[i] << 1) | is_fixed_boundary(p.status()[i]) as u64)
        } else {
            Self::DEAD
        }
    }

    fn alive(self) -> bool {
        self != Self::DEAD
    }
}

/// Marks each build of candidate lists, so that a search knows its own in a table.
static NEXT_TOKEN: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// More changed slots than this since the last search and the lists are rebuilt: each spawned
/// particle is tested against every slot.
const MAX_UPDATES: usize = 32;

/// Cells searched on either side of a particle's own cell, each half an interaction radius wide.
const REACH: i64 = 2;
/// Cells per axis in the stencil.
const STENCIL: usize = 2 * REACH as usize + 1;

/// Geometry of the cell grid for one search.
#[derive(Debug, Clone, Copy)]
struct Grid<const D: usize> {
    origin: [f64; D],
    width: [f64; D],
    dims: [u64; D],
    periodic: [bool; D],
}

impl<const D: usize> Grid<D> {
    fn coords(&self, x: &crate::dim::Vector<D>) -> [u64; D] {
        let mut c = [0u64; D];
        for k in 0..D {
            let f = ((x[k] - self.origin[k]) / self.width[k]).floor();
            c[k] = if f <= 0.0 { 0 } else { (f as u64).min(self.dims[k] - 1) };
        }
        c
    }

    fn key(&self, c: &[u64; D]) -> u64 {
        let mut key = 0u64;
        for k in (0..D).rev() {
            key = key * self.dims[k] + c[k];
        }
        key
    }

    /// Distinct cells to visit along axis `k` around cell coordinate `c`.
    fn axis_candidates(&self, k: usize, c: u64) -> ([u64; STENCIL], usize) {
        let n = self.dims[k];
        let mut out = [0u64; STENCIL];
        let mut len = 0;
        for d in -REACH..=REACH {
            let v = c as i64 + d;
            let v = if self.periodic[k] {
                v.rem_euclid(n as i64) as u64
            } else if v < 0 || v >= n as i64 {
                continue;
            } else {
                v as u64
            };
            if !out[..len].contains(&v) {
                out[len] = v;
                len += 1;
            }
        }
        (out, len)
    }
}

impl<const D: usize> CellList<D> {
    /// The default skin, as a fraction of the interaction radius.
    pub const DEFAULT_SKIN: f64 = 0.1;

    /// An empty cell list with the default skin.
    pub fn new() -> Self {
        Self::with_skin(Self::DEFAULT_SKIN)
    }

    /// An empty cell list keeping candidate lists with this skin, as a fraction of the
    /// interaction radius (0 searches from scratch every time; negative or non-finite values
    /// count as 0). On a periodic axis the widened radius is held below half the box.
    pub fn with_skin(skin: f64) -> Self {
        Self {
            skin: if skin.is_finite() && skin > 0.0 { skin } else { 0.0 },
            verlet: Verlet::default(),
            sorted: Vec::new(),
            dense_start: Vec::new(),
            sparse_keys: Vec::new(),
            sparse_start: Vec::new(),
            pairs: Vec::new(),
            order_grid: None,
            order: Vec::new(),
            order_start: Vec::new(),
        }
    }

    /// The skin, as a fraction of the interaction radius.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// How many times the candidate lists were built from the cells (every other search only
    /// filtered them); 0 without a skin.
    pub fn candidate_builds(&self) -> u64 {
        self.verlet.builds
    }

    /// Slots (in `sorted`) of the cells with keys `lo..=hi`.
    fn keys_range(&self, lo: u64, hi: u64) -> std::ops::Range<usize> {
        if !self.dense_start.is_empty() {
            self.dense_start[lo as usize] as usize..self.dense_start[hi as usize + 1] as usize
        } else {
            let a = self.sparse_keys.partition_point(|&k| k < lo);
            let b = self.sparse_keys.partition_point(|&k| k <= hi);
            if a == b {
                0..0
            } else {
                self.sparse_start[a] as usize..self.sparse_start[b] as usize
            }
        }
    }

    /// Bounding box of the live particles.
    fn bounds(particles: &Particles<D>) -> ([f64; D], [f64; D]) {
        let pos = particles.pos();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for i in particles.alive_indices() {
            for k in 0..D {
                lo[k] = lo[k].min(pos[i][k]);
                hi[k] = hi[k].max(pos[i][k]);
            }
        }
        (lo, hi)
    }

    /// Cells at least `rc / reach` wide over the box `lo..hi` (the periodic box on its axes).
    fn build_grid(lo: [f64; D], hi: [f64; D], rc: f64, reach: i64, periodic: &PeriodicBox<D>) -> Result<Grid<D>> {
        let w = rc / reach as f64;
        let mut grid = Grid { origin: [0.0; D], width: [w; D], dims: [1; D], periodic: periodic.axes };
        let mut total: f64 = 1.0;
        for k in 0..D {
            if periodic.axes[k] {
                // At least `w` wide, so that REACH cells span the radius.
                let l = periodic.length(k);
                let n = (l / w).floor().max(1.0);
                grid.origin[k] = periodic.min[k];
                grid.width[k] = l / n;
                grid.dims[k] = n as u64;
            } else {
                grid.origin[k] = lo[k];
                let n = ((hi[k] - lo[k]) / w).floor() + 1.0;
                grid.dims[k] = n as u64;
            }
            total *= grid.dims[k] as f64;
        }
        if !total.is_finite() || total > 1e18 {
            return Err(SphError::param("cell count", total, "domain too large for the interaction radius"));
        }
        Ok(grid)
    }
}

/// A reference position in single precision.
fn single<const D: usize>(x: &crate::dim::Vector<D>) -> [f32; D] {
    std::array::from_fn(|k| x[k] as f32)
}

/// A single-precision reference position, back in double.
fn double<const D: usize>(r: &[f32; D]) -> crate::dim::Vector<D> {
    crate::dim::Vector::<D>::from_fn(|k, _| f64::from(r[k]))
}

/// How far a particle at `x` may have moved since its reference position `r` was taken: the
/// distance between them plus what rounding the reference to single precision can have hidden
/// (half a unit in the last place: below `|r| 2⁻²³`, and the subnormals' absolute error). An
/// overflowed reference gives an infinite distance, and the lists are rebuilt.
fn displacement<const D: usize>(periodic: &PeriodicBox<D>, x: &crate::dim::Vector<D>, r: &[f32; D]) -> f64 {
    let r = double(r);
    periodic.min_image(x - r).norm() + r.norm() * f64::from(f32::EPSILON) + 1e-40
}

/// Sorts the live slots by cell `key` (slots ascending within a cell) into `sorted` and tells
/// whether it did so densely: a counting sort while the cells cost no more than a few words
/// per particle (`start` then holds each cell's first entry, one entry more than cells), else
/// a sort of (key, slot) pairs left in `pairs` (and `start` empty). Both give the order of a
/// sort of the pairs; the counting sort without their 16 bytes per particle.
fn sort_by_cell<const D: usize>(
    particles: &Particles<D>,
    key: impl Fn(usize) -> u64,
    n_cells: u64,
    sorted: &mut Vec<u32>,
    start: &mut Vec<u32>,
    pairs: &mut Vec<(u64, usize)>,
) -> bool {
    sorted.clear();
    start.clear();
    if n_cells as usize <= 32 * particles.n_alive() + 4096 {
        let n_cells = n_cells as usize;
        start.resize(n_cells + 1, 0);
        for i in particles.alive_indices() {
            start[key(i) as usize + 1] += 1;
        }
        for c in 0..n_cells {
            start[c + 1] += start[c];
        }
        sorted.resize(particles.n_alive(), 0);
        for i in particles.alive_indices() {
            let c = key(i) as usize;
            sorted[start[c] as usize] = i as u32;
            start[c] += 1;
        }
        // Each start has moved on to the next cell's: back by one cell.
        start.copy_within(0..n_cells, 1);
        start[0] = 0;
        true
    } else {
        pairs.clear();
        pairs.extend(particles.alive_indices().map(|i| (key(i), i)));
        pairs.par_sort_unstable();
        sorted.extend(pairs.iter().map(|p| p.1 as u32));
        false
    }
}

impl<const D: usize> CellList<D> {
    /// Sorts the live particles into cells at least `radius / REACH` wide over `lo..hi`, with
    /// their slots in that order. The scans read positions through the slots rather than from
    /// a copy in cell order: the solver keeps the store itself sorted by cells, so the reads
    /// are nearly sequential, and a copy would cost 16–24 bytes per particle.
    fn sort_into_cells(
        &mut self,
        particles: &Particles<D>,
        lo: [f64; D],
        hi: [f64; D],
        radius: f64,
        periodic: &PeriodicBox<D>,
    ) -> Result<Grid<D>> {
        let grid = Self::build_grid(lo, hi, radius, REACH, periodic)?;
        let pos = particles.pos();
        let key = |i: usize| grid.key(&grid.coords(&pos[i]));
        let n_cells: u64 = grid.dims.iter().product();
        self.sparse_keys.clear();
        self.sparse_start.clear();
        let dense = sort_by_cell(particles, key, n_cells, &mut self.sorted, &mut self.dense_start, &mut self.pairs);
        if !dense {
            for (idx, &(key, _)) in self.pairs.iter().enumerate() {
                if self.sparse_keys.last() != Some(&key) {
                    self.sparse_keys.push(key);
                    self.sparse_start.push(idx as u32);
                }
            }
            self.sparse_start.push(self.pairs.len() as u32);
        }
        Ok(grid)
    }

    /// Pushes onto `list` the particles in the cells around live particle `i` that the pair
    /// rule's status test keeps ([`stores_pair`]) and that `accept` (squared minimum-image
    /// distance, `h_i`, `h_j`), sorted by slot if `sort` (unsorted when only the length is wanted).
    #[allow(clippy::too_many_arguments)]
    fn scan_row(
        &self,
        grid: &Grid<D>,
        particles: &Particles<D>,
        periodic: &PeriodicBox<D>,
        i: usize,
        list: &mut Vec<u32>,
        accept: &(impl Fn(f64, f64, f64) -> bool + Sync),
        sort: bool,
    ) {
        let (pos, h, status) = (particles.pos(), particles.h(), particles.status());
        let wraps = periodic.any();
        let (xi, hi, si) = (pos[i], h[i], status[i]);
        let c = grid.coords(&xi);
        let cands: [([u64; STENCIL], usize); D] = std::array::from_fn(|k| grid.axis_candidates(k, c[k]));
        // Along the first axis the candidate cells form at most two runs of consecutive keys
        // (two where a periodic axis wraps), each one range of `sorted`.
        let (first, n_first) = cands[0];
        let mut runs = [(0u64, 0u64); STENCIL];
        let mut n_runs = 0;
        for &v in &first[..n_first] {
            if n_runs > 0 && runs[n_runs - 1].1 + 1 == v {
                runs[n_runs - 1].1 = v;
            } else {
                runs[n_runs] = (v, v);
                n_runs += 1;
            }
        }
        let mut lens: [usize; D] = std::array::from_fn(|k| cands[k].1);
        lens[0] = n_runs;
        for_each_index::<D>(lens, |idx| {
            let mut cell: [u64; D] = std::array::from_fn(|k| cands[k].0[idx[k]]);
            let (a, b) = runs[idx[0]];
            cell[0] = a;
            let key = grid.key(&cell);
            let range = self.keys_range(key, key + (b - a));
            for &j in &self.sorted[range] {
                let ju = j as usize;
                // The status test first: a wall's cells are mostly walls, which it never stores.
                if ju == i || !stores_pair(si, status[ju]) {
                    continue;
                }
                let d = xi - pos[ju];
                let r2 = if wraps { periodic.min_image(d).norm_squared() } else { d.norm_squared() };
                if accept(r2, hi, h[ju]) {
                    list.push(j);
                }
            }
        });
        // Cells come in increasing key order (but for periodic wrap-around), and after the
        // solver's periodic re-sort of the store slots follow cells: the list is a few
        // ascending runs, which the stable sort merges in about linear time.
        if sort {
            list.sort();
        }
    }

    /// The interaction radius widened by the skin, held below half of every periodic box length
    /// (so that a minimum image stays the only image within it).
    fn widened(&self, rc: f64, periodic: &PeriodicBox<D>) -> f64 {
        let mut radius = rc * (1.0 + self.skin);
        for k in 0..D {
            if periodic.axes[k] {
                radius = radius.min(0.5 * periodic.length(k));
            }
        }
        radius
    }

    /// Brings the candidate lists in `out` up to date with the slots spawned or deleted since
    /// the last search and tells whether they still hold every pair within `rc`: false when they
    /// were never built (or `out` holds another search's), the box or the radius changed, too
    /// many slots changed, or some particle moved half the skin. The lists are left inconsistent
    /// only when the answer is false.
    fn keep_candidates(
        &mut self,
        particles: &Particles<D>,
        rc: f64,
        periodic: &PeriodicBox<D>,
        out: &mut NeighbourList,
    ) -> bool {
        let v = &mut self.verlet;
        let n = particles.len();
        if !v.built || out.owner() != v.token || v.periodic != Some(*periodic) || rc >= v.radius || n < v.slots.len() {
            return false;
        }
        let (pos, alive, status) = (particles.pos(), particles.alive(), particles.status());
        let mut changed = std::mem::take(&mut v.changed);
        changed.clear();
        // One past the limit is enough to refuse: a scratch of every slot (the first search finds
        // them all changed) would be kept for the run.
        changed.extend(
            (0..n)
                .filter(|&i| v.slots.get(i).is_none_or(|was| *was != SlotTag::of(particles, i)))
                .take(MAX_UPDATES + 1),
        );
        if changed.len() > MAX_UPDATES {
            v.changed = changed;
            return false;
        }
        out.resize(n);
        v.reference.resize(n, [0.0; D]);
        v.slots.resize(n, SlotTag::DEAD);
        // What a changed slot held leaves the rows it was a candidate in.
        for &r in &changed {
            if v.slots[r].alive() {
                for k in 0..out.row(r).len() {
                    let j = out.row(r)[k] as usize;
                    out.remove(j, r as u32);
                }
            }
            out.clear_row(r);
        }
        // Spawned particles are placed at their present positions before any is tested, so that
        // two spawned together see each other; the relation (one radius for all pairs) is
        // symmetric.
        for &a in &changed {
            if alive[a] {
                v.reference[a] = single(&pos[a]);
            }
        }
        let r2max = v.radius * v.radius;
        let reference = &v.reference;
        for &a in &changed {
            if !alive[a] {
                continue;
            }
            let found = &mut v.found;
            found.clear();
            found.par_extend((0..n).into_par_iter().filter(|&j| {
                j != a
                    && alive[j]
                    && stores_pair(status[a], status[j])
                    && periodic.min_image(double(&reference[a]) - double(&reference[j])).norm_squared() < r2max
            }));
            let found: &[usize] = found;
            v.row.clear();
            v.row.extend(found.iter().map(|&j| j as u32));
            out.set_row(a, &v.row);
            for &j in found {
                out.insert(j, a as u32);
            }
        }
        for &i in &changed {
            v.slots[i] = SlotTag::of(particles, i);
        }
        v.changed = changed;
        // A pair missing from the lists was at least `radius` apart at its reference positions,
        // so it is still farther apart than `rc` while each particle has moved less than half of
        // `radius - rc` (with a margin for rounding).
        let reference = &v.reference;
        let d = (0..n)
            .into_par_iter()
            .filter(|&i| alive[i])
            .map(|i| displacement(periodic, &pos[i], &reference[i]))
            .reduce(|| 0.0, f64::max);
        d < 0.5 * (v.radius - rc) * (1.0 - 1e-9)
    }
}

impl<const D: usize> NeighbourSearch<D> for CellList<D> {
    fn name(&self) -> &str {
        "cell-list"
    }

    fn search(
        &mut self,
        particles: &Particles<D>,
        support: f64,
        periodic: &PeriodicBox<D>,
        out: &mut NeighbourList,
    ) -> Result<()> {
        let rc = support * particles.max_h();
        check_box(periodic, rc)?;
        let n = particles.len();
        let alive = particles.alive();
        if particles.n_alive() == 0 {
            out.build(n, particles.generation(), |_, _| {});
            self.sorted.clear();
            self.order_grid = None;
            self.verlet.built = false;
            return Ok(());
        }
        let (lo, hi) = Self::bounds(particles);
        self.order_grid = Some(Self::build_grid(lo, hi, rc, 1, periodic)?);
        let radius = self.widened(rc, periodic);
        if radius <= rc {
            self.verlet.built = false;
            let grid = self.sort_into_cells(particles, lo, hi, rc, periodic)?;
            let accept = |r2, hi, hj| within_support(r2, hi, hj, support);
            out.build(n, particles.generation(), |i, list| {
                if alive[i] {
                    self.scan_row(&grid, particles, periodic, i, list, &accept, true);
                }
            });
            return Ok(());
        }
        if !self.keep_candidates(particles, rc, periodic, out) {
            self.verlet.built = false;
            // Candidates by distance alone: the smoothing lengths are not copied.
            let grid = self.sort_into_cells(particles, lo, hi, radius, periodic)?;
            let r2max = radius * radius;
            let accept = |r2, _, _| r2 < r2max;
            let token = NEXT_TOKEN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let status = particles.status();
            out.build_candidates(
                n,
                particles.generation(),
                token,
                |i, list, counting| {
                    if alive[i] {
                        self.scan_row(&grid, particles, periodic, i, list, &accept, !counting);
                    }
                },
                // The distance test is symmetric and fixed boundary pairs are never stored.
                |i| alive[i] && is_fixed_boundary(status[i]),
            );
            let v = &mut self.verlet;
            v.reference.clear();
            v.reference.extend(particles.pos().iter().map(single));
            v.slots.clear();
            v.slots.extend((0..n).map(|i| SlotTag::of(particles, i)));
            (v.built, v.token, v.radius, v.periodic, v.builds) = (true, token, radius, Some(*periodic), v.builds + 1);
        }
        // The pair rule applied to the candidates: exactly the lists of a search from scratch.
        let (pos, h) = (particles.pos(), particles.h());
        let wraps = periodic.any();
        out.mark(particles.generation(), |i, j| {
            let d = pos[i] - pos[j as usize];
            let r2 = if wraps { periodic.min_image(d).norm_squared() } else { d.norm_squared() };
            within_support(r2, h[i], h[j as usize], support)
        });
        Ok(())
    }

    fn cell_order(&mut self, particles: &Particles<D>) -> Option<&[u32]> {
        let grid = self.order_grid.as_ref()?;
        let pos = particles.pos();
        let n_cells: u64 = grid.dims.iter().product();
        let key = |i: usize| grid.key(&grid.coords(&pos[i]));
        sort_by_cell(particles, key, n_cells, &mut self.order, &mut self.order_start, &mut self.pairs);
        Some(&self.order)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::Vector;

    /// The single-precision reference never hides motion: the displacement it gives bounds the
    /// true distance from the double-precision position it was taken at, far from the origin
    /// (where rounding is largest) and near it.
    #[test]
    fn displacement_bounds_the_rounding_of_the_reference() {
        let pb = PeriodicBox::<3>::none();
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for scale in [1e-30, 1e-3, 1.0, 1e3, 1e7] {
            for _ in 0..1000 {
                let taken = Vector::<3>::from_fn(|_, _| scale * next());
                let now = taken + Vector::<3>::from_fn(|_, _| 1e-9 * scale * next());
                let r = single(&taken);
                assert!(displacement(&pb, &now, &r) >= (now - taken).norm());
            }
        }
        let huge = Vector::<3>::repeat(1e39);
        assert_eq!(displacement(&pb, &huge, &single(&huge)), f64::INFINITY);
    }
}
