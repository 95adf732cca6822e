//! 2D Taylor–Green vortex at Re = 100 in the unit periodic box: the decay of the velocity
//! amplitude against exp(−8π²t/Re) (validation.md section 4).
//!
//! ```text
//! cargo run --release --example taylor_green [-- --n 40 --t-end 1 --out out/tg]
//! ```

use sphkit_cases::taylor_green as case;

use clap::Parser;
use sphkit::output::VtkSeries;

#[derive(Parser, Debug)]
#[command(about = "2D Taylor-Green vortex, Re = 100")]
struct Args {
    /// Particles per side.
    #[arg(long, default_value_t = 40)]
    n: usize,
    /// End time.
    #[arg(long, default_value_t = 1.0)]
    t_end: f64,
    /// Background pressure in units of ρ0 U².
    #[arg(long, default_value_t = 0.0)]
    background: f64,
    /// δ-SPH coefficient (0: off).
    #[arg(long, default_value_t = 0.0)]
    delta: f64,
    /// Kernel: cubic, quintic, wendland or gaussian.
    #[arg(long, default_value = "quintic")]
    kernel: String,
    /// Smoothing length in units of dx.
    #[arg(long, default_value_t = 1.0)]
    h_factor: f64,
    /// Particle-shifting coefficient A (0: off).
    #[arg(long, default_value_t = 4.0)]
    shifting: f64,
    /// Folder for VTK frames.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Number of report intervals.
    #[arg(long, default_value_t = 10)]
    reports: usize,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("taylor_green", run(&args));
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let mut cfg = case::Config::new(args.n);
    cfg.background = args.background;
    cfg.delta = (args.delta > 0.0).then_some(args.delta);
    cfg.kernel = sphkit_kernels::AnyKernel::from_name(&args.kernel)?;
    cfg.h_factor = args.h_factor;
    cfg.shifting = (args.shifting > 0.0).then(|| sphkit::ParticleShifting { a: args.shifting, ..Default::default() });
    let mut sim = case::build(&cfg)?;
    let mut series = match &args.out {
        Some(d) => Some(VtkSeries::new(d, "taylor_green")?),
        None => None,
    };
    let mut worst: f64 = 0.0;
    for k in 0..=args.reports {
        let t = args.t_end * k as f64 / args.reports as f64;
        sim.run_until(t)?;
        let a = case::amplitude(&sim);
        let exact = case::decay(cfg.re, t);
        let err = (a - exact).abs() / exact;
        worst = worst.max(err);
        println!(
            "  t = {t:.3}  amplitude {a:.5}  exact {exact:.5}  error {:6.2} %  max|v| {:.4}",
            100.0 * err,
            case::max_speed(&sim)
        );
        if let Some(s) = series.as_mut() {
            s.write(sim.particles(), sim.time())?;
        }
    }
    // No walls: the fluid domain is the periodic box, into which every drift wraps.
    let pb = *sim.periodic();
    let left = sim.fluid_outside(|x| pb.wrap(*x) == *x);
    let ok = worst < 0.05 && left == 0;
    println!(
        "taylor_green: amplitude error {:.2} % at most up to t = {} (reference exp(-8 pi^2 t / Re), Re = 100; tolerance 5 %), {left} fluid particles left the periodic box{}",
        100.0 * worst,
        args.t_end,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
