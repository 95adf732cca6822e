//! A straight 3D pipe with a lifecycle inlet (mothers and new-borns on a disc) and outlet
//! (killers on a disc), used by the `lifecycle_3d` example and the dimension tests.
//!
//! Non-dimensional: radius R = 0.5, ν = 0.1, ρ0 = 1, centreline velocity 1 of the parabolic
//! (Poiseuille) inlet profile.

use sphkit::geometry::lattice;
use sphkit::{Particles, Result, Simulation, SimulationBuilder, Vector};
use sphkit_boundaries::profiles::{self, VelocityFn};
use sphkit_boundaries::{Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_geometry::{Opening, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

/// Pipe radius.
pub const R: f64 = 0.5;
/// Kinematic viscosity.
pub const NU: f64 = 0.1;
/// Centreline inlet velocity.
pub const U_MAX: f64 = 1.0;
/// Sound speed.
pub const C0: f64 = 10.0;

/// Steady Poiseuille velocity at distance r from the axis.
pub fn analytic(r: f64) -> f64 {
    U_MAX * (1.0 - (r / R).powi(2)).max(0.0)
}

/// Whether a fluid particle has left the vessel: through the wall, or out of either open end
/// past the wall layers (undeleted).
pub fn escaped(x: &Vector<3>, dx: f64, length: f64) -> bool {
    radius(x) > R + 0.5 * dx || x[0] < -3.0 * dx || x[0] > length + 3.0 * dx
}

/// Distance from the pipe axis (the x axis).
pub fn radius(x: &Vector<3>) -> f64 {
    (x[1] * x[1] + x[2] * x[2]).sqrt()
}

/// The flow through the pipe: inlet (and initial) velocity, viscosity, sound speed.
#[derive(Clone)]
pub struct Flow {
    /// Velocity at the inlet as a function of position and time; also the initial velocity of
    /// a pre-filled pipe (at t = 0).
    pub velocity: VelocityFn<3>,
    /// Kinematic viscosity.
    pub nu: f64,
    /// Sound speed.
    pub c0: f64,
    /// Background pressure, also prescribed at the outlet (keeps the pressure positive where
    /// the flow decelerates).
    pub background: f64,
    /// Shepard re-initialisation interval in steps (0: never).
    pub shepard_every: u64,
    /// δ-SPH density diffusion and particle shifting.
    pub regularise: bool,
    /// With `regularise`: the summation density for interior adults, relaxed over this time
    /// ([`sphkit::SummationDensity::relaxation`]); `None` keeps the continuity density.
    pub summation: Option<f64>,
}

impl Flow {
    /// Steady Poiseuille flow of this module's constants.
    pub fn steady() -> Result<Self> {
        let velocity = profiles::parabolic_pipe(Vector::<3>::zeros(), Vector::<3>::new(1.0, 0.0, 0.0), R, U_MAX)?;
        Ok(Self { velocity, nu: NU, c0: C0, background: 0.0, shepard_every: 20, regularise: false, summation: None })
    }
}

/// Builds a pipe of `length` with `n_radius` particles per radius, empty or pre-filled with the
/// steady profile.
pub fn build(
    n_radius: usize,
    length: f64,
    empty: bool,
) -> Result<(Simulation<3, QuinticSpline>, Arc<Mutex<LifecycleStats>>)> {
    build_with(n_radius, length, empty, &Flow::steady()?)
}

/// Builds a pipe of `length` with `n_radius` particles per radius and the given flow, empty or
/// pre-filled with the flow's velocity at t = 0.
pub fn build_with(
    n_radius: usize,
    length: f64,
    empty: bool,
    flow: &Flow,
) -> Result<(Simulation<3, QuinticSpline>, Arc<Mutex<LifecycleStats>>)> {
    let dx = R / n_radius as f64;
    let (h, rho0) = (dx, 1.0);
    let layers = 3.0 * dx;
    let n_len = (length / dx).round();
    let length = n_len * dx;
    let velocity = flow.velocity.clone();
    let res = Resolution::<3>::new(dx, h, rho0)?;
    let mut inits = Vec::new();
    let b = R + layers;
    // Walls and fluid cut from the lattice; the first layer of the lumen is the new-borns'.
    for x in lattice(Vector::<3>::new(-layers, -b, -b), Vector::<3>::new(length + layers, b, b), dx) {
        let r = radius(&x);
        if r >= R {
            if r < R + layers {
                inits.push(res.wall(x));
            }
        } else if x[0] >= dx && x[0] < length && !empty {
            inits.push(res.fluid(x).with_velocity(velocity(&x, 0.0)));
        }
    }
    let axis = Vector::<3>::new(1.0, 0.0, 0.0);
    inits.extend(Opening::disc(Vector::<3>::zeros(), axis, R, dx)?.inlet(&res, 0, &QuinticSpline, &velocity));
    inits.extend(Opening::disc(axis * length, axis, R, dx)?.outlet(&res, 1));
    let lc = Lifecycle::new()
        .inlet(0, Inlet::new("inlet", velocity, rho0))
        .outlet(1, Outlet::new("outlet").with_pressure(flow.background));
    let stats = lc.stats();
    let mut terms = sphkit::Terms::default()
        .with(sphkit::WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(U_MAX * U_MAX), cutoff: 1.0 });
    // Filling from empty, the continuity density near the inlet grows noisy and the fluid piles
    // up there (measured: 40 % more particles than lattice sites, a 13 % mass imbalance between
    // inlet and outlet at t = 20); a Shepard re-initialisation every 20 steps removes the noise
    // (1.2 % imbalance).
    terms.set((flow.shepard_every > 0).then_some(sphkit::ShepardFilter { every: flow.shepard_every }));
    if flow.regularise {
        terms = terms.with(sphkit::DensityDiffusion { delta: 0.1 }).with(sphkit::ParticleShifting::default());
        if let Some(tau) = flow.summation {
            terms = terms.with(sphkit::SummationDensity { relaxation: tau });
        }
    }
    let sim = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(NewtonianFluid::new(rho0, flow.c0, rho0 * flow.nu)?.with_background_pressure(flow.background)?)
        .boundary(lc)
        .terms(terms)
        .build()?;
    Ok((sim, stats))
}
