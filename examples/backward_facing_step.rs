//! Backward-facing step, laminar mode (Gartling 1990 geometry, Erturk 2008 data; validation.md
//! section 3): expansion ratio 2, parabolic inlet through the lifecycle inlet at the step edge,
//! killers at the outlet. The reattachment length x_r/h comes from the time-averaged velocity
//! of the particle row on the lower wall (where it turns from backward to forward) and is
//! compared with Erturk's; exits non-zero if it is more than 10 % off.
//!
//! ```text
//! cargo run --release --example backward_facing_step [-- --re 100 --n 10 --out out/step]
//! ```
//!
//! Not yet here: the paper's turbulent Re = 5000 case with its elastic wall (issue 5).

#[path = "cases/cli.rs"]
mod cli;
#[path = "cases/figures.rs"]
mod figures;
#[path = "cases/step.rs"]
mod step;

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use sphkit::output::VtkSeries;
use sphkit::{LifeStatus, SphError};

#[derive(Parser, Debug)]
#[command(about = "Laminar backward-facing step (expansion ratio 2) against Erturk (2008)")]
struct Args {
    /// Reynolds number U·2h/ν (Erturk tabulates 100, 200, …, 1000).
    #[arg(long, default_value_t = 100.0)]
    re: f64,
    /// Particles across the step height.
    #[arg(long, default_value_t = 10)]
    n: usize,
    /// Twice the particles across (20 per step height).
    #[arg(long)]
    full: bool,
    /// Downstream length in step heights (default: 4 reattachment lengths, at least 12).
    #[arg(long)]
    length: Option<f64>,
    /// Simulated time in h/U (default: two flow-throughs; averaged over the second half).
    #[arg(long)]
    t_end: Option<f64>,
    /// Output folder: wall velocity CSV, figures, VTK frames with --vtk.
    #[arg(long, default_value = "out/backward_facing_step")]
    out: PathBuf,
    /// Write VTK frames every h/U.
    #[arg(long)]
    vtk: bool,
}

fn main() {
    let args = Args::parse();
    cli::finish("backward_facing_step", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let mut cfg = step::Config::new(args.re);
    cfg.n = if args.full { 20 } else { args.n };
    if let Some(l) = args.length {
        cfg.length = l;
    }
    if let Some(t) = args.t_end {
        cfg.t_end = t;
        cfg.t_average = 0.5 * t;
    }
    let mut sim = step::build(&cfg)?;
    println!(
        "backward_facing_step: Re {}, {} particles ({} per step height), length {} h, ν = {:.4}, c0 = {}, dt = {:.3e}, t_end = {} h/U (average from {})",
        cfg.re,
        sim.particles().len(),
        cfg.n,
        cfg.length,
        cfg.nu(),
        cfg.c0(),
        sim.dt(),
        cfg.t_end,
        cfg.t_average
    );
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "step")?) } else { None };
    let bar = ProgressBar::new(cfg.t_end.ceil() as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} t = {pos}/{len} h/U [{elapsed_precise} / {eta}]").unwrap());
    let wall = step::run(&cfg, &mut sim, 0.25, |sim| {
        bar.set_position(sim.time() as u64);
        if let Some(s) = series.as_mut() {
            if (sim.time() / 1.0).fract() < 1e-6 || (sim.time() / 1.0).fract() > 1.0 - 1e-6 {
                s.write(sim.particles(), sim.time())?;
            }
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let t = sim.timings();
    println!(
        "  {} steps in {:.1} s ({:.3e} particle-steps/s)",
        t.steps,
        t.total.as_secs_f64(),
        t.particle_steps as f64 / t.total.as_secs_f64()
    );

    let profile = wall.profile();
    let csv_path = args.out.join("wall_velocity.csv");
    let mut csv =
        std::fs::File::create(&csv_path).map_err(|e| SphError::Output(format!("{}: {e}", csv_path.display())))?;
    let _ = writeln!(csv, "x_over_h,mean_u_over_U");
    for (x, u) in &profile {
        let _ = writeln!(csv, "{x},{u}");
    }
    let xr = wall.reattachment();
    let fig = args.out.join("wall_velocity.png");
    let reference = step::erturk(cfg.re);
    let mut curves = vec![("u = 0", vec![(0.0, 0.0), (cfg.length, 0.0)], RGBColor(0, 0, 0))];
    if let Some(x) = reference {
        curves.push(("Erturk x_r", vec![(x, -0.1), (x, 0.1)], RGBColor(40, 40, 200)));
    }
    figures::lines(
        &fig,
        "near-wall velocity behind the step (time average)",
        "x / h",
        "u / U",
        &curves,
        &[("SPH, first particle row", profile.clone(), RGBColor(200, 40, 40))],
    )?;
    // Velocity along the flow over the whole channel at the end (the paper's Fig. 10 field).
    let p = sim.particles();
    let pts: Vec<(f64, f64, RGBColor)> = p
        .alive_indices()
        .map(|i| {
            let x = p.pos()[i];
            let c = match p.status()[i] {
                LifeStatus::Adult | LifeStatus::NewBorn | LifeStatus::Dying => figures::ramp(p.vel()[i][0] / 1.5),
                s => figures::status_colour(s),
            };
            (x[0], x[1], c)
        })
        .collect();
    let field = args.out.join("velocity_u.png");
    figures::scatter(
        &field,
        &format!("u / U at t = {:.0} h/U (blue −1.5, white 0, red 1.5)", sim.time()),
        &pts,
        (-0.5, cfg.length + 0.5),
        (-0.4, 2.4),
        (1600, 0),
        &[],
        2,
    )?;
    let ok = match (xr, reference) {
        (Some(x), Some(r)) => (x / r - 1.0).abs() <= 0.10,
        _ => false,
    };
    let xr_text = xr.map_or("none".to_string(), |x| format!("{x:.3}"));
    match reference {
        Some(r) => println!(
            "backward_facing_step: Re {}, Xr/h = {xr_text} (Erturk {r}){}",
            cfg.re,
            if ok { "" } else { ": FAILED (bound 10 %)" }
        ),
        None => println!("backward_facing_step: Re {}, Xr/h = {xr_text} (Erturk: not tabulated at this Re)", cfg.re),
    }
    println!("  figures {}, {}; wall velocity {}", fig.display(), field.display(), csv_path.display());
    Ok(ok)
}
