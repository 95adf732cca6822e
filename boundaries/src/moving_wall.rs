//! Walls that move: a piston, a lid, a vessel wall on a prescribed path.
//!
//! A wall particle shows the fluid its own velocity: the Adami et al. (2012) dummy velocity
//! `2 v_w − ṽ_f` gives no-slip relative to `v_w`, the continuity term reads `v_w`, and the wall's
//! pressure takes the inertial force of its frame, `g − a_w`, from the particle's acceleration.
//! The engine never integrates a wall (it is fixed); this boundary writes `v_w(t)` and `a_w(t)`
//! into the wall particles of one group and, for a wall that translates, moves them with the
//! midpoint velocity of each step (the fluid's leapfrog drift).

use std::sync::Arc;

use sphkit::{Boundary, LifeStatus, Particles, Result, SphError, StepContext, Vector};

/// A prescribed vector function of time (a wall's velocity or acceleration).
pub type MotionFn<const D: usize> = Arc<dyn Fn(f64) -> Vector<D> + Send + Sync>;

/// The wall particles of one group moving with a prescribed velocity `v_w(t)`.
///
/// * [`MovingWall::translating`]: the particles move with the wall (a piston pushing normal to
///   itself, a wall carried along). Its time step is the fluid's; keep `|v_w| dt` well under the
///   spacing (it is, while `|v_w|` is below the sound speed).
/// * [`MovingWall::sliding`]: the particles stay where they are and only show the fluid their
///   velocity, for a wall that moves along itself (a driven lid, a belt): the surface does not
///   change, so the particles need not travel with it.
///
/// The acceleration `a_w(t)` enters the wall pressure; without [`MovingWall::with_acceleration`]
/// it is zero, exact for a wall at constant velocity (an impulsive start included), not for an
/// oscillating one.
#[derive(Clone)]
pub struct MovingWall<const D: usize> {
    group: u32,
    velocity: MotionFn<D>,
    acceleration: Option<MotionFn<D>>,
    translates: bool,
}

impl<const D: usize> std::fmt::Debug for MovingWall<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MovingWall")
            .field("group", &self.group)
            .field("translates", &self.translates)
            .field("velocity(0)", &(self.velocity)(0.0).as_slice())
            .finish()
    }
}

impl<const D: usize> MovingWall<D> {
    /// The wall particles of `group` translate with velocity `velocity(t)`.
    pub fn translating(group: u32, velocity: impl Fn(f64) -> Vector<D> + Send + Sync + 'static) -> Self {
        Self { group, velocity: Arc::new(velocity), acceleration: None, translates: true }
    }

    /// The wall particles of `group` keep their places and move along the wall's surface with
    /// velocity `velocity(t)` (which should be tangential to it).
    pub fn sliding(group: u32, velocity: impl Fn(f64) -> Vector<D> + Send + Sync + 'static) -> Self {
        Self { group, velocity: Arc::new(velocity), acceleration: None, translates: false }
    }

    /// The wall's acceleration `a_w(t)` (the time derivative of its velocity), for the wall
    /// pressure.
    pub fn with_acceleration(mut self, acceleration: impl Fn(f64) -> Vector<D> + Send + Sync + 'static) -> Self {
        self.acceleration = Some(Arc::new(acceleration));
        self
    }

    /// The group tag of the wall particles it moves.
    pub fn group(&self) -> u32 {
        self.group
    }

    fn is_member(&self, p: &Particles<D>, i: usize) -> bool {
        p.alive()[i] && p.status()[i] == LifeStatus::Wall && p.group()[i] == self.group
    }

    fn sample(&self, t: f64) -> (Vector<D>, Vector<D>) {
        let v = (self.velocity)(t);
        let a = self.acceleration.as_ref().map_or_else(Vector::zeros, |a| a(t));
        (v, a)
    }
}

/// Times at which the prescriptions are sampled for the checkpoint fingerprint and checked.
const SAMPLES: [f64; 6] = [0.0, 1e-3, 1e-2, 0.1, 1.0, 10.0];

impl<const D: usize> Boundary<D> for MovingWall<D> {
    fn name(&self) -> &str {
        if self.translates {
            "moving wall (translating)"
        } else {
            "moving wall (sliding)"
        }
    }

    fn validate(&self, particles: &Particles<D>, _support: f64) -> Result<()> {
        if !(0..particles.len()).any(|i| self.is_member(particles, i)) {
            return Err(SphError::IncompatibleBoundary {
                boundary: self.name().into(),
                reason: format!("no wall particle carries group {}", self.group),
            });
        }
        for t in SAMPLES {
            let (v, a) = self.sample(t);
            if v.iter().chain(a.iter()).any(|c| !c.is_finite()) {
                return Err(SphError::param(
                    format!("moving wall (group {}) velocity or acceleration at t = {t}", self.group),
                    f64::NAN,
                    "must be finite",
                ));
            }
        }
        Ok(())
    }

    fn after_drift(&mut self, ctx: &mut StepContext<'_, D>) -> Result<()> {
        if !self.translates {
            return Ok(());
        }
        // The midpoint velocity over the step just drifted, as the fluid's.
        let v = (self.velocity)(ctx.time - 0.5 * ctx.dt);
        if v.iter().any(|c| !c.is_finite()) {
            return Err(SphError::param(
                format!("moving wall (group {}) velocity at t = {}", self.group, ctx.time - 0.5 * ctx.dt),
                f64::NAN,
                "must be finite",
            ));
        }
        let p = &mut *ctx.particles;
        for i in 0..p.len() {
            if self.is_member(p, i) {
                let x = p.pos()[i] + v * ctx.dt;
                p.pos_mut()[i] = ctx.periodic.wrap(x);
            }
        }
        Ok(())
    }

    fn prescribe(&mut self, particles: &mut Particles<D>, time: f64) {
        let (v, a) = self.sample(time);
        for i in 0..particles.len() {
            if self.is_member(particles, i) {
                particles.vel_mut()[i] = v;
                particles.acc_mut()[i] = a;
            }
        }
    }

    fn fingerprint(&self, _particles: &Particles<D>) -> Vec<(String, Vec<u8>)> {
        let mut bytes = vec![self.translates as u8];
        bytes.extend(self.group.to_le_bytes());
        for t in SAMPLES {
            let (v, a) = self.sample(t);
            for c in v.iter().chain(a.iter()) {
                bytes.extend(c.to_le_bytes());
            }
        }
        vec![(format!("moving wall {}", self.group), bytes)]
    }
}
