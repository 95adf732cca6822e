//! Steady shear-thinning flow in a periodic channel (2D) or pipe (3D) driven by a body force,
//! with its exact profile: the shear stress at distance `r` from the centre plane is `τ = ρ F r`
//! (from the pipe's axis `ρ F r/2`); the flow curve `μ(γ̇) γ̇ = τ` is inverted for the shear
//! rate, and the velocity is its integral from the wall. Used by the `non_newtonian_channel`
//! example.

use sphkit::geometry::lattice;
use sphkit::{LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_geometry::pipe_rings;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::{GeneralisedNewtonian, ShearViscosity, BLOOD_DENSITY};

/// The exact steady velocity at distance `s` from the wall, for body force `f`: the shear stress
/// is `ρ F (R − s) k` with `k = 1` in the channel and `1/2` in the pipe.
pub struct Exact {
    radius: f64,
    /// (s, u) on a fine grid from the wall to the centre.
    table: Vec<(f64, f64)>,
}

impl Exact {
    /// The exact profile of `law` across a half width (or radius) `half` with the wall shear
    /// stress `stress_at_wall`.
    pub fn new(law: &ShearViscosity, half: f64, stress_at_wall: f64) -> Self {
        // Trapezoidal integral of γ̇(τ(s)) from the wall on 4000 intervals: the shear rate is
        // smooth (the regularised Casson law included), so the error is far below the SPH one.
        let n = 4000;
        let ds = half / n as f64;
        let rate = |s: f64| law.shear_rate_for_stress(stress_at_wall * (1.0 - s / half));
        let mut table = vec![(0.0, 0.0)];
        let (mut u, mut prev) = (0.0, rate(0.0));
        for k in 1..=n {
            let s = k as f64 * ds;
            let g = rate(s);
            u += 0.5 * (prev + g) * ds;
            prev = g;
            table.push((s, u));
        }
        Self { radius: half, table }
    }

    /// The exact velocity at distance `s` from the wall.
    pub fn at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.radius);
        let ds = self.table[1].0;
        let k = ((s / ds) as usize).min(self.table.len() - 2);
        let (s0, u0) = self.table[k];
        let (s1, u1) = self.table[k + 1];
        u0 + (u1 - u0) * (s - s0) / (s1 - s0)
    }

    /// The exact centreline velocity.
    pub fn centre(&self) -> f64 {
        self.table.last().unwrap().1
    }
}

/// Distance from the centre plane (2D) or the axis (3D, along x).
pub fn from_centre<const D: usize>(x: &Vector<D>) -> f64 {
    (1..D).map(|k| x[k] * x[k]).sum::<f64>().sqrt()
}

/// The channel (2D) or pipe (3D) of half width (radius) `half` along x, periodic over 12 spacings, with wall layers filling
/// the kernel's support.
pub fn build<const D: usize>(
    half: f64,
    law: ShearViscosity,
    n_across: usize,
    f: f64,
    c0: f64,
    rings: bool,
) -> Result<Simulation<D, QuinticSpline>> {
    let dx = 2.0 * half / n_across as f64;
    let h = dx;
    let depth = (sphkit::Kernel::<D>::support(&QuinticSpline) * h / dx).ceil() * dx;
    let lx = 12.0 * dx;
    let mass = BLOOD_DENSITY * dx.powi(D as i32);
    let mut min = Vector::<D>::repeat(-half - depth);
    let mut max = Vector::<D>::repeat(half + depth);
    (min[0], max[0]) = (0.0, lx);
    let mut inits = Vec::new();
    if D == 3 && rings {
        // Body-fitted: concentric rings of fluid and wall (`sphkit_geometry::pipe_rings`).
        let mut axis = Vector::<3>::zeros();
        axis[0] = 1.0;
        let pipe = pipe_rings(Vector::<3>::zeros(), axis, half, lx, dx, (depth / dx).round() as usize)?;
        for (samples, wall) in [(&pipe.fluid, false), (&pipe.wall, true)] {
            for s in samples {
                let x = Vector::<D>::from_fn(|k, _| s.pos[k]);
                let p = ParticleInit::new(x, BLOOD_DENSITY * s.volume, BLOOD_DENSITY, h);
                inits.push(if wall { p.with_status(LifeStatus::Wall) } else { p });
            }
        }
    } else {
        for x in lattice(min, max, dx) {
            let r = from_centre(&x);
            if r < half {
                inits.push(ParticleInit::new(x, mass, BLOOD_DENSITY, h));
            } else if r < half + depth {
                inits.push(ParticleInit::new(x, mass, BLOOD_DENSITY, h).with_status(LifeStatus::Wall));
            }
        }
    }
    let mut g = Vector::<D>::zeros();
    g[0] = f;
    SimulationBuilder::new(Particles::from_inits(inits)?, QuinticSpline)
        .material(GeneralisedNewtonian::blood(c0, law)?)
        .boundary(Periodic::along(0, 0.0, lx)?)
        .params(SolverParams { body_force: g, ..Default::default() })
        .build()
}

/// SPH profile over bins one spacing wide of the distance from the wall: (mean distance, mean
/// u, mean exact u of the bin's particles, mean μ).
pub fn profile<const D: usize>(
    sim: &Simulation<D, QuinticSpline>,
    half: f64,
    dx: f64,
    exact: &Exact,
) -> Vec<(f64, f64, f64, f64)> {
    let bins = (half / dx).round() as usize;
    let p = sim.particles();
    let mut sum = vec![(0.0, 0.0, 0.0, 0.0, 0usize); bins];
    for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
        let s = (half - from_centre(&p.pos()[i])).max(0.0);
        let b = ((s / dx) as usize).min(bins - 1);
        sum[b].0 += s;
        sum[b].1 += p.vel()[i][0];
        sum[b].2 += exact.at(s);
        sum[b].3 += sim.viscosities()[i];
        sum[b].4 += 1;
    }
    sum.iter()
        .map(|&(s, u, e, mu, c)| {
            let c = c.max(1) as f64;
            (s / c, u / c, e / c, mu / c)
        })
        .collect()
}
