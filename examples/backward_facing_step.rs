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

use sphkit_cases::figures;
use sphkit_cases::step;

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use sphkit::output::VtkSeries;
use sphkit::{LifeStatus, Simulation, SphError};
use sphkit_kernels::QuinticSpline;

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

fn out_err(path: &Path, e: impl std::fmt::Display) -> SphError {
    SphError::Output(format!("{}: {e}", path.display()))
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
    if let Some(r) = args.h_ratio {
        sphkit::error::check_positive("h_ratio", r)?;
        cfg.h_ratio = r;
    }
    cfg.regularise |= args.regularise;
    if args.regularise || args.continuity {
        cfg.summation = false;
    }
    if args.per_pair_wall {
        if cfg.is_paper() {
            return Err(SphError::param(
                "per_pair_wall",
                1.0,
                "the per-pair wall no-slip is offered in the laminar mode",
            ));
        }
        cfg.wall_viscosity = sphkit::WallViscosity::PerPair;
    }
    // SolverParams::validate refuses a negative or non-finite τ when the run is built.
    if let Some(tau) = args.summation_relaxation {
        if !cfg.summation {
            return Err(SphError::param(
                "summation_relaxation",
                tau,
                "relaxes the summation density of the laminar mode's default scheme",
            ));
        }
        cfg.summation_relaxation = tau;
    }
    if let Some(lead) = args.inlet_lead {
        sphkit::error::check_non_negative("inlet_lead", lead)?;
        if cfg.is_paper() {
            return Err(SphError::param("inlet_lead", lead, "the inlet lead belongs to the laminar mode"));
        }
        cfg.inlet_lead = lead;
    }
    if let Some(p) = args.background {
        cfg.background = p;
    }
    if let Some(l) = args.length {
        cfg.geometry.length = l;
    }
    if let Some(t) = args.t_end {
        cfg.t_end = t;
        cfg.t_average = 0.5 * t;
    }
    if args.elastic_wall {
        if !cfg.is_paper() {
            return Err(SphError::param("elastic_wall", 1.0, "the elastic wall belongs to the paper's Re 5000 case"));
        }
        cfg.elastic = Some(step::ElasticWall::paper_steel());
    }
    let mut sim = step::build(&cfg)?;
    let wall_kind = match (cfg.elastic, cfg.wall_viscosity) {
        (Some(_), _) => "elastic steel wall",
        (None, sphkit::WallViscosity::PerPair) => "rigid walls (per-pair no-slip)",
        (None, sphkit::WallViscosity::Extrapolated) => "rigid walls",
    };
    let scheme = if cfg.summation && cfg.summation_relaxation > 0.0 {
        format!("summation density in the interior relaxed over {} h/U, shifting, δ-SPH", cfg.summation_relaxation)
    } else if cfg.summation {
        "summation density in the interior, shifting, δ-SPH".to_string()
    } else if cfg.regularise {
        "continuity density, shifting, δ-SPH".to_string()
    } else {
        "continuity density".to_string()
    };
    println!(
        "backward_facing_step: Re {}, {} particles ({} per step height, h = {} dx), {wall_kind}, {scheme}, inlet {:.3} h before the step, downstream length {} h, ν = {:.2e}, c0 = {}, dt = {:.3e}, t_end = {} h/U (average from {})",
        cfg.re,
        sim.particles().len(),
        cfg.n,
        cfg.h_ratio,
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
    std::fs::create_dir_all(&args.out).map_err(|e| out_err(&args.out, e))?;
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
    figures_and_csv(args, &cfg, &sim, &rec, xr)?;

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

fn figures_and_csv(
    args: &Args,
    cfg: &step::Config,
    sim: &Simulation<2, QuinticSpline>,
    rec: &step::Records,
    xr: Option<f64>,
) -> sphkit::Result<()> {
    let g = cfg.geometry;
    let (xs, ys) = ((-cfg.upstream() - 0.5, g.length + 0.5), (-0.4, g.top + 0.4));
    let profile = rec.wall.profile();
    let csv_path = args.out.join("wall_velocity.csv");
    let mut csv = std::fs::File::create(&csv_path).map_err(|e| out_err(&csv_path, e))?;
    let _ = writeln!(csv, "x_over_h,mean_u_over_U");
    for (x, u) in &profile {
        let _ = writeln!(csv, "{x},{u}");
    }
    let fig_wall = args.out.join("wall_velocity.png");
    let mut curves = vec![("u = 0", vec![(0.0, 0.0), (g.length, 0.0)], RGBColor(0, 0, 0))];
    let reference = if cfg.is_paper() { Some(6.0) } else { step::erturk(cfg.re) };
    if let Some(x) = reference {
        let label = if cfg.is_paper() { "experiment Xr" } else { "Erturk x_r" };
        curves.push((label, vec![(x, -0.1), (x, 0.1)], RGBColor(40, 40, 200)));
    }
    if let Some(x) = xr {
        curves.push(("SPH x_r", vec![(x, -0.1), (x, 0.1)], RGBColor(200, 40, 40)));
    }
    figures::lines(
        &fig_wall,
        "near-wall velocity behind the step (time average)",
        "x / h",
        "u / U",
        &curves,
        &[("SPH, first particle row", profile, RGBColor(200, 40, 40))],
    )?;

    let p = sim.particles();
    let walls: Vec<(f64, f64, RGBColor)> = p
        .alive_indices()
        .filter(|&i| !p.status()[i].is_fluid_like() || p.material()[i] != 0)
        .map(|i| (p.pos()[i][0], p.pos()[i][1], figures::status_colour(p.status()[i])))
        .collect();
    let field = |value: &dyn Fn(usize) -> f64| -> Vec<(f64, f64, RGBColor)> {
        let mut pts = walls.clone();
        pts.extend(
            p.alive_indices()
                .filter(|&i| p.status()[i].is_fluid_like() && p.material()[i] == 0)
                .map(|i| (p.pos()[i][0], p.pos()[i][1], figures::ramp(value(i)))),
        );
        pts
    };
    // Paper Fig. 10: velocity along the flow.
    let u_scale = 1.5 * cfg.u_max();
    let fig_u = args.out.join("velocity_u.png");
    figures::scatter(
        &fig_u,
        &format!("velocity along the channel at t = {:.0} H/U", sim.time()),
        &figures::Frame::axes("x / H", "y / H").with_bar("u / U", -u_scale, u_scale),
        &field(&|i| p.vel()[i][0] / u_scale),
        xs,
        ys,
        (1600, 0),
        &[],
        2,
    )?;
    // Paper Fig. 14: pressure relative to the outlet (where it is the background pressure).
    let p_out = cfg.background;
    let p_scale = p
        .alive_indices()
        .filter(|&i| p.status()[i] == LifeStatus::Adult && p.material()[i] == 0)
        .map(|i| (p.p()[i] - p_out).abs())
        .fold(0.0, f64::max)
        .max(1e-12);
    let fig_p = args.out.join("pressure.png");
    figures::scatter(
        &fig_p,
        &format!("pressure relative to the outlet at t = {:.0} H/U", sim.time()),
        &figures::Frame::axes("x / H", "y / H").with_bar("(p − p_out) / ρU²", -p_scale, p_scale),
        &field(&|i| (p.p()[i] - p_out) / p_scale),
        xs,
        ys,
        (1600, 0),
        &[],
        2,
    )?;
    // Paper Fig. 12: the eddy, as time-averaged velocity vectors.
    let cells = rec.field.cells();
    let v_max = cells.iter().map(|c| c.1.norm()).fold(0.0, f64::max).max(1e-12);
    // Length ∝ √|v|, so that the slow eddy behind the step shows beside the fast jet.
    let arrows: Vec<_> = cells
        .iter()
        .filter(|(_, v)| v.norm() > 0.0)
        .map(|(c, v)| {
            let len = 0.9 * rec.field.cell() * (v.norm() / v_max).sqrt();
            ((c[0], c[1]), (v[0] / v.norm() * len, v[1] / v.norm() * len))
        })
        .collect();
    let fig_v = args.out.join("velocity_vectors.png");
    figures::arrows(
        &fig_v,
        &format!(
            "time-averaged velocity, t = {}–{} H/U (length ∝ √|v|, longest {v_max:.2} U)",
            cfg.t_average, cfg.t_end
        ),
        &figures::Frame::axes("x / H", "y / H"),
        &arrows,
        &walls,
        xs,
        ys,
        1600,
    )?;
    // Paper Fig. 15: pressure at the step edge over time.
    let edge_csv = args.out.join("step_edge_pressure.csv");
    let mut csv = std::fs::File::create(&edge_csv).map_err(|e| out_err(&edge_csv, e))?;
    let (t_unit, p_unit) =
        if cfg.is_paper() { (step::PAPER_H_MM / step::PAPER_U_MM_S, step::PAPER_RHO_U2) } else { (1.0, 1.0) };
    let _ = writeln!(csv, "t_over_H_per_U,p_over_rho_U2,t_s,p_Pa");
    for &(t, pr) in &rec.edge_pressure {
        let _ = writeln!(csv, "{t},{pr},{},{}", t * t_unit, pr * p_unit);
    }
    let fig_edge = args.out.join("step_edge_pressure.png");
    figures::lines(
        &fig_edge,
        "pressure at the step edge (relative to the outlet)",
        "t [H/U]",
        "p / (ρU²)",
        &[("SPH", rec.edge_pressure.clone(), RGBColor(200, 40, 40))],
        &[],
    )?;
    println!(
        "  figures {}, {}, {}, {}, {}; CSV {}, {}",
        fig_u.display(),
        fig_v.display(),
        fig_p.display(),
        fig_edge.display(),
        fig_wall.display(),
        csv_path.display(),
        edge_csv.display()
    );
    Ok(())
}
