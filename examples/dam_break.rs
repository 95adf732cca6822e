//! Dam break in a tank: the standard SPH speed and robustness case (DualSPHysics, SPHinXsys and
//! PySPH ship it too), in 2D or 3D.
//!
//! A water column 1 m wide and 2 m high at the left wall of a 4 m wide tank, dx = 0.01 m (about
//! 20k fluid particles in 2D), gravity, weakly compressible SPH with Adami walls, Tait equation of
//! state, artificial viscosity and δ-SPH.
//!
//! ```text
//! cargo run --release --example dam_break -- --steps 200            # throughput, 2D, 20k
//! cargo run --release --example dam_break -- --steps 100 --large    # 2D ≈ 100k
//! cargo run --release --example dam_break -- --dim 3 --steps 50 --large   # 3D ≥ 100k
//! cargo run --release --example dam_break -- --t-end 1.0 --out out/dam   # physical run
//! ```
//!
//! Prints fluid particle-steps per second and the share of time in the neighbour search, with
//! the thread count of rayon (set RAYON_NUM_THREADS). Its own check: no particle goes through a
//! wall (past the first wall layer, dx/2 behind the face)
//! and, for a physical run, the surge front stays behind the Ritter (1892) dry-bed front
//! `a + 2 sqrt(g H) t`, the upper bound of an inviscid shallow-water wave.

use std::time::Instant;

use clap::Parser;
use sphkit::geometry::lattice;
use sphkit::output::VtkSeries;
use sphkit::{
    ArtificialViscosity, DensityDiffusion, Kernel, LifeStatus, Material, ParticleInit, Particles, Simulation,
    SimulationBuilder, SolverParams, Vector,
};
use sphkit_kernels::WendlandC2;
use sphkit_materials::NewtonianFluid;

#[derive(Parser, Debug)]
#[command(about = "Dam break in a tank (2D or 3D): throughput and robustness")]
struct Args {
    /// Dimension: 2 or 3.
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Particle spacing [m] (default 0.01 in 2D, 0.04 in 3D).
    #[arg(long)]
    dx: Option<f64>,
    /// The larger case: 2D dx = 0.0045 (≈ 100k fluid particles), 3D dx = 0.025 (≈ 128k).
    #[arg(long)]
    large: bool,
    /// Run this many steps and report throughput (default when --t-end is not given: 200).
    #[arg(long)]
    steps: Option<u64>,
    /// Run to this physical time instead [s].
    #[arg(long)]
    t_end: Option<f64>,
    /// Folder for VTK frames (every 0.05 s of a physical run, or first and last frame).
    #[arg(long)]
    out: Option<std::path::PathBuf>,
}

const G: f64 = 9.81;
const A: f64 = 1.0;
const H: f64 = 2.0;
const TANK: f64 = 4.0;
const RHO0: f64 = 1000.0;

fn main() {
    let args = Args::parse();
    let res = match args.dim {
        2 => run::<2>(&args),
        3 => run::<3>(&args),
        d => Err(sphkit::SphError::param("dim", d as f64, "must be 2 or 3")),
    };
    sphkit_cases::finish("dam_break", res);
}

fn build<const D: usize>(dx: f64) -> sphkit::Result<Simulation<D, WendlandC2>> {
    let h = 1.3 * dx;
    let c0 = 15.0 * (G * H).sqrt();
    let fluid = NewtonianFluid::new(RHO0, c0, 1e-3)?.with_tait(7.0)?;
    let layers = (Kernel::<D>::support(&WendlandC2) * h / dx).ceil() as usize;
    let depth = 1.0;
    let w = layers as f64 * dx;
    let corner = |x: f64, y: f64, z: f64| Vector::<D>::from_fn(|k, _| [x, y, z][k]);
    let mass = RHO0 * dx.powi(D as i32);
    // Streamed into the store rather than collected first: a list of initial data beside the
    // store would be the run's peak memory.
    let water = lattice(corner(0.0, 0.0, 0.0), corner(A, H, depth), dx).into_iter().map(|x| {
        let rho = Material::<D>::density(&fluid, RHO0 * G * (H - x[1]));
        ParticleInit::new(x, mass, rho, h)
    });
    // Walls: bottom, left, right (and front/back in 3D), open at the top.
    // Walls up to 1.5 H: the run-up on the far wall during the first second stays below.
    let top = 1.5 * H;
    let (zlo, zhi) = if D == 3 { (-w, depth + w) } else { (0.0, 0.0) };
    let walls = lattice(corner(-w, -w, zlo), corner(TANK + w, top, zhi), dx)
        .into_iter()
        .filter(|x| !(x[0] > 0.0 && x[0] < TANK && x[1] > 0.0 && (D < 3 || (x[2] > 0.0 && x[2] < depth))))
        .map(|x| ParticleInit::new(x, mass, RHO0, h).with_status(LifeStatus::Wall));
    let particles = Particles::from_inits(water.chain(walls))?;
    let mut g = Vector::<D>::zeros();
    g[1] = -G;
    SimulationBuilder::new(particles, WendlandC2)
        .material(fluid)
        .params(SolverParams { body_force: g, ..Default::default() })
        .term(ArtificialViscosity { alpha: 0.02, beta: 0.0 })
        .term(DensityDiffusion { delta: 0.1 })
        .build()
}

fn run<const D: usize>(args: &Args) -> sphkit::Result<bool> {
    let dx = args.dx.unwrap_or(match (D, args.large) {
        (2, false) => 0.01,
        (2, true) => 0.0045,
        (_, false) => 0.04,
        (_, true) => 0.025,
    });
    let t_build = Instant::now();
    let mut sim = build::<D>(dx)?;
    let n_fluid = sim.particles().count_status(LifeStatus::Adult);
    let n_wall = sim.particles().count_status(LifeStatus::Wall);
    println!(
        "dam_break {D}D: dx = {dx} m, {n_fluid} fluid + {n_wall} wall particles, {} threads, set-up {:.2} s",
        rayon::current_num_threads(),
        t_build.elapsed().as_secs_f64()
    );
    let mut series = match &args.out {
        Some(d) => Some(VtkSeries::new(d, &format!("dam_break_{D}d"))?),
        None => None,
    };
    if let Some(s) = series.as_mut() {
        s.write(sim.particles(), 0.0)?;
    }
    let t0 = sim.timings().total;
    let s0 = sim.timings().search;
    let (r0, f0) = (sim.timings().rates, sim.timings().forces);
    let ps0 = sim.timings().particle_steps;
    let mut ritter_ok = true;
    let mut front = A;
    if let Some(t_end) = args.t_end {
        let frames = (t_end / 0.05).ceil() as usize;
        for k in 1..=frames {
            let t = (k as f64 * 0.05).min(t_end);
            sim.run_until(t)?;
            front = front_position(&sim);
            let ritter = A + 2.0 * (G * H).sqrt() * t;
            ritter_ok &= front <= ritter;
            println!(
                "  t = {t:.3} s  front at x = {front:.3} m (Ritter bound {ritter:.3} m)  [{} steps]",
                sim.step_count()
            );
            if let Some(s) = series.as_mut() {
                s.write(sim.particles(), sim.time())?;
            }
        }
    } else {
        let steps = args.steps.unwrap_or(200);
        let every = (steps / 10).max(1);
        for k in 0..steps {
            sim.step()?;
            if (k + 1) % every == 0 {
                println!("  step {:>6}/{steps}  t = {:.4e} s", k + 1, sim.time());
            }
        }
        front = front_position(&sim);
        if let Some(s) = series.as_mut() {
            s.write(sim.particles(), sim.time())?;
        }
    }
    let tm = sim.timings();
    let wall = (tm.total - t0).as_secs_f64();
    let search = (tm.search - s0).as_secs_f64();
    let rate = (tm.particle_steps - ps0) as f64 / wall;
    let escaped = sim.fluid_outside(|x| !outside(x, dx));
    if escaped > 0 {
        let p = sim.particles();
        for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
            let x = p.pos()[i];
            if outside(&x, dx) {
                println!("  escaped: id {} at {:?}, velocity {:?}", p.id()[i], x.as_slice(), p.vel()[i].as_slice());
            }
        }
    }
    let ok = escaped == 0 && ritter_ok;
    let tm = sim.timings();
    // Over the timed steps only: the search made while building the simulation is not one.
    let (rates, forces) = ((tm.rates - r0).as_secs_f64(), (tm.forces - f0).as_secs_f64());
    println!(
        "  time by pass: rates {rates:.2} s, forces {forces:.2} s, search {search:.2} s, the rest {:.2} s",
        (wall - rates - forces - search).max(0.0)
    );
    println!(
        "  {:.3e} fluid particle-steps/s, {:.1} % of the time in neighbour search ({} steps in {wall:.2} s)",
        rate,
        100.0 * search / wall,
        sim.step_count()
    );
    println!(
        "dam_break: {D}D front at x = {front:.3} m at t = {:.3} s, {escaped} fluid particles left the tank, {rate:.3e} particle-steps/s (reference Ritter 1892 front bound{})",
        sim.time(),
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}

/// Largest x of the fluid touching the floor region (y < 0.1 m).
fn front_position<const D: usize>(sim: &Simulation<D, WendlandC2>) -> f64 {
    let p = sim.particles();
    p.alive_indices()
        .filter(|&i| p.status()[i] == LifeStatus::Adult && p.pos()[i][1] < 0.1)
        .map(|i| p.pos()[i][0])
        .fold(A, f64::max)
}

/// Whether a fluid particle has passed the first layer of wall particles (which sits dx/2 behind
/// the wall face), i.e. has gone through a wall rather than just touched it.
fn outside<const D: usize>(x: &Vector<D>, dx: f64) -> bool {
    let m = 0.5 * dx;
    x[0] < -m || x[0] > TANK + m || x[1] < -m || (D == 3 && (x[2] < -m || x[2] > 1.0 + m))
}
