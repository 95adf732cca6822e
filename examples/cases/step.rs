//! Laminar backward-facing step (Gartling 1990 geometry, Erturk 2008 data; validation.md
//! section 3), shared by the `backward_facing_step` example and its coarse test.
//!
//! Non-dimensional: step height 1, inlet channel `1 < y < 2` ending at the step edge `x = 0`,
//! downstream channel `0 < y < 2` up to `x = length`; parabolic inlet profile with mean velocity
//! 1 (centreline 1.5) through the lifecycle inlet at the step edge; killers at the outlet.
//! `Re = U · 2h / ν` with `U` the mean inlet velocity and `2h` the downstream height, so
//! `ν = 2 / Re`.

#![allow(dead_code)]

use sphkit::{LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::profiles::{self, VelocityFn};
use sphkit_boundaries::{Inlet, Lifecycle, Outlet};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

/// Wall (and mother) layers: the quintic support is 3h with h = dx.
pub const LAYERS: usize = 3;
/// Mean inlet velocity.
pub const U_MEAN: f64 = 1.0;

/// Erturk's (2008) primary reattachment length x_r/h at the tabulated Reynolds numbers.
pub const ERTURK: [(f64, f64); 10] = [
    (100.0, 2.922),
    (200.0, 4.982),
    (300.0, 6.761),
    (400.0, 8.237),
    (500.0, 9.420),
    (600.0, 10.349),
    (700.0, 11.129),
    (800.0, 11.834),
    (900.0, 12.494),
    (1000.0, 13.121),
];

/// Erturk's reattachment length at `re`, if tabulated.
pub fn erturk(re: f64) -> Option<f64> {
    ERTURK.iter().find(|(r, _)| (r - re).abs() < 1e-9).map(|&(_, x)| x)
}

/// Set-up of a laminar step run.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Reynolds number `U · 2h / ν`.
    pub re: f64,
    /// Particles across the inlet (the step height).
    pub n: usize,
    /// Downstream length in step heights.
    pub length: f64,
    /// Simulated time in units of h/U.
    pub t_end: f64,
    /// Start of the time average of the near-wall velocity.
    pub t_average: f64,
}

impl Config {
    /// Defaults for `re`: 10 particles across the step, the downstream channel 4 reattachment
    /// lengths long (at least 12 h), two flow-throughs of it, averaged over the second half.
    pub fn new(re: f64) -> Self {
        let xr = erturk(re).unwrap_or(0.0135 * re + 1.6);
        let length = (4.0 * xr).max(12.0).ceil();
        Self { re, n: 10, length, t_end: 2.0 * length, t_average: length }
    }

    /// Particle spacing.
    pub fn dx(&self) -> f64 {
        1.0 / self.n as f64
    }

    /// Kinematic viscosity.
    pub fn nu(&self) -> f64 {
        2.0 * U_MEAN / self.re
    }

    /// Sound speed: ten times the inlet centreline velocity.
    pub fn c0(&self) -> f64 {
        15.0 * U_MEAN
    }
}

/// The inlet's parabola over `1 < y < 2`.
pub fn inlet_velocity() -> VelocityFn<2> {
    profiles::parabolic_channel(Vector::<2>::new(0.0, 1.5), Vector::<2>::x(), 0.5, 1.5 * U_MEAN).expect("valid profile")
}

/// Builds the step: walls (bottom, top, step face), mothers and new-borns at the step edge,
/// killers at the outlet, and the downstream channel filled with its developed parabola (a
/// channel filled at rest would freeze its first dying particles at zero velocity).
pub fn build(cfg: &Config) -> Result<Simulation<2, QuinticSpline>> {
    let dx = cfg.dx();
    let h = dx;
    let rho0 = 1.0;
    let m = rho0 * dx * dx;
    let n_len = (cfg.length / dx).round() as i64;
    let length = n_len as f64 * dx;
    let rows = 2 * cfg.n as i64;
    let at = |i: i64, j: i64| Vector::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
    let velocity = inlet_velocity();
    let mut inits = Vec::new();
    // Downstream fluid from the second column on (the first holds the new-borns above the step
    // and adults below it).
    for i in 0..n_len {
        for j in 0..rows {
            let x = at(i, j);
            if i == 0 && j >= cfg.n as i64 {
                inits.push(
                    ParticleInit::new(x, m, rho0, h)
                        .with_status(LifeStatus::NewBorn)
                        .with_velocity(velocity(&x, 0.0))
                        .with_group(0),
                );
                continue;
            }
            let s = x[1] - 1.0;
            let u = 0.75 * U_MEAN * (1.0 - s * s);
            inits.push(ParticleInit::new(x, m, rho0, h).with_velocity(Vector::<2>::new(u, 0.0)));
        }
    }
    let layers = LAYERS as i64;
    // Bottom and top walls along the whole length, past both ends.
    for i in -layers..n_len + layers {
        for k in 0..layers {
            inits.push(ParticleInit::new(at(i, -1 - k), m, rho0, h).with_status(LifeStatus::Wall));
            inits.push(ParticleInit::new(at(i, rows + k), m, rho0, h).with_status(LifeStatus::Wall));
        }
    }
    // The step block under the inlet channel.
    for i in -layers..0 {
        for j in 0..cfg.n as i64 {
            inits.push(ParticleInit::new(at(i, j), m, rho0, h).with_status(LifeStatus::Wall));
        }
    }
    // Mothers behind the new-borns; their h sets the birth spacing dx.
    let h_m = Lifecycle::<2>::mother_h_for_spacing(dx, dx, 3.0);
    for i in -layers..0 {
        for j in cfg.n as i64..rows {
            inits.push(ParticleInit::new(at(i, j), m, rho0, h_m).with_status(LifeStatus::Mother).with_group(0));
        }
    }
    // Killers: one thin column at the outlet.
    for j in 0..rows {
        let x = Vector::<2>::new(length, (j as f64 + 0.5) * dx);
        inits.push(ParticleInit::new(x, m, rho0, 0.3 * dx).with_status(LifeStatus::Killer).with_group(1));
    }
    let lc = Lifecycle::new()
        .inlet(0, Inlet::new("inlet", velocity, rho0))
        .outlet(1, Outlet::new("outlet").with_pressure(0.0));
    let u_max = 1.5 * U_MEAN;
    SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(NewtonianFluid::new(rho0, cfg.c0(), rho0 * cfg.nu())?)
        .boundary(lc)
        .params(SolverParams {
            wall_repulsion: Some(sphkit::WallRepulsion { strength: u_max * u_max, cutoff: 1.0 }),
            ..Default::default()
        })
        .build()
}

/// Time-averaged velocity along the lower wall: `(x, mean u)` of the adults in the first row
/// above it, binned by particle spacing from the step to the outlet.
#[derive(Debug, Clone, Default)]
pub struct WallVelocity {
    sum: Vec<f64>,
    count: Vec<usize>,
    dx: f64,
}

impl WallVelocity {
    /// Empty average for `cfg`.
    pub fn new(cfg: &Config) -> Self {
        let bins = (cfg.length / cfg.dx()).round() as usize;
        Self { sum: vec![0.0; bins], count: vec![0; bins], dx: cfg.dx() }
    }

    /// Adds the adults within one spacing of the lower wall.
    pub fn sample(&mut self, sim: &Simulation<2, QuinticSpline>) {
        let p = sim.particles();
        for i in p.alive_indices() {
            let x = p.pos()[i];
            if p.status()[i] != LifeStatus::Adult || x[1] > self.dx || x[0] < 0.0 {
                continue;
            }
            let b = ((x[0] / self.dx) as usize).min(self.sum.len() - 1);
            self.sum[b] += p.vel()[i][0];
            self.count[b] += 1;
        }
    }

    /// `(x, mean u)` per bin with samples.
    pub fn profile(&self) -> Vec<(f64, f64)> {
        (0..self.sum.len())
            .filter(|&b| self.count[b] > 0)
            .map(|b| ((b as f64 + 0.5) * self.dx, self.sum[b] / self.count[b] as f64))
            .collect()
    }

    /// Reattachment length: the first place downstream of the recirculation (negative near-wall
    /// velocity) where the mean near-wall velocity turns positive, linearly interpolated; `None`
    /// if there is no recirculation or it reaches the outlet.
    pub fn reattachment(&self) -> Option<f64> {
        let prof = self.profile();
        let first_neg = prof.iter().position(|&(_, u)| u < 0.0)?;
        prof[first_neg..]
            .windows(2)
            .find(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
    }
}

/// Runs `sim` to `cfg.t_end`, averaging the near-wall velocity every `every` from
/// `cfg.t_average` on; `on_sample` sees the simulation at each sample time.
pub fn run(
    cfg: &Config,
    sim: &mut Simulation<2, QuinticSpline>,
    every: f64,
    mut on_sample: impl FnMut(&Simulation<2, QuinticSpline>) -> Result<()>,
) -> Result<WallVelocity> {
    let mut wall = WallVelocity::new(cfg);
    let samples = (cfg.t_end / every).round() as usize;
    for k in 1..=samples {
        let t = k as f64 * every;
        sim.run_until(t)?;
        if t >= cfg.t_average - 1e-9 {
            wall.sample(sim);
        }
        on_sample(sim)?;
    }
    Ok(wall)
}
