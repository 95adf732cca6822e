use rayon::prelude::*;

use super::{check_box, for_each_index, within_support, NeighbourList, NeighbourSearch};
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
#[derive(Debug, Clone, Default)]
pub struct CellList<const D: usize> {
    /// Live slots sorted by cell key.
    sorted: Vec<usize>,
    /// Dense mode: start of each cell in `sorted` (length cells + 1). Empty in sparse mode.
    dense_start: Vec<usize>,
    /// Sparse mode: occupied keys and their starts in `sorted`.
    sparse_keys: Vec<u64>,
    sparse_start: Vec<usize>,
    /// (key, slot) scratch, kept to avoid an allocation per search.
    pairs: Vec<(u64, usize)>,
    /// Positions and smoothing lengths parallel to `sorted`.
    sorted_pos: Vec<crate::dim::Vector<D>>,
    sorted_h: Vec<f64>,
    /// Grid of cells one radius wide that [`NeighbourSearch::cell_order`] sorts by.
    order_grid: Option<Grid<D>>,
    /// That order, computed when first asked for after a search.
    order: std::sync::OnceLock<Vec<usize>>,
}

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
    /// An empty cell list.
    pub fn new() -> Self {
        Self::default()
    }

    /// Slots (in `sorted`) of the cells with keys `lo..=hi`.
    fn keys_range(&self, lo: u64, hi: u64) -> std::ops::Range<usize> {
        if !self.dense_start.is_empty() {
            self.dense_start[lo as usize]..self.dense_start[hi as usize + 1]
        } else {
            let a = self.sparse_keys.partition_point(|&k| k < lo);
            let b = self.sparse_keys.partition_point(|&k| k <= hi);
            if a == b {
                0..0
            } else {
                self.sparse_start[a]..self.sparse_start[b]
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
        let lists = out.prepare(particles.len(), particles.generation());
        if particles.n_alive() == 0 {
            self.sorted.clear();
            self.order_grid = None;
            return Ok(());
        }
        let (lo, hi) = Self::bounds(particles);
        let grid = Self::build_grid(lo, hi, rc, REACH, periodic)?;
        self.order_grid = Some(Self::build_grid(lo, hi, rc, 1, periodic)?);
        self.order = std::sync::OnceLock::new();
        let pos = particles.pos();
        let mut pairs: Vec<(u64, usize)> =
            particles.alive_indices().map(|i| (grid.key(&grid.coords(&pos[i])), i)).collect();
        pairs.par_sort_unstable();
        self.sorted.clear();
        self.sorted.extend(pairs.iter().map(|p| p.1));
        let n_cells: u64 = grid.dims.iter().product();
        self.dense_start.clear();
        self.sparse_keys.clear();
        self.sparse_start.clear();
        // Dense while the cell array costs no more than a few words per particle.
        if n_cells as usize <= 32 * pairs.len() + 4096 {
            self.dense_start.resize(n_cells as usize + 1, 0);
            for &(key, _) in &pairs {
                self.dense_start[key as usize + 1] += 1;
            }
            for c in 0..n_cells as usize {
                self.dense_start[c + 1] += self.dense_start[c];
            }
        } else {
            for (idx, &(key, _)) in pairs.iter().enumerate() {
                if self.sparse_keys.last() != Some(&key) {
                    self.sparse_keys.push(key);
                    self.sparse_start.push(idx);
                }
            }
            self.sparse_start.push(pairs.len());
        }
        self.pairs = pairs;
        let (h, alive) = (particles.h(), particles.alive());
        self.sorted_pos.clear();
        self.sorted_pos.extend(self.sorted.iter().map(|&j| pos[j]));
        self.sorted_h.clear();
        self.sorted_h.extend(self.sorted.iter().map(|&j| h[j]));

        let this = &*self;
        let wraps = periodic.any();
        lists.par_iter_mut().enumerate().for_each(|(i, list)| {
            if !alive[i] {
                return;
            }
            let (xi, hi) = (pos[i], h[i]);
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
                let range = this.keys_range(key, key + (b - a));
                let (xs, hs, slots) =
                    (&this.sorted_pos[range.clone()], &this.sorted_h[range.clone()], &this.sorted[range]);
                for ((xj, &hj), &j) in xs.iter().zip(hs).zip(slots) {
                    let d = xi - xj;
                    let r2 = if wraps { periodic.min_image(d).norm_squared() } else { d.norm_squared() };
                    if within_support(r2, hi, hj, support) && j != i {
                        list.push(j as u32);
                    }
                }
            });
            // Cells come in increasing key order (but for periodic wrap-around), and after the
            // solver's periodic re-sort of the store slots follow cells: the list is a few
            // ascending runs, which the stable sort merges in about linear time.
            list.sort();
        });
        Ok(())
    }

    fn cell_order(&self) -> Option<&[usize]> {
        let grid = self.order_grid.as_ref()?;
        Some(self.order.get_or_init(|| {
            let mut pairs: Vec<(u64, usize)> =
                self.sorted_pos.iter().zip(&self.sorted).map(|(x, &i)| (grid.key(&grid.coords(x)), i)).collect();
            pairs.par_sort_unstable();
            pairs.into_iter().map(|p| p.1).collect()
        }))
    }
}
