//! Channel flow between elastic walls (fluid–structure interaction), used by the
//! `elastic_channel` example and its test.
//!
//! Non-dimensional: width W = 1, periodic length 1, ρ = 1, ν = 0.1, c0 = 10, body force for a
//! centreline velocity of 1, fluid background pressure p_b = 2. Each wall is `free_layers`
//! layers of the Jaumann elastic solid on `fixed_layers` fixed ones. The free part, of thickness
//! t, is compressed by the fluid pressure p in uniaxial strain, so its inner face moves out by
//! `δ = p t / M`, `M = K + 4G/3` (thin-layer theory of a wall on a rigid backing).

use sphkit::geometry::lattice;
use sphkit::{
    ArtificialViscosity, LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams,
    Terms, Vector, WallRepulsion,
};
use sphkit_boundaries::Periodic;
use sphkit_kernels::CubicSpline;
use sphkit_materials::{JaumannElastic, NewtonianFluid};

/// Channel width.
pub const W: f64 = 1.0;
/// Periodic length.
pub const LENGTH: f64 = 1.0;
/// Kinematic viscosity.
pub const NU: f64 = 0.1;
/// Fluid sound speed.
pub const C0: f64 = 10.0;
/// Centreline velocity of the Poiseuille profile the body force drives.
pub const U_MAX: f64 = 1.0;
/// Fluid background pressure, which loads the walls.
pub const P_B: f64 = 2.0;

/// Group tag of fluid particles.
pub const FLUID: u32 = 0;
/// Free wall particles (but the innermost layer).
pub const FREE_WALL: u32 = 1;
/// Fixed wall particles (and all particles of a rigid wall).
pub const FIXED_WALL: u32 = 2;
/// The innermost free layer: the fluid–solid interface.
pub const INTERFACE: u32 = 3;

/// Case parameters.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Fluid particles across.
    pub n_across: usize,
    /// Young's modulus of the wall.
    pub youngs: f64,
    /// Poisson's ratio of the wall.
    pub poisson: f64,
    /// Free (inner) layers.
    pub free_layers: usize,
    /// Fixed (outer) layers.
    pub fixed_layers: usize,
    /// Rigid (Adami) walls instead.
    pub rigid: bool,
}

impl Config {
    /// 20 across, E = 30, ν = 0.3, 4 free on 3 fixed layers.
    pub fn new(n_across: usize) -> Self {
        Self { n_across, youngs: 30.0, poisson: 0.3, free_layers: 4, fixed_layers: 3, rigid: false }
    }

    /// Particle spacing.
    pub fn dx(&self) -> f64 {
        W / self.n_across as f64
    }
}

/// Builds the channel; returns the simulation and the wall material.
pub fn build(cfg: &Config) -> Result<(Simulation<2, CubicSpline>, JaumannElastic)> {
    let dx = cfg.dx();
    let h = 1.3 * dx;
    let fluid = NewtonianFluid::new(1.0, C0, NU)?.with_background_pressure(P_B)?;
    let wall = JaumannElastic::new(1.0, cfg.youngs, cfg.poisson)?;
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::new(0.0, -0.5 * W), Vector::<2>::new(LENGTH, 0.5 * W), dx) {
        let u = U_MAX * (1.0 - (2.0 * x[1] / W).powi(2));
        inits.push(ParticleInit::new(x, dx * dx, 1.0, h).with_velocity(Vector::<2>::new(u, 0.0)).with_group(FLUID));
    }
    for k in 0..cfg.free_layers + cfg.fixed_layers {
        let depth = (k as f64 + 0.5) * dx;
        for side in [-1.0, 1.0] {
            for c in 0..(LENGTH / dx).round() as usize {
                let x = Vector::<2>::new((c as f64 + 0.5) * dx, side * (0.5 * W + depth));
                let p = ParticleInit::new(x, dx * dx, 1.0, h);
                let fixed = k >= cfg.free_layers;
                inits.push(if cfg.rigid {
                    p.with_status(LifeStatus::Wall).with_group(FIXED_WALL)
                } else {
                    let group = match (fixed, k) {
                        (true, _) => FIXED_WALL,
                        (false, 0) => INTERFACE,
                        _ => FREE_WALL,
                    };
                    p.with_material(1).with_fixed(fixed).with_group(group)
                });
            }
        }
    }
    let mut terms = Terms::default()
        .with(sphkit::GradientCorrection)
        .with(WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(0.1 * U_MAX * U_MAX), cutoff: 1.0 });
    // Damps the wall's ringing after the fluid pressure is switched on at t = 0.
    terms.set((!cfg.rigid).then_some(ArtificialViscosity { alpha: 0.1, beta: 0.0 }));
    let sim = SimulationBuilder::new(Particles::from_inits(inits)?, CubicSpline)
        .material(fluid)
        .material(wall)
        .boundary(Periodic::along(0, 0.0, LENGTH)?)
        .params(SolverParams {
            body_force: Vector::<2>::new(8.0 * NU * U_MAX / (W * W), 0.0),
            density_band: (0.8, 1.25),
            ..Default::default()
        })
        .terms(terms)
        .build()?;
    Ok((sim, wall))
}

/// What a run measured.
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    /// Mean outward displacement of the interface layer over the second half of the run.
    pub deflection: f64,
    /// Thin-layer theory `p t / M` with the measured wall pressure.
    pub theory: f64,
    /// Mean fluid pressure within two spacings of the walls at the end.
    pub wall_pressure: f64,
    /// Largest number of fluid particles found beyond the wall's inner face.
    pub crossed: usize,
    /// Mean velocity along the channel within a spacing of the centre line (the middle rows), at the end.
    pub u_centre: f64,
}

/// Runs to `t_end`; `on_step` sees the simulation after every step (frames).
pub fn run(
    cfg: &Config,
    t_end: f64,
    mut on_step: impl FnMut(&Simulation<2, CubicSpline>) -> Result<()>,
) -> Result<(Simulation<2, CubicSpline>, Outcome)> {
    let (mut sim, wall) = build(cfg)?;
    let dx = cfg.dx();
    let start: std::collections::HashMap<u64, f64> =
        sim.particles().id().iter().zip(sim.particles().pos()).map(|(&id, x)| (id, x[1])).collect();
    let mut crossed = 0usize;
    let mut deflections = Vec::new();
    while sim.time() < t_end {
        sim.step()?;
        on_step(&sim)?;
        if sim.step_count() % 20 != 0 {
            continue;
        }
        let p = sim.particles();
        // The wall's inner face: the innermost wall particles on each side.
        let face_group = if cfg.rigid { FIXED_WALL } else { INTERFACE };
        let (mut top, mut bottom) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in p.alive_indices().filter(|&i| p.group()[i] == face_group) {
            let y = p.pos()[i][1];
            if y > 0.0 {
                top = top.min(y);
            } else {
                bottom = bottom.max(y);
            }
        }
        crossed = crossed.max(
            p.alive_indices().filter(|&i| p.group()[i] == FLUID && !(bottom..=top).contains(&p.pos()[i][1])).count(),
        );
        if sim.time() > 0.5 * t_end {
            let moved: Vec<f64> = p
                .alive_indices()
                .filter(|&i| p.group()[i] == INTERFACE)
                .map(|i| (p.pos()[i][1] - start[&p.id()[i]]) * p.pos()[i][1].signum())
                .collect();
            if !moved.is_empty() {
                deflections.push(moved.iter().sum::<f64>() / moved.len() as f64);
            }
        }
    }
    let p = sim.particles();
    let mean = |v: Vec<f64>| if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 };
    let fluid = || p.alive_indices().filter(|&i| p.group()[i] == FLUID);
    let wall_pressure = mean(fluid().filter(|&i| 0.5 * W - p.pos()[i][1].abs() < 2.0 * dx).map(|i| p.p()[i]).collect());
    let u_centre = mean(fluid().filter(|&i| p.pos()[i][1].abs() < dx).map(|i| p.vel()[i][0]).collect());
    let modulus = wall.bulk_modulus + 4.0 * wall.shear_modulus / 3.0;
    // The interface layer's centre sits half a spacing inside the free part.
    let t_free = (cfg.free_layers as f64 - 0.5) * dx;
    let outcome = Outcome {
        deflection: if cfg.rigid { 0.0 } else { mean(deflections) },
        theory: if cfg.rigid { 0.0 } else { wall_pressure * t_free / modulus },
        wall_pressure,
        crossed,
        u_centre,
    };
    Ok((sim, outcome))
}
