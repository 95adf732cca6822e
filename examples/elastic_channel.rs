//! Fluid driven through a 2D channel whose walls are layers of the Jaumann elastic solid, the
//! outer layers fixed, the inner ones free (fluid–structure interaction through the SPH momentum
//! equation, with the Lennard-Jones wall force of Monaghan 1994).
//!
//! Non-dimensional: width W = 1, periodic length 1, ρ = 1, ν = 0.1, c0 = 10, body force for a
//! centreline velocity of 1, fluid background pressure p_b = 2. The free part of each wall, of
//! thickness t, sits on its fixed outer layers: under the fluid pressure p it is compressed in
//! uniaxial strain, so its inner face moves out by `δ = p t / M` with the constrained modulus
//! `M = K + 4G/3` (the thin-layer theory of a wall on a rigid backing). Checks that the measured
//! deflection is of that order (within a factor 2), that no fluid particle crosses the wall and
//! that the flow stays near the Poiseuille profile. `--rigid` runs the same case with rigid
//! (Adami) walls for comparison.
//!
//! ```text
//! cargo run --release --example elastic_channel [-- --youngs 30 --out out/elastic_channel --vtk]
//! ```

use sphkit_cases::elastic_channel as case;

use sphkit_cases::figures;

use std::path::PathBuf;

use case::{Config, C0, FLUID, LENGTH, P_B, U_MAX, W};
use clap::Parser;
use plotters::style::RGBColor;
use sphkit::output::VtkSeries;
use sphkit::SphError;

#[derive(Parser, Debug)]
#[command(about = "Channel flow between elastic walls (fluid–structure interaction)")]
struct Args {
    /// Fluid particles across the channel.
    #[arg(long, default_value_t = 20)]
    n_across: usize,
    /// The larger run (40 across).
    #[arg(long)]
    full: bool,
    /// Young's modulus of the wall.
    #[arg(long, default_value_t = 30.0)]
    youngs: f64,
    /// Poisson's ratio of the wall.
    #[arg(long, default_value_t = 0.3)]
    poisson: f64,
    /// Free (inner) wall layers.
    #[arg(long, default_value_t = 4)]
    free_layers: usize,
    /// Fixed (outer) wall layers.
    #[arg(long, default_value_t = 3)]
    fixed_layers: usize,
    /// Rigid (Adami) walls instead of elastic ones.
    #[arg(long)]
    rigid: bool,
    /// Simulated time.
    #[arg(long, default_value_t = 3.0)]
    t_end: f64,
    /// Folder for the figure and (with --vtk) VTK frames.
    #[arg(long, default_value = "out/elastic_channel")]
    out: PathBuf,
    /// Write VTK frames every 0.1.
    #[arg(long)]
    vtk: bool,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("elastic_channel", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let cfg = Config {
        n_across: if args.full { 40 } else { args.n_across },
        youngs: args.youngs,
        poisson: args.poisson,
        free_layers: args.free_layers,
        fixed_layers: args.fixed_layers,
        rigid: args.rigid,
    };
    let (probe, wall) = case::build(&cfg)?;
    let c_wall = wall.longitudinal_wave_speed();
    println!(
        "elastic_channel: {} particles, {} across, {} walls ({} free + {} fixed layers), dt = {:.3e}",
        probe.particles().len(),
        cfg.n_across,
        if cfg.rigid { "rigid" } else { "elastic" },
        cfg.free_layers,
        cfg.fixed_layers,
        probe.dt()
    );
    if !cfg.rigid {
        println!("  wall: E = {}, ν = {}, P-wave speed {c_wall:.2} (fluid c0 = {C0})", cfg.youngs, cfg.poisson);
        if c_wall > C0 {
            println!(
                "  the wall's P-wave speed sets the time step, {:.1}× smaller than the fluid alone needs; --rigid runs the same case with rigid walls",
                c_wall / C0
            );
        }
    }
    drop(probe);
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "elastic_channel")?) } else { None };
    let mut next_frame = 0.0;
    let (sim, out) = case::run(&cfg, args.t_end, |sim| {
        if let Some(s) = series.as_mut() {
            if sim.time() >= next_frame {
                s.write(sim.particles(), sim.time())?;
                next_frame += 0.1;
            }
        }
        Ok(())
    })?;
    let p = sim.particles();
    let pts: Vec<(f64, f64, RGBColor)> = p
        .alive_indices()
        .map(|i| {
            let x = p.pos()[i];
            let colour = if p.group()[i] == FLUID {
                RGBColor(170, 170, 170)
            } else {
                figures::ramp((p.stress()[i][(1, 1)] - p.p()[i]) / P_B)
            };
            (x[0], x[1], colour)
        })
        .collect();
    let fig = args.out.join("elastic_channel.png");
    let extent = 0.5 * W + (cfg.free_layers + cfg.fixed_layers + 1) as f64 * cfg.dx();
    figures::scatter(
        &fig,
        "wall stress σ_yy (blue: compression, red: tension), fluid grey",
        &figures::Frame::axes("x / W", "y / W").with_bar("σ_yy / p_b", -1.0, 1.0),
        &pts,
        (0.0, LENGTH),
        (-extent, extent),
        (700, 0),
        &[("fluid", RGBColor(170, 170, 170))],
        3,
    )?;
    println!(
        "  figure {}{}",
        fig.display(),
        if args.vtk { format!(", VTK frames in {}", args.out.display()) } else { String::new() }
    );
    let u_err = (out.u_centre / U_MAX - 1.0).abs();
    if cfg.rigid {
        let ok = out.crossed == 0 && u_err < 0.1;
        println!(
            "elastic_channel: figure {} (reference Poiseuille): rigid walls, centreline velocity {:.3} (Poiseuille {U_MAX}), {} fluid particles through a wall{}",
            fig.display(),
            out.u_centre,
            out.crossed,
            if ok { "" } else { ": FAILED" }
        );
        return Ok(ok);
    }
    let ratio = out.deflection / out.theory;
    println!(
        "  wall pressure {:.3}: inner-face deflection {:.3e} ({:.2} dx)",
        out.wall_pressure,
        out.deflection,
        out.deflection / cfg.dx()
    );
    let ok = out.crossed == 0 && (0.5..=2.0).contains(&ratio) && u_err < 0.1;
    println!(
        "elastic_channel: figure {} (reference thin-layer theory p t / M): deflection {:.3e} (theory {:.3e}, ratio {ratio:.2}), centreline velocity {:.3} (Poiseuille {U_MAX}), {} fluid particles through the wall{}",
        fig.display(),
        out.deflection,
        out.theory,
        out.u_centre,
        out.crossed,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
