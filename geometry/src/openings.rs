//! Inlets and outlets of the particle lifecycle built from a cross-section: a segment (2D) or a
//! disc (3D), its centre and the direction the fluid crosses it in.
//!
//! At an inlet the paper's mothers fill the kernel support behind the section (fixed, they
//! never move) and one layer of new-borns lies just in front of it; at an outlet one layer of
//! killers lies on the section itself. The section's sites are those of a lattice of the
//! particle spacing in the section's plane, centred on its centre, so that the new-borns line
//! up with the fluid of a channel or pipe of the same spacing and orientation.

use std::f64::consts::PI;

use sphkit::{Kernel, LifeStatus, ParticleInit, Result, Vector};
use sphkit_boundaries::profiles::VelocityFn;
use sphkit_boundaries::Lifecycle;

use crate::{finite, frame, positive, Resolution};

/// Smoothing length of killers, in spacings: small, so that they form a thin barrier which a
/// fluid particle touches only once it has crossed the section.
pub const KILLER_H: f64 = 0.3;

/// A cross-section of a vessel through which fluid enters or leaves.
#[derive(Debug, Clone, PartialEq)]
pub struct Opening<const D: usize> {
    centre: Vector<D>,
    normal: Vector<D>,
    radius: f64,
    dx: f64,
    section: Vec<Vector<D>>,
    rim: Vec<Vector<D>>,
}

fn check<const D: usize>(centre: &Vector<D>, normal: &Vector<D>, radius: f64, dx: f64) -> Result<Vector<D>> {
    finite("opening centre", centre)?;
    positive("opening half-width or radius", radius)?;
    positive("particle spacing", dx)?;
    let l = normal.norm();
    positive("opening direction (length)", l)?;
    Ok(normal / l)
}

impl Opening<2> {
    /// The segment of half-width `half_width` about `centre`, normal to `direction` (the way
    /// the fluid crosses it: into the vessel at an inlet, out of it at an outlet). Its sites
    /// are `round(2 · half_width / dx)` points `dx` apart, the outermost half a spacing from
    /// the segment's ends (on the walls' surface).
    pub fn segment(centre: Vector<2>, direction: Vector<2>, half_width: f64, dx: f64) -> Result<Self> {
        let normal = check(&centre, &direction, half_width, dx)?;
        let tangent = Vector::<2>::new(-normal[1], normal[0]);
        let n = ((2.0 * half_width / dx).round() as usize).max(1);
        let step = 2.0 * half_width / n as f64;
        let section = (0..n).map(|j| centre + tangent * (-half_width + (j as f64 + 0.5) * step)).collect();
        Ok(Self { centre, normal, radius: half_width, dx, section, rim: Vec::new() })
    }
}

impl Opening<3> {
    /// The disc of `radius` about `centre`, normal to `direction` (the way the fluid crosses
    /// it). Its sites are those of the square lattice of spacing `dx` in the disc's plane
    /// (axes from [`frame`]) whose cells are centred about `centre`, within the radius. A ring
    /// of killers half a spacing inside the rim, half a spacing apart, goes with an outlet,
    /// so that no fluid slips past the barrier between the outermost sites and the wall.
    pub fn disc(centre: Vector<3>, direction: Vector<3>, radius: f64, dx: f64) -> Result<Self> {
        let normal = check(&centre, &direction, radius, dx)?;
        let axes = frame(normal)?;
        let (e2, e3) = (axes.column(1).into_owned(), axes.column(2).into_owned());
        let n = (radius / dx).ceil() as i64;
        let mut section = Vec::new();
        for a in -n..n {
            for b in -n..n {
                let (u, v) = ((a as f64 + 0.5) * dx, (b as f64 + 0.5) * dx);
                if (u * u + v * v).sqrt() < radius {
                    section.push(centre + e2 * u + e3 * v);
                }
            }
        }
        let ring = radius - 0.5 * dx;
        let count = if ring > 0.0 { (2.0 * PI * ring / (0.5 * dx)).ceil() as usize } else { 0 };
        let rim = (0..count)
            .map(|k| {
                let phi = 2.0 * PI * k as f64 / count as f64;
                centre + (e2 * phi.cos() + e3 * phi.sin()) * ring
            })
            .collect();
        Ok(Self { centre, normal, radius, dx, section, rim })
    }
}

impl<const D: usize> Opening<D> {
    /// Centre of the section.
    pub fn centre(&self) -> Vector<D> {
        self.centre
    }

    /// Unit normal: the direction in which the fluid crosses the section.
    pub fn normal(&self) -> Vector<D> {
        self.normal
    }

    /// Half-width (2D) or radius (3D).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The section's sites (on the section itself).
    pub fn section(&self) -> &[Vector<D>] {
        &self.section
    }

    /// Where the new-borns of an inlet start: the section's sites half a spacing downstream.
    pub fn newborn_sites(&self) -> Vec<Vector<D>> {
        self.section.iter().map(|x| x + self.normal * (0.5 * self.dx)).collect()
    }

    /// Where the mothers of an inlet lie: `layers` layers of the section's sites behind it,
    /// `(k + ½) dx` upstream, layer by layer.
    pub fn mother_sites(&self, layers: usize) -> Vec<Vector<D>> {
        (0..layers)
            .flat_map(|k| self.section.iter().map(move |x| x - self.normal * ((k as f64 + 0.5) * self.dx)))
            .collect()
    }

    /// Where the killers of an outlet lie: the section's sites and, for a disc, the rim ring.
    pub fn killer_sites(&self) -> Vec<Vector<D>> {
        self.section.iter().chain(&self.rim).copied().collect()
    }

    /// The particles of a lifecycle inlet of `group`: the new-borns (smoothing length `res.h`,
    /// the inlet's velocity at their place at t = 0) and behind them the mothers, enough layers
    /// to cover the new-borns' kernel support (`⌈support · h / dx⌉`), with the smoothing length
    /// that makes a new-born copy itself back when it has moved one spacing
    /// ([`Lifecycle::mother_h_for_spacing`]). Give the same `group` to the
    /// [`sphkit_boundaries::Inlet`] of the [`Lifecycle`].
    pub fn inlet<K: Kernel<D>>(
        &self,
        res: &Resolution<D>,
        group: u32,
        kernel: &K,
        velocity: &VelocityFn<D>,
    ) -> Vec<ParticleInit<D>> {
        let support = kernel.support();
        let layers = (support * res.h / self.dx - 1e-9).ceil().max(1.0) as usize;
        let h_m = Lifecycle::<D>::mother_h_for_spacing(self.dx, self.dx, support);
        let newborns = self
            .newborn_sites()
            .into_iter()
            .map(|x| res.fluid(x).with_status(LifeStatus::NewBorn).with_velocity(velocity(&x, 0.0)).with_group(group));
        let mothers = self
            .mother_sites(layers)
            .into_iter()
            .map(|x| ParticleInit::new(x, res.mass(), res.rho0, h_m).with_status(LifeStatus::Mother).with_group(group));
        newborns.chain(mothers).collect()
    }

    /// The killers of a lifecycle outlet of `group`, with smoothing length [`KILLER_H`]` · dx`.
    /// Give the same `group` to the [`sphkit_boundaries::Outlet`] of the [`Lifecycle`].
    pub fn outlet(&self, res: &Resolution<D>, group: u32) -> Vec<ParticleInit<D>> {
        self.killer_sites()
            .into_iter()
            .map(|x| {
                ParticleInit::new(x, res.mass(), res.rho0, KILLER_H * self.dx)
                    .with_status(LifeStatus::Killer)
                    .with_group(group)
            })
            .collect()
    }
}
