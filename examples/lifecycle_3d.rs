//! A 3D pipe filled from empty through a lifecycle inlet (mothers and new-borns on a disc) and
//! outlet (killers on a disc): the same `Lifecycle` code as in 1D and 2D.
//!
//! Its own check, over the last third of the run: mass in equals mass out within 5 %, the
//! centreline velocity in the middle of the pipe within 10 % of the Poiseuille value (coarse
//! default: 4 particles per radius), no particle leaving the vessel (through the wall, or past the
//! outlet undeleted).
//!
//! ```text
//! cargo run --release --example lifecycle_3d [-- --out out/lifecycle_3d --vtk --full]
//! ```

use sphkit_cases::figures;
use sphkit_cases::pipe;

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use sphkit::output::VtkSeries;
use sphkit::{LifeStatus, SphError};

#[derive(Parser, Debug)]
#[command(about = "3D pipe filled from empty through a lifecycle inlet and outlet")]
struct Args {
    /// Particles per pipe radius.
    #[arg(long, default_value_t = 4)]
    n_radius: usize,
    /// Finer run (8 per radius).
    #[arg(long)]
    full: bool,
    /// Pipe length (radius 0.5).
    #[arg(long, default_value_t = 3.0)]
    length: f64,
    /// End time (the front needs length / mean velocity = 2 length to reach the outlet, then the
    /// pressure field builds up).
    #[arg(long, default_value_t = 20.0)]
    t_end: f64,
    /// Output folder.
    #[arg(long, default_value = "out/lifecycle_3d")]
    out: PathBuf,
    /// Also write ParaView frames every 0.5 time units.
    #[arg(long)]
    vtk: bool,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("lifecycle_3d", run(&args));
}

fn side_view(
    sim: &sphkit::Simulation<3, sphkit_kernels::QuinticSpline>,
    dx: f64,
    length: f64,
    path: &std::path::Path,
) -> sphkit::Result<()> {
    let p = sim.particles();
    // The slab |z| < dx through the axis, seen from the side.
    let pts: Vec<_> = p
        .alive_indices()
        .filter(|&i| p.pos()[i][2].abs() < dx)
        .map(|i| (p.pos()[i][0], p.pos()[i][1], figures::status_colour(p.status()[i])))
        .collect();
    let m = pipe::R + 4.0 * dx;
    figures::scatter(
        path,
        &format!("3D pipe, mid-plane slab, t = {:.1}", sim.time()),
        &figures::Frame::axes("x (non-dimensional, R = 0.5)", "y"),
        &pts,
        (-4.0 * dx, length + 4.0 * dx),
        (-m, m),
        (1400, 0),
        &figures::status_legend(),
        3,
    )
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let n_radius = if args.full { 8 } else { args.n_radius };
    let dx = pipe::R / n_radius as f64;
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(e.to_string()))?;
    let (mut sim, stats) = pipe::build(n_radius, args.length, true)?;
    println!(
        "lifecycle_3d: pipe R = {}, length {}, {} particles per radius, {} particles at start",
        pipe::R,
        args.length,
        n_radius,
        sim.particles().n_alive()
    );
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "pipe")?) } else { None };
    let mut csv =
        std::fs::File::create(args.out.join("lifecycle_stats.csv")).map_err(|e| SphError::Output(e.to_string()))?;
    let _ = writeln!(csv, "t,fluid_particles,births,deaths,mass_in,mass_out");
    let bar = ProgressBar::new((args.t_end * 100.0) as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} / {eta}]").unwrap());
    let t_window = 2.0 * args.t_end / 3.0;
    let mut window = None;
    let mut through_wall = 0;
    let (mut centre_sum, mut centre_n) = (0.0, 0usize);
    let snaps = [2.0, 4.0];
    let mut k = 0;
    while sim.time() < args.t_end - 1e-9 {
        k += 1;
        let t = (0.25 * k as f64).min(args.t_end);
        sim.run_until(t)?;
        let p = sim.particles();
        through_wall = through_wall.max(sim.fluid_outside(|x| !pipe::escaped(x, dx, args.length)));
        let fluid = p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count();
        let s = stats.lock().unwrap().clone();
        let _ = writeln!(
            csv,
            "{t},{fluid},{},{},{},{}",
            s.inlets[0].total_count, s.outlets[0].total_count, s.inlets[0].total_mass, s.outlets[0].total_mass
        );
        if t >= t_window {
            if window.is_none() {
                window = Some(s.clone());
            }
            for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
                let x = p.pos()[i];
                if pipe::radius(&x) < dx && (x[0] - 0.5 * args.length).abs() < 0.25 * args.length {
                    centre_sum += p.vel()[i][0];
                    centre_n += 1;
                }
            }
        }
        if snaps.iter().any(|&s| (s - t).abs() < 1e-9) {
            side_view(&sim, dx, args.length, &args.out.join(format!("pipe_filling_t{t}.png")))?;
        }
        if let Some(v) = series.as_mut() {
            if (t * 2.0).fract().abs() < 1e-9 {
                v.write(sim.particles(), t)?;
            }
        }
        bar.set_position((t * 100.0) as u64);
        bar.set_message(format!("{t:.2}"));
    }
    bar.finish_and_clear();
    let p = sim.particles();
    let adults: Vec<usize> = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult).collect();
    let mean_rho = adults.iter().map(|&i| p.rho()[i]).sum::<f64>() / adults.len() as f64;
    let nb = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::NewBorn).map(|i| p.rho()[i]);
    let (nb_lo, nb_hi) = nb.fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r), hi.max(r)));
    println!(
        "  at the end: {} adults (mean density {mean_rho:.4}), {} new-borns (density {nb_lo:.4}–{nb_hi:.4}), {} dying",
        adults.len(),
        p.count_status(LifeStatus::NewBorn),
        p.count_status(LifeStatus::Dying)
    );
    let fig = args.out.join("pipe_steady.png");
    side_view(&sim, dx, args.length, &fig)?;
    let (w0, w1) = (window.unwrap(), stats.lock().unwrap().clone());
    let mass_in = w1.inlets[0].net_mass() - w0.inlets[0].net_mass();
    let mass_out = w1.outlets[0].total_mass - w0.outlets[0].total_mass;
    let imbalance = (mass_in - mass_out).abs() / mass_in;
    let centre = centre_sum / centre_n.max(1) as f64;
    // Particles within dx of the axis sit at r ≈ dx/√2 on the lattice: compare with the mean of
    // the parabola over that disc, 1 − (dx/R)²/2.
    let expected = pipe::U_MAX * (1.0 - 0.5 * (dx / pipe::R).powi(2));
    let centre_err = (centre - expected).abs() / pipe::U_MAX;
    println!(
        "  births {} deaths {}, over the last third mass in {mass_in:.4} out {mass_out:.4} ({:.2} % apart)",
        w1.inlets[0].total_count,
        w1.outlets[0].total_count,
        100.0 * imbalance
    );
    println!("  centreline velocity {centre:.4} (Poiseuille {expected:.4}, {:.1} % of u_max), most outside the vessel at an output time {through_wall}", 100.0 * centre_err);
    let ok = imbalance < 0.05 && centre_err < 0.10 && through_wall == 0;
    println!(
        "lifecycle_3d: figure {} (reference Poiseuille pipe flow): mass in/out {:.2} % apart, centreline {:.1} % off, {through_wall} fluid particles left the vessel{}",
        fig.display(),
        100.0 * imbalance,
        100.0 * centre_err,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
