//! A 2D Y-bifurcation: a parent channel along x splitting into two daughter channels at angles
//! that are not parallel (and not perpendicular to one another), filled from empty through a
//! lifecycle inlet. Used by the strategy comparison tests.

use sphkit::geometry::lattice;
use sphkit::{Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::profiles;
use sphkit_boundaries::{
    BirthPlane, DeathPlane, Inlet, Lifecycle, LifecycleStats, Outlet, Periodic, Planes, PlanesStats,
};
use sphkit_geometry::{Opening, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

/// Parent width.
pub const W: f64 = 1.0;
/// Daughter width.
pub const WD: f64 = 0.75;
/// Parent length.
pub const LP: f64 = 1.5;
/// Daughter length.
pub const LD: f64 = 1.75;
/// Daughter angles (radians from +x).
pub const ANGLES: [f64; 2] = [35.0 * std::f64::consts::PI / 180.0, -50.0 * std::f64::consts::PI / 180.0];
/// Kinematic viscosity, centreline inlet velocity, sound speed.
pub const NU: f64 = 0.1;
/// Centreline inlet velocity.
pub const U_MAX: f64 = 1.0;
/// Sound speed.
pub const C0: f64 = 10.0;
const LAYERS: f64 = 3.0;

/// Outflow treatment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outflow {
    /// Killers at both daughter outlets (lifecycle).
    Lifecycle,
    /// One death plane with normal +x at the x of the given daughter's outlet centre (planes).
    DeathPlaneAt(usize),
    /// Periodic along x (refused: the ends differ).
    Periodic,
}

fn dir(k: usize) -> Vector<2> {
    Vector::<2>::new(ANGLES[k].cos(), ANGLES[k].sin())
}

/// Junction point (end of the parent's centre line).
pub fn junction() -> Vector<2> {
    Vector::<2>::new(LP, 0.0)
}

/// Centre of daughter k's outlet.
pub fn outlet_centre(k: usize) -> Vector<2> {
    junction() + dir(k) * LD
}

/// (s, n) of a point in daughter k's frame (s from the junction along the daughter).
fn daughter_frame(k: usize, x: &Vector<2>) -> (f64, f64) {
    let d = x - junction();
    let t = dir(k);
    (d.dot(&t), t[0] * d[1] - t[1] * d[0])
}

/// Which daughter a point lies in (inside its open channel, extension past the outlet included).
pub fn in_daughter(x: &Vector<2>, extra: f64, ext: f64) -> Option<usize> {
    (0..2).find(|&k| {
        let (s, n) = daughter_frame(k, x);
        s >= 0.0 && s <= LD + ext && n.abs() < 0.5 * WD + extra
    })
}

fn in_parent(x: &Vector<2>, extra: f64, s_min: f64) -> bool {
    x[0] >= s_min && x[0] <= LP && x[1].abs() < 0.5 * W + extra
}

/// Whether a fluid particle is inside the vessel (walls excluded, outlet extensions included).
pub fn inside(x: &Vector<2>, dx: f64) -> bool {
    in_parent(x, 0.5 * dx, -LAYERS * dx) || in_daughter(x, 0.5 * dx, LAYERS * dx).is_some()
}

/// Bookkeeping handle.
pub enum Stats {
    /// Lifecycle.
    Lifecycle(Arc<Mutex<LifecycleStats>>),
    /// Planes.
    Planes(Arc<Mutex<PlanesStats>>),
}

/// Builds the empty bifurcation with the given outflow treatment.
pub fn build(n_across: usize, outflow: Outflow) -> Result<(Simulation<2, QuinticSpline>, Stats)> {
    let dx = W / n_across as f64;
    let rho0 = 1.0;
    let res = Resolution::<2>::new(dx, dx, rho0)?;
    let ext = LAYERS * dx;
    let mut inits = Vec::new();
    let velocity = profiles::parabolic_channel(Vector::<2>::zeros(), Vector::<2>::new(1.0, 0.0), 0.5 * W, U_MAX)?;
    let lo = Vector::<2>::new(-2.0 * ext, -3.0);
    let hi = Vector::<2>::new(LP + LD + 2.0 * ext, 3.0);
    for x in lattice(lo, hi, dx) {
        let open = in_parent(&x, 0.0, -ext) || in_daughter(&x, 0.0, ext).is_some();
        let band = in_parent(&x, ext, -ext) || in_daughter(&x, ext, ext).is_some();
        // The lumen starts empty; its walls run on past the inlet around the mothers.
        if band && !open {
            inits.push(res.wall(x));
        }
    }
    let inlet = Opening::segment(Vector::<2>::zeros(), Vector::<2>::new(1.0, 0.0), 0.5 * W, dx)?;
    inits.extend(inlet.inlet(&res, 0, &QuinticSpline, &velocity));
    let params = SolverParams { sort_every: 25, ..Default::default() };
    let repulsion = sphkit::WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(U_MAX * U_MAX), cutoff: 1.0 };
    let fluid = NewtonianFluid::new(rho0, C0, rho0 * NU)?;
    let (boundary, stats): (Box<dyn sphkit::Boundary<2>>, Stats) = match outflow {
        Outflow::Lifecycle => {
            for k in 0..2 {
                let outlet = Opening::segment(outlet_centre(k), dir(k), 0.5 * WD, dx)?;
                inits.extend(outlet.outlet(&res, 1 + k as u32));
            }
            let lc = Lifecycle::new()
                .inlet(0, Inlet::new("inlet", velocity.clone(), rho0))
                .outlet(1, Outlet::new("upper"))
                .outlet(2, Outlet::new("lower"));
            let s = Stats::Lifecycle(lc.stats());
            (Box::new(lc), s)
        }
        Outflow::DeathPlaneAt(k) => {
            let planes = Planes::new()
                .birth(BirthPlane::new(
                    Vector::<2>::new(1.5 * dx, 0.0),
                    Vector::<2>::new(1.0, 0.0),
                    0,
                    velocity.clone(),
                    rho0,
                )?)
                .death(DeathPlane::new(outlet_centre(k), Vector::<2>::new(1.0, 0.0))?);
            let s = Stats::Planes(planes.stats());
            (Box::new(planes), s)
        }
        Outflow::Periodic => {
            // The tightest box around the vessel: from the inlet end to the farthest outlet.
            let xmin = inits.iter().map(|p| p.pos[0]).fold(f64::INFINITY, f64::min) - 0.5 * dx;
            let xmax = inits.iter().map(|p| p.pos[0]).fold(f64::NEG_INFINITY, f64::max) + 0.5 * dx;
            let lc = Lifecycle::new().inlet(0, Inlet::new("inlet", velocity.clone(), rho0));
            let s = Stats::Lifecycle(lc.stats());
            let sim = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
                .material(fluid)
                .boundary(Periodic::along(0, xmin, xmax)?)
                .boundary(lc)
                .params(params)
                .term(repulsion)
                .build()?;
            return Ok((sim, s));
        }
    };
    let sim = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(fluid)
        .boxed_boundary(boundary)
        .params(params)
        .term(repulsion)
        .build()?;
    Ok((sim, stats))
}
