//! Library use with your own traits: a kernel, a material and a boundary written here, outside
//! sphkit, as a user's crate would write them, and driven through the public API only.
//!
//! The case is the start-up of plane Couette flow (Morris, Fox & Zhu 1997, section 4.2): fluid at
//! rest between two plates a distance `H` apart; at `t = 0` the upper plate (the lid) starts
//! sliding at `U`. The velocity profile is compared with the series solution
//! `u(y, t) = U y/H + Σ_n 2U (−1)ⁿ/(nπ) sin(nπ y/H) exp(−n²π² ν t/H²)` at four times and at
//! steady state.
//!
//! * The kernel, [`WendlandC4`], implements [`Kernel`]: support, value and radial derivative
//!   (and the cheaper `(dW/dr)/r` the pair sums take). Its normalisation is checked below on the
//!   lattice, as a new kernel should be.
//! * The material, [`LinearFluid`], implements [`Material`]: a Newtonian fluid with the linear
//!   equation of state. Its constant viscosity goes through the pairwise Morris term; a
//!   shear-thinning fluid would return `true` from `variable_viscosity` and compute `μ` from the
//!   [`LocalFlow`] it is handed (see `sphkit_materials::GeneralisedNewtonian`).
//! * The boundary, [`Lid`], implements [`Boundary`]: it prescribes the lid's wall particles'
//!   velocity.
//!
//! **How a wall moves.** A wall particle shows the fluid its own velocity: the no-slip dummy
//! velocity of Adami et al. (2012) is `2 v_w − ṽ_f`, so setting `v_w` (in [`Boundary::prescribe`],
//! which the solver calls after every velocity update) makes a moving wall. A wall that slides
//! along itself, like this lid, need not move its particles. One that moves normal to itself (a
//! piston) must: `sphkit_boundaries::MovingWall::translating` moves them with the fluid's
//! midpoint drift and gives them an acceleration, which the wall pressure takes as the inertial
//! force `g − a_w` (`tests/moving_wall.rs` checks both).
//!
//! ```text
//! cargo run --release --example custom_traits [-- --n-across 24 --out out/custom_traits]
//! ```

use std::f64::consts::PI;

use clap::Parser;
use plotters::style::{BLACK, RED};
use sphkit::output::Csv;
use sphkit::{
    Boundary, Kernel, LocalFlow, Material, MaterialKind, Particles, Result, Simulation, SimulationBuilder, SphError,
    Vector,
};
use sphkit_boundaries::Periodic;
use sphkit_cases::couette::{self, H, NU, RHO0, U};
use sphkit_cases::figures;

/// The Wendland C4 kernel in 2D (Wendland 1995; Dehnen & Aly 2012), support `2h`:
/// `W = 9/(4π h²) (1 − q/2)⁶ (35q²/12 + 3q + 1)`, `q = r/h`.
#[derive(Debug, Clone, Copy)]
struct WendlandC4;

impl WendlandC4 {
    const ALPHA: f64 = 9.0 / (4.0 * PI);
}

impl Kernel<2> for WendlandC4 {
    fn support(&self) -> f64 {
        2.0
    }

    fn w(&self, r: f64, h: f64) -> f64 {
        let q = r / h;
        if q >= 2.0 {
            return 0.0;
        }
        Self::ALPHA / (h * h) * (1.0 - 0.5 * q).powi(6) * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    }

    fn dw_dr(&self, r: f64, h: f64) -> f64 {
        r * self.gradient_factor(r, h)
    }

    // dW/dq = −(14/3) q (1 − q/2)⁵ (1 + 5q/2): the factor q cancels the division by r.
    fn gradient_factor(&self, r: f64, h: f64) -> f64 {
        let q = r / h;
        if q >= 2.0 {
            return 0.0;
        }
        -Self::ALPHA / (h * h * h * h) * 14.0 / 3.0 * (1.0 - 0.5 * q).powi(5) * (1.0 + 2.5 * q)
    }
}

/// A Newtonian fluid with the linear equation of state `p = c0² (ρ − ρ0)`.
#[derive(Debug, Clone, Copy)]
struct LinearFluid {
    rho0: f64,
    c0: f64,
    mu: f64,
}

impl Material<2> for LinearFluid {
    fn name(&self) -> &str {
        "linear fluid (user)"
    }

    fn validate(&self) -> Result<()> {
        for (name, v) in [("rho0", self.rho0), ("c0", self.c0), ("mu", self.mu)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SphError::param(name, v, "must be finite and > 0"));
            }
        }
        Ok(())
    }

    fn rest_density(&self) -> f64 {
        self.rho0
    }

    fn sound_speed(&self) -> f64 {
        self.c0
    }

    fn pressure(&self, rho: f64) -> f64 {
        self.c0 * self.c0 * (rho - self.rho0)
    }

    fn density(&self, p: f64) -> f64 {
        self.rho0 + p / (self.c0 * self.c0)
    }

    fn kind(&self) -> MaterialKind {
        MaterialKind::Fluid
    }

    fn pairwise_viscosity(&self, _flow: &LocalFlow<2>) -> f64 {
        self.mu
    }

    fn kinematic_viscosity(&self) -> f64 {
        self.mu / self.rho0
    }
}

/// The lid: the wall particles of one group slide along themselves at speed `U` in x from
/// `t = 0`.
#[derive(Debug, Clone, Copy)]
struct Lid {
    group: u32,
    speed: f64,
}

impl Boundary<2> for Lid {
    fn name(&self) -> &str {
        "lid"
    }

    fn validate(&self, particles: &Particles<2>, _support: f64) -> Result<()> {
        let lid = particles.alive_indices().filter(|&i| particles.group()[i] == self.group).count();
        if lid == 0 {
            return Err(SphError::IncompatibleBoundary {
                boundary: "lid".into(),
                reason: format!("no particle carries group {}", self.group),
            });
        }
        Ok(())
    }

    fn prescribe(&mut self, particles: &mut Particles<2>, _time: f64) {
        for i in 0..particles.len() {
            if particles.alive()[i] && particles.group()[i] == self.group {
                particles.vel_mut()[i] = Vector::<2>::new(self.speed, 0.0);
            }
        }
    }

    // A checkpoint is restored only into a run with the same lid.
    fn fingerprint(&self, _particles: &Particles<2>) -> Vec<(String, Vec<u8>)> {
        vec![("lid".into(), [self.group.to_le_bytes().as_slice(), &self.speed.to_le_bytes()].concat())]
    }
}

#[derive(Parser, Debug)]
#[command(about = "Couette start-up with a user kernel (Wendland C4), material and moving-lid boundary")]
struct Args {
    /// Fluid particles across the gap.
    #[arg(long, default_value_t = 24)]
    n_across: usize,
    /// Smoothing length in units of dx.
    #[arg(long, default_value_t = 1.5)]
    h_factor: f64,
    /// Folder for the profile CSV and figure.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Largest acceptable error in % of U.
    #[arg(long, default_value_t = 0.5)]
    tolerance: f64,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("custom_traits", run(&args));
}

/// The Couette set-up (`sphkit_cases::couette`) with the user's kernel, material and lid.
fn build(n: usize, h_factor: f64) -> Result<Simulation<2, WendlandC4>> {
    let lx = 16.0 * H / n as f64;
    SimulationBuilder::new(couette::particles(n, h_factor, 2.0)?, WendlandC4)
        .material(LinearFluid { rho0: RHO0, c0: 0.01, mu: RHO0 * NU })
        .boundary(Periodic::along(0, 0.0, lx)?)
        .boundary(Lid { group: couette::LID, speed: U })
        .build()
}

fn run(args: &Args) -> Result<bool> {
    let (n, dx) = (args.n_across, H / args.n_across as f64);
    // A new kernel's first check: its lattice sum Σ W dx² is 1 (to the kernel's own
    // discretisation error at this h).
    let h = args.h_factor * dx;
    let sum: f64 = (-6i32..=6)
        .flat_map(|a| (-6i32..=6).map(move |b| (a as f64, b as f64)))
        .map(|(a, b)| WendlandC4.w((a * a + b * b).sqrt() * dx, h) * dx * dx)
        .sum();
    println!(
        "custom_traits: Couette start-up, {n} across, user kernel Wendland C4 at h = {} dx (lattice sum of W {sum:.5}), \
         user material, user lid at U = {U:.2e} m/s",
        args.h_factor
    );
    let mut sim = build(n, args.h_factor)?;
    let mut csv = match &args.out {
        Some(dir) => Some(Csv::create(dir.join("profiles.csv"), &["t", "y", "u_sph", "u_exact"])?),
        None => None,
    };
    let (mut worst, mut curves, mut dots) = (0.0f64, Vec::new(), Vec::new());
    for t in [0.0225, 0.045, 0.1125, 0.225, f64::INFINITY] {
        sim.run_until(if t.is_finite() { t } else { 1.5 })?;
        let prof = couette::profile(&sim, n);
        let err = prof.iter().map(|&(y, u)| (u - couette::exact(y, t)).abs()).fold(0.0, f64::max) / U;
        worst = worst.max(err);
        let label = if t.is_finite() { format!("t = {t} s") } else { format!("steady (t = {} s)", sim.time()) };
        println!("  {label:<20} max error {:.3} % of U  [{} steps]", 100.0 * err, sim.step_count());
        if let Some(f) = csv.as_mut() {
            for &(y, u) in &prof {
                f.row(&[t, y, u, couette::exact(y, t)])?;
            }
        }
        curves.push(
            (0..=100).map(|k| k as f64 * H / 100.0).map(|y| (couette::exact(y, t) / U, y / H)).collect::<Vec<_>>(),
        );
        dots.extend(prof.iter().map(|&(y, u)| (u / U, y / H)));
    }
    if let Some(f) = csv {
        f.finish()?;
    }
    if let Some(dir) = &args.out {
        let curves: Vec<_> = curves
            .into_iter()
            .enumerate()
            .map(|(k, c)| (if k == 0 { "series solution" } else { "" }, c, BLACK))
            .collect();
        figures::lines(
            &dir.join("profiles.png"),
            &format!("Couette start-up, {n} across: t = 0.0225, 0.045, 0.1125, 0.225 s and steady"),
            "u / U (lid speed)",
            "y / H (gap)",
            &curves,
            &[("SPH (row mean)", dots, RED)],
        )?;
    }
    let ok = 100.0 * worst <= args.tolerance;
    println!(
        "custom_traits: max error {:.2} % of U (reference Morris, Fox & Zhu 1997 Couette series solution; tolerance {} %){}",
        100.0 * worst,
        args.tolerance,
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
