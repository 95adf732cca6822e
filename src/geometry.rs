//! Helpers that generate particle positions: regular lattices in boxes.

use crate::dim::Vector;

/// Cell-centred lattice points with spacing `dx` filling the box `[min, max)`: the first point
/// sits at `min + dx/2` on every axis. Returns points in x-fastest order.
pub fn lattice<const D: usize>(min: Vector<D>, max: Vector<D>, dx: f64) -> Vec<Vector<D>> {
    let counts = lattice_counts(min, max, dx);
    let total: usize = counts.iter().product();
    let mut out = Vec::with_capacity(total);
    let mut idx = [0usize; D];
    if total == 0 {
        return out;
    }
    loop {
        out.push(Vector::<D>::from_fn(|k, _| min[k] + (idx[k] as f64 + 0.5) * dx));
        let mut k = 0;
        loop {
            if k == D {
                return out;
            }
            idx[k] += 1;
            if idx[k] < counts[k] {
                break;
            }
            idx[k] = 0;
            k += 1;
        }
    }
}

/// Number of lattice points per axis that [`lattice`] places in `[min, max)`.
pub fn lattice_counts<const D: usize>(min: Vector<D>, max: Vector<D>, dx: f64) -> [usize; D] {
    std::array::from_fn(|k| (((max[k] - min[k]) / dx) + 1e-9).floor().max(0.0) as usize)
}
