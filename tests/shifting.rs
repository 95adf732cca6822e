//! Particle shifting that carries the velocity along (`ParticleShifting::correct_velocity`):
//! a shifted particle should take the velocity of the flow at the place it was moved to.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{OpenZones, ParticleInit, ParticleShifting, Particles, SimulationBuilder, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

/// A smooth periodic shear flow.
fn flow(x: &Vector<2>) -> Vector<2> {
    Vector::<2>::new((2.0 * PI * x[1]).sin(), 0.5 * (2.0 * PI * x[0]).cos())
}

/// Mean |v − flow(x)| over the particles after one step of an inviscid, pressure-free start on
/// a disordered lattice: shifting moves every particle, and nothing else changes the velocity
/// to first order in the (tiny) step.
fn velocity_misfit(correct_velocity: bool) -> (f64, f64) {
    let n = 24;
    let dx = 1.0 / n as f64;
    let inits = lattice(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0), dx).into_iter().enumerate().map(|(k, x)| {
        // Deterministic disorder of a fifth of a spacing.
        let k = k as f64;
        let x = x + Vector::<2>::new((k * 12.9898).sin(), (k * 78.233).sin()) * (0.2 * dx);
        let x = Vector::<2>::new(x[0].rem_euclid(1.0), x[1].rem_euclid(1.0));
        ParticleInit::new(x, dx * dx, 1.0, dx).with_velocity(flow(&x))
    });
    let shifting = ParticleShifting { correct_velocity, ..Default::default() };
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, 0.0).unwrap())
        .boundary(Periodic::all(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0)).unwrap())
        .term(shifting)
        .build()
        .unwrap();
    let p = sim.particles();
    let before: std::collections::HashMap<u64, Vector<2>> =
        p.alive_indices().map(|i| (p.id()[i], p.pos()[i])).collect();
    // The shift scales with dt, the pressure that the disorder builds with dt², and so does the
    // pressure of the density change the shift itself makes (Δρ ∝ δr ∝ dt, felt over dt/2):
    // at 1e-4 that kick was a fifth of the uncorrected misfit.
    let dt = 2e-5;
    sim.step_with(dt).unwrap();
    let p = sim.particles();
    let (mut misfit, mut moved) = (0.0, 0.0);
    for i in p.alive_indices() {
        let x0 = before[&p.id()[i]];
        // What the shift added to the drift with the flow, across the periodic seam.
        let shift = (p.pos()[i] - x0 - flow(&x0) * dt).map(|c| c - c.round());
        misfit += (p.vel()[i] - flow(&(x0 + shift))).norm();
        moved += shift.norm();
    }
    (misfit / p.len() as f64, moved / p.len() as f64)
}

#[test]
fn shifted_particles_take_the_velocity_of_their_new_place() {
    let (plain, shift) = velocity_misfit(false);
    let (carried, _) = velocity_misfit(true);
    eprintln!("misfit {plain:.3e} -> {carried:.3e}, mean shift {shift:.3e}");
    let dx = 1.0 / 24.0;
    // The shift must be real for the comparison to mean anything.
    assert!(shift > 1e-4 * dx, "mean shift {shift:.3e} too small to test anything");
    // Without the correction the misfit is |∇v|·δr; with it, what is left is second order.
    assert!(plain > 1e-6, "uncorrected misfit {plain:.3e}");
    assert!(carried < 0.1 * plain, "velocity misfit {carried:.3e} with the correction, {plain:.3e} without");
}

/// Shifting restricted to the adults beside outlets moves nobody in a box without one:
/// the run is bitwise the one without shifting (a free surface elsewhere is left alone), while
/// shifting everywhere moves the disordered particles.
#[test]
fn shifting_beside_outlets_only_leaves_a_box_without_them_alone() {
    let n = 16;
    let dx = 1.0 / n as f64;
    let run = |shifting: Option<ParticleShifting>| {
        let inits =
            lattice(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0), dx).into_iter().enumerate().map(|(k, x)| {
                let k = k as f64;
                let x = x + Vector::<2>::new((k * 12.9898).sin(), (k * 78.233).sin()) * (0.2 * dx);
                let x = Vector::<2>::new(x[0].rem_euclid(1.0), x[1].rem_euclid(1.0));
                ParticleInit::new(x, dx * dx, 1.0, dx).with_velocity(flow(&x))
            });
        let builder = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
            .material(NewtonianFluid::new(1.0, 10.0, 0.0).unwrap())
            .boundary(Periodic::all(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0)).unwrap());
        let mut sim = match shifting {
            Some(s) => builder.term(s),
            None => builder,
        }
        .build()
        .unwrap();
        for _ in 0..10 {
            sim.step_with(2e-4).unwrap();
        }
        let p = sim.particles();
        p.alive_indices().flat_map(|i| [p.pos()[i][0].to_bits(), p.pos()[i][1].to_bits()]).collect::<Vec<u64>>()
    };
    let none = run(None);
    let beside = run(Some(ParticleShifting { only_beside: Some(OpenZones::Outlets), ..Default::default() }));
    let everywhere = run(Some(ParticleShifting::default()));
    assert_eq!(beside, none, "shifting beside outlets moved a particle in a box without any");
    assert_ne!(everywhere, none, "shifting everywhere should move the disordered particles");
}
