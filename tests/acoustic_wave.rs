//! A standing acoustic wave in a periodic box: density `ρ0(1 + ε cos(2πx/L))` at rest oscillates
//! with period `L/c0`, and the total energy (kinetic + elastic `½ c0² (δρ)²/ρ0` per volume) is
//! conserved without viscosity (amplitude within 1 %: an integrator that treats density like a
//! velocity gains 4–13 % per period here). Run in 1D, 2D and 3D with the same generic code, and with the Tait
//! equation of state, whose small-amplitude sound speed is the same c0.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{
    ArtificialViscosity, DensityDiffusion, Kernel, ParticleInit, Particles, Simulation, SimulationBuilder,
    SolverParams, Terms, Vector,
};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const EPS: f64 = 1e-3;

fn build<const D: usize>(n: [usize; 3], tait: bool, terms: Terms) -> Simulation<D, QuinticSpline> {
    let dx = 1.0 / n[0] as f64;
    let mut hi = Vector::<D>::repeat(n[1] as f64 * dx);
    hi[0] = 1.0;
    let pts = lattice(Vector::<D>::zeros(), hi, dx);
    let inits = pts.into_iter().map(|x| {
        let rho = 1.0 + EPS * (2.0 * PI * x[0]).cos();
        ParticleInit::new(x, dx.powi(D as i32), rho, dx)
    });
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(if tait {
            NewtonianFluid::new(1.0, 1.0, 0.0).unwrap().with_tait(7.0).unwrap()
        } else {
            NewtonianFluid::new(1.0, 1.0, 0.0).unwrap()
        })
        .boundary(Periodic::all(Vector::<D>::zeros(), hi).unwrap())
        .params(SolverParams { cfl: 0.2, ..Default::default() })
        .terms(terms)
        .build()
        .unwrap()
}

/// Cosine amplitude of the density perturbation.
fn amplitude<const D: usize, K: Kernel<D>>(sim: &Simulation<D, K>) -> f64 {
    let p = sim.particles();
    let (mut num, mut den) = (0.0, 0.0);
    for i in p.alive_indices() {
        let c = (2.0 * PI * p.pos()[i][0]).cos();
        num += (p.rho()[i] - 1.0) * c;
        den += c * c;
    }
    num / den / EPS
}

fn check<const D: usize>(n: [usize; 3], tait: bool) {
    let mut sim = build::<D>(n, tait, Terms::default());
    // Half a period: the density pattern inverts; a full period: it returns.
    sim.run_until(0.5).unwrap();
    let half = amplitude(&sim);
    sim.run_until(1.0).unwrap();
    let full = amplitude(&sim);
    println!("D={D} tait={tait}: amplitude after half period {half:.4} (exact −1), after a period {full:.4} (exact 1)");
    assert!((half + 1.0).abs() < 0.01, "D={D}: half-period amplitude {half}");
    assert!((full - 1.0).abs() < 0.01, "D={D}: full-period amplitude {full}");
}

#[test]
fn standing_wave_1d() {
    check::<1>([100, 1, 1], false);
}

#[test]
fn standing_wave_2d() {
    check::<2>([50, 8, 1], false);
}

#[test]
fn standing_wave_3d() {
    check::<3>([30, 7, 7], false);
}

#[test]
fn standing_wave_1d_tait() {
    check::<1>([100, 1, 1], true);
}

/// Artificial viscosity and δ-SPH are dissipative: switched on, each must damp the wave. The
/// Monaghan term acts like a viscosity ν ≈ α c0 h / 8, which for this long wave (k = 2π) removes
/// about exp(−ν k² t) − 1 ≈ 0.5 % in one period; δ-SPH diffuses density at a rate ∝ δ h c0.
#[test]
fn artificial_viscosity_and_density_diffusion_damp_the_wave() {
    let run = |terms: Terms| {
        let mut sim = build::<1>([100, 1, 1], false, terms);
        sim.run_until(1.0).unwrap();
        amplitude(&sim)
    };
    let plain = run(Terms::default());
    let av = run(Terms::default().with(ArtificialViscosity { alpha: 0.1, beta: 0.0 }));
    let delta = run(Terms::default().with(DensityDiffusion { delta: 0.1 }));
    println!("after one period: plain {plain:.4}, artificial viscosity {av:.4}, δ-SPH {delta:.4}");
    assert!(av < plain - 0.002, "artificial viscosity does not damp: {av} vs {plain}");
    assert!(delta < plain - 0.005, "δ-SPH does not damp: {delta} vs {plain}");
    assert!(av > 0.5 && delta > 0.5, "damping far too strong: {av}, {delta}");
}
