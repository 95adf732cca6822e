//! The flow's particles binned in cells one query radius wide, for many point queries of that
//! radius at once (the wall shear's sites): a query reads the 3^D cells around its point, not
//! the whole store.

use crate::boundary::PeriodicBox;
use crate::dim::Vector;

/// Particles sorted by the cell they lie in, cells `cell` wide from `origin`.
pub(super) struct PointGrid<const D: usize> {
    cell: f64,
    origin: Vector<D>,
    /// (cell, slot), sorted: cells in lexicographic order, slots ascending within a cell.
    entries: Vec<([i64; D], u32)>,
}

impl<const D: usize> PointGrid<D> {
    /// The grid of `slots` at positions `pos`, for queries within `radius` (> 0, finite).
    pub(super) fn new(pos: &[Vector<D>], slots: impl Iterator<Item = usize>, radius: f64) -> Self {
        // A hair wider than the radius: a point within the radius of a query is then in a cell
        // next to the query's whatever the rounding of the cell coordinates.
        let cell = radius * (1.0 + 1e-9);
        let slots: Vec<usize> = slots.collect();
        let mut origin = Vector::<D>::from_element(f64::INFINITY);
        for &i in &slots {
            origin = origin.inf(&pos[i]);
        }
        if slots.is_empty() {
            origin = Vector::zeros();
        }
        let mut grid = Self { cell, origin, entries: Vec::new() };
        let entries: Vec<([i64; D], u32)> = slots.iter().map(|&i| (grid.key(&pos[i]), i as u32)).collect();
        grid.entries = entries;
        grid.entries.sort_unstable();
        grid
    }

    fn key(&self, x: &Vector<D>) -> [i64; D] {
        std::array::from_fn(|k| ((x[k] - self.origin[k]) / self.cell).floor() as i64)
    }

    /// Every slot within the query radius of `x` (minimum image in `periodic`) and some beyond
    /// it, in increasing slot order, into `out` (cleared first).
    pub(super) fn candidates(&self, x: &Vector<D>, periodic: &PeriodicBox<D>, out: &mut Vec<u32>) {
        out.clear();
        if !x.iter().all(|c| c.is_finite()) {
            return;
        }
        // The point and, on periodic axes, its images one box length either way.
        let images: [usize; D] = std::array::from_fn(|k| if periodic.axes[k] { 3 } else { 1 });
        crate::neighbour::for_each_index::<D>(images, |img| {
            let q = Vector::<D>::from_fn(|k, _| {
                let shift = [0.0, 1.0, -1.0][img[k]];
                x[k] + shift * if periodic.axes[k] { periodic.length(k) } else { 0.0 }
            });
            let c = self.key(&q);
            crate::neighbour::for_each_index::<D>([3; D], |off| {
                let key: [i64; D] = std::array::from_fn(|k| c[k] + off[k] as i64 - 1);
                let lo = self.entries.partition_point(|e| e.0 < key);
                out.extend(self.entries[lo..].iter().take_while(|e| e.0 == key).map(|e| e.1));
            });
        });
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The candidates hold every slot within the radius, for points anywhere, with and without a
    /// periodic axis.
    #[test]
    fn candidates_hold_every_point_within_the_radius() {
        let pos: Vec<Vector<2>> = (0..400)
            .map(|k| Vector::<2>::new((k % 20) as f64 * 0.05 + 0.001 * k as f64 % 0.03, (k / 20) as f64 * 0.05))
            .collect();
        let mut periodic = PeriodicBox::<2>::none();
        let radius = 0.13;
        let grid = PointGrid::new(&pos, 0..pos.len(), radius);
        let mut out = Vec::new();
        for pb in [false, true] {
            if pb {
                periodic = PeriodicBox {
                    min: Vector::<2>::new(0.0, 0.0),
                    max: Vector::<2>::new(1.0, 1.0),
                    axes: [true, false],
                };
            }
            for q in [
                Vector::<2>::new(0.0, 0.0),
                Vector::<2>::new(0.51, 0.37),
                Vector::<2>::new(0.99, 0.5),
                Vector::<2>::new(-0.2, 2.0),
            ] {
                grid.candidates(&q, &periodic, &mut out);
                let brute: Vec<u32> = (0..pos.len())
                    .filter(|&i| periodic.min_image(pos[i] - q).norm() < radius)
                    .map(|i| i as u32)
                    .collect();
                assert!(
                    brute.iter().all(|i| out.binary_search(i).is_ok()),
                    "a point within the radius is missed at {q:?}"
                );
                assert!(out.windows(2).all(|w| w[0] < w[1]));
            }
        }
    }
}
