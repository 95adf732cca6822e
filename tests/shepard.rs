//! Shepard density re-initialisation: a uniform density is kept exactly, density noise is
//! smoothed, in new-borns as in adults.

use sphkit::geometry::lattice;
use sphkit::{LifeStatus, ParticleInit, Particles, SimulationBuilder, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

fn spread(rhos: &[f64]) -> f64 {
    let mean = rhos.iter().sum::<f64>() / rhos.len() as f64;
    (rhos.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / rhos.len() as f64).sqrt()
}

fn run(noise: f64) -> (f64, f64, f64) {
    run_as(noise, LifeStatus::Adult)
}

fn run_as(noise: f64, status: LifeStatus) -> (f64, f64, f64) {
    let dx = 0.05;
    let mut state = 12345u64;
    let inits: Vec<_> = lattice(Vector::<2>::zeros(), Vector::<2>::repeat(1.0), dx)
        .into_iter()
        .map(|x| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let r = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            ParticleInit::new(x, dx * dx, 1.0 + noise * r, dx).with_status(status)
        })
        .collect();
    let before: Vec<f64> = inits.iter().map(|p| p.rho).collect();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, 0.0).unwrap())
        .boundary(Periodic::all(Vector::<2>::zeros(), Vector::<2>::repeat(1.0)).unwrap())
        .term(sphkit::ShepardFilter { every: 1 })
        .build()
        .unwrap();
    sim.step_with(1e-9).unwrap();
    let after = sim.particles().rho().to_vec();
    let mean = after.iter().sum::<f64>() / after.len() as f64;
    (spread(&before), spread(&after), mean)
}

#[test]
fn uniform_density_is_kept() {
    let (_, after, mean) = run(0.0);
    assert!(after < 1e-12 && (mean - 1.0).abs() < 1e-12, "spread {after}, mean {mean}");
}

#[test]
fn density_noise_is_smoothed() {
    let (before, after, mean) = run(0.1);
    println!("density spread {before:.4} → {after:.4}, mean {mean:.5}");
    // White noise averaged with the kernel weights: the spread shrinks by about
    // sqrt(N_eff), N_eff = (Σ W)² / Σ W² ≈ 7 for the quintic spline at h = dx, i.e. ≈ 2.6×.
    assert!(after < 0.5 * before, "spread {before} → {after}");
    assert!((mean - 1.0).abs() < 2e-3, "mean density moved to {mean}");
}

/// A lifecycle inlet's copies inherit their original's density: unfiltered, the new-borns'
/// density error would accumulate over the generations.
#[test]
fn new_born_density_noise_is_smoothed() {
    let (before, after, mean) = run_as(0.1, LifeStatus::NewBorn);
    println!("new-born density spread {before:.4} → {after:.4}, mean {mean:.5}");
    assert!(after < 0.5 * before, "spread {before} → {after}");
    assert!((mean - 1.0).abs() < 2e-3, "mean density moved to {mean}");
}
