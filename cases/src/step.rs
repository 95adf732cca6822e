//! Backward-facing step (validation.md section 3), used by the `backward_facing_step` example
//! and its coarse test: the laminar mode (Gartling 1990 geometry, Erturk 2008 data) and the
//! paper's Re = 5000 case (section 5.1).
//!
//! Non-dimensional: step height 1, mean inlet velocity `U = 1`. Laminar: inlet channel
//! `1 < y < 2` ending at the step edge `x = 0`, downstream channel `0 < y < 2`, parabolic inlet
//! profile through the lifecycle inlet 2 spacings before the step edge, `Re = U · 2h / ν`.
//! Paper: the inlet 4H before the step, channel 5H wide, uniform inlet, `Re = U H / ν`.
//! Killers at the outlet.

use sphkit::{
    GridAverage, LifeStatus, NearWallAverage, ParticleInit, Particles, Result, Resume, Simulation, SimulationBuilder,
    SolverParams, SphError, Vector,
};
use std::path::{Path, PathBuf};

use plotters::style::RGBColor;
use sphkit::output::Csv;
use sphkit_boundaries::profiles::{self, VelocityFn};

use crate::figures;
use sphkit_boundaries::{Inlet, Lifecycle, Outlet};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::{JaumannElastic, NewtonianFluid};

/// Wall (and mother) layers at h = dx: the quintic support is 3h.
pub const LAYERS: usize = 3;
/// Mean inlet velocity.
pub const U_MEAN: f64 = 1.0;

/// Erturk's (2008) primary reattachment length x_r/h at the tabulated Reynolds numbers.
pub const ERTURK: [(f64, f64); 10] = [
    (100.0, 2.922),
    (200.0, 4.982),
    (300.0, 6.761),
    (400.0, 8.237),
    (500.0, 9.420),
    (600.0, 10.349),
    (700.0, 11.129),
    (800.0, 11.834),
    (900.0, 12.494),
    (1000.0, 13.121),
];

/// Erturk's reattachment length at `re`, if tabulated.
pub fn erturk(re: f64) -> Option<f64> {
    ERTURK.iter().find(|(r, _)| (r - re).abs() < 1e-9).map(|&(_, x)| x)
}

/// Shape of the channel, in step heights: the inlet channel `[-upstream, 0] × [1, top]` ends at
/// the step edge `(0, 1)`; the downstream channel is `[0, length] × [0, top]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Length of the inlet channel before the step (0: the inlet is at the step edge).
    pub upstream: f64,
    /// Height of the downstream channel (the inlet channel is `top − 1` high).
    pub top: f64,
    /// Downstream length from the step.
    pub length: f64,
}

/// The inlet profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// Parabola over the inlet height with the mean velocity `U`.
    Parabolic,
    /// Uniform velocity `U`.
    Uniform,
}

/// The wall of the paper's case (section 5.1): steel, inner layer free, outer layers fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticWall {
    /// Wall density over the fluid's.
    pub density: f64,
    /// Young's modulus in units of `ρ U²`.
    pub youngs: f64,
    /// Poisson's ratio.
    pub poisson: f64,
}

impl ElasticWall {
    /// Steel of the paper (ρ = 7.83e-3 g/mm³, E = 2.07e11 Pa, ν = 0.3) against water-like fluid
    /// (ρ = 1e-3 g/mm³) at U = 16666 mm/s, i.e. ρU² = 2.78e5 Pa.
    pub fn paper_steel() -> Self {
        Self { density: 7.83, youngs: 2.07e11 / PAPER_RHO_U2, poisson: 0.3 }
    }
}

/// `ρ U²` of the paper's Re = 5000 case in Pa (ρ = 1000 kg/m³, U = 16.666 m/s).
pub const PAPER_RHO_U2: f64 = 1000.0 * 16.666 * 16.666;
/// Step height of the paper's case in mm.
pub const PAPER_H_MM: f64 = 3.0;
/// Mean inlet velocity of the paper's case in mm/s.
pub const PAPER_U_MM_S: f64 = 16666.0;

/// Set-up of a step run.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Reynolds number: `U · 2h / ν` in the laminar (Gartling) geometry, `U H / ν` in the
    /// paper's.
    pub re: f64,
    /// Particles across the step height.
    pub n: usize,
    /// Smoothing length over particle spacing (1 by default); the wall and mother layers
    /// grow with it so that they fill the kernel's support.
    pub h_ratio: f64,
    /// Channel shape.
    pub geometry: Geometry,
    /// Inlet profile.
    pub profile: Profile,
    /// Elastic wall (`None`: rigid walls of dummy particles).
    pub elastic: Option<ElasticWall>,
    /// δ-SPH density diffusion and particle shifting (and, at high Re, a little artificial
    /// viscosity) against the particle noise of a WCSPH shear layer.
    pub regularise: bool,
    /// The laminar scheme that keeps density and particle volume together: δ-SPH, particle
    /// shifting without its anti-clumping term, and the summation density for interior adults
    /// ([`sphkit::SummationDensity`]). Plain continuity density drifts: unshifted, the
    /// disordered particles carry too much drag (the Re 100 bubble shrinks to 2.4 h over
    /// 24–48 h/U, the Re 400 one stops at 4.3 h); shifted, the channel loses particles at
    /// ρ = 1 (2327 → 2259 adults in 24 h/U) and its flow runs 5 % fast.
    pub summation: bool,
    /// The wall velocity the viscous term sees (default: extrapolated). Per pair, the more
    /// accurate no-slip in plane Poiseuille flow, moved the laminar x_r/h without bringing it
    /// closer to Erturk's overall (measured with the scheme before the relaxed summation and the
    /// inlet lead): 3.143 at Re 100 (3.216 extrapolated), but 3.187 at 20 per h (3.059) and
    /// 4.539 at Re 200 (4.735).
    pub wall_viscosity: sphkit::WallViscosity,
    /// Particle shifting of the summation scheme (default: without the anti-clumping term).
    pub shifting: sphkit::ParticleShifting,
    /// Spacings of inlet channel added before the step for the inlet particles (laminar: 2,
    /// paper: 0). The new-borns carry the prescribed profile until they have travelled a
    /// spacing; with them in the first column past the step edge (0) the profile was held
    /// over `0 < x < 1.5 dx`, as if the step were that much longer, and x_r/h at Re 100 read
    /// 3.216 (3.379 with the relaxed summation) against 3.112 (3.136) when they are released
    /// half a spacing before the edge, as the reference's profile is prescribed at the edge.
    pub inlet_lead: f64,
    /// Relaxation time of the summation density in h/U ([`sphkit::SummationDensity::relaxation`];
    /// laminar default 0.1, 0 replaces it every step). Relaxed, the particle noise halves and
    /// x_r moves downstream at every Re (Re 400: about 7.3 against 6.35 once settled).
    pub summation_relaxation: f64,
    /// Background pressure (units ρU²), also held at the outlet, to keep the pressure positive
    /// behind the step. Off by default: it did not help here (Re 100: x_r/h 2.445 with 1 ρU²
    /// against 2.674 without; Re 400 with `regularise`: 6.401 against 6.547).
    pub background: f64,
    /// Sound speed over the mean inlet velocity: 15 by default (ten times the laminar
    /// centreline velocity; Mach 0.1 also for the faster jet over the recirculation at high Re).
    pub sound: f64,
    /// Births exactly a spacing apart ([`Inlet::with_spacing`]) instead of at the initial
    /// position up to a step's travel late.
    pub even_births: bool,
    /// Simulated time in units of h/U.
    pub t_end: f64,
    /// Start of the time average of the near-wall velocity.
    pub t_average: f64,
}

impl Config {
    /// The laminar mode at `re` (Gartling's geometry: expansion ratio 2, parabolic inlet at
    /// the step edge, its new-borns released half a spacing before it): 10 particles across
    /// the step, the downstream channel 4 reattachment lengths long (at least 12 h), two
    /// flow-throughs of it, averaged over the second half; the summation density relaxed over
    /// 0.1 h/U.
    pub fn new(re: f64) -> Self {
        let xr = erturk(re).unwrap_or(0.0135 * re + 1.6);
        let length = (4.0 * xr).max(12.0).ceil();
        Self {
            re,
            n: 10,
            h_ratio: 1.0,
            geometry: Geometry { upstream: 0.0, top: 2.0, length },
            profile: Profile::Parabolic,
            elastic: None,
            regularise: false,
            summation: true,
            wall_viscosity: sphkit::WallViscosity::Extrapolated,
            shifting: sphkit::ParticleShifting { r: 0.0, ..Default::default() },
            inlet_lead: 2.0,
            summation_relaxation: 0.1,
            background: 0.0,
            sound: 15.0,
            even_births: false,
            t_end: 2.0 * length,
            t_average: length,
        }
    }

    /// The paper's case (section 5.1): step length 4H before the step, channel 5H wide, 20H
    /// long in all, Re = U H / ν = 5000, uniform inlet; 8 particles per step height (the paper
    /// averages 7820 particles, about 9 per H), two flow-throughs, averaged over the second.
    pub fn paper() -> Self {
        Self {
            re: 5000.0,
            n: 8,
            h_ratio: 1.0,
            geometry: Geometry { upstream: 4.0, top: 5.0, length: 16.0 },
            profile: Profile::Uniform,
            elastic: None,
            regularise: true,
            summation: false,
            wall_viscosity: sphkit::WallViscosity::Extrapolated,
            shifting: sphkit::ParticleShifting { r: 0.0, ..Default::default() },
            inlet_lead: 0.0,
            summation_relaxation: 0.0,
            background: 0.0,
            sound: 15.0,
            even_births: false,
            t_end: 40.0,
            t_average: 20.0,
        }
    }

    /// Whether this is the paper's high-Reynolds set-up (Re defined on H, not on 2h).
    pub fn is_paper(&self) -> bool {
        matches!(self.profile, Profile::Uniform)
    }

    /// Particle spacing.
    pub fn dx(&self) -> f64 {
        1.0 / self.n as f64
    }

    /// Length of the inlet channel before the step as built: the geometry's plus the inlet lead.
    pub fn upstream(&self) -> f64 {
        self.geometry.upstream + self.inlet_lead * self.dx()
    }

    /// Wall and mother layers: enough to fill the quintic's support `3h`.
    pub fn layers(&self) -> usize {
        (LAYERS as f64 * self.h_ratio - 1e-9).ceil() as usize
    }

    /// Kinematic viscosity.
    pub fn nu(&self) -> f64 {
        let scale = if self.is_paper() { 1.0 } else { 2.0 };
        scale * U_MEAN / self.re
    }

    /// Largest inlet velocity.
    pub fn u_max(&self) -> f64 {
        match self.profile {
            Profile::Parabolic => 1.5 * U_MEAN,
            Profile::Uniform => U_MEAN,
        }
    }

    /// Sound speed: `sound` times the mean inlet velocity.
    pub fn c0(&self) -> f64 {
        self.sound * U_MEAN
    }

    /// Inlet velocity over `1 < y < top`.
    pub fn inlet_velocity(&self) -> VelocityFn<2> {
        let g = self.geometry;
        match self.profile {
            Profile::Parabolic => profiles::parabolic_channel(
                Vector::<2>::new(0.0, 0.5 * (1.0 + g.top)),
                Vector::<2>::x(),
                0.5 * (g.top - 1.0),
                1.5 * U_MEAN,
            )
            .expect("valid profile"),
            Profile::Uniform => std::sync::Arc::new(|_, _| Vector::<2>::new(U_MEAN, 0.0)),
        }
    }

    /// Whether `x` lies in the fluid domain, extended by `ext` past the inlet and the outlet.
    fn inside(&self, x: &Vector<2>, ext: f64) -> bool {
        let (g, up) = (self.geometry, self.upstream());
        let inlet = x[0] >= -up - ext && x[0] < 0.0 && x[1] > 1.0 && x[1] < g.top;
        let downstream = x[0] >= 0.0 && x[0] < g.length + ext && x[1] > 0.0 && x[1] < g.top;
        inlet || downstream
    }

    /// Distance from `x` to the fluid domain extended by `ext` at both ends.
    fn distance(&self, x: &Vector<2>, ext: f64) -> f64 {
        let (g, up) = (self.geometry, self.upstream());
        let rect = |lo: (f64, f64), hi: (f64, f64)| {
            let dx = (lo.0 - x[0]).max(x[0] - hi.0).max(0.0);
            let dy = (lo.1 - x[1]).max(x[1] - hi.1).max(0.0);
            (dx * dx + dy * dy).sqrt()
        };
        let a = if up > 0.0 || ext > 0.0 { rect((-up - ext, 1.0), (0.0, g.top)) } else { f64::INFINITY };
        a.min(rect((0.0, 0.0), (g.length + ext, g.top)))
    }

    /// Whether a fluid particle at `x` has left the fluid domain: past the first wall layer
    /// (half a spacing behind the wall face), or past the wall layers' ends at the inlet and
    /// the outlet.
    pub fn left_domain(&self, x: &Vector<2>) -> bool {
        self.distance(x, self.layers() as f64 * self.dx()) > 0.5 * self.dx()
    }
}

impl Config {
    /// Refuses options that belong to the other mode: the elastic wall to the paper's case,
    /// the per-pair wall no-slip and the inlet lead to the laminar one; and a smoothing length
    /// ratio that is not positive or an inlet lead that is negative.
    pub fn validate(&self) -> Result<()> {
        sphkit::error::check_positive("h_ratio", self.h_ratio)?;
        sphkit::error::check_non_negative("inlet_lead", self.inlet_lead)?;
        if self.is_paper() && self.wall_viscosity == sphkit::WallViscosity::PerPair {
            return Err(SphError::param(
                "per_pair_wall",
                1.0,
                "the per-pair wall no-slip is offered in the laminar mode",
            ));
        }
        if self.is_paper() && self.inlet_lead != 0.0 {
            return Err(SphError::param("inlet_lead", self.inlet_lead, "the inlet lead belongs to the laminar mode"));
        }
        if !self.is_paper() && self.elastic.is_some() {
            return Err(SphError::param("elastic_wall", 1.0, "the elastic wall belongs to the paper's Re 5000 case"));
        }
        Ok(())
    }

    /// The walls and the density scheme in words, for a run's first line.
    pub fn describe(&self) -> String {
        let walls = match (self.elastic, self.wall_viscosity) {
            (Some(_), _) => "elastic steel wall",
            (None, sphkit::WallViscosity::PerPair) => "rigid walls (per-pair no-slip)",
            (None, sphkit::WallViscosity::Extrapolated) => "rigid walls",
        };
        let scheme = if self.summation && self.summation_relaxation > 0.0 {
            format!("summation density in the interior relaxed over {} h/U, shifting, δ-SPH", self.summation_relaxation)
        } else if self.summation {
            "summation density in the interior, shifting, δ-SPH".to_string()
        } else if self.regularise {
            "continuity density, shifting, δ-SPH".to_string()
        } else {
            "continuity density".to_string()
        };
        format!("{walls}, {scheme}")
    }
}

/// Group of the free (inner) layer of an elastic wall: probes of the wall's motion.
pub const FREE_WALL: u32 = 2;
/// Group of the fixed layers of an elastic wall.
pub const FIXED_WALL: u32 = 3;

/// Builds the step: walls (bottom, top, step face), mothers and new-borns at the inlet,
/// killers at the outlet, and the channel filled with a velocity that carries the inlet's flow
/// rate (a channel filled at rest would freeze its first dying particles at zero velocity): the
/// inlet profile over the inlet channel, the developed parabola of the downstream channel after
/// the step.
pub fn build(cfg: &Config) -> Result<Simulation<2, QuinticSpline>> {
    cfg.validate()?;
    let dx = cfg.dx();
    let h = cfg.h_ratio * dx;
    let rho0 = 1.0;
    let m = rho0 * dx * dx;
    let g = cfg.geometry;
    let layers = cfg.layers();
    let ext = layers as f64 * dx;
    let cell = |v: f64| (v / dx).round() as i64;
    // No further than the wall layers past either end: a wall column across the channel
    // behind the killers would close the outlet.
    let (i0, i1) = (cell(-cfg.upstream()) - layers as i64, cell(g.length) + layers as i64);
    let (j0, j1) = (-(layers as i64) - 1, cell(g.top) + layers as i64 + 1);
    let velocity = cfg.inlet_velocity();
    let flow_rate = U_MEAN * (g.top - 1.0);
    let down_max = 1.5 * flow_rate / g.top;
    let x_in = -cfg.upstream();
    let mut inits = Vec::new();
    let h_m = Lifecycle::<2>::mother_h_for_spacing(dx, dx, 3.0);
    for i in i0..i1 {
        for j in j0..j1 {
            let x = Vector::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            if cfg.inside(&x, 0.0) {
                if x[0] < x_in + dx && x[1] > 1.0 {
                    inits.push(
                        ParticleInit::new(x, m, rho0, h)
                            .with_status(LifeStatus::NewBorn)
                            .with_velocity(velocity(&x, 0.0))
                            .with_group(0),
                    );
                } else {
                    let v = if x[0] < 0.0 {
                        velocity(&x, 0.0)
                    } else {
                        let s = 2.0 * x[1] / g.top - 1.0;
                        Vector::<2>::new(down_max * (1.0 - s * s), 0.0)
                    };
                    inits.push(ParticleInit::new(x, m, rho0, h).with_velocity(v));
                }
            } else if x[0] < x_in && x[0] > x_in - ext && x[1] > 1.0 && x[1] < g.top {
                // Mothers behind the new-borns; their h sets the birth spacing dx.
                inits.push(ParticleInit::new(x, m, rho0, h_m).with_status(LifeStatus::Mother).with_group(0));
            } else if !cfg.inside(&x, ext) {
                let d = cfg.distance(&x, ext);
                if d > ext {
                    continue;
                }
                let p = ParticleInit::new(x, m, rho0, h);
                // An elastic wall away from the inlet and the outlet (an adult solid touching
                // a killer would start dying); rigid dummy particles there.
                let elastic = cfg.elastic.filter(|_| x[0] > x_in + dx && x[0] < g.length - 2.0 * dx);
                inits.push(match elastic {
                    Some(w) => {
                        let fixed = d > dx;
                        let p = ParticleInit::new(x, w.density * dx * dx, w.density, h).with_material(1);
                        p.with_fixed(fixed).with_group(if fixed { FIXED_WALL } else { FREE_WALL })
                    }
                    None => p.with_status(LifeStatus::Wall),
                });
            }
        }
    }
    // Killers: one thin column at the outlet.
    for j in 0..cell(g.top) {
        let x = Vector::<2>::new(cell(g.length) as f64 * dx, (j as f64 + 0.5) * dx);
        inits.push(ParticleInit::new(x, m, rho0, 0.3 * dx).with_status(LifeStatus::Killer).with_group(1));
    }
    let lc = Lifecycle::new()
        .inlet(0, {
            let inlet = Inlet::new("inlet", velocity, rho0);
            if cfg.even_births {
                inlet.with_spacing(dx)
            } else {
                inlet
            }
        })
        .outlet(1, Outlet::new("outlet").with_pressure(cfg.background * rho0 * U_MEAN * U_MEAN));
    let u_max = cfg.u_max();
    let params = SolverParams { wall_viscosity: cfg.wall_viscosity, ..Default::default() };
    let mut terms = sphkit::Terms::default()
        .with(sphkit::WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(u_max * u_max), cutoff: 1.0 });
    if cfg.regularise {
        // The shear layer off the step edge scrambles the particles; the noise then acts as a
        // viscosity of its own. δ-SPH density diffusion and particle shifting keep the pressure
        // and the particle distribution smooth.
        terms = terms.with(sphkit::DensityDiffusion { delta: 0.1 }).with(sphkit::ParticleShifting::default());
    }
    if cfg.summation {
        // The anti-clumping repulsion is left out: with the summation density it scrambled
        // the Re 400 flow (centreline 1.1 against 0.75, no bubble left after 24 h/U).
        terms = terms.with(sphkit::DensityDiffusion { delta: 0.1 }).with(cfg.shifting);
        terms = terms.with(sphkit::SummationDensity { relaxation: cfg.summation_relaxation });
    }
    if cfg.is_paper() {
        // At Re = 5000 the physical viscosity no longer damps what is left of that noise.
        terms = terms.with(sphkit::ArtificialViscosity { alpha: 0.02, beta: 0.0 });
    }
    let mut b = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(
            NewtonianFluid::new(rho0, cfg.c0(), rho0 * cfg.nu())?
                .with_background_pressure(cfg.background * rho0 * U_MEAN * U_MEAN)?,
        )
        .boundary(lc)
        .params(params)
        .terms(terms);
    if let Some(w) = cfg.elastic {
        b = b.material(JaumannElastic::new(w.density, w.youngs, w.poisson)?);
    }
    b.build()
}

/// Time-averaged velocity along the lower wall behind the step: the fluid adults within one
/// spacing of it, in bins of one spacing from the step to the outlet.
pub fn wall_velocity(cfg: &Config) -> Result<NearWallAverage<2>> {
    let (x, y) = (Vector::<2>::new(1.0, 0.0), Vector::<2>::new(0.0, 1.0));
    NearWallAverage::new(Vector::<2>::zeros(), x, y, cfg.dx(), cfg.dx(), cfg.geometry.length)
}

/// Time-averaged velocity on square cells of `cell` step heights over the channel's bounding
/// box.
pub fn field_average(cfg: &Config, cell: f64) -> Result<GridAverage<2>> {
    let g = cfg.geometry;
    GridAverage::new(Vector::<2>::new(-cfg.upstream(), 0.0), Vector::<2>::new(g.length + cfg.upstream(), g.top), cell)
}

/// What a step run records.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Records {
    /// Time-averaged near-wall velocity.
    pub wall: NearWallAverage<2>,
    /// Time-averaged velocity field.
    pub field: GridAverage<2>,
    /// `(t, p)` at the step edge (the corner `(0, 1)`), every sample.
    pub edge_pressure: Vec<(f64, f64)>,
    /// `(t, fluid particles)` every sample.
    pub fluid: Vec<(f64, usize)>,
}

/// Runs `sim` to `cfg.t_end`, sampling every `every` (averages from `cfg.t_average` on);
/// `on_sample` sees the simulation at each sample time.
pub fn run(
    cfg: &Config,
    sim: &mut Simulation<2, QuinticSpline>,
    every: f64,
    mut on_sample: impl FnMut(&Simulation<2, QuinticSpline>) -> Result<()>,
) -> Result<Records> {
    Ok(run_resumable(cfg, sim, every, &Resume::default(), (), |sim, _| on_sample(sim))?.0)
}

/// [`run`] with checkpoints ([`Simulation::run_sampled`]): every `ck.every` samples the
/// simulation, the records so far and the caller's `user` state are written to `ck.path`; with
/// `ck.restart` the run goes on from such a file, written with the same `cfg`, `every` and key,
/// and ends bitwise as if it had never stopped. Returns the records and the caller's state.
pub fn run_resumable<U: serde::Serialize + serde::de::DeserializeOwned>(
    cfg: &Config,
    sim: &mut Simulation<2, QuinticSpline>,
    every: f64,
    ck: &Resume,
    user: U,
    mut on_sample: impl FnMut(&Simulation<2, QuinticSpline>, &mut U) -> Result<()>,
) -> Result<(Records, U)> {
    let rec = Records {
        wall: wall_velocity(cfg)?,
        field: field_average(cfg, 0.25)?,
        edge_pressure: Vec::new(),
        fluid: Vec::new(),
    };
    let samples = (cfg.t_end / every).round() as usize;
    let resume = Resume { key: format!("{cfg:?} every {every} {}", ck.key), ..ck.clone() };
    // Half a spacing into the fluid from the corner, on the bisector.
    let edge = Vector::<2>::new(0.5 * cfg.dx(), 1.0 - 0.5 * cfg.dx());
    let mut state = (rec, user);
    sim.run_sampled(every, samples, &resume, &mut state, |sim, _, (rec, user)| {
        let t = sim.time();
        if t >= cfg.t_average - 1e-9 {
            rec.wall.sample(sim);
            rec.field.sample(sim);
        }
        if let Some(p) = sim.probe_pressure(&edge) {
            rec.edge_pressure.push((t, p - cfg.background * U_MEAN * U_MEAN));
        }
        let p = sim.particles();
        rec.fluid
            .push((t, p.alive_indices().filter(|&i| p.status()[i].is_fluid_like() && p.material()[i] == 0).count()));
        on_sample(sim, user)
    })?;
    Ok(state)
}

/// Writes the step's figures and CSV to `out` and returns their paths: the time-averaged
/// near-wall velocity with the reattachment `xr` and the reference (`wall_velocity.png`,
/// `.csv`), the velocity along the flow (paper Fig. 10, `velocity_u.png`), the pressure relative
/// to the outlet (Fig. 14, `pressure.png`), the time-averaged velocity vectors (Fig. 12,
/// `velocity_vectors.png`) and the pressure at the step edge over time (Fig. 15,
/// `step_edge_pressure.png`, `.csv`, in the paper's units too for its case).
pub fn write_outputs(
    out: &Path,
    cfg: &Config,
    sim: &Simulation<2, QuinticSpline>,
    rec: &Records,
    xr: Option<f64>,
) -> Result<Vec<PathBuf>> {
    let g = cfg.geometry;
    let (xs, ys) = ((-cfg.upstream() - 0.5, g.length + 0.5), (-0.4, g.top + 0.4));
    let profile = rec.wall.profile();
    let mut csv = Csv::create(out.join("wall_velocity.csv"), &["x_over_h", "mean_u_over_U"])?;
    for (x, u) in &profile {
        csv.row(&[x, u])?;
    }
    let csv_path = csv.finish()?;
    let fig_wall = out.join("wall_velocity.png");
    let mut curves = vec![("u = 0", vec![(0.0, 0.0), (g.length, 0.0)], RGBColor(0, 0, 0))];
    let reference = if cfg.is_paper() { Some(6.0) } else { erturk(cfg.re) };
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
    let fig_u = out.join("velocity_u.png");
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
    let fig_p = out.join("pressure.png");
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
    let fig_v = out.join("velocity_vectors.png");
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
    let (t_unit, p_unit) = if cfg.is_paper() { (PAPER_H_MM / PAPER_U_MM_S, PAPER_RHO_U2) } else { (1.0, 1.0) };
    let mut csv = Csv::create(out.join("step_edge_pressure.csv"), &["t_over_H_per_U", "p_over_rho_U2", "t_s", "p_Pa"])?;
    for &(t, pr) in &rec.edge_pressure {
        csv.row(&[t, pr, t * t_unit, pr * p_unit])?;
    }
    let edge_csv = csv.finish()?;
    let fig_edge = out.join("step_edge_pressure.png");
    figures::lines(
        &fig_edge,
        "pressure at the step edge (relative to the outlet)",
        "t [H/U]",
        "p / (ρU²)",
        &[("SPH", rec.edge_pressure.clone(), RGBColor(200, 40, 40))],
        &[],
    )?;
    Ok(vec![fig_u, fig_v, fig_p, fig_edge, fig_wall, csv_path, edge_csv])
}
