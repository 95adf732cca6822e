//! 2D Taylor–Green vortex in the unit periodic box (validation.md section 4), used by the
//! `taylor_green` example and its test.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::AnyKernel;
use sphkit_materials::NewtonianFluid;

/// Case parameters.
#[derive(Debug, Clone)]
pub struct Config {
    /// Particles per side.
    pub n: usize,
    /// Reynolds number U L / ν.
    pub re: f64,
    /// Sound speed in units of U.
    pub mach_inv: f64,
    /// Kernel.
    pub kernel: AnyKernel,
    /// Smoothing length in units of dx.
    pub h_factor: f64,
    /// Background pressure in units of ρ0 U².
    pub background: f64,
    /// δ-SPH coefficient (None: off).
    pub delta: Option<f64>,
    /// Particle shifting (None: off).
    pub shifting: Option<sphkit::ParticleShifting>,
}

impl Config {
    /// Default: Re = 100, c0 = 10 U, quintic spline with h = dx, no background pressure, no
    /// δ-SPH, particle shifting at the δ⁺-SPH strength (without it, particles pile up along the
    /// inflow lines of the four stagnation points and the amplitude at t = 1 is lost entirely).
    pub fn new(n: usize) -> Self {
        Self {
            n,
            re: 100.0,
            mach_inv: 10.0,
            kernel: AnyKernel::QuinticSpline,
            h_factor: 1.0,
            background: 0.0,
            delta: None,
            shifting: Some(Default::default()),
        }
    }
}

/// Velocity of the analytic solution at amplitude 1.
pub fn mode(x: &Vector<2>) -> Vector<2> {
    let (a, b) = (2.0 * PI * x[0], 2.0 * PI * x[1]);
    Vector::<2>::new(-a.cos() * b.sin(), a.sin() * b.cos())
}

/// Analytic amplitude decay exp(−8π² t / Re).
pub fn decay(re: f64, t: f64) -> f64 {
    (-8.0 * PI * PI * t / re).exp()
}

/// Builds the vortex with the analytic velocity and the density of the analytic pressure.
pub fn build(cfg: &Config) -> Result<Simulation<2, AnyKernel>> {
    let dx = 1.0 / cfg.n as f64;
    let (rho0, u) = (1.0, 1.0);
    let c0 = cfg.mach_inv * u;
    let fluid =
        NewtonianFluid::new(rho0, c0, rho0 * u / cfg.re)?.with_background_pressure(cfg.background * rho0 * u * u)?;
    let inits = lattice(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0), dx).into_iter().map(|x| {
        let p = -rho0 * u * u * ((4.0 * PI * x[0]).cos() + (4.0 * PI * x[1]).cos()) / 4.0;
        ParticleInit::new(x, rho0 * dx * dx, rho0 + p / (c0 * c0), cfg.h_factor * dx).with_velocity(mode(&x) * u)
    });
    let mut terms = sphkit::Terms::default();
    terms.set(cfg.delta.map(|delta| sphkit::DensityDiffusion { delta }));
    terms.set(cfg.shifting);
    SimulationBuilder::new(Particles::from_inits(inits)?, cfg.kernel)
        .material(fluid)
        .boundary(Periodic::all(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0))?)
        .params(SolverParams::default())
        .terms(terms)
        .build()
}

/// Amplitude of the Taylor–Green mode in the SPH velocity field: the least-squares projection
/// Σ v·m(x) / Σ |m(x)|², insensitive to particle noise that inflates max|v|.
pub fn amplitude(sim: &Simulation<2, AnyKernel>) -> f64 {
    let p = sim.particles();
    let (mut num, mut den) = (0.0, 0.0);
    for i in p.alive_indices() {
        let m = mode(&p.pos()[i]);
        num += p.vel()[i].dot(&m);
        den += m.norm_squared();
    }
    num / den
}

/// Largest speed among particles, normalised by U.
pub fn max_speed(sim: &Simulation<2, AnyKernel>) -> f64 {
    let p = sim.particles();
    p.alive_indices().map(|i| p.vel()[i].norm()).fold(0.0, f64::max)
}
