//! Birth and death planes: the paper's first solution (section 4.2, Fig. 5) and the threshold of
//! DualSPHysics-style buffers.

use std::sync::{Arc, Mutex};

use sphkit::{Boundary, LifeStatus, ParticleInit, Particles, Result, SphError, StepContext, Vector};

use crate::lifecycle::FlowCounter;
use crate::profiles::VelocityFn;

/// A birth plane through `point` with unit `normal` pointing downstream. New-borns of its group
/// that pass it are copied back to their initial position.
pub struct BirthPlane<const D: usize> {
    /// A point of the plane.
    pub point: Vector<D>,
    /// Unit normal, pointing downstream.
    pub normal: Vector<D>,
    /// Group tag of its new-borns (and of optional upstream reservoir particles with status
    /// [`LifeStatus::Mother`], which the planes strategy moves with the prescribed velocity).
    pub group: u32,
    /// Prescribed velocity of its new-borns.
    pub velocity: VelocityFn<D>,
    /// Reference density of the inlet fluid (validated; copies take their original's density).
    pub density: f64,
}

/// A death plane through `point` with unit `normal` pointing out of the domain: adults that pass
/// it are deleted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeathPlane<const D: usize> {
    /// A point of the plane.
    pub point: Vector<D>,
    /// Unit normal, pointing out of the domain.
    pub normal: Vector<D>,
}

fn unit<const D: usize>(name: &str, n: Vector<D>) -> Result<Vector<D>> {
    let l = n.norm();
    if !(l.is_finite() && l > 0.0) {
        return Err(SphError::param(name, l, "plane normal must be a non-zero finite vector"));
    }
    Ok(n / l)
}

impl<const D: usize> BirthPlane<D> {
    /// A birth plane; `normal` is normalised.
    pub fn new(point: Vector<D>, normal: Vector<D>, group: u32, velocity: VelocityFn<D>, density: f64) -> Result<Self> {
        sphkit::error::check_positive("birth plane density", density)?;
        Ok(Self { point, normal: unit("birth plane normal", normal)?, group, velocity, density })
    }
}

impl<const D: usize> DeathPlane<D> {
    /// A death plane; `normal` is normalised.
    pub fn new(point: Vector<D>, normal: Vector<D>) -> Result<Self> {
        Ok(Self { point, normal: unit("death plane normal", normal)? })
    }

    /// Whether `x` lies past the plane.
    pub fn passed(&self, x: &Vector<D>) -> bool {
        (x - self.point).dot(&self.normal) > 0.0
    }
}

/// Bookkeeping of a [`Planes`] boundary: per birth plane births and mass in, per death plane
/// deaths and mass out.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlanesStats {
    /// Simulated time of the last update.
    pub time: f64,
    /// Per birth plane.
    pub births: Vec<FlowCounter>,
    /// Per death plane.
    pub deaths: Vec<FlowCounter>,
}

/// Birth and death planes, checked after every position update.
///
/// A new-born that has passed its birth plane is copied back to its initial position and,
/// with `copy_once` (the default, and the paper's fix), becomes an adult so that it is never
/// copied again. Without `copy_once` the original stays a new-born and is copied once more in
/// every following step while it is past the plane: two particles at a tiny distance, the
/// instability the paper describes (shown by the `fig5_birth_death_1d` example).
///
/// An adult past any death plane is deleted. All outlets must therefore lie on planes; a single
/// death plane cannot serve two outlets that are not parallel.
///
/// An adult that has flowed back upstream across a birth plane by more than half its spacing
/// `(m/ρ0)^{1/D}` (anywhere: the plane is unbounded, as a death plane is) is deleted too, and counted in that plane's [`FlowCounter::backflow_mass`]:
/// without it, fluid pushed back through an inlet would pile up among its new-borns and the
/// reservoir behind them, where particles pair up (the lifecycle's inlets delete it the same
/// way). Flow that reverses for good is beyond the planes: nothing re-enters at a death plane,
/// and new-borns whose prescribed velocity points upstream drift back and are never copied
/// (the lifecycle's [`crate::Inlet::reversible`] and [`crate::Outlet::reversible`] handle
/// both directions).
pub struct Planes<const D: usize> {
    births: Vec<BirthPlane<D>>,
    deaths: Vec<DeathPlane<D>>,
    copy_once: bool,
    stats: Arc<Mutex<PlanesStats>>,
    copies: Vec<(usize, usize)>,
    kills: Vec<(usize, usize)>,
    /// Adults back upstream of a birth plane in the step (scratch).
    backflow: Vec<(usize, usize)>,
}

impl<const D: usize> Default for Planes<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> Planes<D> {
    /// No planes yet; copy-once on.
    pub fn new() -> Self {
        Self {
            births: Vec::new(),
            deaths: Vec::new(),
            copy_once: true,
            stats: Arc::new(Mutex::new(PlanesStats::default())),
            copies: Vec::new(),
            kills: Vec::new(),
            backflow: Vec::new(),
        }
    }

    /// Adds a birth plane.
    pub fn birth(mut self, plane: BirthPlane<D>) -> Self {
        self.births.push(plane);
        self.stats.lock().unwrap().births.push(FlowCounter::default());
        self
    }

    /// Adds a death plane.
    pub fn death(mut self, plane: DeathPlane<D>) -> Self {
        self.deaths.push(plane);
        self.stats.lock().unwrap().deaths.push(FlowCounter::default());
        self
    }

    /// Switches the copy-once rule (on by default); off reproduces the naive first attempt.
    pub fn copy_once(mut self, on: bool) -> Self {
        self.copy_once = on;
        self
    }

    /// A handle on the bookkeeping, readable while the simulation owns the boundary.
    pub fn stats(&self) -> Arc<Mutex<PlanesStats>> {
        self.stats.clone()
    }

    fn birth_index(&self, group: u32) -> Option<usize> {
        self.births.iter().position(|b| b.group == group)
    }
}

impl<const D: usize> Boundary<D> for Planes<D> {
    fn name(&self) -> &str {
        "birth/death planes"
    }

    /// The flow counters: everything else is in the particles' status.
    fn save_state(&self) -> Result<Vec<u8>> {
        sphkit::checkpoint::encode("plane counters", &*self.stats.lock().unwrap())
    }

    fn restore_state(&mut self, state: &[u8]) -> Result<()> {
        let stats: PlanesStats = sphkit::checkpoint::decode("plane counters", state)?;
        crate::lifecycle::restore_counters("birth/death planes", &self.stats, stats, |s| {
            (s.births.len(), s.deaths.len())
        })
    }

    /// Per birth plane: its plane, group, density and prescribed velocity at its new-borns at
    /// [`sphkit::checkpoint::FINGERPRINT_TIMES`]; per death plane: its plane.
    fn fingerprint(&self, particles: &Particles<D>) -> Vec<(String, Vec<u8>)> {
        let mut parts = Vec::new();
        for (k, b) in self.births.iter().enumerate() {
            let mut bytes = b.group.to_le_bytes().to_vec();
            sphkit::checkpoint::push_f64s(&mut bytes, b.point.iter().chain(b.normal.iter()).copied());
            sphkit::checkpoint::push_f64s(&mut bytes, [b.density]);
            let at = particles
                .alive_indices()
                .filter(|&i| particles.status()[i] == LifeStatus::NewBorn && particles.group()[i] == b.group);
            crate::lifecycle::sample_velocity(&mut bytes, &b.velocity, at.map(|i| particles.pos()[i]));
            parts.push((format!("birth plane {k}"), bytes));
        }
        for (k, d) in self.deaths.iter().enumerate() {
            let mut bytes = Vec::new();
            sphkit::checkpoint::push_f64s(&mut bytes, d.point.iter().chain(d.normal.iter()).copied());
            parts.push((format!("death plane {k}"), bytes));
        }
        parts
    }

    fn validate(&self, particles: &Particles<D>, _support: f64) -> Result<()> {
        if self.births.is_empty() && self.deaths.is_empty() {
            return Err(SphError::Empty("planes boundary without birth or death planes".into()));
        }
        for b in &self.births {
            let n = particles
                .alive_indices()
                .filter(|&i| particles.status()[i] == LifeStatus::NewBorn && particles.group()[i] == b.group)
                .count();
            if n == 0 {
                return Err(SphError::Empty(format!("birth plane of group {} has no new-born particles", b.group)));
            }
        }
        Ok(())
    }

    fn after_drift(&mut self, ctx: &mut StepContext<'_, D>) -> Result<()> {
        let p = &*ctx.particles;
        self.copies.clear();
        self.kills.clear();
        self.backflow.clear();
        for i in p.alive_indices() {
            let x = p.pos()[i];
            match p.status()[i] {
                LifeStatus::NewBorn => {
                    if let Some(k) = self.birth_index(p.group()[i]) {
                        let b = &self.births[k];
                        if (x - b.point).dot(&b.normal) > 0.0 {
                            self.copies.push((i, k));
                        }
                    }
                }
                LifeStatus::Adult => {
                    if let Some(k) = self.deaths.iter().position(|d| d.passed(&x)) {
                        self.kills.push((i, k));
                    } else if !self.births.is_empty() {
                        let half = 0.5 * crate::lifecycle::spacing(p, ctx.materials, i);
                        if let Some(k) = self.births.iter().position(|b| (x - b.point).dot(&b.normal) < -half) {
                            self.backflow.push((i, k));
                        }
                    }
                }
                _ => {}
            }
        }
        let mut guard = self.stats.lock().unwrap();
        let stats = &mut *guard;
        stats.time = ctx.time;
        stats.births.iter_mut().chain(stats.deaths.iter_mut()).for_each(FlowCounter::new_step);
        let particles = &mut *ctx.particles;
        for &(i, k) in &self.copies {
            let b = &self.births[k];
            let x0 = particles.init_pos()[i];
            // As in the lifecycle: the copy takes the original's density, not the rest density.
            let copy = ParticleInit::new(x0, particles.mass()[i], particles.rho()[i], particles.h()[i])
                .with_velocity((b.velocity)(&x0, ctx.time))
                .with_status(LifeStatus::NewBorn)
                .with_material(particles.material()[i])
                .with_group(b.group);
            if self.copy_once {
                particles.status_mut()[i] = LifeStatus::Adult;
            }
            let mass = particles.mass()[i];
            particles.spawn(copy)?;
            stats.births[k].add(mass);
        }
        for &(i, k) in &self.kills {
            let mass = particles.mass()[i];
            particles.delete(i)?;
            stats.deaths[k].add(mass);
        }
        for &(i, k) in &self.backflow {
            let mass = particles.mass()[i];
            particles.delete(i)?;
            stats.births[k].backflow_count += 1;
            stats.births[k].backflow_mass += mass;
        }
        Ok(())
    }

    fn prescribe(&mut self, particles: &mut Particles<D>, time: f64) {
        let f = particles.fields();
        for i in 0..f.pos.len() {
            if f.alive[i] && matches!(f.status[i], LifeStatus::NewBorn | LifeStatus::Mother) {
                if let Some(k) = self.birth_index(f.group[i]) {
                    let x = if f.status[i] == LifeStatus::NewBorn { f.init_pos[i] } else { f.pos[i] };
                    f.vel[i] = (self.births[k].velocity)(&x, time);
                }
            }
        }
    }
}
