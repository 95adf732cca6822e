//! An idealised carotid bifurcation (validation.md section 6), generated in code: the common
//! carotid (CCA) along +z splits into the internal carotid (ICA, with its sinus bulb, tapering
//! distally) and the external carotid (ECA) in the x–z plane, at angles to the CCA axis that
//! make the two outlets non-parallel. Units: mm, s, g (so pressures come out in Pa).
//!
//! The vessel is a union of tapered tubes around centreline segments; rigid walls of three
//! dummy-particle layers (the kernel's support), mothers behind the CCA inlet, new-borns on its
//! first layer with a Womersley profile, killers on both outlet discs. Starts empty.

#![allow(dead_code)]

use sphkit::geometry::lattice;
use sphkit::{LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::profiles::{VelocityFn, Womersley, WomersleyGeometry};
use sphkit_boundaries::{Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

/// Blood density (g/mm³).
pub const RHO: f64 = 1.05e-3;
/// Blood dynamic viscosity (g/(mm·s)).
pub const MU: f64 = 3.675e-3;
/// Heartbeat (s).
pub const BEAT: f64 = 0.8;
/// Systole: the inlet's peak (s into the beat).
pub const SYSTOLE: f64 = 0.1;
/// Peak centreline velocity at the inlet (mm/s).
pub const PEAK: f64 = 327.0;
/// Womersley number of the inlet profile (Ponzini et al., as in the paper).
pub const ALPHA: f64 = 4.7;
/// Pulsatile part of the inlet flow over its mean (the inlet profile must not reverse: the
/// lifecycle inlet only lets fluid in).
pub const PULSE: f64 = 0.5;
/// CCA radius (inner diameter 6.82 mm).
pub const R_CCA: f64 = 3.41;
/// CCA length before the bifurcation.
pub const L_CCA: f64 = 20.0;
/// Sound speed (mm/s): ten times the fastest expected velocity (the distal ICA, ~1.35 × the
/// inlet peak).
pub const C0: f64 = 4400.0;
/// Wall layers (quintic support 3h, h = dx).
pub const LAYERS: f64 = 3.0;

/// A centreline segment with linearly varying radius.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    /// Start point.
    pub a: Vector<3>,
    /// End point.
    pub b: Vector<3>,
    /// Radius at `a`.
    pub ra: f64,
    /// Radius at `b`.
    pub rb: f64,
}

impl Segment {
    /// Distance of `x` from the segment's axis (clamped to the segment) minus the local
    /// radius: negative inside the tube.
    pub fn signed_distance(&self, x: &Vector<3>) -> f64 {
        let d = self.b - self.a;
        let t = ((x - self.a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        (x - (self.a + d * t)).norm() - (self.ra + (self.rb - self.ra) * t)
    }
}

/// One outlet: end point, outward axis and radius.
#[derive(Debug, Clone, Copy)]
pub struct Opening {
    /// Centre of the cap.
    pub centre: Vector<3>,
    /// Unit normal, pointing out of the vessel.
    pub normal: Vector<3>,
    /// Radius of the cap.
    pub radius: f64,
}

/// The idealised geometry.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Tube segments (CCA, then ICA, then ECA).
    pub segments: Vec<Segment>,
    /// The inlet cap (normal −z).
    pub inlet: Opening,
    /// Outlet caps: ICA, ECA.
    pub outlets: [Opening; 2],
    /// Apex of the flow divider, where the ICA and ECA walls meet (probe of the bifurcation
    /// pressure, paper Fig. 25).
    pub apex: Vector<3>,
}

/// Unit vector at `deg` degrees from +z towards +x (in the x–z plane).
fn tilt(deg: f64) -> Vector<3> {
    let a = deg.to_radians();
    Vector::<3>::new(a.sin(), 0.0, a.cos())
}

impl Geometry {
    /// Dimensions of validation.md section 6 (age ≤ 40): CCA 6.82 mm; ICA 7.14 mm at its
    /// origin, bulb 7.57 mm, distal 4.90 mm; ECA 4.32 mm; bifurcation angle 45° (ICA 20° and
    /// ECA 25° either side of the CCA axis).
    pub fn idealised() -> Self {
        let b = Vector::<3>::new(0.0, 0.0, L_CCA);
        let (di, de) = (tilt(20.0), tilt(-25.0));
        let segments = vec![
            Segment { a: Vector::<3>::new(0.0, 0.0, -10.0), b, ra: R_CCA, rb: R_CCA },
            // ICA: origin → bulb (6 mm) → taper to distal (16 mm) → straight (30 mm).
            Segment { a: b, b: b + di * 6.0, ra: 3.57, rb: 3.785 },
            Segment { a: b + di * 6.0, b: b + di * 16.0, ra: 3.785, rb: 2.45 },
            Segment { a: b + di * 16.0, b: b + di * 30.0, ra: 2.45, rb: 2.45 },
            // ECA.
            Segment { a: b, b: b + de * 26.0, ra: 2.16, rb: 2.16 },
        ];
        let inlet = Opening { centre: Vector::<3>::zeros(), normal: -Vector::<3>::z(), radius: R_CCA };
        let outlets = [
            Opening { centre: b + di * 30.0, normal: di, radius: 2.45 },
            Opening { centre: b + de * 26.0, normal: de, radius: 2.16 },
        ];
        let mut g = Self { segments, inlet, outlets, apex: b };
        // March along the bisector of the branches from the bifurcation until the lumen ends.
        let bis = (di + de).normalize();
        let mut s = 0.0;
        while g.signed_distance(&(b + bis * (s + 0.05))) < 0.0 && s < 30.0 {
            s += 0.05;
        }
        g.apex = b + bis * s;
        g
    }

    /// Signed distance from the lumen's surface (negative inside), ignoring the caps.
    pub fn signed_distance(&self, x: &Vector<3>) -> f64 {
        self.segments.iter().map(|s| s.signed_distance(x)).fold(f64::INFINITY, f64::min)
    }

    /// Distance past cap `o` along its normal (positive beyond it), if `x` is within `reach`
    /// of its axis.
    fn beyond(o: &Opening, x: &Vector<3>, reach: f64) -> Option<f64> {
        let along = (x - o.centre).dot(&o.normal);
        let radial = ((x - o.centre) - o.normal * along).norm();
        (along > 0.0 && radial < o.radius + reach).then_some(along)
    }
}

/// Set-up of a carotid run.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Particle spacing (mm).
    pub dx: f64,
    /// Filling time before the measured heartbeat (s).
    pub t_fill: f64,
    /// Output interval (s).
    pub every: f64,
}

impl Config {
    /// Default: dx = 1.25 mm (between 5 and 6 particles across the CCA: coarse, so that one
    /// beat runs in minutes), 0.6 s to fill the empty vessel (at dx = 1 mm it takes about
    /// 0.5 s before both outlets deliver), output every 0.02 s.
    pub fn new() -> Self {
        Self { dx: 1.25, t_fill: 0.6, every: 0.02 }
    }
}

impl Default for Config {
    fn default() -> Self {
        Self::new()
    }
}

/// The inlet flow: Womersley profile of α = 4.7 in the CCA, `Q(τ) = Q0 (1 + PULSE cos ω(τ −
/// systole))` with beat time `τ = t − t_fill`, scaled so that the centreline velocity peaks at
/// 327 mm/s.
pub fn inlet_profile(cfg: &Config) -> Result<(Womersley, f64)> {
    let omega = 2.0 * PI / BEAT;
    // The profile's shape is set by α: ν_profile = ω R² / α².
    let nu_p = omega * R_CCA * R_CCA / (ALPHA * ALPHA);
    let shift = omega * (cfg.t_fill + SYSTOLE);
    let make = |q0: f64| {
        let q1 = sphkit::nalgebra::Complex::from_polar(PULSE * q0, -shift);
        Womersley::from_flow_rate(WomersleyGeometry::Pipe { radius: R_CCA }, nu_p, omega, q0, vec![q1])
    };
    let unit = make(1.0)?;
    let times: Vec<f64> = (0..200).map(|k| k as f64 * BEAT / 200.0).collect();
    let peak = times.iter().map(|&t| unit.velocity(0.0, t)).fold(f64::NEG_INFINITY, f64::max);
    // The lifecycle inlet only lets fluid in: refuse a pulse whose profile reverses anywhere.
    let lowest = times
        .iter()
        .flat_map(|&t| (0..20).map(move |k| (k as f64 / 20.0 * R_CCA, t)))
        .map(|(s, t)| unit.velocity(s, t))
        .fold(f64::INFINITY, f64::min);
    if lowest < 0.0 {
        return Err(sphkit::SphError::param(
            "carotid pulse",
            PULSE,
            "the inlet profile reverses near the wall; the lifecycle inlet only lets fluid in",
        ));
    }
    let q0 = PEAK / peak;
    Ok((make(q0)?, q0))
}

/// Outlet groups.
pub const ICA: u32 = 1;
/// Outlet group of the ECA.
pub const ECA: u32 = 2;

/// Builds the empty vessel; returns the simulation, the lifecycle counters and the geometry.
pub fn build(cfg: &Config) -> Result<(Simulation<3, QuinticSpline>, Arc<Mutex<LifecycleStats>>, Geometry)> {
    let g = Geometry::idealised();
    let dx = cfg.dx;
    let (h, m) = (dx, RHO * dx.powi(3));
    let ext = LAYERS * dx;
    let (womersley, _) = inlet_profile(cfg)?;
    let velocity: VelocityFn<3> = womersley.into_velocity_fn(Vector::<3>::zeros(), Vector::<3>::z())?;
    let h_m = Lifecycle::<3>::mother_h_for_spacing(dx, dx, 3.0);
    let (lo, hi) = g.segments.iter().fold(
        (Vector::<3>::repeat(f64::INFINITY), Vector::<3>::repeat(f64::NEG_INFINITY)),
        |(lo, hi), s| {
            let r = s.ra.max(s.rb) + ext + dx;
            (lo.inf(&s.a.inf(&s.b)).add_scalar(-r), hi.sup(&s.a.sup(&s.b)).add_scalar(r))
        },
    );
    let lo = Vector::<3>::new(lo[0], lo[1], -ext - dx);
    let mut inits = Vec::new();
    for x in lattice(lo, hi, dx) {
        let sd = g.signed_distance(&x);
        if x[2] < 0.0 {
            // Behind the inlet cap: mothers in the lumen, walls around them, nothing further.
            if x[2] > -ext {
                let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
                if r < R_CCA {
                    inits.push(ParticleInit::new(x, m, RHO, h_m).with_status(LifeStatus::Mother).with_group(0));
                } else if r < R_CCA + ext {
                    inits.push(ParticleInit::new(x, m, RHO, h).with_status(LifeStatus::Wall));
                }
            }
            continue;
        }
        if let Some(along) = g.outlets.iter().find_map(|o| Geometry::beyond(o, &x, ext)) {
            // Past an outlet cap: the wall goes on for its layers, the lumen stays empty.
            if along < ext && (0.0..ext).contains(&sd) {
                inits.push(ParticleInit::new(x, m, RHO, h).with_status(LifeStatus::Wall));
            }
            continue;
        }
        if sd < 0.0 {
            if x[2] < dx {
                inits.push(
                    ParticleInit::new(x, m, RHO, h)
                        .with_status(LifeStatus::NewBorn)
                        .with_velocity(velocity(&x, 0.0))
                        .with_group(0),
                );
            }
        } else if sd < ext {
            inits.push(ParticleInit::new(x, m, RHO, h).with_status(LifeStatus::Wall));
        }
    }
    // Killers on each outlet disc (a square grid in the cap's plane) and a ring half a spacing
    // inside the wall, so that no fluid slips between the outermost lanes and the wall.
    let h_k = 0.3 * dx;
    for (k, o) in g.outlets.iter().enumerate() {
        let group = if k == 0 { ICA } else { ECA };
        let e1 = o.normal.cross(&Vector::<3>::y()).normalize();
        let e2 = o.normal.cross(&e1);
        let n = (o.radius / dx).ceil() as i64;
        for a in -n..=n {
            for b in -n..=n {
                let (u, v) = ((a as f64 + 0.5) * dx, (b as f64 + 0.5) * dx);
                if (u * u + v * v).sqrt() < o.radius - 0.5 * dx {
                    let x = o.centre + e1 * u + e2 * v;
                    inits.push(ParticleInit::new(x, m, RHO, h_k).with_status(LifeStatus::Killer).with_group(group));
                }
            }
        }
        let ring = o.radius - 0.5 * dx;
        let n_ring = (2.0 * PI * ring / (0.5 * dx)).ceil() as usize;
        for j in 0..n_ring {
            let a = 2.0 * PI * j as f64 / n_ring as f64;
            let x = o.centre + e1 * (ring * a.cos()) + e2 * (ring * a.sin());
            inits.push(ParticleInit::new(x, m, RHO, h_k).with_status(LifeStatus::Killer).with_group(group));
        }
    }
    let lc = Lifecycle::new()
        .inlet(0, Inlet::new("CCA", velocity, RHO))
        .outlet(ICA, Outlet::new("ICA"))
        .outlet(ECA, Outlet::new("ECA"));
    let stats = lc.stats();
    let params = SolverParams {
        wall_repulsion: Some(sphkit::WallRepulsion { strength: PEAK * PEAK, cutoff: 1.0 }),
        // As in the straight pipe filled from empty (lifecycle_3d): without it the fluid piles
        // up behind the inlet.
        shepard_every: 20,
        ..Default::default()
    };
    let sim = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(NewtonianFluid::new(RHO, C0, MU)?)
        .boundary(lc)
        .params(params)
        .build()?;
    Ok((sim, stats, g))
}
