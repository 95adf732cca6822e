//! Probes: what a run's fluid does at a point, along a line, through a section and over a region
//! and a time window. Each visits every particle, for sampling between steps, not for the step
//! loop.
//!
//! The point probes are Shepard (kernel-weighted) averages over the fluid particles whose support
//! reaches the point: adults and new-borns of fluid materials, the particles whose state is the
//! flow's (dying particles carry a frozen state, walls and mothers a mirrored one).

use super::Simulation;
use crate::dim::Vector;
use crate::error::{Result, SphError};
use crate::kernel::Kernel;
use crate::status::LifeStatus;

/// A flat section through the fluid, for [`Simulation::flux`]: the part of the plane through
/// `point` with unit normal `normal` that lies within `radius` of `point` (a disc in 3D, a
/// segment in 2D, the point itself in 1D, where `radius` is not used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section<const D: usize> {
    /// The section's centre.
    pub point: Vector<D>,
    /// Unit normal: the flux counts positive along it.
    pub normal: Vector<D>,
    /// Extent of the section within its plane, from `point`.
    pub radius: f64,
}

impl<const D: usize> Section<D> {
    /// A section; refused with [`SphError::InvalidParameter`] for a non-finite point, a zero or
    /// non-finite normal (normalised here) or a radius that is not finite and > 0.
    pub fn new(point: Vector<D>, normal: Vector<D>, radius: f64) -> Result<Self> {
        if point.iter().any(|c| !c.is_finite()) {
            return Err(SphError::param("section point", f64::NAN, "must be finite"));
        }
        let l = normal.norm();
        if !(l.is_finite() && l > 0.0) {
            return Err(SphError::param("section normal length", l, "must be finite and > 0"));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(SphError::param("section radius", radius, "must be finite and > 0"));
        }
        Ok(Self { point, normal: normal / l, radius })
    }
}

impl<const D: usize, K: Kernel<D>> Simulation<D, K> {
    /// Whether particle `i` carries the flow's own state (an adult or new-born of a fluid).
    fn samples_flow(&self, i: usize) -> bool {
        let p = &self.particles;
        matches!(p.status()[i], LifeStatus::Adult | LifeStatus::NewBorn) && !self.mat[p.material()[i]].solid
    }

    /// The Shepard average `Σ f_i W_i / Σ W_i` of `f` over the flow's particles whose support
    /// reaches `x`; `None` where none does.
    fn shepard<T>(&self, x: &Vector<D>, zero: T, f: impl Fn(usize) -> T) -> Option<T>
    where
        T: std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
    {
        let p = &self.particles;
        let (mut sw, mut sum) = (0.0, zero);
        for i in p.alive_indices().filter(|&i| self.samples_flow(i)) {
            let w = self.kernel.w(self.periodic.min_image(p.pos()[i] - x).norm(), p.h()[i]);
            if w > 0.0 {
                sw += w;
                sum = sum + f(i) * w;
            }
        }
        (sw > 0.0).then(|| sum * (1.0 / sw))
    }

    /// Fluid pressure at a point (a probe): the Shepard average over the adults and new-borns of
    /// fluid materials whose support reaches `x`; `None` where none does.
    pub fn probe_pressure(&self, x: &Vector<D>) -> Option<f64> {
        self.shepard(x, 0.0, |i| self.particles.p()[i])
    }

    /// Fluid velocity at a point, as [`Simulation::probe_pressure`] averages the pressure.
    pub fn probe_velocity(&self, x: &Vector<D>) -> Option<Vector<D>> {
        self.shepard(x, Vector::zeros(), |i| self.particles.vel()[i])
    }

    /// Velocity and pressure at `n ≥ 2` points evenly spaced from `a` to `b` (both included):
    /// `(point, velocity, pressure)`, the last two `None` where no fluid reaches the point.
    pub fn probe_line(
        &self,
        a: &Vector<D>,
        b: &Vector<D>,
        n: usize,
    ) -> Vec<(Vector<D>, Option<Vector<D>>, Option<f64>)> {
        let n = n.max(2);
        (0..n)
            .map(|k| {
                let x = a + (b - a) * (k as f64 / (n - 1) as f64);
                (x, self.probe_velocity(&x), self.probe_pressure(&x))
            })
            .collect()
    }

    /// Volume flux through a section (per unit depth in 2D, per unit area in 1D):
    /// `Q = Σ V_i (v_i·n) w(d_i)` over the flow's particles whose projection on the plane lies on
    /// the section, `V_i = m_i/ρ_i`, `d_i` the distance from the plane and `w` the 1D cubic
    /// B-spline of smoothing length `2 h_i` (support `4 h_i`, `∫ w = 1`). Over particles evenly
    /// spaced along the normal, `h` one to two spacings, its samples sum to 1 within 5e-4
    /// wherever the plane lies (exactly at 1, 1.5 and 2), so a uniform flow's flux is exact to
    /// that. Multiply by the density for the mass flux.
    pub fn flux(&self, section: &Section<D>) -> f64 {
        let p = &self.particles;
        let n = section.normal;
        let bspline = |d: f64, h: f64| {
            let q = d.abs() / h;
            let s = 2.0 / (3.0 * h);
            if q < 1.0 {
                s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
            } else if q < 2.0 {
                s * 0.25 * (2.0 - q).powi(3)
            } else {
                0.0
            }
        };
        p.alive_indices()
            .filter(|&i| self.samples_flow(i))
            .map(|i| {
                let d = self.periodic.min_image(p.pos()[i] - section.point);
                let normal = d.dot(&n);
                let w = bspline(normal, 2.0 * p.h()[i]);
                if w > 0.0 && (D == 1 || (d - n * normal).norm() <= section.radius) {
                    p.mass()[i] / p.rho()[i] * p.vel()[i].dot(&n) * w
                } else {
                    0.0
                }
            })
            .sum()
    }
}

/// The fluid's velocity and pressure averaged over a region and a time window: each
/// [`RegionAverage::sample`] takes the volume-weighted mean `Σ V_i f_i / Σ V_i` over the flow's
/// particles whose centre the region holds, and the samples are averaged with equal weights
/// (sample at even intervals for a time average).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionAverage<const D: usize> {
    samples: usize,
    velocity: Vector<D>,
    pressure: f64,
    window: Option<(f64, f64)>,
}

impl<const D: usize> RegionAverage<D> {
    /// No sample yet.
    pub fn new() -> Self {
        Self { samples: 0, velocity: Vector::zeros(), pressure: 0.0, window: None }
    }

    /// Adds the present state of `sim` over the particles `inside` holds; a sample in which no
    /// fluid particle lies in the region is refused with [`SphError::Empty`] (an average over
    /// nothing would read as zero flow).
    pub fn sample<K: Kernel<D>>(&mut self, sim: &Simulation<D, K>, inside: impl Fn(&Vector<D>) -> bool) -> Result<()> {
        let p = sim.particles();
        let (mut vol, mut u, mut pr) = (0.0, Vector::<D>::zeros(), 0.0);
        for i in p.alive_indices().filter(|&i| sim.samples_flow(i) && inside(&p.pos()[i])) {
            let v = p.mass()[i] / p.rho()[i];
            vol += v;
            u += p.vel()[i] * v;
            pr += p.p()[i] * v;
        }
        if vol <= 0.0 {
            return Err(SphError::Empty(format!("no fluid particle in the averaging region at t = {}", sim.time())));
        }
        self.velocity += u / vol;
        self.pressure += pr / vol;
        self.samples += 1;
        let t = sim.time();
        self.window = Some(self.window.map_or((t, t), |(a, _)| (a, t)));
        Ok(())
    }

    /// Samples taken.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Times of the first and the last sample.
    pub fn window(&self) -> Option<(f64, f64)> {
        self.window
    }

    /// Mean velocity over the samples (`None` before the first).
    pub fn velocity(&self) -> Option<Vector<D>> {
        (self.samples > 0).then(|| self.velocity / self.samples as f64)
    }

    /// Mean pressure over the samples (`None` before the first).
    pub fn pressure(&self) -> Option<f64> {
        (self.samples > 0).then(|| self.pressure / self.samples as f64)
    }
}

impl<const D: usize> Default for RegionAverage<D> {
    fn default() -> Self {
        Self::new()
    }
}
