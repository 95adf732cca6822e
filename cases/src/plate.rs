//! Oscillating cantilever plate (Gray, Monaghan & Swift 2001; validation.md section 5), shared
//! by the `oscillating_plate` example and its coarse test.

use sphkit::geometry::lattice;
use sphkit::{
    ArtificialStress, ArtificialViscosity, HourglassControl, ParticleInit, Particles, Result, Simulation,
    SimulationBuilder, SolverParams, Terms, Vector,
};
use sphkit_kernels::CubicSpline;
use sphkit_materials::JaumannElastic;

/// Free plate length.
pub const L: f64 = 0.2;
/// Thickness.
pub const H: f64 = 0.02;
/// Clamped length.
pub const CLAMP: f64 = 0.06;
/// kL of the first mode.
pub const KL: f64 = 1.875_104_07;

/// Theoretical period of the first mode (thin plate theory).
pub fn theory_period(m: &JaumannElastic) -> f64 {
    let k = KL / L;
    let omega2 = m.youngs_modulus * H * H * k.powi(4) / (12.0 * m.rho0 * (1.0 - m.poisson_ratio.powi(2)));
    2.0 * std::f64::consts::PI / omega2.sqrt()
}

/// Initial transverse velocity of the first mode, x measured from the clamp.
pub fn mode_velocity(x: f64, tip_speed: f64) -> f64 {
    let k = KL / L;
    let (s, c, sh, ch) = (KL.sin(), KL.cos(), KL.sinh(), KL.cosh());
    let (m, n) = (s + sh, c + ch);
    let q = 2.0 * (c * sh - s * ch);
    let kx = k * x;
    tip_speed * (m * (kx.cos() - kx.cosh()) - n * (kx.sin() - kx.sinh())) / q
}

/// Set-up of a plate run.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Particles across the thickness.
    pub n: usize,
    /// Tip speed in units of c0.
    pub vf: f64,
    /// Smoothing length in units of dx.
    pub h_factor: f64,
    /// Randles–Libersky gradient correction (and corrected continuity in the solid).
    pub correction: bool,
    /// Gray–Monaghan artificial stress coefficient ε; `None`: off.
    pub artificial_stress: Option<f64>,
    /// Hourglass-control strength α; `None`: off.
    pub hourglass: Option<f64>,
    /// Monaghan artificial viscosity α (β = 0); `None`: off.
    pub artificial_viscosity: Option<f64>,
}

impl Config {
    /// The validation set-up with `n` particles across: V_f = 0.01, h = dx (the period error
    /// grows with h/H), corrected gradients, hourglass control α = 5 and no artificial stress.
    /// Without hourglass control the plate is too soft (+4.6 % in period at 10 across, linear
    /// regime) and, at V_f = 0.01, tensile-unstable; artificial stress cures the instability but
    /// softens the plate further (+9.3 % with ε = 0.2), while hourglass control cures both.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            vf: 0.01,
            h_factor: 1.0,
            correction: true,
            artificial_stress: None,
            hourglass: Some(5.0),
            artificial_viscosity: None,
        }
    }
}

/// Builds the plate; returns the simulation, its material and the slot of the tip particle (at
/// mid-thickness on the free end).
pub fn build(cfg: &Config) -> Result<(Simulation<2, CubicSpline>, JaumannElastic, usize)> {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975)?;
    let dx = H / cfg.n as f64;
    let h = cfg.h_factor * dx;
    let mut inits = Vec::new();
    let mut tip = 0;
    let mut best = (f64::NEG_INFINITY, f64::INFINITY);
    for x in lattice(Vector::<2>::new(-CLAMP, -0.5 * H), Vector::<2>::new(L, 0.5 * H), dx) {
        let mut p = ParticleInit::new(x, m.rho0 * dx * dx, m.rho0, h);
        if x[0] < 0.0 {
            p = p.with_fixed(true);
        } else {
            p = p.with_velocity(Vector::<2>::new(0.0, mode_velocity(x[0], cfg.vf * m.c0)));
        }
        // The tip: the right-most column, nearest the mid-plane.
        if x[0] > best.0 + 1e-12 || ((x[0] - best.0).abs() <= 1e-12 && x[1].abs() < best.1) {
            best = (x[0], x[1].abs());
            tip = inits.len();
        }
        inits.push(p);
    }
    let mut terms = Terms::default();
    terms.set(cfg.hourglass.map(|alpha| HourglassControl { alpha }));
    terms.set(cfg.artificial_stress.map(|epsilon| ArtificialStress { epsilon, n: 4 }));
    terms.set(cfg.artificial_viscosity.map(|alpha| ArtificialViscosity { alpha, beta: 0.0 }));
    terms.set(cfg.correction.then_some(sphkit::GradientCorrection));
    let sim = SimulationBuilder::new(Particles::from_inits(inits)?, CubicSpline)
        .material(m)
        .params(SolverParams { density_band: (0.8, 1.2), ..Default::default() })
        .terms(terms)
        .build()?;
    Ok((sim, m, tip))
}

/// Tip history of a plate run: `(t, vertical displacement)` samples.
#[derive(Debug, Clone, Default)]
pub struct TipHistory {
    /// `(t, y − y0)` of the tip particle.
    pub samples: Vec<(f64, f64)>,
}

impl TipHistory {
    /// Times at which the displacement changes sign, linearly interpolated.
    pub fn zero_crossings(&self) -> Vec<f64> {
        self.samples
            .windows(2)
            .filter(|w| (w[0].1 > 0.0 && w[1].1 <= 0.0) || (w[0].1 < 0.0 && w[1].1 >= 0.0))
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
            .collect()
    }

    /// Period from the sign changes: twice the mean spacing of successive zero crossings,
    /// counting t = 0 (the plate starts at rest position) as the first; `None` before T/2.
    pub fn period(&self) -> Option<f64> {
        let z = self.zero_crossings();
        let last = *z.last()?;
        Some(2.0 * last / z.len() as f64)
    }

    /// Largest |displacement| reached.
    pub fn amplitude(&self) -> f64 {
        self.samples.iter().fold(0.0, |a, s| a.max(s.1.abs()))
    }
}

/// Runs the plate to `t_end`, recording the tip displacement every step; `on_step` sees the
/// simulation after each step (frames, progress).
pub fn run(
    sim: &mut Simulation<2, CubicSpline>,
    tip: usize,
    t_end: f64,
    mut on_step: impl FnMut(&Simulation<2, CubicSpline>) -> Result<()>,
) -> Result<TipHistory> {
    let id = sim.particles().id()[tip];
    let y0 = sim.particles().pos()[tip][1];
    let mut hist = TipHistory { samples: vec![(0.0, 0.0)] };
    while sim.time() < t_end {
        sim.step()?;
        let slot = sim.particles().slot_of_id(id).expect("the tip particle is never deleted");
        hist.samples.push((sim.time(), sim.particles().pos()[slot][1] - y0));
        on_step(sim)?;
    }
    Ok(hist)
}
