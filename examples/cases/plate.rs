//! Oscillating cantilever plate (Gray, Monaghan & Swift 2001; validation.md section 5), shared
//! by the `oscillating_plate` example and its coarse test.

#![allow(dead_code)]

use sphkit::geometry::lattice;
use sphkit::{ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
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

/// Builds the plate with `n` particles across the thickness; tip speed `vf · c0`.
pub fn build(n: usize, vf: f64) -> Result<(Simulation<2, CubicSpline>, JaumannElastic, usize)> {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975)?;
    let dx = H / n as f64;
    let h = 1.3 * dx;
    let mut inits = Vec::new();
    let mut tip = 0;
    let mut tip_x = f64::NEG_INFINITY;
    for x in lattice(Vector::<2>::new(-CLAMP, -0.5 * H), Vector::<2>::new(L, 0.5 * H), dx) {
        let mut p = ParticleInit::new(x, m.rho0 * dx * dx, m.rho0, h);
        if x[0] < 0.0 {
            p = p.with_fixed(true);
        } else {
            p = p.with_velocity(Vector::<2>::new(0.0, mode_velocity(x[0], vf * m.c0)));
        }
        if x[0] > tip_x || (x[0] == tip_x && x[1].abs() < 0.5 * dx + 1e-12) {
            if x[1].abs() < dx {
                tip_x = x[0];
                tip = inits.len();
            }
        }
        inits.push(p);
    }
    let sim = SimulationBuilder::new(Particles::from_inits(inits)?, CubicSpline)
        .material(m)
        .params(SolverParams {
            density_band: (0.8, 1.2),
            gradient_correction: true,
            ..Default::default()
        })
        .build()?;
    Ok((sim, m, tip))
}
