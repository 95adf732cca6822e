//! Start-up of plane Poiseuille flow between fixed plates (Morris, Fox & Zhu 1997), 2D.
//!
//! Compares the SPH velocity profile with the series solution at t = 0.0225, 0.045, 0.1125,
//! 0.225 s and at steady state, and exits non-zero if the largest error exceeds the tolerance
//! (2 % of v0 by default).
//!
//! ```text
//! cargo run --release --example poiseuille [-- --n-across 40 --out out/poiseuille]
//! ```

use sphkit_cases::poiseuille as case;

use std::io::Write;
use std::time::Instant;

use clap::Parser;
use sphkit::output::VtkSeries;
use sphkit_kernels::AnyKernel;

#[derive(Parser, Debug)]
#[command(about = "Start-up of plane Poiseuille flow (Morris et al. 1997)")]
struct Args {
    /// Fluid particles across the channel.
    #[arg(long, default_value_t = 40)]
    n_across: usize,
    /// The paper-size run (80 particles across).
    #[arg(long)]
    full: bool,
    /// Kernel: cubic, quintic, wendland or gaussian.
    #[arg(long, default_value = "quintic")]
    kernel: String,
    /// Smoothing length in units of dx (default: the kernel's own, `AnyKernel::h_factor`).
    #[arg(long)]
    h_factor: Option<f64>,
    /// Folder for VTK frames and the profile CSV.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Largest acceptable error in % of v0.
    #[arg(long, default_value_t = 2.0)]
    tolerance: f64,
    /// Walls show each fluid particle its own mirror image in the viscous term
    /// ([`sphkit::WallViscosity::PerPair`]) instead of the extrapolated wall velocity.
    #[arg(long)]
    per_pair_wall: bool,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("poiseuille", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let kernel = AnyKernel::from_name(&args.kernel)?;
    let mut cfg = case::Config::new(if args.full { 80 } else { args.n_across });
    cfg.kernel = kernel;
    cfg.h_factor = args.h_factor.unwrap_or(kernel.h_factor());
    if args.per_pair_wall {
        cfg.wall_viscosity = sphkit::WallViscosity::PerPair;
    }
    let mut series = match &args.out {
        Some(dir) => Some(VtkSeries::new(dir, "poiseuille")?),
        None => None,
    };
    let mut csv = match &args.out {
        Some(dir) => {
            let path = dir.join("profiles.csv");
            let mut f = std::fs::File::create(&path)
                .map_err(|e| sphkit::SphError::Output(format!("{}: {e}", path.display())))?;
            let _ = writeln!(f, "t_compare,t_sim,y,v_sph,v_exact");
            Some(f)
        }
        None => None,
    };
    println!(
        "poiseuille: L = {} m, {} particles across, kernel {:?}, h = {} dx, wall viscosity {:?}, v0 = {:.3e} m/s",
        case::L,
        cfg.n_across,
        cfg.kernel,
        cfg.h_factor,
        cfg.wall_viscosity,
        case::V0
    );
    let start = Instant::now();
    let mut left = 0;
    let results = case::run(&cfg, |sim, c| {
        left = sim.fluid_outside(|x| cfg.in_channel(x)).max(left);
        let label = if c.t.is_finite() { format!("t = {:.4} s", c.t) } else { format!("steady (t = {} s)", c.t_sim) };
        println!(
            "  {label:<22} max error {:6.3} % of v0   centreline {:.4e} (exact {:.4e})  [{} steps, {:.1} s]",
            100.0 * c.error,
            c.profile[c.profile.len() / 2].1,
            case::analytic(c.profile[c.profile.len() / 2].0, c.t),
            sim.step_count(),
            start.elapsed().as_secs_f64()
        );
        if let Some(s) = series.as_mut() {
            s.write(sim.particles(), sim.time())?;
        }
        if let Some(f) = csv.as_mut() {
            for &(y, v) in &c.profile {
                let _ = writeln!(f, "{},{},{y},{v},{}", c.t, c.t_sim, case::analytic(y, c.t));
            }
        }
        Ok(())
    })?;
    let worst = results.iter().map(|c| c.error).fold(0.0, f64::max) * 100.0;
    let ok = worst <= args.tolerance && left == 0;
    println!(
        "poiseuille: max error {worst:.2} % of v0 (reference Morris, Fox & Zhu 1997 series solution; tolerance {} %), {left} fluid particles left the channel{}",
        args.tolerance,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
