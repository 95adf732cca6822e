//! Pulsatile (Womersley) flow through a 2D channel driven by the lifecycle inlet with the
//! analytic profile, at α = 4.7 (the paper's carotid value) and α = 1 (validation.md section 2).
//! After four start-up cycles, the profile at ωt = 0 and π/2 and the centreline velocity over
//! the fifth are compared with the analytic solution; exits non-zero if any profile error
//! exceeds 5 % of the peak centreline velocity. A background pressure, also held at the outlet,
//! keeps the pressure positive while the flow decelerates (see `cases/womersley.rs`).
//!
//! `--pipe`: the same in a 3D pipe of diameter 1 (Bessel-function profile), 10 across, α = 4.7
//! only by default, with the summation density relaxed over 0.1 (`--continuity`: the continuity
//! density, whose profiles ran up to 7.9 % of the peak fast).
//!
//! ```text
//! cargo run --release --example womersley [-- --alpha 4.7 --n-across 20 | --pipe]
//! ```

use sphkit_cases::figures;
use sphkit_cases::womersley;

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use plotters::style::RGBColor;
use sphkit::SphError;

#[derive(Parser, Debug)]
#[command(about = "Womersley flow in a channel through the lifecycle inlet")]
struct Args {
    /// One Womersley number only (default: 4.7 and 1).
    #[arg(long)]
    alpha: Option<f64>,
    /// Particles across the channel or the pipe's diameter (default 20 for the channel, 10 for
    /// the pipe).
    #[arg(long)]
    n_across: Option<usize>,
    /// Finer run (40 across, six cycles; the pipe 20 across).
    #[arg(long)]
    full: bool,
    /// A 3D pipe instead of the 2D channel (10 across: the profiles within 4.32 % of the peak at α = 4.7).
    #[arg(long)]
    pipe: bool,
    /// Cycles to run; the last is measured. The start-up transient (the pressure field building
    /// up in a channel that starts with the velocity but not the pressure) takes about four:
    /// at α = 1 the error is 4.8 % of the peak after three cycles, 1.7 % after five.
    #[arg(long, default_value_t = 5)]
    cycles: usize,
    /// Pipe only: relaxation time of the summation density of interior adults
    /// (`SummationDensity::relaxation`, in the time unit of which the period is 4;
    /// default 0.1, about 60 steps).
    #[arg(long)]
    summation_relaxation: Option<f64>,
    /// Pipe only: the continuity density instead of the relaxed summation density (the scheme
    /// before: profiles up to 7.9 % of the peak fast at α = 4.7).
    #[arg(long)]
    continuity: bool,
    /// Folder for figures and CSV.
    #[arg(long, default_value = "out/womersley")]
    out: PathBuf,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("womersley", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    // The pipe takes about nine minutes per Womersley number at 10 across: α = 4.7 only unless
    // asked.
    let alphas = args.alpha.map_or(if args.pipe { vec![4.7] } else { vec![4.7, 1.0] }, |a| vec![a]);
    if let (Some(tau), false) = (args.summation_relaxation, args.pipe) {
        return Err(SphError::param(
            "summation_relaxation",
            tau,
            "the summation density option belongs to the pipe (--pipe)",
        ));
    }
    if args.continuity && !args.pipe {
        return Err(SphError::param("continuity", 1.0, "belongs to the pipe (--pipe); the channel always uses it"));
    }
    if let (Some(tau), true) = (args.summation_relaxation, args.continuity) {
        return Err(SphError::param("summation_relaxation", tau, "--continuity leaves no summation density to relax"));
    }
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    let mut errors = Vec::new();
    let mut left = 0;
    for &alpha in &alphas {
        let (shape, default_n, full_n) =
            if args.pipe { (womersley::Shape::Pipe, 10, 20) } else { (womersley::Shape::Channel, 20, 40) };
        let cfg = womersley::Config {
            shape,
            n_across: if args.full { full_n } else { args.n_across.unwrap_or(default_n) },
            alpha,
            cycles: if args.full { 6 } else { args.cycles.max(2) },
            summation: (args.pipe && !args.continuity).then(|| args.summation_relaxation.unwrap_or(0.1)),
        };
        let w = womersley::analytic_for(shape, alpha)?;
        println!(
            "womersley: {} alpha {alpha}, {} across, period {}, Q = {:.4} + {:.4} cos ωt, {} cycles{}",
            if args.pipe { "pipe" } else { "channel" },
            cfg.n_across,
            womersley::PERIOD,
            w.flow_rate(0.25 * womersley::PERIOD),
            w.flow_rate(0.0) - w.flow_rate(0.25 * womersley::PERIOD),
            cfg.cycles,
            match cfg.summation {
                Some(tau) => format!(", summation density relaxed over {tau}"),
                None => ", continuity density".into(),
            }
        );
        let started = std::time::Instant::now();
        let out = womersley::run(&cfg, |_| {})?;
        let tag = format!("{}alpha{alpha}", if args.pipe { "pipe_" } else { "" });
        let csv_path = args.out.join(format!("{tag}_profiles.csv"));
        let mut csv =
            std::fs::File::create(&csv_path).map_err(|e| SphError::Output(format!("{}: {e}", csv_path.display())))?;
        let _ = writeln!(csv, "omega_t,y,u_sph,u_exact");
        let mut sph = Vec::new();
        let mut exact = Vec::new();
        let colours = [RGBColor(200, 40, 40), RGBColor(40, 90, 200)];
        for (k, (phase, rows)) in out.profiles.iter().enumerate() {
            for &(y, u, e) in rows {
                let _ = writeln!(csv, "{phase},{y},{u},{e}");
            }
            let label = if k == 0 { "ωt = 0" } else { "ωt = π/2" };
            exact.push((label, rows.iter().map(|r| (r.0, r.2)).collect::<Vec<_>>(), RGBColor(0, 0, 0)));
            sph.push((label, rows.iter().map(|r| (r.0, r.1)).collect::<Vec<_>>(), colours[k % 2]));
        }
        let fig = args.out.join(format!("{tag}_profiles.png"));
        let exact_ref: Vec<figures::Series> = exact.iter().map(|(l, v, c)| (*l, v.clone(), *c)).collect();
        let sph_ref: Vec<figures::Series> = sph.iter().map(|(l, v, c)| (*l, v.clone(), *c)).collect();
        figures::lines(
            &fig,
            &format!("Womersley α = {alpha}: SPH (points) and analytic (lines)"),
            if args.pipe { "r (from the axis)" } else { "y (across the channel)" },
            "u along the channel",
            &exact_ref,
            &sph_ref,
        )?;
        let cl = args.out.join(format!("{tag}_centreline.png"));
        figures::lines(
            &cl,
            &format!("Womersley α = {alpha}: centreline velocity over the last cycle"),
            "t",
            "u on the centre line",
            &[("analytic", out.centreline.iter().map(|c| (c.0, c.2)).collect(), RGBColor(0, 0, 0))],
            &[("SPH", out.centreline.iter().map(|c| (c.0, c.1)).collect(), RGBColor(200, 40, 40))],
        )?;
        let amp_err = (out.amplitude.0 - out.amplitude.1).abs() / out.u_peak;
        println!(
            "  profile error {:.2} % of the peak {:.3}; centreline amplitude {:.4} (analytic {:.4}, {:.2} % of the peak); {:.0} s",
            100.0 * out.profile_error,
            out.u_peak,
            out.amplitude.0,
            out.amplitude.1,
            100.0 * amp_err,
            started.elapsed().as_secs_f64()
        );
        println!("  figures {} and {}, profiles {}", fig.display(), cl.display(), csv_path.display());
        errors.push((alpha, out.profile_error.max(amp_err)));
        left += out.left;
    }
    let ok = errors.iter().all(|e| e.1 <= 0.05) && left == 0;
    let list: Vec<String> = errors.iter().map(|(a, e)| format!("alpha {a}: {:.2} %", 100.0 * e)).collect();
    println!(
        "womersley: {}max profile error {} (reference analytic Womersley, bound 5 % of the peak), {left} fluid particles left the vessel{}",
        if args.pipe { "pipe, " } else { "" },
        list.join(", "),
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
