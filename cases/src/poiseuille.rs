//! Start-up of plane Poiseuille flow (Morris, Fox & Zhu 1997), used by the `poiseuille`
//! example and the coarse regression test.
//!
//! Plates at y = 0 and y = L, body force F along x, periodic in x, fluid at rest at t = 0.

use sphkit::geometry::lattice;
use sphkit::{LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::AnyKernel;
use sphkit_materials::NewtonianFluid;

/// Channel width L (m).
pub const L: f64 = 1e-3;
/// Kinematic viscosity ν (m²/s).
pub const NU: f64 = 1e-6;
/// Density ρ0 (kg/m³).
pub const RHO0: f64 = 1000.0;
/// Body force F (m/s²).
pub const F: f64 = 2e-4;
/// Steady centreline velocity v0 = F L²/(8ν).
pub const V0: f64 = F * L * L / (8.0 * NU);
/// Times at which the profile is compared with the series solution (steady state added last).
pub const TIMES: [f64; 4] = [0.0225, 0.045, 0.1125, 0.225];

/// Analytic start-up velocity v_x(y, t) (series of validation.md section 1; t = ∞ for steady).
pub fn analytic(y: f64, t: f64) -> f64 {
    let steady = F / (2.0 * NU) * y * (L - y);
    if t.is_infinite() {
        return steady;
    }
    let pi = std::f64::consts::PI;
    let mut s = 0.0;
    for n in 0..200 {
        let k = (2 * n + 1) as f64;
        s += 4.0 * F * L * L / (NU * pi.powi(3) * k.powi(3))
            * (k * pi * y / L).sin()
            * (-k * k * pi * pi * NU * t / (L * L)).exp();
    }
    steady - s
}

/// Case parameters.
#[derive(Debug, Clone)]
pub struct Config {
    /// Fluid particles across the channel.
    pub n_across: usize,
    /// Kernel.
    pub kernel: AnyKernel,
    /// Smoothing length in units of dx.
    pub h_factor: f64,
    /// Sound speed (m/s).
    pub c0: f64,
    /// Time taken as steady state (s).
    pub t_steady: f64,
    /// The wall velocity the viscous term sees.
    pub wall_viscosity: sphkit::WallViscosity,
}

impl Config {
    /// Default set-up with `n` particles across.
    pub fn new(n_across: usize) -> Self {
        Self {
            n_across,
            kernel: AnyKernel::QuinticSpline,
            h_factor: 1.0,
            c0: 1e-2,
            t_steady: 1.0,
            wall_viscosity: sphkit::WallViscosity::Extrapolated,
        }
    }

    /// Spacing.
    pub fn dx(&self) -> f64 {
        L / self.n_across as f64
    }

    /// Whether `x` is in the fluid domain, the gap between the plates widened by the half
    /// spacing to each plate's first wall layer (the channel is periodic in x).
    pub fn in_channel(&self, x: &Vector<2>) -> bool {
        x[1].abs().min((x[1] - L).abs()) <= 0.5 * self.dx() || (x[1] > 0.0 && x[1] < L)
    }
}

/// Builds the channel: fluid lattice, wall layers deep enough to fill the kernel support.
pub fn build(cfg: &Config) -> Result<Simulation<2, AnyKernel>> {
    let dx = cfg.dx();
    let h = cfg.h_factor * dx;
    let support = sphkit::Kernel::<2>::support(&cfg.kernel);
    let layers = (support * h / dx).ceil() as usize;
    // Periodic length: at least two interaction radii, in whole particles.
    let nx = ((2.0 * support * h / dx).ceil() as usize + 2).max(12);
    let lx = nx as f64 * dx;
    let mass = RHO0 * dx * dx;
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::new(0.0, 0.0), Vector::<2>::new(lx, L), dx) {
        inits.push(ParticleInit::new(x, mass, RHO0, h));
    }
    for x in lattice(Vector::<2>::new(0.0, -(layers as f64) * dx), Vector::<2>::new(lx, 0.0), dx)
        .into_iter()
        .chain(lattice(Vector::<2>::new(0.0, L), Vector::<2>::new(lx, L + layers as f64 * dx), dx))
    {
        inits.push(ParticleInit::new(x, mass, RHO0, h).with_status(LifeStatus::Wall));
    }
    let particles = Particles::from_inits(inits)?;
    let params =
        SolverParams { body_force: Vector::<2>::new(F, 0.0), wall_viscosity: cfg.wall_viscosity, ..Default::default() };
    SimulationBuilder::new(particles, cfg.kernel)
        .material(NewtonianFluid::new(RHO0, cfg.c0, RHO0 * NU)?)
        .boundary(Periodic::along(0, 0.0, lx)?)
        .params(params)
        .build()
}

/// Layer-averaged SPH profile: (y, mean v_x) for each fluid layer.
pub fn profile(sim: &Simulation<2, AnyKernel>, n_across: usize) -> Vec<(f64, f64)> {
    let dx = L / n_across as f64;
    let p = sim.particles();
    let mut sum = vec![0.0; n_across];
    let mut count = vec![0usize; n_across];
    for i in p.alive_indices() {
        if p.status()[i] != LifeStatus::Adult {
            continue;
        }
        let j = ((p.pos()[i][1] / dx).floor().max(0.0) as usize).min(n_across - 1);
        sum[j] += p.vel()[i][0];
        count[j] += 1;
    }
    (0..n_across).map(|j| ((j as f64 + 0.5) * dx, sum[j] / count[j].max(1) as f64)).collect()
}

/// Largest |v_sph − v_exact| / v0 over the profile at time t.
pub fn max_error(prof: &[(f64, f64)], t: f64) -> f64 {
    prof.iter().map(|&(y, v)| (v - analytic(y, t)).abs() / V0).fold(0.0, f64::max)
}

/// One comparison: time (∞ for steady), max error / v0, profile.
pub struct Comparison {
    /// Time compared at (f64::INFINITY for the steady state).
    pub t: f64,
    /// Simulated time of the sample.
    pub t_sim: f64,
    /// Max error / v0.
    pub error: f64,
    /// Profile (y, v_x).
    pub profile: Vec<(f64, f64)>,
}

/// Runs the case, calling `on_sample` at each comparison time.
pub fn run(
    cfg: &Config,
    mut on_sample: impl FnMut(&Simulation<2, AnyKernel>, &Comparison) -> Result<()>,
) -> Result<Vec<Comparison>> {
    let mut sim = build(cfg)?;
    let mut out = Vec::new();
    for &t in TIMES.iter().chain(std::iter::once(&f64::INFINITY)) {
        let t_sim = if t.is_finite() { t } else { cfg.t_steady };
        sim.run_until(t_sim)?;
        let profile = profile(&sim, cfg.n_across);
        let c = Comparison { t, t_sim, error: max_error(&profile, t), profile };
        on_sample(&sim, &c)?;
        out.push(c);
    }
    Ok(out)
}
