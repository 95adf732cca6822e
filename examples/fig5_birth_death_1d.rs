//! Paper Fig. 5 in 1D: birth and death planes. A new-born starts a dx before the birth plane,
//! passes it, is copied back to its initial position and becomes an adult; the copies form a
//! train at spacing dx that runs to the death plane, where adults are deleted.
//!
//! The second run switches the copy-once rule off, as in the paper's first attempt: a new-born
//! past the plane is copied again in every following step: copies pile up at the initial
//! position, the mass per length there (summation density) grows without bound and with it the
//! pressure a consistent density would carry, the force spike the paper describes.
//!
//! Figures: x–t diagrams coloured by life status (new-born green, adult pink, deleted grey).
//!
//! ```text
//! cargo run --release --example fig5_birth_death_1d [-- --out out/fig5]
//! ```

use sphkit_cases::figures;

use std::path::PathBuf;

use clap::Parser;
use sphkit::output::VtkSeries;
use sphkit::{
    Kernel, LifeStatus, ParticleInit, Particles, Simulation, SimulationBuilder, SolverParams, SphError, Vector,
};
use sphkit_boundaries::{profiles, BirthPlane, DeathPlane, Planes};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

#[derive(Parser, Debug)]
#[command(about = "Paper Fig. 5: birth and death planes in 1D, and why each particle is copied once")]
struct Args {
    /// Output folder for figures and VTK.
    #[arg(long, default_value = "out/fig5_birth_death_1d")]
    out: PathBuf,
    /// Run time of the copy-once run.
    #[arg(long, default_value_t = 4.0)]
    t_end: f64,
    /// Also write ParaView frames.
    #[arg(long)]
    vtk: bool,
}

const DX: f64 = 0.1;
const U: f64 = 1.0;
const X_BIRTH: f64 = 0.5 * DX;
const X_DEATH: f64 = 2.0;

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("fig5_birth_death_1d", run(&args));
}

fn build(copy_once: bool) -> sphkit::Result<Simulation<1, QuinticSpline>> {
    let v = Vector::<1>::new(U);
    let mut inits = Vec::new();
    // Upstream reservoir particles (moved with the inlet velocity) complete the kernel support
    // behind the new-born; the new-born sits one dx before the birth plane.
    for k in 1..=3 {
        inits.push(
            ParticleInit::new(Vector::<1>::new(X_BIRTH - (k as f64 + 1.0) * DX), DX, 1.0, DX)
                .with_status(LifeStatus::Mother)
                .with_velocity(v),
        );
    }
    inits.push(
        ParticleInit::new(Vector::<1>::new(X_BIRTH - DX), DX, 1.0, DX)
            .with_status(LifeStatus::NewBorn)
            .with_velocity(v),
    );
    let planes = Planes::new()
        .birth(BirthPlane::new(Vector::<1>::new(X_BIRTH), Vector::<1>::new(1.0), 0, profiles::uniform(v), 1.0)?)
        .death(DeathPlane::new(Vector::<1>::new(X_DEATH), Vector::<1>::new(1.0))?)
        .copy_once(copy_once);
    SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0 * U, 0.01)?)
        .boundary(planes)
        .params(SolverParams::default())
        .build()
}

/// Smallest distance between two fluid particles.
fn min_gap(sim: &Simulation<1, QuinticSpline>) -> f64 {
    let p = sim.particles();
    let mut xs: Vec<f64> =
        p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.pos()[i][0]).collect();
    xs.sort_by(f64::total_cmp);
    xs.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min)
}

/// Summation density `Σ m_j W(x − x_j)` of the fluid at `x`: the mass per length the particles
/// actually put there, whatever the continuity equation carries.
fn summation_density(sim: &Simulation<1, QuinticSpline>, x: f64) -> f64 {
    let p = sim.particles();
    p.alive_indices()
        .filter(|&i| p.status()[i].is_fluid_like())
        .map(|i| p.mass()[i] * Kernel::<1>::w(&QuinticSpline, (p.pos()[i][0] - x).abs(), p.h()[i]))
        .sum()
}

struct Trace {
    points: Vec<(f64, f64, plotters::style::RGBColor)>,
}

impl Trace {
    /// Records every fluid particle; a particle seen before and now gone is marked deleted.
    fn record(&mut self, sim: &Simulation<1, QuinticSpline>, last: &mut Vec<(u64, f64)>) {
        let p = sim.particles();
        let now: Vec<(u64, f64)> =
            p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| (p.id()[i], p.pos()[i][0])).collect();
        for &(id, x) in last.iter() {
            if !now.iter().any(|n| n.0 == id) {
                self.points.push((x, sim.time(), figures::DELETED));
            }
        }
        for i in p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()) {
            self.points.push((p.pos()[i][0], sim.time(), figures::status_colour(p.status()[i])));
        }
        *last = now;
    }
}

fn run(args: &Args) -> sphkit::Result<bool> {
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(e.to_string()))?;
    let legend = [
        ("new-born", figures::status_colour(LifeStatus::NewBorn)),
        ("adult", figures::status_colour(LifeStatus::Adult)),
        ("deleted", figures::DELETED),
    ];

    // 1. Copy-once: births every dx of travel, each new-born copied exactly once.
    let mut sim = build(true)?;
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "fig5")?) } else { None };
    let mut trace = Trace { points: Vec::new() };
    let mut last = Vec::new();
    let mut peak_once: f64 = 0.0;
    let mut gap_once = f64::INFINITY;
    while sim.time() < args.t_end {
        sim.step()?;
        if sim.step_count() % 4 == 0 {
            trace.record(&sim, &mut last);
            if let Some(s) = series.as_mut() {
                s.write(sim.particles(), sim.time())?;
            }
        }
        peak_once = peak_once.max(summation_density(&sim, X_BIRTH + 0.5 * DX));
        gap_once = gap_once.min(min_gap(&sim));
    }
    let fig = args.out.join("fig5_xt.png");
    figures::scatter(
        &fig,
        "birth/death planes, copy once: x-t diagram",
        &figures::Frame::axes("x (non-dimensional, dx = 0.1)", "t (non-dimensional, U = 1)"),
        &trace.points,
        (-0.3, X_DEATH + 0.2),
        (0.0, args.t_end),
        (900, 700),
        &legend,
        2,
    )?;
    // The fluid domain runs from a spacing behind the new-born's start to a spacing past the
    // death plane (an adult is deleted in the step after it crosses it).
    let left = sim.fluid_outside(|x| x[0] >= X_BIRTH - 2.0 * DX && x[0] <= X_DEATH + DX);
    let p = sim.particles();
    let mut xs: Vec<f64> =
        p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult).map(|i| p.pos()[i][0]).collect();
    xs.sort_by(f64::total_cmp);
    let gaps: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    let mean_gap = gaps.iter().sum::<f64>() / gaps.len() as f64;
    let worst = gaps.iter().map(|g| (g - DX).abs() / DX).fold(0.0, f64::max);
    let adults = xs.len();
    let newborns = p.count_status(LifeStatus::NewBorn);
    println!(
        "  copy once: {adults} adults in the train at mean spacing {:.4} dx (worst {:.2} % off), {newborns} new-born, smallest gap ever {:.3} dx, largest summation density just past the plane {peak_once:.3} ρ0",
        mean_gap / DX,
        100.0 * worst,
        gap_once / DX
    );

    // 2. No copy-once: a new-born past the plane is copied in every following step.
    let mut sim = build(false)?;
    let mut trace2 = Trace { points: Vec::new() };
    let mut last = Vec::new();
    let mut peak: f64 = 0.0;
    let mut gap = f64::INFINITY;
    let mut stopped = None;
    // A fixed number of steps: the piling copies shrink the time step without bound.
    for _ in 0..150 {
        if let Err(e) = sim.step() {
            stopped = Some(e);
            break;
        }
        trace2.record(&sim, &mut last);
        peak = peak.max(summation_density(&sim, X_BIRTH + 0.5 * DX));
        gap = gap.min(min_gap(&sim));
    }
    figures::scatter(
        &args.out.join("fig5_xt_no_copy_once.png"),
        "without copy-once: a copy in every step",
        &figures::Frame::axes("x (non-dimensional, dx = 0.1)", "t (non-dimensional, U = 1)"),
        &trace2.points,
        (-0.3, 0.3),
        (0.0, sim.time().max(1e-3)),
        (900, 700),
        &legend,
        2,
    )?;
    let n2 = sim.particles().alive_indices().filter(|&i| sim.particles().status()[i].is_fluid_like()).count();
    println!(
        "  without copy-once: {n2} fluid particles after {} steps (t = {:.3}), smallest gap {:.4} dx, summation density just past the plane {peak:.1} ρ0, i.e. a pressure spike c0²(ρ − ρ0) = {:.0} ρ0 U² where the copy-once run has {:.2}{}",
        sim.step_count(),
        sim.time(),
        gap / DX,
        100.0 * (peak - 1.0),
        100.0 * (peak_once - 1.0),
        match &stopped {
            Some(e) => format!("; stopped: {e}"),
            None => String::new(),
        }
    );
    let ok = worst < 0.05 && gap_once > 0.9 * DX && gap < 0.2 * DX && peak > 2.0 * peak_once && left == 0;
    println!(
        "fig5_birth_death_1d: figure {} (reference Topalovic et al. Fig. 5): spacing {:.3} dx with copy-once, smallest gap {:.3} dx without, {left} fluid particles left the domain with copy-once{}",
        fig.display(),
        mean_gap / DX,
        gap / DX,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
