//! Masses, smoothing lengths and particle spacing that disagree are refused when the simulation
//! is built, naming the particle and both densities (its stated one and its neighbours' kernel
//! sum), and a wall thinner than the kernel's support is named as the cause when it is one.
//! Before this check, a tank with h = 0.1 dx, h = 4 dx or a mass of 2 ρ0 dx² ran, and its fluid
//! fell through the floor.

use sphkit::geometry::lattice;
use sphkit::{Kernel, LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SphError, Vector};
use sphkit_kernels::{CubicSpline, QuinticSpline, WendlandC2};
use sphkit_materials::NewtonianFluid;

const RHO0: f64 = 1000.0;

/// A 2D tank, fluid 1 × 0.6 with a free surface on top, walls of `layers` layers below and at
/// the sides; `h = h_ratio · dx`, fluid mass `mass_ratio · ρ0 dx²`.
fn tank<K: Kernel<2>>(kernel: K, h_ratio: f64, mass_ratio: f64, layers: usize) -> Result<Simulation<2, K>> {
    let dx = 0.025;
    let (h, m) = (h_ratio * dx, RHO0 * dx * dx);
    let t = layers as f64 * dx;
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::new(-t, -t), Vector::<2>::new(1.0 + t, 0.8), dx) {
        if x[0] >= 0.0 && x[0] < 1.0 && x[1] >= 0.0 {
            if x[1] < 0.6 {
                inits.push(ParticleInit::new(x, mass_ratio * m, RHO0, h));
            }
        } else {
            inits.push(ParticleInit::new(x, m, RHO0, h).with_status(LifeStatus::Wall));
        }
    }
    SimulationBuilder::new(Particles::from_inits(inits)?, kernel)
        .material(NewtonianFluid::new(RHO0, 40.0, 1e-3)?)
        .params(sphkit::SolverParams { body_force: Vector::<2>::new(0.0, -9.81), ..Default::default() })
        .build()
}

fn refused<K: Kernel<2>>(r: Result<Simulation<2, K>>) -> (f64, f64, String) {
    match r {
        Err(SphError::InconsistentParticles { summation, stated, reason, .. }) => (summation, stated, reason),
        Err(e) => panic!("expected InconsistentParticles, got {e}"),
        Ok(_) => panic!("expected InconsistentParticles, the set-up was accepted"),
    }
}

#[test]
fn consistent_tanks_are_accepted() {
    // Each built-in kernel at its usual h, with walls as deep as its support.
    tank(CubicSpline, 1.3, 1.0, 3).unwrap();
    tank(WendlandC2, 1.3, 1.0, 3).unwrap();
    tank(QuinticSpline, 1.0, 1.0, 3).unwrap();
    tank(QuinticSpline, 1.5, 1.0, 5).unwrap();
}

#[test]
fn smoothing_length_far_below_the_spacing_is_refused() {
    let (sum, stated, reason) = refused(tank(WendlandC2, 0.1, 1.0, 3));
    println!("h = 0.1 dx: summation {sum:.1} against {stated}: {reason}");
    assert!(sum > 10.0 * stated, "{sum}");
    assert!(reason.contains("mass is too large") && reason.contains("h too small"), "{reason}");
}

#[test]
fn mass_twice_the_spacing_is_refused() {
    let (sum, stated, reason) = refused(tank(WendlandC2, 1.3, 2.0, 3));
    println!("m = 2 ρ0 dx²: summation {sum:.1} against {stated}: {reason}");
    // The first particle found sits at the free surface, whose truncated sum is still 1.6.
    assert!(sum / stated > 1.3 && reason.contains("mass is too large"), "{sum}: {reason}");
    let (sum, stated, reason) = refused(tank(WendlandC2, 1.3, 0.5, 3));
    println!("m = 0.5 ρ0 dx²: summation {sum:.1} against {stated}: {reason}");
    assert!((sum / stated - 0.5).abs() < 0.1 && reason.contains("too small"), "{sum}: {reason}");
}

#[test]
fn wall_thinner_than_the_support_is_named() {
    let (sum, stated, reason) = refused(tank(WendlandC2, 4.0, 1.0, 3));
    println!("h = 4 dx: summation {sum:.1} against {stated}: {reason}");
    assert!(reason.contains("wall is thinner than the kernel's support"), "{reason}");
}
