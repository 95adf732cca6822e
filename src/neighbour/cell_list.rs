use rayon::prelude::*;

use super::{check_box, for_each_index, within_support, NeighbourList, NeighbourSearch};
use crate::boundary::PeriodicBox;
use crate::error::{Result, SphError};
use crate::particles::Particles;

/// Cell-linked list (paper section 4.4): cells at least one interaction radius wide, particles
/// sorted by cell, each particle testing its own and the adjacent cells (3^D of them).
///
/// Cells are stored densely while their number is of the order of the particle count; a sparse
/// domain (a long thin vessel in a large bounding box, one stray particle far away) switches to a
/// sorted list of occupied cells looked up by binary search, so memory stays O(N).
#[derive(Debug, Clone, Default)]
pub struct CellList<const D: usize> {
    /// Live slots sorted by cell key.
    sorted: Vec<usize>,
    /// Cell key per live slot, parallel to `sorted`.
    sorted_keys: Vec<u64>,
    /// Dense mode: start of each cell in `sorted` (length cells + 1). Empty in sparse mode.
    dense_start: Vec<usize>,
    /// Sparse mode: occupied keys and their starts in `sorted`.
    sparse_keys: Vec<u64>,
    sparse_start: Vec<usize>,
    /// (key, slot) scratch, kept to avoid an allocation per search.
    pairs: Vec<(u64, usize)>,
}

/// Geometry of the cell grid for one search.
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
    fn axis_candidates(&self, k: usize, c: u64) -> ([u64; 3], usize) {
        let n = self.dims[k];
        let mut out = [0u64; 3];
        let mut len = 0;
        for d in [-1i64, 0, 1] {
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

    fn cell_range(&self, key: u64) -> std::ops::Range<usize> {
        if !self.dense_start.is_empty() {
            let k = key as usize;
            self.dense_start[k]..self.dense_start[k + 1]
        } else {
            match self.sparse_keys.binary_search(&key) {
                Ok(idx) => self.sparse_start[idx]..self.sparse_start[idx + 1],
                Err(_) => 0..0,
            }
        }
    }

    fn build_grid(particles: &Particles<D>, rc: f64, periodic: &PeriodicBox<D>) -> Result<Grid<D>> {
        let pos = particles.pos();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for i in particles.alive_indices() {
            for k in 0..D {
                lo[k] = lo[k].min(pos[i][k]);
                hi[k] = hi[k].max(pos[i][k]);
            }
        }
        let mut grid = Grid { origin: [0.0; D], width: [rc; D], dims: [1; D], periodic: periodic.axes };
        let mut total: f64 = 1.0;
        for k in 0..D {
            if periodic.axes[k] {
                let l = periodic.length(k);
                let n = (l / rc).floor().max(1.0);
                grid.origin[k] = periodic.min[k];
                grid.width[k] = l / n;
                grid.dims[k] = n as u64;
            } else {
                grid.origin[k] = lo[k];
                let n = ((hi[k] - lo[k]) / rc).floor() + 1.0;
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
            return Ok(());
        }
        let grid = Self::build_grid(particles, rc, periodic)?;
        let pos = particles.pos();
        let mut pairs: Vec<(u64, usize)> =
            particles.alive_indices().map(|i| (grid.key(&grid.coords(&pos[i])), i)).collect();
        pairs.par_sort_unstable();
        self.sorted.clear();
        self.sorted.extend(pairs.iter().map(|p| p.1));
        self.sorted_keys.clear();
        self.sorted_keys.extend(pairs.iter().map(|p| p.0));
        let n_cells: u64 = grid.dims.iter().product();
        self.dense_start.clear();
        self.sparse_keys.clear();
        self.sparse_start.clear();
        if n_cells as usize <= 4 * pairs.len() + 1024 {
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
        let this = &*self;
        lists.par_iter_mut().enumerate().for_each(|(i, list)| {
            if !alive[i] {
                return;
            }
            let c = grid.coords(&pos[i]);
            let cands: [([u64; 3], usize); D] = std::array::from_fn(|k| grid.axis_candidates(k, c[k]));
            for_each_index::<D>(std::array::from_fn(|k| cands[k].1), |idx| {
                let cell: [u64; D] = std::array::from_fn(|k| cands[k].0[idx[k]]);
                for &j in &this.sorted[this.cell_range(grid.key(&cell))] {
                    if j != i {
                        let r2 = periodic.min_image(pos[i] - pos[j]).norm_squared();
                        if within_support(r2, h[i], h[j], support) {
                            list.push(j as u32);
                        }
                    }
                }
            });
            list.sort_unstable();
        });
        Ok(())
    }

    fn cell_order(&self) -> Option<&[usize]> {
        Some(&self.sorted)
    }
}
