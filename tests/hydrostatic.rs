//! A fluid column at rest on a wall under gravity, in 1D, 2D and 3D with the same generic code:
//! the Adami wall pressure extrapolation must hold it up, so the column stays at rest and the
//! pressure grows linearly with depth, p = ρ0 g (H − y).
//!
//! Measured: 1.6 % of ρ0 g H at most in every D with the quintic spline at h = dx (the lattice
//! error of the SPH gradient); without the `g·r` term of the wall extrapolation the error is of
//! the order of the wall depth, 3 dx = 15 % here. Wendland C2 at h = 1.3 dx gives a 5 % steeper
//! profile on a square lattice, the reason for the kernel choice.

use sphkit::geometry::lattice;
use sphkit::{ArtificialViscosity, LifeStatus, ParticleInit, Particles, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

/// Runs the column (vertical axis 0 in 1D, axis 1 otherwise; horizontal axes periodic) and
/// returns (largest speed / sqrt(gH), largest |p − ρ0 g (H − y)| / (ρ0 g H) over the fluid).
fn column<const D: usize>() -> (f64, f64) {
    let (g, height, rho0) = (9.81, 1.0, 1000.0);
    let n = 20;
    let dx = height / n as f64;
    let h = dx;
    let up = if D == 1 { 0 } else { 1 };
    let c0 = 10.0 * (g * height).sqrt();
    let fluid = NewtonianFluid::new(rho0, c0, 1.0).unwrap();
    let width = 8.0 * dx;
    let corner = |lo_up: f64, hi_up: f64| {
        let mut lo = Vector::<D>::zeros();
        let mut hi = Vector::<D>::repeat(width);
        lo[up] = lo_up;
        hi[up] = hi_up;
        (lo, hi)
    };
    let mut inits = Vec::new();
    let (lo, hi) = corner(0.0, height);
    for x in lattice(lo, hi, dx) {
        let p = rho0 * g * (height - x[up]);
        inits.push(ParticleInit::new(x, rho0 * dx.powi(D as i32), rho0 + p / (c0 * c0), h));
    }
    let (lo, hi) = corner(-3.0 * dx, 0.0);
    for x in lattice(lo, hi, dx) {
        inits.push(ParticleInit::new(x, rho0 * dx.powi(D as i32), rho0, h).with_status(LifeStatus::Wall));
    }
    let mut gv = Vector::<D>::zeros();
    gv[up] = -g;
    let mut builder = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(fluid)
        .params(SolverParams { body_force: gv, ..Default::default() })
        .term(ArtificialViscosity { alpha: 0.05, beta: 0.0 });
    if D > 1 {
        let mut axes = [true; D];
        axes[up] = false;
        let (lo, hi) = corner(-1.0, 1.0);
        builder = builder.boundary(Periodic::new(lo, hi, axes).unwrap());
    }
    let mut sim = builder.build().unwrap();
    sim.run_until(2.0 * height / (g * height).sqrt()).unwrap();
    let p = sim.particles();
    let fluid_slots: Vec<usize> = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult).collect();
    let vmax = fluid_slots.iter().map(|&i| p.vel()[i].norm()).fold(0.0, f64::max) / (g * height).sqrt();
    // Away from the free surface, where the kernel is truncated and p → 0 anyway.
    let perr = fluid_slots
        .iter()
        .filter(|&&i| p.pos()[i][up] < 0.7 * height)
        .map(|&i| (p.p()[i] - rho0 * g * (height - p.pos()[i][up])).abs() / (rho0 * g * height))
        .fold(0.0, f64::max);
    println!("D={D}: max speed {vmax:.2e} sqrt(gH), max pressure error {:.2} % of ρ0 g H", 100.0 * perr);
    (vmax, perr)
}

fn check<const D: usize>() {
    let (vmax, perr) = column::<D>();
    assert!(vmax < 0.02, "D={D}: column moves, max speed {vmax} sqrt(gH)");
    assert!(perr < 0.03, "D={D}: pressure off hydrostatic by {:.2} % of ρ0 g H", 100.0 * perr);
}

#[test]
fn hydrostatic_1d() {
    check::<1>();
}

#[test]
fn hydrostatic_2d() {
    check::<2>();
}

#[test]
fn hydrostatic_3d() {
    check::<3>();
}
