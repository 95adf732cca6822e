//! Wall shear stress: the tangential traction the fluid's viscous stress exerts on a wall,
//! `τ_w = μ (L + Lᵀ) n − ((μ (L + Lᵀ) n)·n) n` with `n` the wall's unit normal into the fluid,
//! and its time statistics over a window (TAWSS, OSI, relative residence time).
//!
//! The velocity gradient `L` at a point on the wall surface comes from a weighted least-squares
//! fit of the fluid particles on the fluid side within a radius,
//! `v_f = v_s + L r + ½ rᵀ H r` (`r` from the site), quadratic so that it is exact for a
//! parabolic profile (Poiseuille) and its error for a smooth profile is of the order of the
//! radius squared times the profile's third derivative. A first-order fit (a corrected SPH
//! gradient, or the one-sided difference `u(d)/d`) is biased by the curvature of the profile
//! over the support: in a channel 20 particles across the one-sided difference at 1.5 dx
//! underestimates the Poiseuille wall shear by 7.5 %. The velocity at the wall `v_s` is a
//! coefficient of the fit, not held at the wall's velocity: dummy-particle walls let the fluid
//! slip by a small fraction of a spacing, and read as shear that slip biased the stress. In the
//! Poiseuille start-up at 20 across the first fluid rows run about 1e-7 m/s (0.4 % of the
//! centreline velocity) faster than the series, uniformly; holding `v_s = 0` made the steady
//! wall shear 5.5 % high, the free `v_s` 0.1 %. The fit reads only particle positions, so it
//! serves a staircase lattice wall and a body-fitted one alike.
//!
//! The sites are places on the wall surface with the normal into the fluid, given by the
//! caller (`sphkit_geometry::wall_sites` makes them from a shape and the first wall layer).

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::dim::{Tensor, Vector};
use crate::error::{Result, SphError};
use crate::kernel::Kernel;
use crate::material::LocalFlow;

use super::point_grid::PointGrid;
use super::Simulation;

/// A place on a wall where the shear stress is measured: a point of the wall surface and the
/// wall's unit normal there, pointing into the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallSite<const D: usize> {
    /// The point on the wall surface.
    pub point: Vector<D>,
    /// Unit normal into the fluid.
    pub normal: Vector<D>,
}

impl<const D: usize> WallSite<D> {
    /// A site at `point` with the normal `normal` (any length but zero; it is normalised).
    pub fn new(point: Vector<D>, normal: Vector<D>) -> Result<Self> {
        if !point.iter().chain(normal.iter()).all(|x| x.is_finite()) {
            return Err(SphError::param("wall site", f64::NAN, "point and normal must be finite"));
        }
        let l = normal.norm();
        if l == 0.0 {
            return Err(SphError::param("wall site normal", 0.0, "must not be zero"));
        }
        Ok(Self { point, normal: normal / l })
    }
}

/// The wall shear at one site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallShear<const D: usize> {
    /// The wall shear stress vector: the tangential part of the viscous traction the fluid
    /// exerts on the wall (in the fluid's units of pressure).
    pub stress: Vector<D>,
    /// The velocity gradient `L = ∇v` of the fit at the wall (`L[(a, b)] = ∂v_a/∂x_b`).
    pub velocity_gradient: Tensor<D>,
    /// The shear rate `√(2 D:D)` at the wall.
    pub shear_rate: f64,
    /// The viscosity the stress was taken with (the fluid material's at that shear rate).
    pub viscosity: f64,
    /// The fluid velocity the fit gives at the wall point; against the wall's own velocity it
    /// is the slip of the SPH solution there.
    pub velocity: Vector<D>,
    /// Fluid particles in the fit.
    pub samples: usize,
}

/// Number of fit coefficients per velocity component: the velocity at the site, the gradient
/// and the Hessian's upper triangle.
const fn unknowns(d: usize) -> usize {
    1 + d + d * (d + 1) / 2
}

impl<const D: usize, K: Kernel<D>> Simulation<D, K> {
    /// The wall shear at `site` from the flow's particles (adults and new-borns of fluid
    /// materials) on the fluid side within `radius` of the site, weighted by the kernel of
    /// support `radius`. `None` where fewer particles than twice the fit's unknowns (12 in 2D,
    /// 20 in 3D) are in reach, or where they do not span the fit: take `radius` at least about
    /// 3 particle spacings.
    pub fn wall_shear(&self, site: &WallSite<D>, radius: f64) -> Option<WallShear<D>> {
        if !(radius.is_finite() && radius > 0.0) {
            return None;
        }
        self.shear_of(site, radius, self.particles.alive_indices())
    }

    /// [`Simulation::wall_shear`] from the particles `candidates` (live slots in increasing
    /// order, a superset of the flow's particles within `radius`): the sums of the fit then add
    /// up in slot order whichever way the candidates were found.
    fn shear_of(
        &self,
        site: &WallSite<D>,
        radius: f64,
        candidates: impl Iterator<Item = usize>,
    ) -> Option<WallShear<D>> {
        let p = &self.particles;
        let h_fit = radius / self.kernel.support();
        let n = site.normal;
        let mut near: Vec<(Vector<D>, f64, usize)> = Vec::new();
        for i in candidates {
            let r = self.periodic.min_image(p.pos()[i] - site.point);
            let d = r.norm();
            if d >= radius {
                continue;
            }
            let w = self.kernel.w(d, h_fit);
            if self.samples_flow(i) && r.dot(&n) > 0.0 && w > 0.0 {
                near.push((r, w, i));
            }
        }
        let m = unknowns(D);
        if near.len() < 2 * m {
            return None;
        }
        // Coordinates scaled by the radius, so that the normal matrix is of order one.
        let basis = |r: &Vector<D>| -> DVector<f64> {
            let s = r / radius;
            let mut phi = DVector::zeros(m);
            phi[0] = 1.0;
            let mut k = 1;
            for a in 0..D {
                phi[k] = s[a];
                k += 1;
            }
            for a in 0..D {
                for b in a..D {
                    phi[k] = if a == b { 0.5 * s[a] * s[a] } else { s[a] * s[b] };
                    k += 1;
                }
            }
            phi
        };
        let mut normal_matrix = DMatrix::<f64>::zeros(m, m);
        let mut rhs = DMatrix::<f64>::zeros(m, D);
        let mut rho = 0.0;
        let mut nearest = (f64::INFINITY, near[0].2);
        for (r, w, i) in &near {
            let phi = basis(r);
            normal_matrix += &phi * phi.transpose() * *w;
            let dv = p.vel()[*i];
            for a in 0..D {
                for k in 0..m {
                    rhs[(k, a)] += w * phi[k] * dv[a];
                }
            }
            rho += w * p.rho()[*i];
            if r.norm() < nearest.0 {
                nearest = (r.norm(), *i);
            }
        }
        let wsum: f64 = near.iter().map(|x| x.1).sum();
        // An ill-spanned fit (particles on a line, or all at one distance) has a singular
        // normal matrix: Cholesky fails or its pivots collapse.
        let chol = normal_matrix.cholesky()?;
        let diag_min = chol.l().diagonal().iter().fold(f64::INFINITY, |a, &b| a.min(b));
        let diag_max = chol.l().diagonal().iter().fold(0.0f64, |a, &b| a.max(b));
        if diag_min.is_nan() || diag_min <= 1e-6 * diag_max {
            return None;
        }
        let coef = chol.solve(&rhs);
        let l = Tensor::<D>::from_fn(|a, b| coef[(1 + b, a)] / radius);
        let velocity = Vector::<D>::from_fn(|a, _| coef[(0, a)]);
        let flow = LocalFlow::new(l, rho / wsum, Tensor::zeros());
        let mu = self.materials[p.material()[nearest.1]].pairwise_viscosity(&flow);
        let traction = (l + l.transpose()) * n * mu;
        let stress = traction - n * traction.dot(&n);
        Some(WallShear {
            stress,
            velocity_gradient: l,
            shear_rate: flow.shear_rate,
            velocity,
            viscosity: mu,
            samples: near.len(),
        })
    }

    /// [`Simulation::wall_shear`] at every site, in parallel (each site reads the particles
    /// alone, so the result does not depend on the number of threads), bitwise as one site at a
    /// time. The flow's particles are binned once in cells of the radius, and each site reads
    /// the cells around it: one pass over the store in all, not one per site.
    pub fn wall_shears(&self, sites: &[WallSite<D>], radius: f64) -> Vec<Option<WallShear<D>>> {
        if !(radius.is_finite() && radius > 0.0) {
            return vec![None; sites.len()];
        }
        let p = &self.particles;
        let grid = PointGrid::new(p.pos(), p.alive_indices().filter(|&i| self.samples_flow(i)), radius);
        sites
            .par_iter()
            .map_init(Vec::new, |near, s| {
                grid.candidates(&s.point, &self.periodic, near);
                self.shear_of(s, radius, near.iter().map(|&i| i as usize))
            })
            .collect()
    }
}

/// Wall shear statistics over a time window, per site: each [`WallShearAverage::add`] takes one
/// sample of every site with equal weight (sample at even intervals):
/// TAWSS `= ⟨|τ_w|⟩`, OSI `= ½ (1 − |⟨τ_w⟩| / ⟨|τ_w|⟩)` (0 for a shear that keeps its direction,
/// ½ for one that reverses as much as it goes forward) and the relative residence time
/// RRT `= 1 / ((1 − 2 OSI) TAWSS) = 1/|⟨τ_w⟩|`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WallShearAverage<const D: usize> {
    sum: Vec<Vector<D>>,
    sum_abs: Vec<f64>,
    count: Vec<usize>,
    window: Option<(f64, f64)>,
}

impl<const D: usize> WallShearAverage<D> {
    /// An empty average over `sites` sites.
    pub fn new(sites: usize) -> Self {
        Self { sum: vec![Vector::zeros(); sites], sum_abs: vec![0.0; sites], count: vec![0; sites], window: None }
    }

    /// Adds the sample at `time` (one entry per site; `None` where a site had no fit).
    pub fn add(&mut self, time: f64, shears: &[Option<WallShear<D>>]) -> Result<()> {
        if shears.len() != self.sum.len() {
            return Err(SphError::param(
                "wall shear sample",
                shears.len() as f64,
                format!("has one entry per site: {} sites", self.sum.len()),
            ));
        }
        for (k, s) in shears.iter().enumerate() {
            if let Some(s) = s {
                self.sum[k] += s.stress;
                self.sum_abs[k] += s.stress.norm();
                self.count[k] += 1;
            }
        }
        self.window = Some(self.window.map_or((time, time), |(a, _)| (a, time)));
        Ok(())
    }

    /// First and last sample times.
    pub fn window(&self) -> Option<(f64, f64)> {
        self.window
    }

    /// The time-averaged wall shear stress vector `⟨τ_w⟩` per site.
    pub fn mean(&self) -> Vec<Option<Vector<D>>> {
        (0..self.sum.len()).map(|k| (self.count[k] > 0).then(|| self.sum[k] / self.count[k] as f64)).collect()
    }

    /// TAWSS `⟨|τ_w|⟩` per site.
    pub fn tawss(&self) -> Vec<Option<f64>> {
        (0..self.sum.len()).map(|k| (self.count[k] > 0).then(|| self.sum_abs[k] / self.count[k] as f64)).collect()
    }

    /// OSI per site (`None` where the shear was zero throughout or never sampled).
    pub fn osi(&self) -> Vec<Option<f64>> {
        (0..self.sum.len())
            .map(|k| (self.sum_abs[k] > 0.0).then(|| 0.5 * (1.0 - self.sum[k].norm() / self.sum_abs[k])))
            .collect()
    }

    /// Relative residence time `1/|⟨τ_w⟩|` per site (`None` where the mean shear is zero).
    pub fn rrt(&self) -> Vec<Option<f64>> {
        self.mean().into_iter().map(|m| m.and_then(|m| (m.norm() > 0.0).then(|| 1.0 / m.norm()))).collect()
    }
}
