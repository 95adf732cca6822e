//! Oscillating cantilever plate (Gray, Monaghan & Swift 2001; validation.md section 5), 2D.
//!
//! A plate of the Jaumann elastic solid, clamped over its first 0.06 m, starts with the
//! velocity of its first bending mode (tip speed V_f·c0). The tip's vertical displacement gives
//! the period and amplitude, compared with thin-plate theory (T = 0.254 s and 0.0231 m for
//! V_f = 0.01). Exits non-zero if the period is more than 5 % or the amplitude more than 10 %
//! off.
//!
//! ```text
//! cargo run --release --example oscillating_plate [-- --n 10 --out out/plate]
//! ```

use sphkit_cases::figures;
use sphkit_cases::plate;

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use sphkit::output::VtkSeries;
use sphkit::SphError;

#[derive(Parser, Debug)]
#[command(about = "Oscillating cantilever plate (Gray, Monaghan & Swift 2001)")]
struct Args {
    /// Particles across the plate thickness.
    #[arg(long, default_value_t = 10)]
    n: usize,
    /// A finer run (dx = H/16; the validation set-up's H/10 is the default).
    #[arg(long)]
    full: bool,
    /// Tip speed in units of the sound speed c0.
    #[arg(long, default_value_t = 0.01)]
    vf: f64,
    /// Simulated time in theory periods.
    #[arg(long, default_value_t = 1.6)]
    periods: f64,
    /// Smoothing length in units of dx.
    #[arg(long, default_value_t = 1.0)]
    h_factor: f64,
    /// Artificial stress strength ε (0 switches it off; hourglass control already keeps the
    /// plate free of the tensile instability).
    #[arg(long, default_value_t = 0.0)]
    epsilon: f64,
    /// Hourglass-control strength α (0 switches it off).
    #[arg(long, default_value_t = 5.0)]
    hourglass: f64,
    /// Artificial viscosity α (0 switches it off).
    #[arg(long, default_value_t = 0.0)]
    alpha: f64,
    /// Switch off the gradient correction.
    #[arg(long)]
    no_correction: bool,
    /// Folder for the tip history, the figure and (with --vtk) VTK frames.
    #[arg(long, default_value = "out/oscillating_plate")]
    out: PathBuf,
    /// Write VTK frames every 0.01 s.
    #[arg(long)]
    vtk: bool,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("oscillating_plate", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let mut cfg = plate::Config::new(if args.full { 16 } else { args.n });
    cfg.vf = args.vf;
    cfg.h_factor = args.h_factor;
    cfg.correction = !args.no_correction;
    cfg.artificial_stress = (args.epsilon > 0.0).then_some(args.epsilon);
    cfg.artificial_viscosity = (args.alpha > 0.0).then_some(args.alpha);
    cfg.hourglass = (args.hourglass > 0.0).then_some(args.hourglass);
    let (mut sim, m, tip) = plate::build(&cfg)?;
    let period = plate::theory_period(&m);
    let amplitude = cfg.vf * m.c0 * period / (2.0 * std::f64::consts::PI);
    let t_end = args.periods * period;
    println!(
        "oscillating_plate: {} particles ({} across), V_f = {}, h = {} dx, hourglass α = {}, artificial stress ε = {}, dt = {:.3e} s from the P-wave speed {:.2} m/s, {:.0} steps",
        sim.particles().len(),
        cfg.n,
        cfg.vf,
        cfg.h_factor,
        cfg.hourglass.unwrap_or(0.0),
        cfg.artificial_stress.unwrap_or(0.0),
        sim.dt(),
        m.longitudinal_wave_speed(),
        t_end / sim.dt()
    );
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "plate")?) } else { None };
    let bar = ProgressBar::new(1000);
    bar.set_style(ProgressStyle::with_template("{bar:40} t = {msg} s [{elapsed_precise} / {eta}]").unwrap());
    let mut next_frame = 0.0;
    let hist = plate::run(&mut sim, tip, t_end, |sim| {
        bar.set_position((1000.0 * sim.time() / t_end) as u64);
        bar.set_message(format!("{:.4}", sim.time()));
        if let Some(s) = series.as_mut() {
            if sim.time() >= next_frame {
                s.write(sim.particles(), sim.time())?;
                next_frame += 0.01;
            }
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let timings = sim.timings();
    println!(
        "  {} steps in {:.1} s ({:.3e} particle-steps/s)",
        timings.steps,
        timings.total.as_secs_f64(),
        timings.particle_steps as f64 / timings.total.as_secs_f64()
    );
    let csv_path = args.out.join("tip.csv");
    let mut csv =
        std::fs::File::create(&csv_path).map_err(|e| SphError::Output(format!("{}: {e}", csv_path.display())))?;
    let _ = writeln!(csv, "t,tip_displacement");
    for (t, y) in &hist.samples {
        let _ = writeln!(csv, "{t},{y}");
    }
    let crossings = hist.zero_crossings();
    println!("  tip zero crossings at t = {crossings:.4?} s");
    let sph_period = hist.period().unwrap_or(f64::NAN);
    let sph_amplitude = hist.amplitude();
    let theory: Vec<(f64, f64)> = (0..=400)
        .map(|k| k as f64 * t_end / 400.0)
        .map(|t| (t, amplitude * (2.0 * std::f64::consts::PI * t / period).sin()))
        .collect();
    let every = (hist.samples.len() / 2000).max(1);
    let sph: Vec<(f64, f64)> = hist.samples.iter().step_by(every).copied().collect();
    let fig = args.out.join("oscillating_plate.png");
    figures::lines(
        &fig,
        "cantilever plate: tip displacement",
        "t [s]",
        "tip displacement [m]",
        &[("thin-plate theory", theory, RGBColor(0, 0, 0))],
        &[("SPH", sph, RGBColor(200, 40, 40))],
    )?;
    let e_t = (sph_period / period - 1.0).abs();
    let e_a = (sph_amplitude / amplitude - 1.0).abs();
    let ok = e_t <= 0.05 && e_a <= 0.10;
    // A solid alone: no fluid that could leave a fluid domain (every fluid particle counts).
    let fluid = sim.fluid_outside(|_| false);
    println!("  figure {}, tip history {}", fig.display(), csv_path.display());
    println!(
        "oscillating_plate: period {sph_period:.4} s (theory {period:.3} s), amplitude {sph_amplitude:.4} m (theory {amplitude:.4} m), {fluid} fluid particles (a solid plate alone){}",
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
