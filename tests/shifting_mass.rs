//! Particle shifting must not change the amount of fluid: in a closed lid-driven cavity
//! (Re = 100, 40 across, continuity density, δ-SPH 0.1, `ParticleShifting` with its defaults) the
//! mean density used to climb by about 0.25 % per L/U, to ρ/ρ0 = 1.07–1.13 by 15 L/U, while
//! without shifting it stayed near 1.004. The box holds the same particles in the same volume
//! throughout, so the mean density must stay at ρ0. (Measured with the fix: 0.9993 from 1 to
//! 5 L/U; without it, 1.0372 at 5 L/U.)

use sphkit::geometry::lattice;
use sphkit::{
    DensityDiffusion, LifeStatus, ParticleInit, ParticleShifting, Particles, Simulation, SimulationBuilder, Vector,
};
use sphkit_kernels::WendlandC2;
use sphkit_materials::NewtonianFluid;

const N: usize = 40;
const U: f64 = 1.0;

/// The cavity: unit square of fluid, three layers of wall, the top layers moving at U, shifting on.
fn cavity() -> Simulation<2, WendlandC2> {
    let dx = 1.0 / N as f64;
    let (h, m) = (1.3 * dx, dx * dx);
    let t = 3.0 * dx;
    let inits = lattice(Vector::<2>::repeat(-t), Vector::<2>::repeat(1.0 + t), dx).into_iter().map(|x| {
        let inside = (0.0..1.0).contains(&x[0]) && (0.0..1.0).contains(&x[1]);
        if inside {
            ParticleInit::new(x, m, 1.0, h)
        } else {
            let lid = x[1] > 1.0;
            ParticleInit::new(x, m, 1.0, h)
                .with_status(LifeStatus::Wall)
                .with_velocity(Vector::<2>::new(if lid { U } else { 0.0 }, 0.0))
        }
    });
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), WendlandC2)
        .material(NewtonianFluid::new(1.0, 10.0 * U, U / 100.0).unwrap())
        .term(DensityDiffusion { delta: 0.1 })
        .term(ParticleShifting::default())
        .build()
        .unwrap()
}

fn mean_density(sim: &Simulation<2, WendlandC2>) -> f64 {
    let p = sim.particles();
    let fluid: Vec<f64> =
        p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult).map(|i| p.rho()[i]).collect();
    fluid.iter().sum::<f64>() / fluid.len() as f64
}

#[test]
fn shifting_keeps_the_mean_density_of_a_closed_cavity() {
    let mut sim = cavity();
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        sim.run_until(0.5 * k as f64).unwrap();
        let rho = mean_density(&sim);
        println!("t = {:.1} L/U, mean ρ/ρ0 = {rho:.5}", sim.time());
        worst = worst.max((rho - 1.0).abs());
    }
    assert!(worst < 0.005, "mean density off by {:.3} %", 100.0 * worst);
}
