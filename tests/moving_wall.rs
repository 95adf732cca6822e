//! Walls that move normal to themselves ([`MovingWall::translating`]).
//!
//! A piston started impulsively at speed `U` into fluid at rest drives a compression front at
//! speed `s`; mass and momentum across the front with the linear equation of state
//! `p = c0² (ρ − ρ0)` give `s (s − U) = c0²` and `p = ρ0 s U` behind it (the acoustic `ρ0 c0 U`
//! to first order in `U/c0`). A wall box accelerating at `a` carries its fluid with it, and in
//! the box's frame the fluid is hydrostatic under `−a`: the pressure falls by `ρ0 a` per unit
//! length from the rear wall to the front one, which the walls see only through `a_w` in their
//! pressure (Adami et al. 2012).

use sphkit::geometry::lattice;
use sphkit::{DensityDiffusion, LifeStatus, ParticleInit, Particles, Simulation, SimulationBuilder, Vector};
use sphkit_boundaries::{MovingWall, Periodic};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const DX: f64 = 1e-3;
const RHO0: f64 = 1000.0;
const C0: f64 = 10.0;
/// Fluid particles along the column and across its periodic width.
const NX: usize = 200;
const NY: usize = 6;
const REAR: u32 = 1;
const FRONT: u32 = 2;

/// A column of fluid `[0, NX dx)` between a rear wall (group 1) and a front wall (group 2), three
/// layers each, periodic across.
fn column(rear: MovingWall<2>, front: Option<MovingWall<2>>, p_b: f64) -> Simulation<2, QuinticSpline> {
    let (l, w) = (NX as f64 * DX, NY as f64 * DX);
    let m = RHO0 * DX * DX;
    let inits: Vec<ParticleInit<2>> = lattice(Vector::<2>::new(-3.0 * DX, 0.0), Vector::<2>::new(l + 3.0 * DX, w), DX)
        .into_iter()
        .map(|x| {
            let p = ParticleInit::new(x, m, RHO0, DX);
            if x[0] < 0.0 {
                p.with_status(LifeStatus::Wall).with_group(REAR)
            } else if x[0] > l {
                p.with_status(LifeStatus::Wall).with_group(FRONT)
            } else {
                p
            }
        })
        .collect();
    let mut b = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(RHO0, C0, 1e-3).unwrap().with_background_pressure(p_b).unwrap())
        .term(DensityDiffusion::default())
        .boundary(Periodic::along(1, 0.0, w).unwrap())
        .boundary(rear);
    if let Some(f) = front {
        b = b.boundary(f);
    }
    b.build().unwrap()
}

/// Mean pressure and x-velocity of the fluid with `x` in `[lo, hi)`.
fn mean(sim: &Simulation<2, QuinticSpline>, lo: f64, hi: f64) -> (f64, f64, usize) {
    let p = sim.particles();
    let inside: Vec<usize> = p
        .alive_indices()
        .filter(|&i| p.status()[i] == LifeStatus::Adult && (lo..hi).contains(&p.pos()[i][0]))
        .collect();
    let n = inside.len() as f64;
    let pm = inside.iter().map(|&i| p.p()[i]).sum::<f64>() / n;
    let um = inside.iter().map(|&i| p.vel()[i][0]).sum::<f64>() / n;
    (pm, um, inside.len())
}

/// Least-squares line `p ≈ p0 + k x` through the fluid pressures with `x` in `[lo, hi)`.
fn line(sim: &Simulation<2, QuinticSpline>, lo: f64, hi: f64) -> (f64, f64) {
    let p = sim.particles();
    let pts: Vec<(f64, f64)> = p
        .alive_indices()
        .filter(|&i| p.status()[i] == LifeStatus::Adult && (lo..hi).contains(&p.pos()[i][0]))
        .map(|i| (p.pos()[i][0], p.p()[i]))
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|q| q.0).sum::<f64>() / n, pts.iter().map(|q| q.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|q| (q.0 - mx) * (q.0 - mx)).sum();
    let k = sxy / sxx;
    (my - k * mx, k)
}

/// The rear wall's position now (its particles' mean x).
fn wall_x(sim: &Simulation<2, QuinticSpline>, group: u32) -> f64 {
    let p = sim.particles();
    let xs: Vec<f64> = p
        .alive_indices()
        .filter(|&i| p.group()[i] == group && p.status()[i] == LifeStatus::Wall)
        .map(|i| p.pos()[i][0])
        .collect();
    xs.iter().sum::<f64>() / xs.len() as f64
}

#[test]
fn a_piston_drives_the_compression_front_of_mass_and_momentum_balance() {
    let u = 0.1;
    let mut sim = column(MovingWall::translating(REAR, move |_| Vector::<2>::new(u, 0.0)), None, 0.0);
    let x0 = wall_x(&sim, REAR);
    let t_end = 0.5 * NX as f64 * DX / C0;
    sim.run_until(t_end).unwrap();
    let moved = wall_x(&sim, REAR) - x0;
    assert!((moved / (u * t_end) - 1.0).abs() < 1e-9, "the piston moved {moved}, not U t = {}", u * t_end);
    let s = 0.5 * u + (C0 * C0 + 0.25 * u * u).sqrt();
    let front = s * t_end;
    let piston = moved;
    // Behind the front, clear of the piston's own rows and of the front's spread.
    let (pm, um, n) = mean(&sim, piston + 10.0 * DX, front - 30.0 * DX);
    assert!(n > 200, "{n} particles behind the front");
    let p_exact = RHO0 * s * u;
    assert!((pm / p_exact - 1.0).abs() < 0.01, "pressure behind the front {pm} Pa against ρ0 s U = {p_exact} Pa");
    assert!((um / u - 1.0).abs() < 0.01, "fluid velocity behind the front {um} against the piston's {u}");
    // Ahead of it, the fluid has not heard of the piston.
    let (pa, ua, _) = mean(&sim, front + 30.0 * DX, NX as f64 * DX - 10.0 * DX);
    assert!(pa.abs() < 0.02 * p_exact && ua.abs() < 0.02 * u, "ahead of the front: p {pa}, u {ua}");
    // No fluid behind the piston.
    let p = sim.particles();
    let behind = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult && p.pos()[i][0] < piston).count();
    assert_eq!(behind, 0, "{behind} fluid particles got behind the piston");
}

#[test]
fn an_accelerating_box_carries_its_fluid_hydrostatically() {
    // The box's acceleration, ramped in over a time long against the column's acoustic period
    // so that it starts no sloshing: a(t) = a0 (1 − cos(π t/T)) / 2 for t < T, then a0.
    let (a0, ramp) = (0.5, 0.1);
    let acc = move |t: f64| if t < ramp { 0.5 * a0 * (1.0 - (std::f64::consts::PI * t / ramp).cos()) } else { a0 };
    let vel = move |t: f64| {
        let pi = std::f64::consts::PI;
        if t < ramp {
            0.5 * a0 * (t - ramp / pi * (pi * t / ramp).sin())
        } else {
            0.5 * a0 * ramp + a0 * (t - ramp)
        }
    };
    let wall = |g| {
        MovingWall::translating(g, move |t| Vector::<2>::new(vel(t), 0.0))
            .with_acceleration(move |t| Vector::<2>::new(acc(t), 0.0))
    };
    // A background pressure keeps the front's (lower) pressure positive: the fluid would
    // otherwise tear from the leading wall (tensile instability).
    let mut sim = column(wall(REAR), Some(wall(FRONT)), 200.0);
    let t_end = 0.2;
    sim.run_until(t_end).unwrap();
    let l = NX as f64 * DX;
    let rear = wall_x(&sim, REAR) + 2.0 * DX;
    let (p0, k) = line(&sim, rear + 12.0 * DX, rear + 0.5 * l);
    let exact = RHO0 * a0;
    assert!((-k / exact - 1.0).abs() < 0.01, "pressure gradient {} Pa/m against ρ0 a = {exact} Pa/m", -k);
    let (p1, u1, _) = mean(&sim, rear, rear + 0.25 * l);
    let (p2, u2, _) = mean(&sim, rear + 0.75 * l, rear + l);
    assert!(
        ((p1 - p2) / (exact * 0.75 * l) - 1.0).abs() < 0.01,
        "pressure drop {} Pa against {} Pa",
        p1 - p2,
        exact * 0.75 * l
    );
    let v = vel(t_end);
    assert!(
        (u1 / v - 1.0).abs() < 1e-3 && (u2 / v - 1.0).abs() < 1e-3,
        "fluid velocity {u1}, {u2} against the box's {v}"
    );
    // The rear wall's particles continue the interior's line (measured: 0.87 ρ0 a dx below
    // it; with a_w left out of their pressure, 2.8 ρ0 a dx).
    let p = sim.particles();
    let walls: Vec<usize> = p.alive_indices().filter(|&i| p.group()[i] == REAR).collect();
    let off = walls.iter().map(|&i| p.p()[i] - (p0 + k * p.pos()[i][0])).sum::<f64>() / walls.len() as f64;
    assert!(
        off.abs() < exact * DX,
        "the rear wall's pressure {off} Pa off the interior's line (ρ0 a dx = {} Pa)",
        exact * DX
    );
}
