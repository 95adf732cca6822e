//! Steady shear-thinning blood flow in a 2D periodic channel and a 3D periodic pipe driven by a
//! body force: the SPH velocity profile against the exact one, for the Carreau fit of Cho & Kensey (1991) and the
//! regularised Casson law (HemeLB's constants), each through the Morris viscous term with each
//! particle's own viscosity of the step.
//!
//! Exact profile: the shear stress at distance `r` from the centre plane is `τ = ρ F r` (at
//! distance `r` from the pipe's axis `ρ F r/2`); the flow curve `μ(γ̇) γ̇ = τ` is inverted for
//! the shear rate, and the velocity is its integral from the wall. The body force is chosen so
//! that the wall shear rate is 100 1/s; the channel is 1 mm wide, the pipe 1 mm across.
//!
//! By default both laws run in both shapes. The pipe's particles are body-fitted: concentric
//! rings of fluid and wall, so that the wall is a smooth cylinder. Cut from the Cartesian
//! lattice instead (`--layout lattice`), its wall is a staircase, and at 12 across the Casson
//! pipe is 3.91 % off (the Carreau one 2.85 %), most of it from the first two rings beside the
//! wall; the rings take both to about 1.3 % (`docs/validation.md`).
//!
//! ```text
//! cargo run --release --example non_newtonian_channel [-- --model casson --n-across 24 --out out/nn]
//! ```

use std::fmt::Display;
use std::time::Instant;

use clap::Parser;
use plotters::style::{BLACK, RED};
use sphkit::output::Csv;
use sphkit::{Result, SphError};
use sphkit_cases::figures;
use sphkit_cases::shear_thinning::{self, Exact};
use sphkit_materials::{ShearViscosity, BLOOD_DENSITY};

/// Half width of the channel, radius of the pipe [m].
const R: f64 = 0.5e-3;
/// Wall shear rate of the exact solution [1/s].
const WALL_SHEAR_RATE: f64 = 100.0;

#[derive(Parser, Debug)]
#[command(about = "Steady shear-thinning blood flow in a periodic channel against the exact profile")]
struct Args {
    /// Viscosity law: carreau, casson, cross, power-law, or all (carreau and casson).
    #[arg(long, default_value = "all")]
    model: String,
    /// Fluid particles across the channel.
    #[arg(long, default_value_t = 24)]
    n_across: usize,
    /// Fluid particles across the pipe.
    #[arg(long, default_value_t = 12)]
    n_across_3d: usize,
    /// Only the 2D channel (2) or the 3D pipe (3); both by default.
    #[arg(long)]
    dim: Option<usize>,
    /// Simulated time [s]; the slowest viscous mode has decayed by e⁻⁸ or more by then.
    #[arg(long, default_value_t = 0.25)]
    t_end: f64,
    /// Largest acceptable error in the channel, % of the exact centreline velocity.
    #[arg(long, default_value_t = 1.0)]
    tolerance: f64,
    /// Largest acceptable error in the pipe, % of the exact centreline velocity.
    #[arg(long, default_value_t = 3.0)]
    tolerance_3d: f64,
    /// Folder for the profile CSV and figure.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Particles of the pipe: `rings` (body-fitted: concentric rings of fluid and wall, the
    /// wall a smooth cylinder) or `lattice` (cut from the Cartesian lattice, a staircase wall).
    #[arg(long, default_value = "rings")]
    layout: String,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("non_newtonian_channel", run(&args));
}

fn models(name: &str) -> Result<Vec<(&'static str, ShearViscosity)>> {
    let names: &[&'static str] = match name {
        "all" => &["carreau", "casson"],
        "carreau" => &["carreau"],
        "casson" => &["casson"],
        "cross" => &["cross"],
        "power-law" => &["power-law"],
        _ => {
            let known = "all, carreau, casson, cross, power-law".into();
            return Err(SphError::UnknownName { kind: "viscosity model".into(), name: name.into(), known });
        }
    };
    names.iter().map(|&n| Ok((n, ShearViscosity::blood_fit(n)?))).collect()
}

/// Runs one law in one shape; returns the largest profile error over the exact centreline
/// velocity and the number of fluid particles that left the vessel.
fn case<const D: usize>(
    name: &str,
    law: ShearViscosity,
    n_across: usize,
    t_end: f64,
    csv: &mut Option<Csv>,
    out: Option<&std::path::Path>,
    rings: bool,
) -> Result<(f64, usize)> {
    let shape = if D == 2 { "channel" } else { "pipe" };
    // The body force that makes the wall shear rate 100 1/s: τ_w = ρ F R (channel), ρ F R/2 (pipe).
    let tau_w = law.stress(WALL_SHEAR_RATE);
    let f = tau_w / (BLOOD_DENSITY * R * if D == 2 { 1.0 } else { 0.5 });
    let exact = Exact::new(&law, R, tau_w);
    let u_c = exact.centre();
    let dx = 2.0 * R / n_across as f64;
    let mut sim = shear_thinning::build::<D>(R, law, n_across, f, 20.0 * u_c, rings)?;
    println!(
        "{name} {shape}: {} m across, {n_across} particles, F = {f:.4} m/s², exact centreline {u_c:.5e} m/s, μ {:.4e} Pa·s at the wall, {:.4e} Pa·s at the centre",
        2.0 * R,
        law.mu(WALL_SHEAR_RATE),
        law.mu(0.0)
    );
    let start = Instant::now();
    let mut before = 0.0;
    for k in 1..=5 {
        sim.run_until(t_end * k as f64 / 5.0)?;
        let prof = shear_thinning::profile(&sim, R, dx, &exact);
        let centre = prof.last().unwrap().1;
        println!(
            "  t = {:.3} s  centreline {:.5e} m/s ({:+.3} % of exact; {:+.2e} since the last line)  [{} steps, {:.1} s]",
            sim.time(),
            centre,
            100.0 * (centre / u_c - 1.0),
            (centre - before) / u_c,
            sim.step_count(),
            start.elapsed().as_secs_f64()
        );
        before = centre;
    }
    let prof = shear_thinning::profile(&sim, R, dx, &exact);
    let err = prof.iter().map(|&(_, u, e, _)| (u - e).abs()).fold(0.0, f64::max) / u_c;
    let left = sim.fluid_outside(|x| shear_thinning::from_centre(x) < R + 0.5 * dx);
    println!(
        "  {name} {shape}: max profile error {:.3} % of the exact centreline velocity, {left} fluid particles left",
        100.0 * err
    );
    if let Some(file) = csv.as_mut() {
        for &(s, u, e, mu) in &prof {
            let mu_exact = law.mu(law.shear_rate_for_stress(tau_w * (1.0 - s / R)));
            file.row::<&dyn Display>(&[&name, &shape, &s, &u, &e, &mu, &mu_exact])?;
        }
    }
    if let Some(dir) = out {
        let curve: Vec<(f64, f64)> =
            (0..=200).map(|k| k as f64 * R / 200.0).map(|s| (s * 1e3, exact.at(s) * 1e3)).collect();
        let dots: Vec<(f64, f64)> = prof.iter().map(|&(s, u, _, _)| (s * 1e3, u * 1e3)).collect();
        figures::lines(
            &dir.join(format!("profile_{name}_{shape}.png")),
            &format!(
                "{name} blood, periodic {shape}{}, {n_across} across: steady profile",
                if D == 3 && rings { " (rings)" } else { "" }
            ),
            "distance from the wall [mm]",
            "u [mm/s]",
            &[("exact", curve, BLACK)],
            &[("SPH (bin mean)", dots, RED)],
        )?;
    }
    Ok((err, left))
}

fn run(args: &Args) -> Result<bool> {
    let mut ok = true;
    let mut summary = Vec::new();
    let header =
        ["model", "shape", "distance_from_wall_m", "u_sph_m_per_s", "u_exact_m_per_s", "mu_sph_pa_s", "mu_exact_pa_s"];
    let mut csv = match &args.out {
        Some(dir) => Some(Csv::create(dir.join("profiles.csv"), &header)?),
        None => None,
    };
    let out = args.out.as_deref();
    let rings = match args.layout.as_str() {
        "rings" => true,
        "lattice" => false,
        other => {
            return Err(SphError::UnknownName {
                kind: "pipe layout".into(),
                name: other.into(),
                known: "rings, lattice".into(),
            })
        }
    };
    for (name, law) in models(&args.model)? {
        if args.dim != Some(3) {
            let (err, left) = case::<2>(name, law, args.n_across, args.t_end, &mut csv, out, false)?;
            ok &= 100.0 * err <= args.tolerance && left == 0;
            summary.push(format!("{name} channel {:.2} %", 100.0 * err));
        }
        if args.dim != Some(2) {
            let (err, left) = case::<3>(name, law, args.n_across_3d, args.t_end, &mut csv, out, rings)?;
            ok &= 100.0 * err <= args.tolerance_3d && left == 0;
            summary.push(format!("{name} pipe {:.2} %", 100.0 * err));
        }
    }
    if let Some(f) = csv {
        f.finish()?;
    }
    println!(
        "non_newtonian_channel: max profile error {} of the exact centreline velocity at {} across (channel) and {} (pipe, {}) (reference exact steady profile of each law; tolerance {} % / {} %){}",
        summary.join(", "),
        args.n_across,
        args.n_across_3d,
        args.layout,
        args.tolerance,
        args.tolerance_3d,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
