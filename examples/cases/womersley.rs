//! Pulsatile channel flow driven by the lifecycle inlet with the analytic Womersley profile
//! (validation.md section 2), shared by the `womersley` example and its coarse test.
//!
//! Channel of width W = 1 (half-width h = 1/2), length 3W, quintic kernel, the lifecycle strategy
//! of [`super::channel`]. The flow rate is `Q(t) = Q0 + Q1 cos ωt` with period 4; the viscosity
//! gives the requested α = h √(ω/ν). The channel starts full with the analytic profile at
//! t = 0; the profile is compared over the middle third of the channel at ωt = 0 and π/2 of the
//! last cycle run, and the centreline velocity over that cycle.

#![allow(dead_code)]

use std::f64::consts::PI;

use sphkit::nalgebra::Complex;
use sphkit::{LifeStatus, Result, SphError, Vector};
use sphkit_boundaries::profiles::{Womersley, WomersleyGeometry};

use super::channel::{self, Config as ChannelConfig, Flow, Strategy, W};

/// Period of the pulsation.
pub const PERIOD: f64 = 4.0;
/// Mean flow per unit depth (mean centreline velocity 0.75).
pub const Q0: f64 = 0.5;
/// Amplitude of the oscillating flow.
pub const Q1: f64 = 0.2;
/// Smallest sound speed: ωL/c ≈ 0.3 keeps the column of fluid nearly incompressible.
pub const C0: f64 = 15.0;

/// Case parameters.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Particles across.
    pub n_across: usize,
    /// Womersley number.
    pub alpha: f64,
    /// Cycles to run; the last is measured.
    pub cycles: usize,
}

/// The analytic solution of the case.
pub fn analytic(alpha: f64) -> Result<Womersley> {
    let omega = 2.0 * PI / PERIOD;
    let h = 0.5 * W;
    let nu = omega * h * h / (alpha * alpha);
    Womersley::from_flow_rate(WomersleyGeometry::Channel { half_width: h }, nu, omega, Q0, vec![Complex::new(Q1, 0.0)])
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
}

fn sample(sim: &sphkit::Simulation<2, sphkit_kernels::QuinticSpline>, ch: &ChannelConfig) -> Vec<(f64, f64)> {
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
    (0..ch.n_across).map(|j| (-0.5 * W + (j as f64 + 0.5) * dx, sum[j] / cnt[j].max(1) as f64)).collect()
}

/// Runs the case; `on_progress` gets the simulated time now and then.
pub fn run(cfg: &Config, mut on_progress: impl FnMut(f64)) -> Result<Outcome> {
    let w = analytic(cfg.alpha)?;
    let omega = 2.0 * PI / PERIOD;
    let min_inlet = (0..=200)
        .flat_map(|a| (0..40).map(move |b| (a, b)))
        .map(|(a, b)| w.velocity((b as f64 / 40.0) * 0.5 * W, a as f64 * PERIOD / 200.0))
        .fold(f64::INFINITY, f64::min);
    if min_inlet <= 0.0 {
        return Err(SphError::param("Q1", Q1, "the inlet flow reverses: the lifecycle inlet only lets fluid in"));
    }
    let u_peak = (0..200).map(|a| w.velocity(0.0, a as f64 * PERIOD / 200.0)).fold(0.0, f64::max);
    let mut ch = ChannelConfig::new(cfg.n_across);
    ch.length = 3.0;
    let velocity = w.clone().into_velocity_fn(Vector::<2>::zeros(), Vector::<2>::new(1.0, 0.0))?;
    let nu = omega * 0.25 * W * W / (cfg.alpha * cfg.alpha);
    // The viscous pressure drop along the channel, 12 ν (Q0/W) L / W², kept below 1 % of ρc²
    // so that the fluid is not compressed along it (this sets c0 at low α).
    let drop = 12.0 * nu * (Q0 / W) * ch.length / (W * W);
    // The pressure that decelerates the column, ρ ω L Q1/W, added to the viscous drop, swings
    // the inlet below the outlet for part of the cycle. A background pressure twice their sum,
    // also prescribed at the outlet, keeps the pressure positive: with a negative pressure
    // voids open behind the inlet and the middle of the channel lags the inlet flow (a 14 %
    // profile error at α = 4.7 before this).
    let swing = omega * ch.length * Q1 / W + drop;
    let flow = Flow { velocity, nu, c0: C0.max((100.0 * drop).sqrt()), background: 2.0 * swing };
    let (mut sim, _) = channel::build_with(&ch, Strategy::Lifecycle, &flow)?;
    let start = (cfg.cycles - 1) as f64 * PERIOD;
    let mut profiles = Vec::new();
    let mut centreline = Vec::new();
    let mut profile_error = 0.0f64;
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
        let prof = sample(&sim, &ch);
        let t_now = sim.time();
        // Centreline: the two middle rows.
        let mid = prof.len() / 2;
        let u_c = if prof.len().is_multiple_of(2) { 0.5 * (prof[mid - 1].1 + prof[mid].1) } else { prof[mid].1 };
        let u_c_exact =
            if prof.len().is_multiple_of(2) { w.velocity(0.5 * ch.dx(), t_now) } else { w.velocity(0.0, t_now) };
        centreline.push((t_now, u_c, u_c_exact));
        if k == 0 || k == steps / 4 {
            let rows: Profile = prof.iter().map(|&(y, u)| (y, u, w.velocity(y.abs(), t_now))).collect();
            for &(_, u, e) in &rows {
                profile_error = profile_error.max((u - e).abs() / u_peak);
            }
            profiles.push((omega * (t_now - start), rows));
        }
    }
    let span = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        let (lo, hi) =
            centreline.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        0.5 * (hi - lo)
    };
    let amplitude = (span(&|c| c.1), span(&|c| c.2));
    Ok(Outcome { u_peak, profiles, profile_error, centreline, amplitude, min_inlet })
}
