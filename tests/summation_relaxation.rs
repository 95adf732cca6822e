//! The summation density relaxed over a time (`SummationDensity::relaxation`) against the
//! two schemes it sits between, in a body-force driven periodic channel at the laminar step's
//! Re 400 (height 2, centreline 0.75, ν = 0.005, 10 particles per unit, c0 = 15, δ-SPH and
//! shifting as the step uses them) started from the exact Poiseuille velocity on a jittered
//! lattice, the disorder a shear layer leaves behind.
//!
//! Measured at 16 time units (`noise` = r.m.s. vertical velocity of the particles 0.3 or more
//! from the walls; `rate` = mean u over Poiseuille's; `ρ` = r.m.s. density error there):
//!
//! | scheme | noise | rate | ρ |
//! |---|---|---|---|
//! | summation, replaced every step | 0.0185 | 0.987 | 9.3e-4 |
//! | summation, relaxed over 0.1 | 0.0038 | 1.001 | 1.6e-4 |
//! | continuity | 0.0022 | 1.002 | 7.4e-3 |
//!
//! Replaced every step, the pressure follows each particle's neighbourhood at once and the
//! particles jostle across the shear, which costs the channel its flow rate (0.92 by 36); the
//! continuity density keeps them quiet but loses track of their volume. The test checks that the
//! relaxed scheme has neither fault: the first two rows each fail one of its bounds. (Later the
//! relaxed channel slows too, to 0.95 of the rate by 64; it delays the disorder's growth.)

use sphkit::{LifeStatus, ParticleInit, Particles, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const DX: f64 = 0.1;
const U_MAX: f64 = 0.75;
const NU: f64 = 0.005;

fn poiseuille(y: f64) -> f64 {
    let s = y - 1.0;
    U_MAX * (1.0 - s * s)
}

fn channel(summation: bool, relaxation: f64) -> Simulation<2, QuinticSpline> {
    let (nx, ny, layers) = (40, 20, 3);
    // A fixed linear congruential sequence: the same jitter on every run.
    let mut seed: u64 = 12345;
    let mut jitter = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        0.25 * DX * ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
    };
    let mut inits = Vec::new();
    for i in 0..nx {
        for j in -layers..ny + layers {
            let mut x = Vector::<2>::new((i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX);
            if j < 0 || j >= ny {
                inits.push(ParticleInit::new(x, DX * DX, 1.0, DX).with_status(LifeStatus::Wall));
                continue;
            }
            // The rows next to the walls stay on the lattice, which the walls continue.
            if j > 0 && j < ny - 1 {
                x[0] += jitter();
                x[1] += jitter();
            }
            inits.push(ParticleInit::new(x, DX * DX, 1.0, DX).with_velocity(Vector::<2>::new(poiseuille(x[1]), 0.0)));
        }
    }
    let mut terms = sphkit::Terms::default()
        .with(sphkit::WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(1.5 * 1.5), cutoff: 1.0 })
        .with(sphkit::DensityDiffusion { delta: 0.1 })
        .with(sphkit::ParticleShifting { r: 0.0, ..Default::default() });
    terms.set(summation.then_some(sphkit::SummationDensity { relaxation }));
    let params = SolverParams { body_force: Vector::<2>::new(2.0 * NU * U_MAX, 0.0), ..Default::default() };
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 15.0, NU).unwrap())
        .boundary(Periodic::along(0, 0.0, nx as f64 * DX).unwrap())
        .params(params)
        .terms(terms)
        .build()
        .unwrap()
}

/// `(noise, rate, density error)` of the particles away from the walls.
fn measure(sim: &Simulation<2, QuinticSpline>) -> (f64, f64, f64) {
    let p = sim.particles();
    let (mut vy, mut u, mut ua, mut rho, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
        let x = p.pos()[i];
        if x[1] < 0.3 || x[1] > 1.7 {
            continue;
        }
        vy += p.vel()[i][1].powi(2);
        u += p.vel()[i][0];
        ua += poiseuille(x[1]);
        rho += (p.rho()[i] - 1.0).powi(2);
        n += 1.0;
    }
    ((vy / n).sqrt(), u / ua, (rho / n).sqrt())
}

#[test]
fn relaxed_summation_keeps_a_disordered_channel_quiet_and_its_flow() {
    let mut sim = channel(true, 0.1);
    sim.run_until(16.0).unwrap();
    let (noise, rate, rho) = measure(&sim);
    println!("relaxed over 0.1: noise {noise:.4} U, rate {rate:.4}, density error {rho:.2e}");
    // Replaced every step: 0.0185.
    assert!(noise < 0.006, "vertical velocity noise {noise:.4} U");
    // Replaced every step: 0.987.
    assert!((rate - 1.0).abs() < 0.005, "flow rate {rate:.4} of Poiseuille's");
    // Continuity: 7.4e-3.
    assert!(rho < 2e-3, "density error {rho:.2e}");
}

#[test]
fn negative_relaxation_time_is_refused() {
    for tau in [-1.0, f64::NAN, f64::INFINITY] {
        let s = sphkit::SummationDensity { relaxation: tau };
        assert!(s.validate().is_err(), "summation_density.relaxation = {tau} accepted");
    }
}
