//! Jaumann elastic solid in the SPH solver: a shear wave travels at sqrt(G/ρ0) and a
//! compressional wave at sqrt((K + 4G/3)/ρ0) (plane strain); a standing wave of each returns
//! after one period within 1 % — a material without its deviatoric stress would carry no shear
//! wave at all, and one with G instead of 2G a shear wave 29 % and a P wave 6 % slow. With a
//! Kelvin–Voigt viscosity η the standing shear wave decays as exp(−η k² t / (2ρ0)).

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{ParticleInit, Particles, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::CubicSpline;
use sphkit_materials::JaumannElastic;

fn material() -> JaumannElastic {
    JaumannElastic::new(1000.0, 2.0e6, 0.3975).unwrap()
}

/// Velocity amplitude (over the initial one) of a standing wave of wavelength 1 in `m` after
/// half a period and after a period of `omega` (angular frequency).
fn standing_wave(m: JaumannElastic, pwave: bool, omega: Option<f64>) -> (f64, f64) {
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
    let period = omega.map_or(1.0 / c, |w| 2.0 * PI / w);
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
    sim.run_until(0.5 * period).unwrap();
    let half = amp(&sim);
    sim.run_until(period).unwrap();
    (half, amp(&sim))
}

#[test]
fn shear_and_compressional_wave_speeds() {
    for pwave in [false, true] {
        let (half, full) = standing_wave(material(), pwave, None);
        println!(
            "{} wave: amplitude after half a period {half:.4} (exact −1), after a period {full:.4} (exact 1)",
            if pwave { "P" } else { "S" }
        );
        assert!((half + 1.0).abs() < 0.01 && (full - 1.0).abs() < 0.01, "pwave={pwave}: {half}, {full}");
    }
}

#[test]
fn kelvin_voigt_damping_decays_a_shear_wave() {
    // ü + 2γ u̇ + ω0² u = 0 for the mode of wavenumber k: γ = η k²/(2ρ0). From u = 0, u̇ = V the
    // velocity is V e^{−γt} (cos ω_d t − γ/ω_d sin ω_d t), ω_d = sqrt(ω0² − γ²): −V e^{−γ T/2}
    // after half a damped period T and V e^{−γ T} after one. η is chosen to halve it.
    let elastic = material();
    let k = 2.0 * PI;
    let omega0 = k * (elastic.shear_modulus / elastic.rho0).sqrt();
    let gamma = 2.0f64.ln() * omega0 / (2.0 * PI);
    let eta = 2.0 * elastic.rho0 * gamma / (k * k);
    let omega_d = (omega0 * omega0 - gamma * gamma).sqrt();
    let period = 2.0 * PI / omega_d;
    let (half, full) = standing_wave(elastic.with_damping(eta).unwrap(), false, Some(omega_d));
    let (half_exact, full_exact) = (-(-gamma * 0.5 * period).exp(), (-gamma * period).exp());
    println!("η = {eta:.1} Pa s: amplitude {half:.4} after half a period (exact {half_exact:.4}), {full:.4} after one (exact {full_exact:.4})");
    // An elastic wall would keep 1; a stress of η ε̇ instead of 2η ε̇ would keep 0.71.
    assert!((half / half_exact - 1.0).abs() < 0.03 && (full / full_exact - 1.0).abs() < 0.03, "{half}, {full}");
}

#[test]
fn negative_damping_is_refused() {
    let err = material().with_damping(-1.0).unwrap_err();
    assert!(err.to_string().contains("damping"), "{err}");
}
