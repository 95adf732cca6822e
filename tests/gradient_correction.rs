//! Kernel gradient correction: the SPH velocity gradient of a linear velocity field is exact at
//! a free corner of a solid block with the correction, and wrong without it (truncated support).

use sphkit::geometry::lattice;
use sphkit::{ParticleInit, Particles, SimulationBuilder, Vector};
use sphkit_kernels::CubicSpline;
use sphkit_materials::JaumannElastic;

fn corner_shear_rate(correct: bool) -> (f64, f64) {
    let dx = 0.01;
    let gamma = 0.5;
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3).unwrap();
    let inits: Vec<_> = lattice(Vector::<2>::zeros(), Vector::<2>::repeat(0.1), dx)
        .into_iter()
        .map(|x| {
            ParticleInit::new(x, 1000.0 * dx * dx, 1000.0, 1.3 * dx).with_velocity(Vector::<2>::new(gamma * x[1], 0.0))
        })
        .collect();
    let corner = 0; // the lattice starts at the lower-left corner
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), CubicSpline)
        .material(m)
        .terms({
            let mut t = sphkit::Terms::default();
            t.set(correct.then_some(sphkit::GradientCorrection));
            t
        })
        .build()
        .unwrap();
    sim.step_with(1e-9).unwrap();
    // Simple shear: dS_xy/dt = 2G · γ/2.
    (sim.particles().dstress()[corner][(0, 1)], m.shear_modulus * gamma)
}

#[test]
fn corrected_gradient_is_exact_at_a_free_corner() {
    let (got, exact) = corner_shear_rate(true);
    assert!((got / exact - 1.0).abs() < 1e-6, "corrected: {got} vs {exact}");
    let (raw, _) = corner_shear_rate(false);
    println!("corner dS_xy/dt: corrected {got:.6e}, uncorrected {raw:.6e}, exact {exact:.6e}");
    assert!((raw / exact - 1.0).abs() > 0.1, "the uncorrected gradient should be off at a corner: {raw} vs {exact}");
}
