//! Jaumann elastic solid in the SPH solver: a shear wave travels at sqrt(G/ρ0) and a
//! compressional wave at sqrt((K + 4G/3)/ρ0) (plane strain); a standing wave of each returns
//! after one period within 1 % — a material without its deviatoric stress would carry no shear
//! wave at all, and one with G instead of 2G a shear wave 29 % and a P wave 6 % slow.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{ParticleInit, Particles, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::CubicSpline;
use sphkit_materials::JaumannElastic;

fn standing_wave(pwave: bool) -> (f64, f64) {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975).unwrap();
    let dx = 1.0 / 40.0;
    let hi = Vector::<2>::new(1.0, 8.0 * dx);
    let comp = if pwave { 0 } else { 1 };
    let inits: Vec<_> = lattice(Vector::<2>::zeros(), hi, dx)
        .into_iter()
        .map(|x| {
            let mut v = Vector::<2>::zeros();
            v[comp] = 1e-3 * (2.0 * PI * x[0]).sin();
            ParticleInit::new(x, 1000.0 * dx * dx, 1000.0, 1.3 * dx).with_velocity(v)
        })
        .collect();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), CubicSpline)
        .material(m)
        .boundary(Periodic::all(Vector::<2>::zeros(), hi).unwrap())
        .params(SolverParams::default())
        .build()
        .unwrap();
    let c = if pwave {
        ((m.bulk_modulus + 4.0 * m.shear_modulus / 3.0) / m.rho0).sqrt()
    } else {
        (m.shear_modulus / m.rho0).sqrt()
    };
    let amp = |sim: &Simulation<2, CubicSpline>| {
        let p = sim.particles();
        let (mut n, mut d) = (0.0, 0.0);
        for i in p.alive_indices() {
            let s = (2.0 * PI * p.pos()[i][0]).sin();
            n += p.vel()[i][comp] * s;
            d += s * s;
        }
        n / d / 1e-3
    };
    sim.run_until(0.5 / c).unwrap();
    let half = amp(&sim);
    sim.run_until(1.0 / c).unwrap();
    (half, amp(&sim))
}

#[test]
fn shear_and_compressional_wave_speeds() {
    for pwave in [false, true] {
        let (half, full) = standing_wave(pwave);
        println!(
            "{} wave: amplitude after half a period {half:.4} (exact −1), after a period {full:.4} (exact 1)",
            if pwave { "P" } else { "S" }
        );
        assert!((half + 1.0).abs() < 0.01 && (full - 1.0).abs() < 0.01, "pwave={pwave}: {half}, {full}");
    }
}
