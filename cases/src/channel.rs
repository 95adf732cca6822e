//! A straight 2D channel at Poiseuille conditions, run with each boundary strategy (periodic,
//! birth/death planes, lifecycle) and optionally rotated to an angle to both axes. Used by the
//! strategy comparison tests and the `fig6_lifecycle_2d` example.
//!
//! Non-dimensional: width W = 1, length `length`, ν = 0.1, ρ0 = 1, centreline velocity 1
//! (Re = U_mean W / ν ≈ 6.7). Inflow/outflow strategies prescribe the parabolic profile at the
//! inlet and zero pressure at the outlet; the periodic strategy drives the same flow with the
//! body force F = 8 ν u_max / W².

use sphkit::nalgebra::Rotation2;
use sphkit::{LifeStatus, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::profiles::{self, VelocityFn};
use sphkit_boundaries::{
    BirthPlane, DeathPlane, Inlet, Lifecycle, LifecycleStats, Outlet, Periodic, Planes, PlanesStats,
};
use sphkit_geometry::{Channel, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

/// Channel width.
pub const W: f64 = 1.0;
/// Kinematic viscosity.
pub const NU: f64 = 0.1;
/// Centreline velocity of the steady profile.
pub const U_MAX: f64 = 1.0;
/// Sound speed.
pub const C0: f64 = 10.0;
/// Wall (and mother) layers: the quintic support is 3h with h = dx.
pub const LAYERS: usize = 3;

/// Which boundary strategy drives the channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// Periodic along the channel, body-force driven.
    Periodic,
    /// Birth plane at the inlet, death plane at the outlet.
    Planes,
    /// Mothers, new-borns, killers and dying particles.
    Lifecycle,
}

/// Case parameters.
#[derive(Debug, Clone)]
pub struct Config {
    /// Particles across the channel.
    pub n_across: usize,
    /// Channel length in widths.
    pub length: f64,
    /// Rotation of the whole channel (radians) — an angle to both axes when not a multiple of 90°.
    pub angle: f64,
    /// Start with the channel empty (only new-borns and walls) instead of full of fluid moving
    /// with the steady profile. (Filled at rest, the outlet column would start dying with zero
    /// velocity and, frozen, stay forever as a barrier: dying particles keep the velocity they
    /// had, as in the paper, which starts from an empty vessel.)
    pub empty: bool,
}

impl Config {
    /// Default: 16 across, 4 widths long, axis-aligned, pre-filled with the steady profile.
    pub fn new(n_across: usize) -> Self {
        Self { n_across, length: 4.0, angle: 0.0, empty: false }
    }

    /// Particle spacing.
    pub fn dx(&self) -> f64 {
        W / self.n_across as f64
    }

    /// Unit vector along the channel.
    pub fn dir(&self) -> Vector<2> {
        Vector::<2>::new(self.angle.cos(), self.angle.sin())
    }

    /// Maps channel coordinates (s along from the inlet, n across from the centre line) to space.
    pub fn to_space(&self, s: f64, n: f64) -> Vector<2> {
        Rotation2::new(self.angle) * Vector::<2>::new(s, n)
    }

    /// Channel coordinates (s, n) of a point.
    pub fn to_channel(&self, x: &Vector<2>) -> (f64, f64) {
        let l = Rotation2::new(-self.angle) * x;
        (l[0], l[1])
    }

    /// Whether a fluid particle at `x` is still in the channel: not past the first wall layer,
    /// half a spacing behind either wall face.
    pub fn in_channel(&self, x: &Vector<2>) -> bool {
        self.to_channel(x).1.abs() <= 0.5 * W + 0.5 * self.dx()
    }
}

/// Steady analytic velocity along the channel at distance n from the centre line.
pub fn analytic(n: f64) -> f64 {
    let y = 2.0 * n / W;
    U_MAX * (1.0 - y * y).max(0.0)
}

/// Bookkeeping handle of the strategy in use.
pub enum Stats {
    /// Periodic: no inflow or outflow.
    None,
    /// Planes.
    Planes(Arc<Mutex<PlanesStats>>),
    /// Lifecycle.
    Lifecycle(Arc<Mutex<LifecycleStats>>),
}

impl Stats {
    /// Cumulative (mass in, mass out).
    pub fn mass_in_out(&self) -> (f64, f64) {
        match self {
            Stats::None => (0.0, 0.0),
            Stats::Planes(s) => {
                let s = s.lock().unwrap();
                (s.births.iter().map(|c| c.total_mass).sum(), s.deaths.iter().map(|c| c.total_mass).sum())
            }
            Stats::Lifecycle(s) => {
                let s = s.lock().unwrap();
                (s.inlets.iter().map(|c| c.net_mass()).sum(), s.outlets.iter().map(|c| c.total_mass).sum())
            }
        }
    }
}

/// Inlet velocity: the steady parabola about the centre line, along the channel.
pub fn inlet_velocity(cfg: &Config) -> VelocityFn<2> {
    profiles::parabolic_channel(Vector::<2>::zeros(), cfg.dir(), 0.5 * W, U_MAX).expect("valid profile")
}

/// The flow in the channel: inlet (and initial) velocity, viscosity and sound speed.
#[derive(Clone)]
pub struct Flow {
    /// Velocity at the inlet as a function of position and time; also the initial velocity of
    /// a pre-filled channel (at t = 0).
    pub velocity: VelocityFn<2>,
    /// Kinematic viscosity.
    pub nu: f64,
    /// Sound speed.
    pub c0: f64,
    /// Background pressure, also prescribed at the outlet: it keeps the absolute pressure
    /// positive where the flow decelerates (a negative pressure opens voids at the inlet).
    pub background: f64,
}

impl Flow {
    /// The steady Poiseuille flow of this module's constants.
    pub fn steady(cfg: &Config) -> Self {
        Self { velocity: inlet_velocity(cfg), nu: NU, c0: C0, background: 0.0 }
    }
}

/// Builds the channel with the chosen strategy and the steady flow.
pub fn build(cfg: &Config, strategy: Strategy) -> Result<(Simulation<2, QuinticSpline>, Stats)> {
    build_with(cfg, strategy, &Flow::steady(cfg))
}

/// Builds the channel with the chosen strategy and flow (the periodic strategy drives the steady
/// Poiseuille flow by a body force whatever the flow's velocity).
pub fn build_with(cfg: &Config, strategy: Strategy, flow: &Flow) -> Result<(Simulation<2, QuinticSpline>, Stats)> {
    let dx = cfg.dx();
    let rho0 = 1.0;
    let res = Resolution::<2>::new(dx, dx, rho0)?;
    let length = (cfg.length / dx).round() * dx;
    let channel = Channel::new(Vector::<2>::zeros(), cfg.dir(), length, W)?;
    let periodic = strategy == Strategy::Periodic;
    // Inflow/outflow strategies: the new-borns take the first column, the fluid the rest; the
    // walls run on past both ends for the mothers and the outlet's kernel support.
    let mut inits = Vec::new();
    if !cfg.empty || periodic {
        let from = if periodic { 0.0 } else { dx };
        for x in channel.fluid(dx, from, length)? {
            inits.push(res.fluid(x).with_velocity((flow.velocity)(&x, 0.0)));
        }
    }
    let extend = if periodic { 0.0 } else { LAYERS as f64 * dx };
    inits.extend(channel.walls(dx, LAYERS, extend)?.iter().map(|s| res.wall(s.pos)));
    let velocity = flow.velocity.clone();
    let builder_boundary: Option<Box<dyn sphkit::Boundary<2>>>;
    let mut stats = Stats::None;
    // A Lennard-Jones wall force (strength U²) stops the slow creep of fluid into the walls at the
    // inlet corners, where births disturb the pressure field.
    let mut params = SolverParams::default();
    let repulsion = sphkit::WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(U_MAX * U_MAX), cutoff: 1.0 };
    match strategy {
        Strategy::Periodic => {
            params.body_force = cfg.dir() * (8.0 * flow.nu * U_MAX / (W * W));
            if cfg.angle != 0.0 {
                return Err(sphkit::SphError::IncompatibleBoundary {
                    boundary: "periodic".into(),
                    reason: "the periodic box is axis-aligned; an oblique channel cannot wrap".into(),
                });
            }
            builder_boundary = Some(Box::new(Periodic::along(0, 0.0, length)?));
        }
        Strategy::Planes | Strategy::Lifecycle => {
            inits.extend(channel.inlet(dx)?.inlet(&res, 0, &QuinticSpline, &velocity));
            if strategy == Strategy::Lifecycle {
                inits.extend(channel.outlet(dx)?.outlet(&res, 1));
                let lc = Lifecycle::new()
                    .inlet(0, Inlet::new("inlet", velocity.clone(), rho0))
                    .outlet(1, Outlet::new("outlet").with_pressure(flow.background));
                stats = Stats::Lifecycle(lc.stats());
                builder_boundary = Some(Box::new(lc));
            } else {
                let planes = Planes::new()
                    .birth(BirthPlane::new(cfg.to_space(1.5 * dx, 0.0), cfg.dir(), 0, velocity.clone(), rho0)?)
                    .death(DeathPlane::new(cfg.to_space(length, 0.0), cfg.dir())?);
                stats = Stats::Planes(planes.stats());
                builder_boundary = Some(Box::new(planes));
            }
        }
    }
    let mut builder = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(NewtonianFluid::new(rho0, flow.c0, rho0 * flow.nu)?.with_background_pressure(flow.background)?)
        .params(params)
        .term(repulsion);
    if let Some(b) = builder_boundary {
        builder = builder.boxed_boundary(b);
    }
    Ok((builder.build()?, stats))
}

/// Samples taken over a run.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    /// (time, fluid particle count, store capacity) per sample.
    pub counts: Vec<(f64, usize, usize)>,
    /// (time, mass in, mass out) per sample.
    pub mass: Vec<(f64, f64, f64)>,
    /// Time-averaged velocity along the channel per layer across, over the sampling window.
    pub profile: Vec<(f64, f64)>,
    /// The most fluid particles found beyond the first wall layer (half a spacing behind the
    /// wall face) at one sample.
    pub through_wall: usize,
}

/// Fluid particles (adult, new-born, dying).
pub fn fluid_count(sim: &Simulation<2, QuinticSpline>) -> usize {
    let p = sim.particles();
    p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count()
}

/// Runs to `t_end`, sampling every `every` (the profile from `t_sample` on) and calling
/// `on_sample` after each sample.
pub fn run(
    cfg: &Config,
    strategy: Strategy,
    t_end: f64,
    t_sample: f64,
    every: f64,
    mut on_sample: impl FnMut(&Simulation<2, QuinticSpline>, &Samples) -> Result<()>,
) -> Result<(Simulation<2, QuinticSpline>, Samples)> {
    let (mut sim, stats) = build(cfg, strategy)?;
    let dx = cfg.dx();
    let mut out = Samples::default();
    let mut sum = vec![0.0; cfg.n_across];
    let mut cnt = vec![0usize; cfg.n_across];
    let mut t = 0.0;
    let n_len = (cfg.length / dx).round();
    while t < t_end - 1e-9 {
        t = (t + every).min(t_end);
        sim.run_until(t)?;
        let beyond = sim.fluid_outside(|x| cfg.in_channel(x));
        out.through_wall = out.through_wall.max(beyond);
        let p = sim.particles();
        for i in p.alive_indices() {
            if p.status()[i] != LifeStatus::Adult {
                continue;
            }
            let (s, n) = cfg.to_channel(&p.pos()[i]);
            // Profile over the middle half of the channel, away from inlet and outlet.
            if t >= t_sample && s > 0.25 * n_len * dx && s < 0.75 * n_len * dx {
                let j = (((n + 0.5 * W) / dx).floor().max(0.0) as usize).min(cfg.n_across - 1);
                sum[j] += (p.vel()[i]).dot(&cfg.dir());
                cnt[j] += 1;
            }
        }
        out.counts.push((t, fluid_count(&sim), sim.particles().len()));
        let (mi, mo) = stats.mass_in_out();
        out.mass.push((t, mi, mo));
        on_sample(&sim, &out)?;
    }
    out.profile =
        (0..cfg.n_across).map(|j| (-0.5 * W + (j as f64 + 0.5) * dx, sum[j] / cnt[j].max(1) as f64)).collect();
    Ok((sim, out))
}

/// Largest |u − u_exact| / u_max over the profile.
pub fn profile_error(profile: &[(f64, f64)]) -> f64 {
    profile.iter().map(|&(n, u)| (u - analytic(n)).abs() / U_MAX).fold(0.0, f64::max)
}
