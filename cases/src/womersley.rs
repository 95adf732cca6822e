//! Pulsatile channel flow driven by the lifecycle inlet with the analytic Womersley profile
//! (validation.md section 2), used by the `womersley` example and its coarse test.
//!
//! Channel of width W = 1 (half-width h = 1/2), length 3W, quintic kernel, the lifecycle strategy
//! of [`crate::channel`]. The flow rate is `Q(t) = Q0 + Q1 cos ωt` with period 4; the viscosity
//! gives the requested α = h √(ω/ν). The channel starts full with the analytic profile at
//! t = 0; the profile is compared over the middle third of the channel at ωt = 0 and π/2 of the
//! last cycle run, and the centreline velocity over that cycle.
//!
//! The 3D variant is a pipe of radius R = 1/2 and length 3 (`crate::pipe`) with the
//! pipe's Womersley profile (Bessel functions of i^{3/2} α r/R), the volume flow
//! `Q0 + Q1 cos ωt` with the same mean centreline velocity 0.75 and ratio Q1/Q0; its profile is
//! binned in rings one spacing wide and compared with the analytic solution averaged over the
//! same particles.

use std::f64::consts::PI;

use sphkit::nalgebra::Complex;
use sphkit::{LifeStatus, Result, Simulation, SphError, Vector};
use sphkit_boundaries::profiles::{Womersley, WomersleyGeometry};
use sphkit_kernels::QuinticSpline;

use crate::channel::{self, Config as ChannelConfig, Flow, Strategy, W};
use crate::pipe;

/// Period of the pulsation.
pub const PERIOD: f64 = 4.0;
/// Mean flow per unit depth (mean centreline velocity 0.75).
pub const Q0: f64 = 0.5;
/// Amplitude of the oscillating flow.
pub const Q1: f64 = 0.2;
/// Smallest sound speed: ωL/c ≈ 0.3 keeps the column of fluid nearly incompressible.
pub const C0: f64 = 15.0;

/// Plane channel (2D) or round pipe (3D).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// 2D channel of width 1.
    Channel,
    /// 3D pipe of diameter 1.
    Pipe,
}

/// Case parameters.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Channel or pipe.
    pub shape: Shape,
    /// Particles across (the width of the channel, the diameter of the pipe).
    pub n_across: usize,
    /// Womersley number.
    pub alpha: f64,
    /// Cycles to run; the last is measured.
    pub cycles: usize,
    /// Pipe only: the summation density of interior adults relaxed over this time
    /// ([`sphkit::SummationDensity`]; the example's default 0.1); `None`
    /// keeps the continuity density.
    pub summation: Option<f64>,
}

/// Pipe volume flow with the channel's mean centreline velocity (0.75 in Poiseuille flow, twice
/// the mean velocity in a pipe).
fn pipe_flows() -> (f64, f64) {
    let area = PI * 0.25 * W * W;
    (0.375 * area, 0.375 * area * Q1 / Q0)
}

/// The analytic solution of the case in either shape.
pub fn analytic_for(shape: Shape, alpha: f64) -> Result<Womersley> {
    let omega = 2.0 * PI / PERIOD;
    let h = 0.5 * W;
    let nu = omega * h * h / (alpha * alpha);
    match shape {
        Shape::Channel => Womersley::from_flow_rate(
            WomersleyGeometry::Channel { half_width: h },
            nu,
            omega,
            Q0,
            vec![Complex::new(Q1, 0.0)],
        ),
        Shape::Pipe => {
            let (q0, q1) = pipe_flows();
            Womersley::from_flow_rate(WomersleyGeometry::Pipe { radius: h }, nu, omega, q0, vec![Complex::new(q1, 0.0)])
        }
    }
}

/// A sampled profile: (y, SPH, analytic) per row across.
pub type Profile = Vec<(f64, f64, f64)>;

/// What a run measured, errors in units of the cycle's peak centreline velocity.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Peak centreline velocity of the analytic solution.
    pub u_peak: f64,
    /// (ωt, profile as (y, SPH, analytic)) at ωt = 0 and π/2.
    pub profiles: Vec<(f64, Profile)>,
    /// Largest profile error.
    pub profile_error: f64,
    /// (t, SPH, analytic) centreline velocity over the last cycle.
    pub centreline: Vec<(f64, f64, f64)>,
    /// Centreline amplitude (max − min)/2: SPH and analytic.
    pub amplitude: (f64, f64),
    /// Smallest inlet velocity over the cycle (must stay positive: the lifecycle inlet only
    /// lets fluid in).
    pub min_inlet: f64,
    /// Fluid particles that left the vessel (past the first wall layer) by the end.
    pub left: usize,
}

/// One sample: the profile as (coordinate, SPH, analytic) and the centreline (SPH, analytic).
type Sample = (Profile, (f64, f64));

/// Rows of the middle third of the channel.
fn sample_channel(sim: &Simulation<2, QuinticSpline>, ch: &ChannelConfig, w: &Womersley) -> Sample {
    let p = sim.particles();
    let dx = ch.dx();
    let mut sum = vec![0.0; ch.n_across];
    let mut cnt = vec![0usize; ch.n_across];
    for i in p.alive_indices() {
        if p.status()[i] != LifeStatus::Adult {
            continue;
        }
        let (s, n) = ch.to_channel(&p.pos()[i]);
        if s > ch.length / 3.0 && s < 2.0 * ch.length / 3.0 && n.abs() < 0.5 * W {
            let j = (((n + 0.5 * W) / dx).floor() as usize).min(ch.n_across - 1);
            sum[j] += p.vel()[i][0];
            cnt[j] += 1;
        }
    }
    let t = sim.time();
    let prof: Profile = (0..ch.n_across)
        .map(|j| {
            let y = -0.5 * W + (j as f64 + 0.5) * dx;
            (y, sum[j] / cnt[j].max(1) as f64, w.velocity(y.abs(), t))
        })
        .collect();
    // Centreline: the two middle rows (the middle one for an odd count).
    let mid = prof.len() / 2;
    let centre = if prof.len().is_multiple_of(2) {
        (0.5 * (prof[mid - 1].1 + prof[mid].1), w.velocity(0.5 * dx, t))
    } else {
        (prof[mid].1, w.velocity(0.0, t))
    };
    (prof, centre)
}

/// Rings one spacing wide over the middle third of the pipe; the analytic value of a ring is
/// averaged over the particles in it, whose radii are not spread evenly over the ring.
fn sample_pipe(sim: &Simulation<3, QuinticSpline>, dx: f64, length: f64, w: &Womersley) -> Sample {
    let p = sim.particles();
    let rings = (0.5 * W / dx).round() as usize;
    let t = sim.time();
    let mut sum = vec![(0.0, 0.0, 0.0); rings];
    let mut cnt = vec![0usize; rings];
    for i in p.alive_indices() {
        let x = p.pos()[i];
        let r = pipe::radius(&x);
        if p.status()[i] != LifeStatus::Adult || x[0] < length / 3.0 || x[0] > 2.0 * length / 3.0 || r >= 0.5 * W {
            continue;
        }
        let k = ((r / dx) as usize).min(rings - 1);
        sum[k].0 += r;
        sum[k].1 += p.vel()[i][0];
        sum[k].2 += w.velocity(r, t);
        cnt[k] += 1;
    }
    let prof: Profile = (0..rings)
        .map(|k| {
            let c = cnt[k].max(1) as f64;
            (sum[k].0 / c, sum[k].1 / c, sum[k].2 / c)
        })
        .collect();
    let centre = (prof[0].1, prof[0].2);
    (prof, centre)
}

/// Runs the case; `on_progress` gets the simulated time now and then.
pub fn run(cfg: &Config, on_progress: impl FnMut(f64)) -> Result<Outcome> {
    let w = analytic_for(cfg.shape, cfg.alpha)?;
    let omega = 2.0 * PI / PERIOD;
    let min_inlet = (0..=200)
        .flat_map(|a| (0..40).map(move |b| (a, b)))
        .map(|(a, b)| w.velocity((b as f64 / 40.0) * 0.5 * W, a as f64 * PERIOD / 200.0))
        .fold(f64::INFINITY, f64::min);
    if min_inlet <= 0.0 {
        return Err(SphError::param("Q1", Q1, "the inlet flow reverses: the lifecycle inlet only lets fluid in"));
    }
    let u_peak = (0..200).map(|a| w.velocity(0.0, a as f64 * PERIOD / 200.0)).fold(0.0, f64::max);
    let nu = omega * 0.25 * W * W / (cfg.alpha * cfg.alpha);
    let length = 3.0;
    // The viscous pressure drop along the vessel (12 ν U L / W² in the channel, 32 ν U L / W²
    // in the pipe, U the mean velocity), kept below 1 % of ρc² so that the fluid is not
    // compressed along it (this sets c0 at low α).
    let (u_mean, u_osc, friction) = match cfg.shape {
        Shape::Channel => (Q0 / W, Q1 / W, 12.0),
        Shape::Pipe => {
            let (q0, q1) = pipe_flows();
            let area = PI * 0.25 * W * W;
            (q0 / area, q1 / area, 32.0)
        }
    };
    let drop = friction * nu * u_mean * length / (W * W);
    // The pressure that decelerates the column, ρ ω L U1, added to the viscous drop, swings
    // the inlet below the outlet for part of the cycle. A background pressure twice their sum,
    // also prescribed at the outlet, keeps the pressure positive: with a negative pressure
    // voids open behind the inlet and the middle of the channel lags the inlet flow (a 14 %
    // profile error at α = 4.7 before this).
    let swing = omega * length * u_osc + drop;
    let c0 = C0.max((100.0 * drop).sqrt());
    let background = 2.0 * swing;
    let start = (cfg.cycles - 1) as f64 * PERIOD;
    let measured = match cfg.shape {
        Shape::Channel => {
            let mut ch = ChannelConfig::new(cfg.n_across);
            ch.length = length;
            let velocity = w.clone().into_velocity_fn(Vector::<2>::zeros(), Vector::<2>::new(1.0, 0.0))?;
            let flow = Flow { velocity, nu, c0, background };
            let (mut sim, _) = channel::build_with(&ch, Strategy::Lifecycle, &flow)?;
            let m = measure(&mut sim, start, on_progress, |sim| sample_channel(sim, &ch, &w))?;
            (m, sim.fluid_outside(|x| ch.in_channel(x)))
        }
        Shape::Pipe => {
            let n_radius = (cfg.n_across / 2).max(1);
            let dx = 0.5 * W / n_radius as f64;
            let velocity = w.clone().into_velocity_fn(Vector::<3>::zeros(), Vector::<3>::x())?;
            // No Shepard re-initialisation (the filled pipe of `pipe::build` uses one every 20
            // steps): with it the pipe piled up particles while the flow accelerated and ran
            // 40 % slow (α = 4.7 and 1, 8 across, two cycles); without, 8.5 % at 10 across.
            // δ-SPH and particle shifting: at 8 across after three cycles they bring the error
            // from 13.3 % of the peak to 7.6 %; at 10 across after five the centreline
            // amplitude from 11.5 % to 0.6 %, but the whole profile then runs 4–8 % of the peak
            // fast, as the regularised step did, where the shifted particles spread without
            // their density falling. The summation density relaxed over 0.1 (about 60 steps;
            // `Config::summation`) ties the density to the particle volume again: at α = 4.7
            // the profiles then come within 4.32 % of the peak, the centreline amplitude
            // within 0.88 %.
            let flow = pipe::Flow {
                velocity,
                nu,
                c0,
                background,
                shepard_every: 0,
                regularise: true,
                summation: cfg.summation,
            };
            let (mut sim, _) = pipe::build_with(n_radius, length, false, &flow)?;
            let length = (length / dx).round() * dx;
            let m = measure(&mut sim, start, on_progress, |sim| sample_pipe(sim, dx, length, &w))?;
            (m, sim.fluid_outside(|x| !pipe::escaped(x, dx, length)))
        }
    };
    let ((profiles, centreline), left) = measured;
    let profile_error =
        profiles.iter().flat_map(|(_, rows)| rows.iter()).map(|&(_, u, e)| (u - e).abs() / u_peak).fold(0.0, f64::max);
    let span = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        let (lo, hi) =
            centreline.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        0.5 * (hi - lo)
    };
    let amplitude = (span(&|c| c.1), span(&|c| c.2));
    Ok(Outcome { u_peak, profiles, profile_error, centreline, amplitude, min_inlet, left })
}

/// Profiles at ωt = 0 and π/2 and the centreline over the cycle from `start`.
type Measured = (Vec<(f64, Profile)>, Vec<(f64, f64, f64)>);

/// Runs `sim` through the cycle from `start`, sampling 40 times.
fn measure<const D: usize>(
    sim: &mut Simulation<D, QuinticSpline>,
    start: f64,
    mut on_progress: impl FnMut(f64),
    sample: impl Fn(&Simulation<D, QuinticSpline>) -> Sample,
) -> Result<Measured> {
    let omega = 2.0 * PI / PERIOD;
    let mut profiles = Vec::new();
    let mut centreline = Vec::new();
    let steps = 40;
    for k in 0..=steps {
        let t = start + k as f64 * PERIOD / steps as f64;
        // In chunks, for progress; run_until stops within round-off of its target.
        let mut next = sim.time();
        while next < t - 1e-9 {
            next = (next + 0.1 * PERIOD).min(t);
            sim.run_until(next)?;
            on_progress(sim.time());
        }
        let (prof, (u_c, u_c_exact)) = sample(sim);
        let t_now = sim.time();
        centreline.push((t_now, u_c, u_c_exact));
        if k == 0 || k == steps / 4 {
            profiles.push((omega * (t_now - start), prof));
        }
    }
    Ok((profiles, centreline))
}
