//! With `SolverParams::default()` and the built-in boundaries, no fluid gets through a wall.
//!
//! Four lifecycle vessels in 2D, 16 particles across (quintic spline, h = dx, ν = 0.1, c0 = 10
//! times the inlet speed), fixed walls three layers thick, started
//! empty and run until their flow is steady: a straight channel, the same channel rotated by
//! 30°, a T-junction fed by two inlets of different speeds, and a Y-bifurcation. At every output
//! time the test counts the fluid particles (adults, new-borns, dying) more than a quarter
//! spacing past the wall surface, the face half a spacing in front of the first wall layer
//! (here the boundary of the vessel's lumen): there must be none.
//!
//! Particles beyond an outlet's section (dying ones, moving on in a straight line until they
//! lose contact with the killers) have left through the outlet and are not counted.
//!
//! Without wall repulsion, and with the wall's own velocity in the continuity equation, fluid
//! got through beside the corners of the inlets: 2 particles more than a quarter spacing past
//! the surface in the straight and rotated channels, 2 in the Y-bifurcation and 19 in the
//! T-junction, the deepest 3.71 spacings out (through the wall). A particle sliding into the
//! wall lattice keeps its density, and once its pressure is below its neighbours' (2.0 against
//! 3.3 beside the side inlet at t = 4.4) they push it in. The default wall repulsion
//! (`WallRepulsion::default()`, 0.01 c0², one wall spacing) lets none through; away from the
//! inlet and outlet sections the farthest any fluid particle gets is 0.23 spacings past the
//! surface (Y-bifurcation, where the lattice-built wall steps along the oblique daughters).
//! The mirrored wall velocity in the continuity equation (`WallContinuity::Mirrored`) without
//! any repulsion does it too (farthest 0.13 spacings), but is not the default: three other tests
//! fail with it (see its doc). `WALL_LEAKS_WHERE=1` prints every particle found past the wall
//! surface, with its state.

use sphkit::geometry::lattice;
use sphkit::nalgebra::Rotation2;
use sphkit::{
    LifeStatus, ParticleInit, Particles, Simulation, SimulationBuilder, SolverParams, Terms, Vector, WallContinuity,
    WallRepulsion,
};
use sphkit_boundaries::{profiles, Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

type V = Vector<2>;

const N: usize = 16;
const DX: f64 = 1.0 / N as f64;
const LAYERS: f64 = 3.0;

/// A straight piece of lumen: the rectangle of half-width `half` along the segment a → b.
#[derive(Clone, Copy)]
struct Branch {
    a: V,
    b: V,
    half: f64,
}

impl Branch {
    /// Signed distance to the rectangle (negative inside).
    fn sd(&self, x: &V) -> f64 {
        let len = (self.b - self.a).norm();
        let t = (self.b - self.a) / len;
        let d = x - self.a;
        let (s, n) = (d.dot(&t), (d[0] * t[1] - d[1] * t[0]).abs());
        let q = V::new((s - 0.5 * len).abs() - 0.5 * len, n - self.half);
        q.sup(&V::zeros()).norm() + q.max().min(0.0)
    }
}

/// An open end of the lumen: the cross-section through `centre`, `dir` its unit normal
/// pointing into the lumen (inlets) or out of it (outlets).
#[derive(Clone, Copy)]
struct Port {
    centre: V,
    dir: V,
    half: f64,
    /// Inlets: the centreline speed of the parabolic profile.
    speed: f64,
}

impl Port {
    /// (along dir from the section, across from the centre).
    fn local(&self, x: &V) -> (f64, f64) {
        let d = x - self.centre;
        (d.dot(&self.dir), d[0] * self.dir[1] - d[1] * self.dir[0])
    }

    /// Whether `x` lies in the mouth beyond the section (outside the lumen, within `depth`).
    fn mouth(&self, x: &V, depth: f64, outward: bool) -> bool {
        let (s, n) = self.local(x);
        let s = if outward { s } else { -s };
        s > -1e-9 && s < depth && n.abs() < self.half
    }
}

struct Vessel {
    name: &'static str,
    branches: Vec<Branch>,
    inlets: Vec<Port>,
    outlets: Vec<Port>,
    /// The whole vessel is built on the lattice and then turned by this angle.
    angle: f64,
    t_end: f64,
}

impl Vessel {
    fn sd(&self, x: &V) -> f64 {
        self.branches.iter().map(|b| b.sd(x)).fold(f64::INFINITY, f64::min)
    }

    fn in_mouth(&self, x: &V, depth: f64) -> bool {
        self.inlets.iter().any(|p| p.mouth(x, depth, false)) || self.outlets.iter().any(|p| p.mouth(x, depth, true))
    }

    /// Whether `x` lies beyond the cross-section of an outlet, within the end face of the vessel
    /// and its wall layers: a dying particle there has left through the outlet (it moves on in
    /// a straight line until it loses contact with the killers), not through a wall.
    fn past_outlet(&self, x: &V) -> bool {
        self.outlets.iter().any(|p| {
            let (s, n) = p.local(x);
            s > 0.0 && n.abs() < p.half + LAYERS * DX
        })
    }

    /// Whether `x` lies within `dist` of the cross-section of an inlet or outlet.
    fn near_port(&self, x: &V, dist: f64) -> bool {
        self.inlets.iter().chain(&self.outlets).any(|p| {
            let (s, n) = p.local(x);
            s.abs() < dist && n.abs() < p.half + dist
        })
    }

    /// Walls, mothers, new-borns and killers, all in the unturned frame.
    fn build(&self, (params, terms): Method) -> (Simulation<2, QuinticSpline>, Arc<Mutex<LifecycleStats>>) {
        let (h, m) = (DX, DX * DX);
        let h_m = Lifecycle::<2>::mother_h_for_spacing(DX, DX, 3.0);
        let rot = Rotation2::new(self.angle);
        let (mut lo, mut hi) = (V::repeat(f64::INFINITY), V::repeat(f64::NEG_INFINITY));
        for b in &self.branches {
            lo = lo.inf(&b.a.inf(&b.b));
            hi = hi.sup(&b.a.sup(&b.b));
        }
        let pad = V::repeat(1.0 + 4.0 * DX);
        let mut inits = Vec::new();
        for x in lattice(lo - pad, hi + pad, DX) {
            let sd = self.sd(&x);
            let at = rot * x;
            let newborn = self.inlets.iter().position(|p| {
                let (s, n) = p.local(&x);
                (0.0..DX).contains(&s) && n.abs() < p.half
            });
            let mother = self.inlets.iter().position(|p| p.mouth(&x, LAYERS * DX, false));
            if sd <= 0.0 {
                if let Some(k) = newborn {
                    let v = rot * inlet_profile(&self.inlets[k])(&x, 0.0);
                    let init = ParticleInit::new(at, m, 1.0, h).with_status(LifeStatus::NewBorn);
                    inits.push(init.with_group(k as u32).with_velocity(v));
                }
            } else if let Some(k) = mother {
                inits.push(ParticleInit::new(at, m, 1.0, h_m).with_status(LifeStatus::Mother).with_group(k as u32));
            } else if sd <= LAYERS * DX && !self.in_mouth(&x, LAYERS * DX + 1e-9) {
                inits.push(ParticleInit::new(at, m, 1.0, h).with_status(LifeStatus::Wall));
            }
        }
        let n_in = self.inlets.len() as u32;
        for (k, p) in self.outlets.iter().enumerate() {
            let across = V::new(-p.dir[1], p.dir[0]);
            let count = (2.0 * p.half / DX).round() as i64;
            for j in 0..count {
                let x = p.centre + across * (-p.half + (j as f64 + 0.5) * DX);
                let killer = ParticleInit::new(rot * x, m, 1.0, 0.3 * DX).with_status(LifeStatus::Killer);
                inits.push(killer.with_group(n_in + k as u32));
            }
        }
        let mut lc = Lifecycle::new();
        for (k, p) in self.inlets.iter().enumerate() {
            let profile = inlet_profile(p);
            let turned = profiles::custom(move |x: &V, t| {
                let back = Rotation2::new(-rot.angle()) * x;
                rot * profile(&back, t)
            });
            lc = lc.inlet(k as u32, Inlet::new(&format!("inlet {k}"), turned, 1.0));
        }
        for k in 0..self.outlets.len() {
            lc = lc.outlet(n_in + k as u32, Outlet::new(&format!("outlet {k}")));
        }
        let stats = lc.stats();
        let sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
            .material(NewtonianFluid::new(1.0, 10.0, 0.1).unwrap())
            .boundary(lc)
            .params(params)
            .terms(terms)
            .build()
            .unwrap();
        (sim, stats)
    }
}

fn inlet_profile(p: &Port) -> profiles::VelocityFn<2> {
    profiles::parabolic_channel(p.centre, p.dir, p.half, p.speed).unwrap()
}

/// Runs the vessel to its end time and returns, over every output time, the largest number of
/// fluid particles more than a quarter spacing past the wall surface, the farthest any fluid
/// particle more than 1.5 spacings from the inlet and outlet sections got past it (in
/// spacings; negative: it never reached it), and the fluid count at the end.
fn leaks(v: &Vessel, method: Method) -> (usize, f64, usize) {
    let (mut sim, _stats) = v.build(method);
    let back = Rotation2::new(-v.angle);
    let (mut worst, mut deepest) = (0usize, f64::NEG_INFINITY);
    let mut k = 0;
    while sim.time() < v.t_end - 1e-9 {
        k += 1;
        sim.run_until((0.25 * k as f64).min(v.t_end)).unwrap();
        let p = sim.particles();
        let depths: Vec<f64> = p
            .alive_indices()
            .filter(|&i| p.status()[i].is_fluid_like())
            .map(|i| back * p.pos()[i])
            .filter(|x| !v.in_mouth(x, f64::INFINITY) && !v.past_outlet(x))
            .map(|x| v.sd(&x) / DX)
            .collect();
        let out = depths.iter().filter(|&&d| d > 0.25).count();
        // The margin, away from the open ends, whose sections the distance would measure.
        let side = p
            .alive_indices()
            .filter(|&i| p.status()[i].is_fluid_like())
            .map(|i| back * p.pos()[i])
            .filter(|x| !v.near_port(x, 1.5 * DX))
            .map(|x| v.sd(&x) / DX);
        if std::env::var("WALL_LEAKS_WHERE").is_ok() && out > 0 {
            let p = sim.particles();
            for i in p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()) {
                let x = back * p.pos()[i];
                if !v.in_mouth(&x, f64::INFINITY) && !v.past_outlet(&x) && v.sd(&x) / DX > 0.25 {
                    println!(
                        "  t {:.2} {:?} at {:.3?} depth {:.2} v {:.3?} rho {:.4} p {:.3}",
                        sim.time(),
                        p.status()[i],
                        x.as_slice(),
                        v.sd(&x) / DX,
                        p.vel()[i].as_slice(),
                        p.rho()[i],
                        p.p()[i]
                    );
                }
            }
        }
        worst = worst.max(out);
        deepest = side.fold(deepest, f64::max);
    }
    let p = sim.particles();
    let fluid = p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count();
    println!(
        "{} ({:?} wall continuity): at most {worst} fluid particles past the wall surface at an output time, the farthest {deepest:.2} dx past it, {fluid} fluid particles at t = {}",
        v.name,
        sim.params().wall_continuity,
        v.t_end
    );
    (worst, deepest, fluid)
}

fn straight(angle: f64, name: &'static str) -> Vessel {
    let (a, b) = (V::new(0.0, 0.0), V::new(4.0, 0.0));
    Vessel {
        name,
        branches: vec![Branch { a, b, half: 0.5 }],
        inlets: vec![Port { centre: a, dir: V::new(1.0, 0.0), half: 0.5, speed: 1.0 }],
        outlets: vec![Port { centre: b, dir: V::new(1.0, 0.0), half: 0.5, speed: 0.0 }],
        angle,
        t_end: 12.0,
    }
}

/// The solver parameters and the optional terms of a run.
type Method = (SolverParams<2>, Terms);

/// The defaults, and the mirrored wall continuity in place of their wall repulsion.
fn both() -> [Method; 2] {
    let mirrored = SolverParams { wall_continuity: WallContinuity::Mirrored, ..Default::default() };
    [(SolverParams::default(), Terms::default()), (mirrored, Terms::default().without::<WallRepulsion>())]
}

#[test]
fn straight_channel_is_wall_tight() {
    assert_eq!(leaks(&straight(0.0, "straight"), both()[0].clone()).0, 0);
}

#[test]
fn rotated_channel_is_wall_tight() {
    assert_eq!(leaks(&straight(30f64.to_radians(), "rotated 30°"), both()[0].clone()).0, 0);
}

#[test]
fn straight_and_rotated_channels_are_wall_tight_with_mirrored_wall_continuity() {
    assert_eq!(leaks(&straight(0.0, "straight"), both()[1].clone()).0, 0);
    assert_eq!(leaks(&straight(30f64.to_radians(), "rotated 30°"), both()[1].clone()).0, 0);
}

fn t_junction() -> Vessel {
    // Main channel along x, a side branch from below joining at x = 1.5; inlets of speeds 1
    // and 0.6.
    let main = Branch { a: V::new(0.0, 0.0), b: V::new(4.0, 0.0), half: 0.5 };
    let side = Branch { a: V::new(1.5, -2.0), b: V::new(1.5, 0.0), half: 0.5 };
    Vessel {
        name: "T-junction",
        branches: vec![main, side],
        inlets: vec![
            Port { centre: main.a, dir: V::new(1.0, 0.0), half: 0.5, speed: 1.0 },
            Port { centre: side.a, dir: V::new(0.0, 1.0), half: 0.5, speed: 0.6 },
        ],
        outlets: vec![Port { centre: main.b, dir: V::new(1.0, 0.0), half: 0.5, speed: 0.0 }],
        angle: 0.0,
        t_end: 12.0,
    }
}

fn y_bifurcation() -> Vessel {
    // A parent channel along x splitting at x = 2 into two daughters at ±30°, 0.7 wide each.
    let parent = Branch { a: V::new(0.0, 0.0), b: V::new(2.0, 0.0), half: 0.5 };
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let up = Branch { a: V::new(2.0, 0.0), b: V::new(2.0 + 2.5 * c, 2.5 * s), half: 0.35 };
    let down = Branch { a: V::new(2.0, 0.0), b: V::new(2.0 + 2.5 * c, -2.5 * s), half: 0.35 };
    Vessel {
        name: "Y-bifurcation",
        branches: vec![parent, up, down],
        inlets: vec![Port { centre: parent.a, dir: V::new(1.0, 0.0), half: 0.5, speed: 1.0 }],
        outlets: vec![
            Port { centre: up.b, dir: V::new(c, s), half: 0.35, speed: 0.0 },
            Port { centre: down.b, dir: V::new(c, -s), half: 0.35, speed: 0.0 },
        ],
        angle: 0.0,
        t_end: 12.0,
    }
}

#[test]
fn t_junction_with_two_inlets_is_wall_tight() {
    assert_eq!(leaks(&t_junction(), both()[0].clone()).0, 0);
}

#[test]
fn y_bifurcation_is_wall_tight() {
    assert_eq!(leaks(&y_bifurcation(), both()[0].clone()).0, 0);
}

#[test]
fn t_junction_and_y_bifurcation_are_wall_tight_with_mirrored_wall_continuity() {
    assert_eq!(leaks(&t_junction(), both()[1].clone()).0, 0);
    assert_eq!(leaks(&y_bifurcation(), both()[1].clone()).0, 0);
}
