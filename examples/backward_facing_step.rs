//! Backward-facing step (validation.md section 3).
//!
//! Default: the paper's case (section 5.1): step height H, the lifecycle inlet 4H before the
//! step, channel 5H wide and 20H long, uniform inlet at Re = U H / ν = 5000, killers at the
//! outlet, rigid walls (`--elastic-wall`: the paper's steel wall, inner layer free, outer layers
//! fixed). The reattachment length Xr/H comes from the time-averaged velocity of the particle
//! row on the lower wall, printed beside the experiment's 6.0 (Jovic & Driver 1994; a 2D run of
//! a turbulent 3D flow shows its structure, not its number). Exits non-zero if the flow does
//! not separate and reattach inside the channel.
//!
//! `--re N`: the laminar mode (Gartling 1990 geometry, expansion ratio 2, parabolic inlet at
//! the step edge), Re = U·2h/ν; exits non-zero if x_r/h is more than 10 % off Erturk's (2008).
//! At Re 400 the default 10 particles per h leave the bubble 18 % short, and it grows for
//! about 100 h/U: `--re 400 --n 15 --length 16 --t-end 160` is the run within 10 %.
//! It runs the summation scheme (summation density for interior adults relaxed over 0.1 h/U,
//! particle shifting, δ-SPH) with the inlet's new-borns released half a spacing before the
//! step edge; `--summation-relaxation 0 --inlet-lead 0` gives the scheme before,
//! `--continuity` and `--regularise` the continuity-density schemes, `--per-pair-wall` the
//! per-pair wall no-slip in the viscous term.
//!
//! Figures: velocity along the flow (paper Fig. 10), time-averaged velocity vectors (Fig. 12),
//! the pressure field relative to the outlet (Fig. 14), the pressure at the step edge over time
//! (Fig. 15, also CSV), the near-wall velocity; VTK frames with `--vtk`.
//!
//! `--checkpoint FILE` writes the run's state every `--checkpoint-every` samples, and
//! `--restart FILE` goes on from it with the same arguments, bitwise as one run: the
//! full-length elastic-wall case (hours) can be taken in parts.
//!
//! ```text
//! cargo run --release --example backward_facing_step [-- --full | --re 100 | --elastic-wall]
//! ```

use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use sphkit::output::VtkSeries;
use sphkit::SphError;
use sphkit_cases::step;

#[derive(Parser, Debug)]
#[command(about = "Backward-facing step: the paper's Re 5000 case, or the laminar mode against Erturk (2008)")]
struct Args {
    /// Laminar mode at this Reynolds number U·2h/ν (Erturk tabulates 100, 200, …, 1000). At
    /// Re 400 add `--n 15 --length 16 --t-end 160`: 10 per h falls 18 % short.
    #[arg(long)]
    re: Option<f64>,
    /// Particles across the step height (default: 8 for the paper's case, 10 laminar).
    #[arg(long)]
    n: Option<usize>,
    /// Smoothing length over particle spacing (default 1; the wall and mother layers grow to
    /// fill the kernel's support). At Re 400, 1.5 and 2 gave what 1 gives.
    #[arg(long)]
    h_ratio: Option<f64>,
    /// The paper's size: 9 particles per H (≈ 7800 fluid particles) and 100 H/U (five
    /// flow-throughs); laminar mode: 20 per step height.
    #[arg(long)]
    full: bool,
    /// The paper's elastic steel wall instead of rigid dummy particles (paper's case only; its
    /// P-wave speed makes the time step ~20 times smaller).
    #[arg(long)]
    elastic_wall: bool,
    /// Laminar mode: δ-SPH and particle shifting on the continuity density (always on in the
    /// paper's case) instead of the default summation scheme.
    #[arg(long)]
    regularise: bool,
    /// Laminar mode: the plain continuity density, no shifting (the scheme before the
    /// summation density; its bubble drifts short in long runs).
    #[arg(long)]
    continuity: bool,
    /// Laminar mode: the walls show each fluid particle its own mirror image in the viscous
    /// term instead of the extrapolated wall velocity of Adami et al. (2012).
    #[arg(long)]
    per_pair_wall: bool,
    /// Laminar mode: relax the summation density over this time in h/U (default 0.1), so that
    /// δ-SPH and the continuity equation act in the interior too
    /// (`SummationDensity::relaxation`); 0 replaces it every step, the scheme before.
    #[arg(long)]
    summation_relaxation: Option<f64>,
    /// Laminar mode: spacings of inlet channel before the step for the inlet particles
    /// (default 2: the new-borns are released half a spacing before the step edge; 0 puts them
    /// in the first column past it, where they held the profile 1.5 spacings too far).
    #[arg(long)]
    inlet_lead: Option<f64>,
    /// Background pressure in units of ρU² (also held at the outlet); default 0 (1 made the
    /// laminar reattachment shorter, not longer).
    #[arg(long)]
    background: Option<f64>,
    /// Downstream length in step heights (laminar default: 4 reattachment lengths, at least 12).
    #[arg(long)]
    length: Option<f64>,
    /// Simulated time in H/U (averages over the second half).
    #[arg(long)]
    t_end: Option<f64>,
    /// Output folder: CSV, figures, VTK frames with --vtk.
    #[arg(long, default_value = "out/backward_facing_step")]
    out: PathBuf,
    /// Write VTK frames every H/U.
    #[arg(long)]
    vtk: bool,
    /// Write a checkpoint (the run's state, to go on from with --restart) to this file.
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// Samples (of 0.25 h/U) between checkpoints.
    #[arg(long, default_value_t = 40)]
    checkpoint_every: usize,
    /// Go on from a checkpoint written by a run with the same arguments.
    #[arg(long)]
    restart: Option<PathBuf>,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("backward_facing_step", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let mut cfg = match args.re {
        Some(re) => step::Config::new(re),
        None => step::Config::paper(),
    };
    if args.full {
        cfg.n = if cfg.is_paper() { 9 } else { 20 };
        if cfg.is_paper() {
            cfg.t_end = 100.0;
            cfg.t_average = 50.0;
        }
    }
    if let Some(n) = args.n {
        cfg.n = n;
    }
    cfg.h_ratio = args.h_ratio.unwrap_or(cfg.h_ratio);
    cfg.regularise |= args.regularise;
    if args.regularise || args.continuity {
        cfg.summation = false;
    }
    if args.per_pair_wall {
        cfg.wall_viscosity = sphkit::WallViscosity::PerPair;
    }
    // SolverParams::validate refuses a negative or non-finite τ when the run is built.
    if let Some(tau) = args.summation_relaxation {
        if !cfg.summation {
            let why = "relaxes the summation density of the laminar mode's default scheme";
            return Err(SphError::param("summation_relaxation", tau, why));
        }
        cfg.summation_relaxation = tau;
    }
    cfg.inlet_lead = args.inlet_lead.unwrap_or(cfg.inlet_lead);
    cfg.background = args.background.unwrap_or(cfg.background);
    cfg.geometry.length = args.length.unwrap_or(cfg.geometry.length);
    if let Some(t) = args.t_end {
        (cfg.t_end, cfg.t_average) = (t, 0.5 * t);
    }
    if args.elastic_wall {
        cfg.elastic = Some(step::ElasticWall::paper_steel());
    }
    // step::build refuses the options of the other mode (Config::validate).
    let mut sim = step::build(&cfg)?;
    println!(
        "backward_facing_step: Re {}, {} particles ({} per step height, h = {} dx), {}, inlet {:.3} h before the step, downstream length {} h, ν = {:.2e}, c0 = {}, dt = {:.3e}, t_end = {} h/U (average from {})",
        cfg.re,
        sim.particles().len(),
        cfg.n,
        cfg.h_ratio,
        cfg.describe(),
        cfg.upstream(),
        cfg.geometry.length,
        cfg.nu(),
        cfg.c0(),
        sim.dt(),
        cfg.t_end,
        cfg.t_average
    );
    if cfg.elastic.is_some() {
        println!(
            "  the steel wall's P-wave speed sets the step: {:.0} steps for t_end (rigid walls: about {:.0})",
            cfg.t_end / sim.dt(),
            cfg.t_end / (0.25 * cfg.h_ratio * cfg.dx() / (cfg.c0() + 1.5 * cfg.u_max()))
        );
    }
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    let series = if args.vtk { Some(VtkSeries::new(&args.out, "step")?) } else { None };
    let bar = ProgressBar::new(cfg.t_end.ceil() as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} t = {pos}/{len} h/U [{elapsed_precise} / {eta}]").unwrap());
    let every = 0.25;
    let ck = sphkit::Resume {
        path: args.checkpoint.clone(),
        every: args.checkpoint_every,
        restart: args.restart.clone(),
        key: format!("vtk {} out {}", args.vtk, args.out.display()),
    };
    if let Some(path) = &args.restart {
        println!("  going on from the checkpoint {}", path.display());
    }
    // Samples taken and the VTK series: the caller's state, kept in the checkpoints.
    let (rec, _) = step::run_resumable(&cfg, &mut sim, every, &ck, (0u64, series), |sim, (k, series)| {
        bar.set_position(sim.time() as u64);
        *k += 1;
        if let Some(s) = series.as_mut() {
            if k.is_multiple_of((1.0 / every) as u64) {
                s.write(sim.particles(), sim.time())?;
            }
        }
        Ok(())
    })?;

    bar.finish_and_clear();
    let t = sim.timings();
    println!(
        "  {} steps{} in {:.1} s ({:.3e} particle-steps/s), {} fluid particles at the end",
        t.steps,
        if args.restart.is_some() { " since the restart" } else { "" },
        t.total.as_secs_f64(),
        t.particle_steps as f64 / t.total.as_secs_f64(),
        rec.fluid.last().map_or(0, |f| f.1)
    );
    if cfg.elastic.is_some() {
        let p = sim.particles();
        let moved = p
            .alive_indices()
            .filter(|&i| p.group()[i] == step::FREE_WALL)
            .map(|i| (p.pos()[i] - p.init_pos()[i]).norm())
            .fold(0.0, f64::max);
        println!("  largest displacement of the free wall layer: {moved:.3e} H ({:.3e} mm)", moved * step::PAPER_H_MM);
    }
    let xr = rec.wall.reattachment(3);
    let files: Vec<String> =
        step::write_outputs(&args.out, &cfg, &sim, &rec, xr)?.iter().map(|p| p.display().to_string()).collect();
    println!("  figures and CSV: {}", files.join(", "));

    let xr_text = xr.map_or("none".to_string(), |x| format!("{x:.3}"));
    let left = sim.fluid_outside(|x| !cfg.left_domain(x));
    let sealed = if left == 0 { String::new() } else { ": FAILED (fluid left the domain)".into() };
    if cfg.is_paper() {
        // The check: the flow separates at the step and reattaches inside the channel.
        let ok = xr.is_some() && left == 0;
        println!(
            "backward_facing_step: Re {}, Xr/H = {xr_text} (experiment 6.0), {left} fluid particles left the domain{}",
            cfg.re,
            if xr.is_some() { sealed } else { ": FAILED (no reattachment inside the channel)".into() }
        );
        return Ok(ok);
    }
    let reference = step::erturk(cfg.re);
    let close = match (xr, reference) {
        (Some(x), Some(r)) => (x / r - 1.0).abs() <= 0.10,
        _ => false,
    };
    let ok = close && left == 0;
    match reference {
        Some(r) => println!(
            "backward_facing_step: Re {}, Xr/h = {xr_text} (Erturk {r}), {left} fluid particles left the domain{}",
            cfg.re,
            if close { sealed } else { ": FAILED (bound 10 %)".into() }
        ),
        None => println!(
            "backward_facing_step: Re {}, Xr/h = {xr_text} (Erturk: not tabulated at this Re), {left} fluid particles left the domain{sealed}",
            cfg.re
        ),
    }
    Ok(ok)
}
