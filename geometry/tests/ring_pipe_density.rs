//! The kernel sum of a ring pipe's particle volumes, `Σ_j V_j W_ij` (walls included, periodic
//! along the axis, the quintic spline at h = dx), at 12 across: 1 within 0.1 % from the third
//! ring out, +0.7 % in the second (nine particles) and +7.7 % in the innermost (three particles
//! half a spacing from the axis, 0.87 dx apart). The summation density of a ring pipe is
//! therefore not uniform at its axis; with the continuity density (the examples' default) the
//! particles start at ρ0 all the same.

use sphkit::{Kernel, Vector};
use sphkit_geometry::pipe_rings;
use sphkit_kernels::QuinticSpline;

#[test]
fn the_kernel_sum_of_a_ring_pipe_ring_by_ring() {
    let (radius, dx) = (0.5, 1.0 / 12.0);
    let length = 12.0 * dx;
    let pipe = pipe_rings(Vector::<3>::zeros(), Vector::<3>::new(1.0, 0.0, 0.0), radius, length, dx, 3).unwrap();
    let all: Vec<_> = pipe.fluid.iter().chain(&pipe.wall).collect();
    let sums: Vec<(f64, f64)> = pipe
        .fluid
        .iter()
        .map(|s| {
            let sum = all
                .iter()
                .map(|t| {
                    let mut d = s.pos - t.pos;
                    d[0] -= length * (d[0] / length).round();
                    t.volume * Kernel::<3>::w(&QuinticSpline, d.norm(), dx)
                })
                .sum::<f64>();
            ((s.pos[1] * s.pos[1] + s.pos[2] * s.pos[2]).sqrt(), sum)
        })
        .collect();
    for &(r, s) in &sums {
        let ring = (r / dx - 0.5).round() as usize;
        let bound = match ring {
            0 => 0.08,
            1 => 0.01,
            _ => 2e-3,
        };
        assert!((s - 1.0).abs() < bound, "ring {ring} (r = {r}): kernel sum {s}");
    }
}
