//! An idealised carotid bifurcation (validation.md section 6), generated in code: the common
//! carotid (CCA) along +z splits into the internal carotid (ICA, with its sinus bulb, tapering
//! distally) and the external carotid (ECA) in the x–z plane, at angles to the CCA axis that
//! make the two outlets non-parallel. Units: mm, s, g (so pressures come out in Pa).
//!
//! The vessel is a union of tapered tubes around centreline segments; rigid walls of three
//! dummy-particle layers (the kernel's support), mothers behind the CCA inlet, new-borns on its
//! first layer with a Womersley profile, killers on both outlet discs. Starts empty.

pub mod record;

use sphkit::geometry::lattice;
use sphkit::{LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SphError, Vector};
use sphkit_boundaries::profiles::{VelocityFn, Womersley, WomersleyGeometry};
use sphkit_boundaries::{Inlet, Lifecycle, LifecycleStats, Outlet, Windkessel};
use sphkit_geometry::mesh::{TriMesh, Triangle};
use sphkit_geometry::{Shape, TaperedTube};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::{GeneralisedNewtonian, JaumannElastic, NewtonianFluid, ShearViscosity};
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
/// Sound speed with Windkessel outlets (mm/s): the RCRs' pulse pressure, about ±2 kPa for this
/// inflow, is a ±10 % density swing at [`C0`] (ρ c0² = 20 kPa), ±1.1 % at three times it.
pub const C0_WINDKESSEL: f64 = 3.0 * C0;
/// Gauge of the pressures with Windkessel outlets (Pa): the RCRs' mean pressure for the mean
/// inflow is about 7.4 kPa (ICA) and 8.0 kPa (ECA), a third of ρ c0² even at
/// [`C0_WINDKESSEL`]; the weakly compressible fluid only feels pressure differences, so the
/// outlets are given their RCR's pressure less this and the fluid's pressures are read the same
/// way.
pub const P_GAUGE: f64 = 7500.0;

/// The published RCR for an outlet by name, in g, mm, s, its distal pressure lowered by
/// [`P_GAUGE`]: the internal (names starting `ICA` or containing `internal`) and external
/// (`ECA`, `external`) carotid terminals of the 56-artery ADAN network
/// ([`Windkessel::published`]); the proximal resistance sees the outflow through a 2 ms
/// filter. Other names are refused.
pub fn windkessel_for(name: &str) -> Result<Windkessel> {
    let lower = name.to_lowercase();
    let preset = if lower.starts_with("ica") || lower.contains("internal") {
        "adan56-internal-carotid"
    } else if lower.starts_with("eca") || lower.contains("external") {
        "adan56-external-carotid"
    } else {
        return Err(SphError::UnknownName {
            kind: "carotid outlet for a published Windkessel".into(),
            name: name.into(),
            known: "ICA…, ECA…, …internal…, …external…".into(),
        });
    };
    let w = Windkessel::published(preset)?.in_units(1.0, 1e9)?;
    Windkessel::new(w.r_p, w.c, w.r_d, w.p_d - P_GAUGE)?.with_flow_filter(0.002)
}

/// Wall layers (quintic support 3h, h = dx).
pub const LAYERS: f64 = 3.0;
/// Vessel wall density (g/mm³), validation.md section 6.
pub const WALL_RHO: f64 = 1.1e-3;
/// Vessel wall Young's modulus (Pa = g/(mm·s²)).
pub const WALL_E: f64 = 3.61e5;
/// Vessel wall Poisson's ratio.
pub const WALL_NU: f64 = 0.49;
/// Group of the first free wall probe; probe `k` has group `PROBE_GROUP + k`.
pub const PROBE_GROUP: u32 = 100;

/// A centreline segment with linearly varying radius: a tapered tube of the geometry crate
/// (its signed distance is the tube's, [`Shape::signed_distance`]).
pub type Segment = TaperedTube<3>;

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

/// The vessel: the idealised one built from tube segments, or a surface mesh.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Tube segments (CCA, then ICA, then ECA); empty for a mesh.
    pub segments: Vec<Segment>,
    /// The surface mesh, when the vessel comes from an STL file.
    pub mesh: Option<Arc<TriMesh>>,
    /// The inlet cap (the CCA's; normal out of the vessel).
    pub inlet: Opening,
    /// Outlet caps (ICA, then ECA for the idealised vessel).
    pub outlets: Vec<Opening>,
    /// Outlet names (from the mesh's patch names).
    pub outlet_names: Vec<String>,
    /// Apex of the flow divider, where the branches' walls meet (probe of the bifurcation
    /// pressure, paper Fig. 25).
    pub apex: Vector<3>,
    /// Unit vector from the apex into the lumen.
    pub apex_inward: Vector<3>,
    /// Named points on the wall where the wall's state and the blood pressure beside it are
    /// recorded (the paper's free probe particles).
    pub wall_probes: Vec<(String, Vector<3>)>,
    /// Per mesh patch: whether it is wall.
    mesh_walls: Vec<bool>,
}

/// Unit vector at `deg` degrees from +z towards +x (in the x–z plane).
fn tilt(deg: f64) -> Vector<3> {
    let a = deg.to_radians();
    Vector::<3>::new(a.sin(), 0.0, a.cos())
}

/// Beyond this distance from the wall a mesh's [`Geometry::signed_distance`] saturates.
const MESH_REACH: f64 = 8.0;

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
        let outlets = vec![
            Opening { centre: b + di * 30.0, normal: di, radius: 2.45 },
            Opening { centre: b + de * 26.0, normal: de, radius: 2.16 },
        ];
        let mut g = Self {
            segments,
            mesh: None,
            inlet,
            outlets,
            outlet_names: vec!["ICA".into(), "ECA".into()],
            apex: b,
            apex_inward: -Vector::<3>::z(),
            wall_probes: Vec::new(),
            mesh_walls: Vec::new(),
        };
        // March along the bisector of the branches from the bifurcation until the lumen ends.
        let bis = (di + de).normalize();
        let mut s = 0.0;
        while g.signed_distance(&(b + bis * (s + 0.05))) < 0.0 && s < 30.0 {
            s += 0.05;
        }
        g.apex = b + bis * s;
        g.apex_inward = -bis;
        // Probes on the wall out of the bifurcation plane (+y), where the wall is smooth.
        let on_wall = |k: usize, t: f64| {
            let s = &g.segments[k];
            s.a + (s.b - s.a) * t + Vector::<3>::y() * (s.ra + (s.rb - s.ra) * t)
        };
        g.wall_probes = vec![
            ("apex".to_string(), g.apex),
            ("CCA".to_string(), on_wall(0, 2.0 / 3.0)),
            ("bulb".to_string(), on_wall(1, 1.0)),
            ("ICA".to_string(), on_wall(3, 0.5)),
            ("ECA".to_string(), on_wall(4, 0.5)),
        ];
        g
    }

    /// A vessel from a closed surface mesh whose patches are named `wall…` (the vessel wall,
    /// one patch or several), `inlet…` (exactly one flat cap) and `outlet…` (one or more flat
    /// caps; the rest of the name, e.g. `outlet_ICA`, names the outlet). Any other patch name
    /// is an error. The apex probe is found by marching from the outlets' mean centre towards
    /// the inlet until the lumen begins: the crotch of a bifurcation.
    pub fn from_mesh(mesh: TriMesh) -> Result<Self> {
        let mut inlets = Vec::new();
        let mut outlets = Vec::new();
        let mut outlet_names = Vec::new();
        for (k, name) in mesh.patches().iter().enumerate() {
            let lower = name.to_lowercase();
            if lower.starts_with("wall") {
                continue;
            }
            let disc = if lower.starts_with("inlet") || lower.starts_with("outlet") {
                mesh.disc(k)?
            } else {
                return Err(SphError::UnknownName {
                    kind: "surface patch".into(),
                    name: name.clone(),
                    known: "wall…, inlet…, outlet…".into(),
                });
            };
            let opening = Opening { centre: disc.centre, normal: disc.normal, radius: disc.radius };
            if lower.starts_with("inlet") {
                inlets.push(opening);
            } else {
                outlets.push(opening);
                let label = name["outlet".len()..].trim_matches(|c: char| c == '_' || c == '-' || c.is_whitespace());
                outlet_names.push(if label.is_empty() { name.clone() } else { label.to_string() });
            }
        }
        if inlets.len() != 1 {
            return Err(SphError::IncompatibleBoundary {
                boundary: "carotid mesh".into(),
                reason: format!("the mesh needs exactly one `inlet…` patch, it has {}", inlets.len()),
            });
        }
        if outlets.is_empty() {
            return Err(SphError::Empty("`outlet…` patches of the surface mesh".into()));
        }
        if !mesh.patches().iter().any(|n| n.to_lowercase().starts_with("wall")) {
            return Err(SphError::Empty("`wall…` patches of the surface mesh".into()));
        }
        let inlet = inlets[0];
        let mesh_walls = mesh.patches().iter().map(|n| n.to_lowercase().starts_with("wall")).collect();
        let mut g = Self {
            mesh_walls,
            segments: Vec::new(),
            mesh: Some(Arc::new(mesh)),
            inlet,
            outlets,
            outlet_names,
            apex: inlet.centre,
            apex_inward: -inlet.normal,
            wall_probes: Vec::new(),
        };
        let target = g.outlets.iter().map(|o| o.centre).sum::<Vector<3>>() / g.outlets.len() as f64;
        let dir = (inlet.centre - target).normalize();
        let length = (inlet.centre - target).norm();
        let mut s = 0.0;
        while s < length && g.signed_distance(&(target + dir * s)) >= 0.0 {
            s += 0.05;
        }
        g.apex = target + dir * s;
        g.apex_inward = dir;
        g.wall_probes = vec![("apex".to_string(), g.apex)];
        Ok(g)
    }

    /// The idealised vessel as a closed surface mesh (marching tetrahedra at `spacing`) with
    /// patches `wall`, `inlet`, `outlet_ICA` and `outlet_ECA`: a sample input for
    /// [`Geometry::from_mesh`], written by the example's `--write-stl`.
    pub fn to_mesh(&self, spacing: f64) -> Result<TriMesh> {
        let caps: Vec<Opening> = std::iter::once(self.inlet).chain(self.outlets.iter().copied()).collect();
        let margin = 2.0 * spacing;
        // Closed vessel: the tubes cut flat at each cap (the cut acts only near the cap, so that
        // its plane does not slice the other branch).
        let closed = |x: &Vector<3>| {
            caps.iter().fold(self.signed_distance(x), |f, o| {
                let along = (x - o.centre).dot(&o.normal);
                let radial = ((x - o.centre) - o.normal * along).norm();
                if radial < o.radius + margin && along > -margin {
                    f.max(along)
                } else {
                    f
                }
            })
        };
        let (lo, hi) = self.bounds(margin);
        let tris = sphkit_geometry::mesh::triangulate_implicit(closed, lo, hi, spacing);
        let mut patches: Vec<(String, Vec<Triangle>)> = vec![("wall".into(), Vec::new()), ("inlet".into(), Vec::new())];
        patches.extend(self.outlet_names.iter().map(|n| (format!("outlet_{n}"), Vec::new())));
        for t in tris {
            // A triangle lies on a cap when all its corners lie in the cap's plane.
            let on = caps.iter().position(|o| {
                t.iter().all(|v| {
                    let along = (v - o.centre).dot(&o.normal);
                    along.abs() < 1e-9 * (1.0 + o.radius)
                        && ((v - o.centre) - o.normal * along).norm() < o.radius + margin
                })
            });
            patches[on.map_or(0, |k| k + 1)].1.push(t);
        }
        // Marching tetrahedra bevel the sharp rim where a cap meets the wall: the cap ends about
        // a spacing short of the rim. Push the wall's corners that lie in a cap's plane (the
        // cap's boundary among them; shared corners are bit-identical) out onto the rim, which
        // squares the bevel back onto the tube.
        let key = |v: &Vector<3>| [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()];
        let mut moved = std::collections::HashMap::new();
        for v in patches[0].1.iter().flatten() {
            for o in &caps {
                let along = (v - o.centre).dot(&o.normal);
                let r = (v - o.centre) - o.normal * along;
                if along.abs() < 1e-9 * (1.0 + o.radius) && r.norm() > 0.0 && r.norm() < o.radius + margin {
                    moved.insert(key(v), o.centre + r * (o.radius / r.norm()));
                }
            }
        }
        for (_, tris) in patches.iter_mut() {
            for v in tris.iter_mut().flatten() {
                if let Some(to) = moved.get(&key(v)) {
                    *v = *to;
                }
            }
        }
        TriMesh::new(patches)
    }

    /// Bounding box of the vessel, widened by `margin`.
    pub fn bounds(&self, margin: f64) -> (Vector<3>, Vector<3>) {
        if let Some(m) = &self.mesh {
            let (lo, hi) = m.bounds();
            return (lo.add_scalar(-margin), hi.add_scalar(margin));
        }
        self.segments.iter().fold(
            (Vector::<3>::repeat(f64::INFINITY), Vector::<3>::repeat(f64::NEG_INFINITY)),
            |(lo, hi), s| {
                let r = s.ra.max(s.rb) + margin;
                (lo.inf(&s.a.inf(&s.b)).add_scalar(-r), hi.sup(&s.a.sup(&s.b)).add_scalar(r))
            },
        )
    }

    /// Signed distance from the lumen's wall (negative inside), ignoring the caps. For a mesh
    /// the distance saturates at 8 mm, and only the wall patches count.
    pub fn signed_distance(&self, x: &Vector<3>) -> f64 {
        if let Some(m) = &self.mesh {
            let d = m.nearest(x, MESH_REACH, |p| self.mesh_walls[p]).map_or(MESH_REACH, |(d, _)| d);
            return if m.contains(x) { -d } else { d };
        }
        self.segments.iter().map(|s| s.signed_distance(x)).fold(f64::INFINITY, f64::min)
    }

    /// Outward unit normal of the wall at `x`: the gradient of [`Geometry::signed_distance`],
    /// by central differences over `step`.
    pub fn normal(&self, x: &Vector<3>, step: f64) -> Vector<3> {
        Vector::<3>::from_fn(|k, _| {
            let d = Vector::<3>::ith(k, step);
            self.signed_distance(&(x + d)) - self.signed_distance(&(x - d))
        })
        .normalize()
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
    /// Filling time before the measured heartbeats (s).
    pub t_fill: f64,
    /// Heartbeats after the filling (at least 1): the last is the one reported (TAWSS, OSI,
    /// the figures), and the change of each outlet's volume from the beat before shows
    /// whether the flow has become periodic.
    pub beats: usize,
    /// Output interval (s).
    pub every: f64,
    /// Layers of wall particles (3, the quintic kernel's support; 1: the paper's single layer,
    /// the lattice's shell around the lumen).
    pub wall_layers: usize,
    /// The paper's free wall probes: at each of [`Geometry::wall_probes`] a free particle of
    /// the elastic wall material (E = 3.61e5 Pa, ν = 0.49), held by fixed particles of the
    /// same material around it, in a wall of fixed dummy particles. Off: no free particle.
    pub elastic_wall: bool,
    /// Kelvin–Voigt viscosity of the elastic wall material in Pa·s (0: the paper's purely
    /// elastic wall, whose free probes ring undamped).
    pub wall_damping: f64,
    /// A point of the particle lattice (default: the corner of the vessel's bounds). Two
    /// vessels built on the same lattice differ only where their shapes do.
    pub origin: Option<Vector<3>>,
    /// Three-element Windkessel outlets with the published carotid parameters
    /// ([`windkessel_for`]) instead of both outlets at 0, at the sound speed [`C0_WINDKESSEL`];
    /// pressures are then relative to [`P_GAUGE`]. At the default dx the outlets often hold
    /// no dying particle in diastole, and the RCRs' low pressure then does not reach the blood
    /// (see docs/validation.md, "Carotid: several beats and Windkessel outlets").
    pub windkessel: bool,
    /// Reversible outlets ([`sphkit_boundaries::Outlet::reversible`]): a buffer zone a kernel
    /// support deep past each outlet's killers, through which blood may also flow back in; the
    /// blood beside them is kept ordered by particle shifting
    /// ([`sphkit::ParticleShifting::only_beside`] the outlets).
    pub reversible_outlets: bool,
    /// A shear-thinning viscosity law for the blood (its SI values hold in g, mm, s: 1 Pa·s is
    /// 1 g/(mm·s)); `None`: Newtonian, [`MU`].
    pub blood: Option<ShearViscosity>,
}

impl Config {
    /// Default: dx = 1.25 mm (between 5 and 6 particles across the CCA: coarse, so that one
    /// beat runs in about a minute on 2 cores), 0.6 s to fill the empty vessel (at dx = 1 mm it
    /// takes about 0.5 s before both outlets deliver), three beats, output every 0.02 s,
    /// outlets at 0 Pa.
    pub fn new() -> Self {
        Self {
            dx: 1.25,
            t_fill: 0.6,
            beats: 3,
            every: 0.02,
            wall_layers: 3,
            elastic_wall: false,
            wall_damping: 0.0,
            origin: None,
            windkessel: false,
            reversible_outlets: false,
            blood: None,
        }
    }
}

impl Config {
    /// Refuses a set-up that cannot run: a spacing that is not positive and finite, no wall
    /// layer, a filling time or output interval that is not positive, or a wall damping
    /// without the elastic wall it would damp.
    pub fn validate(&self) -> Result<()> {
        sphkit::error::check_positive("dx", self.dx)?;
        sphkit::error::check_positive("every", self.every)?;
        sphkit::error::check_non_negative("t_fill", self.t_fill)?;
        if self.beats == 0 {
            return Err(SphError::param("beats", 0.0, "at least one heartbeat after the filling"));
        }
        if self.wall_layers == 0 {
            return Err(SphError::param("wall-layers", 0.0, "the vessel needs at least one layer of wall particles"));
        }
        if self.wall_damping != 0.0 && !self.elastic_wall {
            let why = "needs --elastic-wall (a rigid wall has nothing to damp)";
            return Err(SphError::param("wall-damping", self.wall_damping, why));
        }
        sphkit::error::check_non_negative("wall-damping", self.wall_damping)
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
    inlet_profile_for(cfg, R_CCA)
}

/// [`inlet_profile`] for an inlet of radius `radius` (a vessel from a mesh).
pub fn inlet_profile_for(cfg: &Config, radius: f64) -> Result<(Womersley, f64)> {
    let omega = 2.0 * PI / BEAT;
    // The profile's shape is set by α: ν_profile = ω R² / α².
    let nu_p = omega * radius * radius / (ALPHA * ALPHA);
    let shift = omega * (cfg.t_fill + SYSTOLE);
    let make = |q0: f64| {
        let q1 = sphkit::nalgebra::Complex::from_polar(PULSE * q0, -shift);
        Womersley::from_flow_rate(WomersleyGeometry::Pipe { radius }, nu_p, omega, q0, vec![q1])
    };
    let unit = make(1.0)?;
    let times: Vec<f64> = (0..200).map(|k| k as f64 * BEAT / 200.0).collect();
    let peak = times.iter().map(|&t| unit.velocity(0.0, t)).fold(f64::NEG_INFINITY, f64::max);
    // The lifecycle inlet only lets fluid in: refuse a pulse whose profile reverses anywhere.
    let lowest = times
        .iter()
        .flat_map(|&t| (0..20).map(move |k| (k as f64 / 20.0 * radius, t)))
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

/// Builds the empty idealised vessel; returns the simulation, the lifecycle counters and the
/// geometry.
pub fn build(cfg: &Config) -> Result<(Simulation<3, QuinticSpline>, Arc<Mutex<LifecycleStats>>, Geometry)> {
    build_in(cfg, Geometry::idealised())
}

/// Corner of the particle lattice: [`Config::origin`] moved back by whole spacings to cover the
/// vessel, or else the corner of the vessel's bounds.
pub fn lattice_origin(cfg: &Config, g: &Geometry) -> Vector<3> {
    let ext = LAYERS * cfg.dx;
    let (mut lo, _) = g.bounds(ext + cfg.dx);
    if g.mesh.is_none() {
        // The CCA tube runs on behind the inlet only to make the wall there; the lattice starts
        // just behind the mothers.
        lo[2] = -ext - cfg.dx;
    }
    match cfg.origin {
        Some(o) => o.zip_map(&lo, |o, l| o - ((o - l) / cfg.dx).ceil() * cfg.dx),
        None => lo,
    }
}

/// The lumen's sites on the particle lattice at `cfg.dx`: those inside the vessel (negative
/// signed distance), ahead of the inlet cap and behind every outlet cap, where [`build_in`]
/// would put blood at rest (it puts the new-borns on the first row of them and leaves the rest
/// empty, to be filled). `dx³` times this is the volume of blood the lumen holds at rest, the
/// measure of [`record::fill_report`].
pub fn lumen_sites(cfg: &Config, g: &Geometry) -> usize {
    let ext = LAYERS * cfg.dx;
    let (_, hi) = g.bounds(ext + cfg.dx);
    lattice(lattice_origin(cfg, g), hi, cfg.dx)
        .into_iter()
        .filter(|x| {
            Geometry::beyond(&g.inlet, x, ext).is_none()
                && g.outlets.iter().all(|o| Geometry::beyond(o, x, ext).is_none())
                && g.signed_distance(x) < 0.0
        })
        .count()
}

/// Whether one of the 26 lattice neighbours of `x` lies `inside`: the sites of a single wall
/// layer, the lattice's shell around the lumen. The sites within one spacing of the wall, taken
/// instead, leave gaps between diagonal neighbours where the wall is oblique to the lattice: at
/// dx = 1.25 mm, straight paths out of the lumen passed up to 0.84 spacings from every wall
/// site (the repulsion's range is one spacing), and the rigid `--wall-layers 1` run let blood
/// through at systole (seven particles by t = 0.68 s, at the bulb and at the bifurcation). The
/// shell's cells cover every path out of the lumen's cells; its widest path passes 0.69
/// spacings from a site (`tests/carotid.rs`).
fn on_shell(x: &Vector<3>, dx: f64, inside: impl Fn(&Vector<3>) -> bool) -> bool {
    (-1..=1)
        .flat_map(|a| (-1..=1).flat_map(move |b| (-1..=1).map(move |c| Vector::<3>::new(a as f64, b as f64, c as f64))))
        .any(|o| o != Vector::<3>::zeros() && inside(&(x + o * dx)))
}

/// Two unit vectors spanning the plane normal to `n`.
fn plane_axes(n: &Vector<3>) -> (Vector<3>, Vector<3>) {
    // Cross with the axis least aligned with n, so that the product never vanishes.
    let k = (0..3).min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs())).unwrap_or(0);
    let e1 = n.cross(&Vector::<3>::ith(k, 1.0)).normalize();
    (e1, n.cross(&e1))
}

/// Builds the empty vessel `g` (idealised or from a mesh): wall particles in the layers
/// outside the lumen, mothers behind the inlet cap with walls around them, new-borns in the
/// lumen's first layer at the inlet, killers on each outlet cap; outlet `k` has group `k + 1`.
pub fn build_in(
    cfg: &Config,
    g: Geometry,
) -> Result<(Simulation<3, QuinticSpline>, Arc<Mutex<LifecycleStats>>, Geometry)> {
    cfg.validate()?;
    let dx = cfg.dx;
    sphkit::error::check_positive("dx", dx)?;
    let (h, m) = (dx, RHO * dx.powi(3));
    let ext = LAYERS * dx;
    let radius = if g.mesh.is_some() { g.inlet.radius } else { R_CCA };
    let (womersley, _) = inlet_profile_for(cfg, radius)?;
    let velocity: VelocityFn<3> = womersley.into_velocity_fn(g.inlet.centre, -g.inlet.normal)?;
    let h_m = Lifecycle::<3>::mother_h_for_spacing(dx, dx, 3.0);
    let (_, hi) = g.bounds(ext + dx);
    let lo = lattice_origin(cfg, &g);
    let mut inits = Vec::new();
    // Wall particles fill `wall_layers` spacings outside the lumen, or for one layer its shell
    // (the rim around the mothers and past the outlets included); the mothers always fill
    // LAYERS behind the inlet, so that the new-borns have a full kernel support.
    let layers = cfg.wall_layers as f64;
    // A neighbour is at most √3 spacings away, so a shell site lies within that of the lumen.
    let single = cfg.wall_layers == 1;
    let in_wall = |x: &Vector<3>, sd: f64| {
        if single {
            sd < 3f64.sqrt() * dx && on_shell(x, dx, |y| g.signed_distance(y) < 0.0)
        } else {
            sd < layers * dx
        }
    };
    let radial_of = |x: &Vector<3>| {
        let along = (x - g.inlet.centre).dot(&g.inlet.normal);
        ((x - g.inlet.centre) - g.inlet.normal * along).norm()
    };
    let in_rim = |x: &Vector<3>, radial: f64| {
        if single {
            radial < g.inlet.radius + 3f64.sqrt() * dx && on_shell(x, dx, |y| radial_of(y) < g.inlet.radius)
        } else {
            radial < g.inlet.radius + layers * dx
        }
    };
    for x in lattice(lo, hi, dx) {
        if let Some(along) = Geometry::beyond(&g.inlet, &x, ext) {
            // Behind the inlet cap: mothers in the lumen, walls around them, nothing further.
            if along < ext {
                let radial = ((x - g.inlet.centre) - g.inlet.normal * along).norm();
                if radial < g.inlet.radius {
                    inits.push(ParticleInit::new(x, m, RHO, h_m).with_status(LifeStatus::Mother).with_group(0));
                } else if in_rim(&x, radial) {
                    inits.push(ParticleInit::new(x, m, RHO, h).with_status(LifeStatus::Wall));
                }
            }
            continue;
        }
        let sd = g.signed_distance(&x);
        if let Some(along) = g.outlets.iter().find_map(|o| Geometry::beyond(o, &x, ext)) {
            // Past an outlet cap: the wall goes on for its layers, the lumen stays empty.
            if along < ext && sd >= 0.0 && in_wall(&x, sd) {
                inits.push(ParticleInit::new(x, m, RHO, h).with_status(LifeStatus::Wall));
            }
            continue;
        }
        if sd < 0.0 {
            if (x - g.inlet.centre).dot(&g.inlet.normal) > -dx {
                inits.push(
                    ParticleInit::new(x, m, RHO, h)
                        .with_status(LifeStatus::NewBorn)
                        .with_velocity(velocity(&x, 0.0))
                        .with_group(0),
                );
            }
        } else if in_wall(&x, sd) {
            inits.push(ParticleInit::new(x, m, RHO, h).with_status(LifeStatus::Wall));
        }
    }
    if cfg.elastic_wall {
        make_elastic(cfg, &g, &mut inits);
    }
    // Killers on each outlet disc (a square grid in the cap's plane) and a ring half a spacing
    // inside the wall, so that no fluid slips between the outermost lanes and the wall.
    let h_k = 0.3 * dx;
    for (k, o) in g.outlets.iter().enumerate() {
        let group = k as u32 + 1;
        let (e1, e2) = plane_axes(&o.normal);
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
    let mut lc = Lifecycle::new().inlet(0, Inlet::new("CCA", velocity, RHO));
    for (k, name) in g.outlet_names.iter().enumerate() {
        let outlet = Outlet::new(name);
        let outlet = if cfg.windkessel { outlet.with_model(windkessel_for(name)?) } else { outlet };
        let outlet = if cfg.reversible_outlets { outlet.reversible(g.outlets[k].normal) } else { outlet };
        lc = lc.outlet(k as u32 + 1, outlet);
    }
    let stats = lc.stats();
    let c0 = if cfg.windkessel { C0_WINDKESSEL } else { C0 };
    // Shepard every 20 steps of the blood's own time step, as in the straight pipe filled from
    // empty (lifecycle_3d): without it the fluid piles up behind the inlet. Counted in time,
    // not steps: the wall material's P-wave speed makes the step 16 times smaller, and
    // re-initialising 16 times as often thinned the free surface of the filling blood into
    // tension (a dummy wall particle at rho/rho0 = 0.498 by t = 0.14 s).
    let speeds = if cfg.elastic_wall {
        let m = WALL_E * (1.0 - WALL_NU) / ((1.0 + WALL_NU) * (1.0 - 2.0 * WALL_NU));
        ((m / WALL_RHO).sqrt() + 1.5 * PEAK) / (c0 + 1.5 * PEAK)
    } else {
        1.0
    };
    let builder = SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline);
    let builder = match cfg.blood {
        None => builder.material(NewtonianFluid::new(RHO, c0, MU)?),
        Some(law) => builder.material(GeneralisedNewtonian::new(RHO, c0, law)?),
    };
    let mut builder = builder
        .boundary(lc)
        .term(sphkit::ShepardFilter { every: (20.0 * speeds).round() as u64 })
        .term(sphkit::WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(PEAK * PEAK), cutoff: 1.0 });
    if cfg.reversible_outlets {
        // Keeps the blood beside the zones ordered against particles that do not answer the
        // pressure term (a gap there holds a drop in proportion to the pressure); beside the
        // outlets only, so the filling's front is not pushed out.
        builder = builder
            .term(sphkit::ParticleShifting { only_beside: Some(sphkit::OpenZones::Outlets), ..Default::default() });
    }
    if cfg.elastic_wall {
        builder = builder.material(JaumannElastic::new(WALL_RHO, WALL_E, WALL_NU)?.with_damping(cfg.wall_damping)?);
    }
    Ok((builder.build()?, stats, g))
}

/// Puts a free particle of the wall material (material 1) at each wall probe, one layer into
/// the wall behind the first, intact layer of dummy particles (the lattice's shell around the
/// lumen, [`on_shell`]), and holds it with fixed particles of that material on the lattice
/// sites around and behind it (within 1.5 spacings, the shell excepted; added where the wall is
/// thinner). The probe feels the blood through
/// the kernel, across the first layer. Every site the blood touches stays a rigid dummy
/// particle: fixed particles of a solid do not mirror the blood's pressure as dummy particles
/// do, and the blood went through a whole wall of them (blow-up at t = 0.27 s), through a
/// patch of them around a probe (0.25 s) and past a probe alone in a single layer (0.20 s).
/// A probe held only within its own layer has no stiffness across the wall (a membrane
/// without tension): the blood pushed one out at 0.09 s. Probes within two spacings of a cap
/// are skipped (an adult solid touching a killer would start dying).
fn make_elastic(cfg: &Config, g: &Geometry, inits: &mut Vec<ParticleInit<3>>) {
    let dx = cfg.dx;
    let near_cap =
        |x: &Vector<3>| std::iter::once(&g.inlet).chain(&g.outlets).any(|o| (x - o.centre).dot(&o.normal) > -2.0 * dx);
    let solid =
        |x: Vector<3>| ParticleInit::new(x, WALL_RHO * dx.powi(3), WALL_RHO, dx).with_material(1).with_fixed(true);
    let Some(anchor) = inits.iter().find(|p| p.status == LifeStatus::Wall).map(|p| p.pos) else { return };
    // Behind the first layer: outside the lumen and off its shell.
    let behind = |y: &Vector<3>| g.signed_distance(y) >= 0.0 && !on_shell(y, dx, |z| g.signed_distance(z) < 0.0);
    let snap = |y: Vector<3>| anchor + (y - anchor).map(|c| (c / dx).round() * dx);
    for (n, (_, x)) in g.wall_probes.iter().enumerate() {
        // The second-layer site nearest the probe point.
        let around = snap(*x);
        let probe = lattice(Vector::<3>::repeat(-3.5 * dx), Vector::<3>::repeat(3.5 * dx), dx)
            .into_iter()
            .map(|o| around + o)
            .filter(|y| behind(y) && !near_cap(y))
            .min_by(|a, b| (a - x).norm().total_cmp(&(b - x).norm()));
        let Some(centre) = probe else { continue };
        for offset in lattice(Vector::<3>::repeat(-2.5 * dx), Vector::<3>::repeat(2.5 * dx), dx) {
            let site = centre + offset;
            if offset.norm() > 1.5 * dx || !behind(&site) {
                continue;
            }
            let init = if offset.norm() < 0.1 * dx {
                solid(site).with_fixed(false).with_group(PROBE_GROUP + n as u32)
            } else {
                solid(site)
            };
            match inits.iter().position(|p| (p.pos - site).norm() < 0.1 * dx) {
                Some(k) if inits[k].status == LifeStatus::Wall => inits[k] = init,
                Some(_) => {}
                None => inits.push(init),
            }
        }
    }
}
