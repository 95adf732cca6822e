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
    pub(super) fn samples_flow(&self, i: usize) -> bool {
        let p = &self.particles;
        matches!(p.status()[i], LifeStatus::Adult | LifeStatus::NewBorn) && !self.mat[p.material()[i]].solid
    }

    /// Whether slot `i` is an adult of a fluid material: the developed flow, without the
    /// prescribed velocity of new-borns.
    fn fluid_adult(&self, i: usize) -> bool {
        let p = &self.particles;
        p.status()[i] == LifeStatus::Adult && !self.mat[p.material()[i]].solid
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

/// The fluid's velocity along a wall, averaged over time in bins along it: the near-wall
/// velocity from which a separated flow's reattachment point is read (Armaly et al. 1983; the
/// backward-facing step).
///
/// The wall is the line (or plane) through `origin` with unit tangent `along` and unit normal
/// `into` pointing into the fluid; each [`NearWallAverage::sample`] adds the velocity along
/// `along` of the fluid adults within `band` of the wall, in bins `bin` wide from `origin`
/// (those beyond the last bin count in it).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NearWallAverage<const D: usize> {
    origin: Vector<D>,
    along: Vector<D>,
    into: Vector<D>,
    band: f64,
    bin: f64,
    sum: Vec<f64>,
    count: Vec<usize>,
}

impl<const D: usize> NearWallAverage<D> {
    /// Bins over `length` along the wall; refused for non-finite vectors, zero directions, or a
    /// band, bin or length that is not finite and > 0.
    pub fn new(origin: Vector<D>, along: Vector<D>, into: Vector<D>, band: f64, bin: f64, length: f64) -> Result<Self> {
        if let Some(c) = origin.iter().find(|c| !c.is_finite()) {
            return Err(SphError::param("near-wall probe origin", *c, "must be finite"));
        }
        for (name, v) in [
            ("near-wall probe band", band),
            ("near-wall probe bin", bin),
            ("near-wall probe length", length),
            ("near-wall probe tangent (length)", along.norm()),
            ("near-wall probe normal (length)", into.norm()),
        ] {
            crate::error::check_positive(name, v)?;
        }
        let bins = ((length / bin).round() as usize).max(1);
        Ok(Self {
            origin,
            along: along.normalize(),
            into: into.normalize(),
            band,
            bin,
            sum: vec![0.0; bins],
            count: vec![0; bins],
        })
    }

    /// Adds the present velocities of `sim`'s fluid adults within the band.
    pub fn sample<K: Kernel<D>>(&mut self, sim: &Simulation<D, K>) {
        let p = sim.particles();
        for i in p.alive_indices().filter(|&i| sim.fluid_adult(i)) {
            let d = p.pos()[i] - self.origin;
            let (s, n) = (d.dot(&self.along), d.dot(&self.into));
            if n > self.band || s < 0.0 {
                continue;
            }
            let b = ((s / self.bin) as usize).min(self.sum.len() - 1);
            self.sum[b] += p.vel()[i].dot(&self.along);
            self.count[b] += 1;
        }
    }

    /// `(distance along the wall of the bin's centre, mean velocity)` per bin with samples.
    pub fn profile(&self) -> Vec<(f64, f64)> {
        (0..self.sum.len())
            .filter(|&b| self.count[b] > 0)
            .map(|b| ((b as f64 + 0.5) * self.bin, self.sum[b] / self.count[b] as f64))
            .collect()
    }

    /// Reattachment: where the mean near-wall velocity, smoothed along the wall by a running
    /// mean over `half` bins either side, turns from backward to forward downstream of the core
    /// of the eddy (the most negative smoothed velocity), linearly interpolated. Corner eddies
    /// and noise upstream of the core, where the near-wall flow hovers about zero, are passed
    /// over. `None` if nothing flows backward or the eddy reaches the last bin.
    ///
    /// Unsmoothed, the first sign change is biased short by the particle noise where the
    /// backflow fades: behind a step at Re 100 (10 particles per step height, averaged over
    /// 12–24 h/U) the bins scatter by about ±0.02 U about a backflow of 0.03 U, and the first
    /// crossing came at 2.94 h while the profile stays negative to 3.2–3.3 h; the backward-facing
    /// step example smooths over 3 bins, the quintic kernel's support.
    pub fn reattachment(&self, half: usize) -> Option<f64> {
        let raw = self.profile();
        let prof: Vec<(f64, f64)> = (0..raw.len())
            .map(|k| {
                let window = &raw[k.saturating_sub(half)..(k + half + 1).min(raw.len())];
                (raw[k].0, window.iter().map(|p| p.1).sum::<f64>() / window.len() as f64)
            })
            .collect();
        let core = prof.iter().enumerate().filter(|(_, p)| p.1 < 0.0).min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?.0;
        prof[core..]
            .windows(2)
            .find(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
    }
}

/// The fluid's velocity averaged over time on a grid of cubic (square in 2D) cells: each
/// [`GridAverage::sample`] adds the velocity of every fluid adult to its cell, and a cell's mean
/// is over all that it received. For maps of a mean flow (streamlines of the eddies behind a
/// step, say).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridAverage<const D: usize> {
    origin: Vector<D>,
    cell: f64,
    // A Vec, not an array: serde has no impls for arrays of generic length.
    shape: Vec<usize>,
    sum: Vec<Vector<D>>,
    count: Vec<usize>,
}

impl<const D: usize> GridAverage<D> {
    /// Cells of `cell` from `origin` covering `extent`; refused for a non-finite origin or a
    /// cell or extent that is not finite and > 0.
    pub fn new(origin: Vector<D>, extent: Vector<D>, cell: f64) -> Result<Self> {
        if let Some(c) = origin.iter().find(|c| !c.is_finite()) {
            return Err(SphError::param("grid average origin", *c, "must be finite"));
        }
        crate::error::check_positive("grid average cell", cell)?;
        for e in extent.iter() {
            crate::error::check_positive("grid average extent", *e)?;
        }
        let shape: Vec<usize> = (0..D).map(|k| (extent[k] / cell).ceil() as usize).collect();
        let n = shape.iter().product();
        Ok(Self { origin, cell, shape, sum: vec![Vector::zeros(); n], count: vec![0; n] })
    }

    /// Cells per axis.
    pub fn shape(&self) -> [usize; D] {
        std::array::from_fn(|k| self.shape[k])
    }

    /// Cell size.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// Adds the present velocities of `sim`'s fluid adults inside the grid.
    pub fn sample<K: Kernel<D>>(&mut self, sim: &Simulation<D, K>) {
        let p = sim.particles();
        'particles: for i in p.alive_indices().filter(|&i| sim.fluid_adult(i)) {
            let x = p.pos()[i];
            let (mut k, mut stride) = (0usize, 1usize);
            for a in 0..D {
                let c = ((x[a] - self.origin[a]) / self.cell).floor();
                if c < 0.0 || c as usize >= self.shape[a] {
                    continue 'particles;
                }
                k += c as usize * stride;
                stride *= self.shape[a];
            }
            self.sum[k] += p.vel()[i];
            self.count[k] += 1;
        }
    }

    /// `(cell centre, mean velocity)` of the cells with samples, the first axis fastest.
    pub fn cells(&self) -> Vec<(Vector<D>, Vector<D>)> {
        (0..self.sum.len())
            .filter(|&k| self.count[k] > 0)
            .map(|k| {
                let mut rest = k;
                let centre = Vector::<D>::from_fn(|a, _| {
                    let c = rest % self.shape[a];
                    rest /= self.shape[a];
                    self.origin[a] + (c as f64 + 0.5) * self.cell
                });
                (centre, self.sum[k] / self.count[k] as f64)
            })
            .collect()
    }
}
