//! Paper Fig. 6 in 2D: a channel with wall, mother, new-born, adult, killer and dying particles,
//! filling from empty through a lifecycle inlet and reaching steady Poiseuille flow.
//!
//! Its own check over the last 40 % of the run: velocity profile within 5 % of u_max of the
//! parabola, mass in and out within 2 %, fluid count within two rows of new-borns without drift,
//! no particle through a wall.
//!
//! Writes PNG snapshots coloured as in the paper (wall brown, adult pink, mother blue, killer
//! black, new-born green, dying yellow), the steady velocity profile against the parabola, the
//! inlet/outlet bookkeeping as CSV and, with `--vtk`, ParaView frames.
//!
//! ```text
//! cargo run --release --example fig6_lifecycle_2d [-- --out out/fig6 --full]
//! ```

use sphkit_cases::channel;
use sphkit_cases::figures;

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use sphkit::output::VtkSeries;
use sphkit::LifeStatus;

#[derive(Parser, Debug)]
#[command(about = "Paper Fig. 6: lifecycle inflow/outflow in a 2D channel, filling from empty")]
struct Args {
    /// Particles across the channel.
    #[arg(long, default_value_t = 16)]
    n_across: usize,
    /// Paper-like resolution (32 across).
    #[arg(long)]
    full: bool,
    /// End time (flow-through time ≈ 6).
    #[arg(long, default_value_t = 16.0)]
    t_end: f64,
    /// Output folder for figures, CSV and VTK.
    #[arg(long, default_value = "out/fig6_lifecycle_2d")]
    out: PathBuf,
    /// Also write ParaView frames every 0.5 time units.
    #[arg(long)]
    vtk: bool,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("fig6_lifecycle_2d", run(&args));
}

fn snapshot(
    sim: &sphkit::Simulation<2, sphkit_kernels::QuinticSpline>,
    cfg: &channel::Config,
    path: &std::path::Path,
) -> sphkit::Result<()> {
    let p = sim.particles();
    let mut pts: Vec<(f64, f64, plotters::style::RGBColor)> =
        p.alive_indices().map(|i| (p.pos()[i][0], p.pos()[i][1], figures::status_colour(p.status()[i]))).collect();
    // Killers on top, so the thin outlet barrier stays visible.
    pts.sort_by_key(|q| (q.2 == figures::status_colour(LifeStatus::Killer)) as u8);
    let dx = cfg.dx();
    figures::scatter(
        path,
        &format!("lifecycle channel, t = {:.1} ({} fluid particles)", sim.time(), channel::fluid_count(sim)),
        &figures::Frame::axes("x / W", "y / W"),
        &pts,
        (-4.0 * dx, cfg.length + 4.0 * dx),
        (-0.5 * channel::W - 4.0 * dx, 0.5 * channel::W + 4.0 * dx),
        (1400, 0),
        &figures::status_legend(),
        if cfg.n_across > 20 { 2 } else { 3 },
    )
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let mut cfg = channel::Config::new(if args.full { 32 } else { args.n_across });
    cfg.empty = true;
    std::fs::create_dir_all(&args.out).map_err(|e| sphkit::SphError::Output(e.to_string()))?;
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "fig6")?) } else { None };
    let csv_path = args.out.join("lifecycle_stats.csv");
    let mut csv = std::fs::File::create(&csv_path).map_err(|e| sphkit::SphError::Output(e.to_string()))?;
    let _ = writeln!(csv, "t,fluid_particles,capacity,mass_in,mass_out");
    let bar = ProgressBar::new((args.t_end * 100.0) as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} / {eta}]").unwrap());
    let snaps = [1.0, 3.0, 5.0];
    let mut next_snap = 0;
    let t_sample = 0.6 * args.t_end;
    let (sim, samples) = channel::run(&cfg, channel::Strategy::Lifecycle, args.t_end, t_sample, 0.25, |sim, s| {
        let (t, n, cap) = *s.counts.last().unwrap();
        let (_, mi, mo) = *s.mass.last().unwrap();
        let _ = writeln!(csv, "{t},{n},{cap},{mi},{mo}");
        bar.set_position((t * 100.0) as u64);
        bar.set_message(format!("{t:.2}"));
        if next_snap < snaps.len() && t >= snaps[next_snap] {
            snapshot(sim, &cfg, &args.out.join(format!("fig6_filling_t{}.png", snaps[next_snap])))?;
            next_snap += 1;
        }
        if let Some(v) = series.as_mut() {
            if (t * 2.0).fract().abs() < 1e-9 {
                v.write(sim.particles(), t)?;
            }
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let steady = args.out.join("fig6_steady.png");
    snapshot(&sim, &cfg, &steady)?;
    let exact: Vec<(f64, f64)> = (0..=100)
        .map(|k| {
            let n = -0.5 + k as f64 / 100.0;
            (n, channel::analytic(n))
        })
        .collect();
    figures::lines(
        &args.out.join("fig6_profile.png"),
        "steady velocity across the channel (middle half, time-averaged)",
        "n (distance from the centre line)",
        "u along the channel",
        &[("analytic parabola", exact, plotters::style::RGBColor(0, 0, 0))],
        &[("SPH, lifecycle", samples.profile.clone(), figures::status_colour(LifeStatus::Adult))],
    )?;
    // Checks: profile, mass balance and particle count over the sampling window, walls.
    let err = channel::profile_error(&samples.profile);
    let (_, i0, o0) = *samples.mass.iter().find(|m| m.0 >= t_sample).unwrap();
    let (_, i1, o1) = *samples.mass.last().unwrap();
    let imbalance = ((i1 - i0) - (o1 - o0)).abs() / (i1 - i0);
    let late: Vec<usize> = samples.counts.iter().filter(|c| c.0 >= t_sample).map(|c| c.1).collect();
    let (mn, mx) = (*late.iter().min().unwrap(), *late.iter().max().unwrap());
    // Births and deletions come a row at a time (one row of new-borns is born at once), so the
    // count is stable when it stays within two rows and does not drift.
    let row = sim.particles().count_status(LifeStatus::NewBorn);
    let (a, b) = late.split_at(late.len() / 2);
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
    let drift = mean(b) / mean(a) - 1.0;
    println!("  steady profile error {:.2} % of u_max over the middle half (t ≥ {t_sample})", 100.0 * err);
    println!("  mass in {:.4}, mass out {:.4} over the window ({:.2} % apart)", i1 - i0, o1 - o0, 100.0 * imbalance);
    println!(
        "  fluid particles {mn}..{mx} (rows of {row}), drift {:.2} %, through a wall at most {} at a sample",
        100.0 * drift,
        samples.through_wall
    );
    println!("  figures and CSV in {}", args.out.display());
    let ok = err < 0.05 && imbalance < 0.02 && mx - mn <= 2 * row && drift.abs() < 0.01 && samples.through_wall == 0;
    println!(
        "fig6_lifecycle_2d: figure {} (reference Topalovic et al. Fig. 6): profile error {:.2} % of u_max, mass in/out {:.2} % apart, {} fluid particles left the channel{}",
        steady.display(),
        100.0 * err,
        100.0 * imbalance,
        samples.through_wall,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
