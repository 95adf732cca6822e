//! Start-up of plane Couette flow (Morris, Fox & Zhu 1997, section 4.2): fluid at rest between
//! two plates a distance `H` apart; at `t = 0` the upper plate (the lid) starts sliding at `U`.
//! The particles, the series solution and the row-averaged profile, for any kernel, material
//! and lid: the `custom_traits` example runs it with a user's own three.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{Kernel, LifeStatus, ParticleInit, Particles, Result, Simulation, Vector};

/// Gap between the plates (m).
pub const H: f64 = 1e-3;
/// Kinematic viscosity (m²/s).
pub const NU: f64 = 1e-6;
/// Density (kg/m³).
pub const RHO0: f64 = 1000.0;
/// Lid speed (m/s).
pub const U: f64 = 2.5e-5;
/// Group of the lid's wall particles.
pub const LID: u32 = 1;

/// The series solution `u(y, t) = U y/H + Σ_n 2U (−1)ⁿ/(nπ) sin(nπ y/H) exp(−n²π² ν t/H²)`
/// (`t = ∞`: the steady linear profile).
pub fn exact(y: f64, t: f64) -> f64 {
    let mut u = U * y / H;
    if t.is_finite() {
        for n in 1..400 {
            let k = n as f64 * PI;
            u += 2.0 * U * (-1f64).powi(n) / k * (k * y / H).sin() * (-k * k * NU * t / (H * H)).exp();
        }
    }
    u
}

/// `n` rows of fluid across the gap, periodic over 16 spacings in x, with wall layers below
/// and above (the lid, group [`LID`]) as deep as the kernel's support of `support` smoothing
/// lengths at `h = h_factor dx`.
pub fn particles(n: usize, h_factor: f64, support: f64) -> Result<Particles<2>> {
    let dx = H / n as f64;
    let h = h_factor * dx;
    let layers = (support * h_factor).ceil();
    let lx = 16.0 * dx;
    let m = RHO0 * dx * dx;
    let fluid = lattice(Vector::<2>::new(0.0, 0.0), Vector::<2>::new(lx, H), dx)
        .into_iter()
        .map(|x| ParticleInit::new(x, m, RHO0, h));
    let bottom = lattice(Vector::<2>::new(0.0, -layers * dx), Vector::<2>::new(lx, 0.0), dx)
        .into_iter()
        .map(|x| ParticleInit::new(x, m, RHO0, h).with_status(LifeStatus::Wall));
    let lid = lattice(Vector::<2>::new(0.0, H), Vector::<2>::new(lx, H + layers * dx), dx)
        .into_iter()
        .map(|x| ParticleInit::new(x, m, RHO0, h).with_status(LifeStatus::Wall).with_group(LID));
    Particles::from_inits(fluid.chain(bottom).chain(lid))
}

/// Row-averaged fluid velocity of a run on [`particles`]`(n, …)`: (y, mean u) per row.
pub fn profile<K: Kernel<2>>(sim: &Simulation<2, K>, n: usize) -> Vec<(f64, f64)> {
    let dx = H / n as f64;
    let p = sim.particles();
    let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
    for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
        let row = ((p.pos()[i][1] / dx).floor().max(0.0) as usize).min(n - 1);
        sum[row] += p.vel()[i][0];
        count[row] += 1;
    }
    (0..n).map(|r| ((r as f64 + 0.5) * dx, sum[r] / count[r].max(1) as f64)).collect()
}
