//! The weakly compressible SPH solver and its time integration.
//!
//! Equations (per particle `i`, sums over neighbours `j`, `∇_i W_ij` evaluated with `h̄ = (h_i+h_j)/2`):
//!
//! * continuity: `dρ_i/dt = Σ m_j (v_i − v_j)·∇_i W_ij` (+ δ-SPH diffusion
//!   `δ h̄ c0 Σ 2 (ρ_j − ρ_i) (x_j − x_i)·∇_i W_ij / (r² + 0.01h̄²) · m_j/ρ_j`, fluid pairs only);
//! * momentum: `dv_i/dt = Σ m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I)·∇_i W_ij + F_visc + g` with
//!   `σ = −pI + S` (Eqs. 4 and 9 of the reference paper) and the Monaghan term `Π_ij` if enabled;
//! * laminar viscosity, when a material gives [`Material::pairwise_viscosity`]: the Morris, Fox &
//!   Zhu (1997) form `Σ m_j (μ_i + μ_j)/(ρ_i ρ_j) · (r_ij·∇_i W_ij)/(r² + 0.01h̄²) · (v_i − v_j)`.
//!   It is used instead of differentiating the SPH stress of Eqs. 10–11 twice because it needs
//!   only first derivatives of the kernel and stays accurate next to walls at 20–40 particles
//!   across a channel; materials that want the paper's tensor form return the viscous stress from
//!   [`Material::extra_stress`] instead;
//! * walls: fixed [`LifeStatus::Wall`] particles get the pressure, density and velocity of Adami,
//!   Hu & Adams (2012): `p_w = (Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f r_wf W_wf)/Σ_f W_wf` and the dummy
//!   velocity `2 v_w − ṽ_f`, which gives no-slip through the viscous term.
//!
//! Time integration is a kick–drift–kick leapfrog (velocity Verlet) with one force evaluation per
//! step: `v += dt/2·a; x += dt·v; search; a = f(x, v, ρ); v += dt/2·a` (density and material state
//! kicked alongside the velocity). The step is the minimum of the acoustic, viscous and force
//! limits. Every loop is a rayon parallel loop in which each particle sums its own interactions in
//! the sorted order of its neighbour list, so results are bitwise identical for any thread count.

mod params;

pub use params::{ArtificialViscosity, SolverParams};

use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::boundary::{Boundary, PeriodicBox, StepContext};
use crate::dim::{Tensor, Vector};
use crate::error::{check_positive, Result, SphError};
use crate::kernel::Kernel;
use crate::material::Material;
use crate::neighbour::{CellList, NeighbourList, NeighbourSearch};
use crate::particles::Particles;
use crate::status::LifeStatus;

/// Wall-clock time spent, for throughput reports.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timings {
    /// Time in neighbour searches (including re-searches after spawns and sorting).
    pub search: Duration,
    /// Time in [`Simulation::step`] altogether.
    pub total: Duration,
    /// Steps taken.
    pub steps: u64,
    /// Sum over steps of the number of integrated (adult and new-born) particles.
    pub particle_steps: u64,
}

/// Material constants copied out of the trait objects once, so the pair loop makes no virtual call.
#[derive(Debug, Clone, Copy)]
struct MatInfo {
    rho0: f64,
    c0: f64,
    mu: f64,
    nu: f64,
    needs_grad: bool,
    has_state: bool,
}

/// A running SPH simulation in `D` dimensions with kernel `K`.
pub struct Simulation<const D: usize, K: Kernel<D>> {
    particles: Particles<D>,
    kernel: K,
    materials: Vec<Box<dyn Material<D>>>,
    mat: Vec<MatInfo>,
    boundaries: Vec<Box<dyn Boundary<D>>>,
    search: Box<dyn NeighbourSearch<D>>,
    neighbours: NeighbourList,
    params: SolverParams<D>,
    periodic: PeriodicBox<D>,
    time: f64,
    step: u64,
    dt: f64,
    timings: Timings,
    /// Velocity seen by neighbours: the dummy velocity for walls, the velocity otherwise.
    vel_seen: Vec<Vector<D>>,
    /// Extra stress used in the momentum equation.
    tau: Vec<Tensor<D>>,
    /// Wall pressure and density before they are applied.
    wall_scratch: Vec<(f64, f64)>,
}

/// Builds a [`Simulation`], validating everything it is given.
pub struct SimulationBuilder<const D: usize, K: Kernel<D>> {
    particles: Particles<D>,
    kernel: K,
    materials: Vec<Box<dyn Material<D>>>,
    boundaries: Vec<Box<dyn Boundary<D>>>,
    search: Option<Box<dyn NeighbourSearch<D>>>,
    params: SolverParams<D>,
}

impl<const D: usize, K: Kernel<D>> SimulationBuilder<D, K> {
    /// Starts a builder with the particles and the kernel. Defaults: no material (add at least one),
    /// no boundary, a [`CellList`] search, [`SolverParams::default`].
    pub fn new(particles: Particles<D>, kernel: K) -> Self {
        Self {
            particles,
            kernel,
            materials: Vec::new(),
            boundaries: Vec::new(),
            search: None,
            params: SolverParams::default(),
        }
    }

    /// Registers a material; particles refer to it by its index in registration order.
    pub fn material(mut self, m: impl Material<D> + 'static) -> Self {
        self.materials.push(Box::new(m));
        self
    }

    /// Adds a boundary strategy; several are applied in the order added.
    pub fn boundary(mut self, b: impl Boundary<D> + 'static) -> Self {
        self.boundaries.push(Box::new(b));
        self
    }

    /// Adds an already boxed boundary strategy.
    pub fn boxed_boundary(mut self, b: Box<dyn Boundary<D>>) -> Self {
        self.boundaries.push(b);
        self
    }

    /// Chooses the neighbour search.
    pub fn search(mut self, s: impl NeighbourSearch<D> + 'static) -> Self {
        self.search = Some(Box::new(s));
        self
    }

    /// Sets the solver parameters.
    pub fn params(mut self, p: SolverParams<D>) -> Self {
        self.params = p;
        self
    }

    /// Validates the set-up and computes the initial rates and time step.
    pub fn build(self) -> Result<Simulation<D, K>> {
        let SimulationBuilder { mut particles, kernel, materials, boundaries, search, params } = self;
        params.validate()?;
        check_positive("kernel support", kernel.support())?;
        if particles.n_alive() == 0 {
            return Err(SphError::Empty("the simulation has no particles".into()));
        }
        if materials.is_empty() {
            return Err(SphError::Empty("no material registered".into()));
        }
        let mut mat = Vec::with_capacity(materials.len());
        for m in &materials {
            check_positive(&format!("{}: rest density", m.name()), m.rest_density())?;
            check_positive(&format!("{}: sound speed", m.name()), m.sound_speed())?;
            crate::error::check_non_negative(&format!("{}: viscosity", m.name()), m.pairwise_viscosity())?;
            mat.push(MatInfo {
                rho0: m.rest_density(),
                c0: m.sound_speed(),
                mu: m.pairwise_viscosity(),
                nu: m.kinematic_viscosity(),
                needs_grad: m.needs_velocity_gradient(),
                has_state: m.has_state(),
            });
        }
        for i in particles.alive_indices() {
            let m = particles.material()[i];
            if m >= materials.len() {
                return Err(SphError::UnknownMaterial { index: i, material: m, count: materials.len() });
            }
        }
        let mut periodic = PeriodicBox::none();
        for b in &boundaries {
            if let Some(pb) = b.periodic() {
                periodic = periodic.merge(&pb)?;
            }
        }
        for i in particles.alive_indices() {
            let x = particles.pos()[i];
            for k in 0..D {
                if periodic.axes[k] && !(x[k] >= periodic.min[k] && x[k] < periodic.max[k]) {
                    return Err(SphError::OutsidePeriodicBox {
                        index: i,
                        position: x.as_slice().to_vec(),
                        axis: k,
                        min: periodic.min[k],
                        max: periodic.max[k],
                    });
                }
            }
        }
        for b in &boundaries {
            b.validate(&particles, kernel.support())?;
        }
        // Walls, mothers and killers never move, whatever the caller set.
        for i in 0..particles.len() {
            if matches!(particles.status()[i], LifeStatus::Wall | LifeStatus::Mother | LifeStatus::Killer) {
                particles.fixed_mut()[i] = true;
            }
        }
        let mut sim = Simulation {
            particles,
            kernel,
            materials,
            mat,
            boundaries,
            search: search.unwrap_or_else(|| Box::new(CellList::<D>::new())),
            neighbours: NeighbourList::new(),
            params,
            periodic,
            time: 0.0,
            step: 0,
            dt: 0.0,
            timings: Timings::default(),
            vel_seen: Vec::new(),
            tau: Vec::new(),
            wall_scratch: Vec::new(),
        };
        sim.initialize()?;
        Ok(sim)
    }
}

impl<const D: usize, K: Kernel<D>> Simulation<D, K> {
    /// The particle store.
    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }

    /// The particle store, mutable (e.g. to change prescribed values between steps). Changes take
    /// effect from the next step.
    pub fn particles_mut(&mut self) -> &mut Particles<D> {
        &mut self.particles
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of completed steps.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// The time step the next [`Simulation::step`] will take.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// The registered materials.
    pub fn materials(&self) -> &[Box<dyn Material<D>>] {
        &self.materials
    }

    /// The boundary strategies, in the order they are applied.
    pub fn boundaries(&self) -> &[Box<dyn Boundary<D>>] {
        &self.boundaries
    }

    /// The boundary strategies, mutable (e.g. to read their bookkeeping and reset counters).
    pub fn boundaries_mut(&mut self) -> &mut [Box<dyn Boundary<D>>] {
        &mut self.boundaries
    }

    /// The current neighbour lists.
    pub fn neighbours(&self) -> &NeighbourList {
        &self.neighbours
    }

    /// The solver parameters.
    pub fn params(&self) -> &SolverParams<D> {
        &self.params
    }

    /// The periodic box in force (merged from the boundaries).
    pub fn periodic(&self) -> &PeriodicBox<D> {
        &self.periodic
    }

    /// Timings accumulated so far.
    pub fn timings(&self) -> &Timings {
        &self.timings
    }

    fn initialize(&mut self) -> Result<()> {
        self.wrap_positions();
        self.search_neighbours()?;
        self.prescribe();
        self.compute_rates();
        self.dt = self.compute_dt();
        self.check_sanity()?;
        Ok(())
    }

    fn search_neighbours(&mut self) -> Result<()> {
        let t0 = Instant::now();
        let support = self.kernel.support();
        self.search.search(&self.particles, support, &self.periodic, &mut self.neighbours)?;
        self.timings.search += t0.elapsed();
        Ok(())
    }

    fn wrap_positions(&mut self) {
        if self.periodic.any() {
            let pb = self.periodic;
            self.particles.pos_mut().par_iter_mut().for_each(|x| *x = pb.wrap(*x));
        }
    }

    fn prescribe(&mut self) {
        let t = self.time;
        for b in &mut self.boundaries {
            b.prescribe(&mut self.particles, t);
        }
    }

    fn run_hooks(&mut self, after_search: bool) -> Result<()> {
        let mut boundaries = std::mem::take(&mut self.boundaries);
        let mut ctx = StepContext {
            particles: &mut self.particles,
            time: self.time,
            dt: self.dt,
            step: self.step,
            periodic: &self.periodic,
            support: self.kernel.support(),
        };
        let mut res = Ok(());
        for b in &mut boundaries {
            res = if after_search {
                b.after_neighbour_search(&mut ctx, &self.neighbours)
            } else {
                b.after_drift(&mut ctx)
            };
            if res.is_err() {
                break;
            }
        }
        self.boundaries = boundaries;
        res
    }

    /// Advances by one step of the current time step.
    pub fn step(&mut self) -> Result<()> {
        let dt = self.dt;
        self.step_with(dt)
    }

    /// Advances until `t_end`, shortening the last step to land on it exactly.
    pub fn run_until(&mut self, t_end: f64) -> Result<()> {
        while self.time < t_end - 1e-12 * t_end.abs().max(self.dt) {
            let dt = self.dt.min(t_end - self.time);
            self.step_with(dt)?;
        }
        Ok(())
    }

    /// Advances by one step of the given size (≤ the stable step is the caller's responsibility).
    pub fn step_with(&mut self, dt: f64) -> Result<()> {
        check_positive("dt", dt)?;
        let t0 = Instant::now();
        self.kick(0.5 * dt);
        self.time += 0.5 * dt;
        self.prescribe();
        self.drift(dt);
        self.time += 0.5 * dt;
        self.dt = dt;
        self.run_hooks(false)?;

        self.search_neighbours()?;
        let sort = self.params.sort_every > 0 && (self.step + 1) % self.params.sort_every == 0;
        if sort {
            if let Some(order) = self.search.cell_order().map(|o| o.to_vec()) {
                self.particles.reorder(&order)?;
                self.search_neighbours()?;
            }
        }
        self.run_hooks(true)?;
        if self.neighbours.generation() != self.particles.generation() {
            self.search_neighbours()?;
        }
        self.compute_rates();
        self.kick(0.5 * dt);
        self.prescribe();
        self.step += 1;
        self.check_sanity()?;
        self.dt = self.compute_dt();
        let integrated = self.particles.alive_indices().filter(|&i| self.particles.status()[i].is_integrated()).count();
        self.timings.steps += 1;
        self.timings.particle_steps += integrated as u64;
        self.timings.total += t0.elapsed();
        Ok(())
    }

    fn kick(&mut self, h: f64) {
        let mat = &self.mat;
        let f = self.particles.fields();
        let on = |i: usize| f.alive[i] && !f.fixed[i] && f.status[i].is_integrated();
        let (acc, drho, dstress) = (&*f.acc, &*f.drho, &*f.dstress);
        f.vel.par_iter_mut().zip(f.rho.par_iter_mut()).zip(f.stress.par_iter_mut()).enumerate().for_each(
            |(i, ((v, r), s))| {
                if on(i) {
                    *v += acc[i] * h;
                    *r += drho[i] * h;
                    if mat[f.material[i]].has_state {
                        *s += dstress[i] * h;
                    }
                }
            },
        );
    }

    fn drift(&mut self, dt: f64) {
        let pb = self.periodic;
        let f = self.particles.fields();
        let vel = &*f.vel;
        f.pos.par_iter_mut().enumerate().for_each(|(i, x)| {
            if f.alive[i] && !f.fixed[i] {
                *x = pb.wrap(*x + vel[i] * dt);
            }
        });
    }

    /// Computes pressure, wall extrapolation, stresses, accelerations and density rates.
    fn compute_rates(&mut self) {
        let n = self.particles.len();
        let support = self.kernel.support();
        let g = self.params.body_force;
        let pb = self.periodic;
        let av = self.params.artificial_viscosity;
        let delta = self.params.density_diffusion;
        let kernel = &self.kernel;
        let mat = &self.mat;
        let materials = &self.materials;
        let nl = &self.neighbours;
        let f = self.particles.fields();
        let (pos, vel, mass, h, status, material, alive, fixed) =
            (&*f.pos, &*f.vel, f.mass, f.h, f.status, f.material, f.alive, f.fixed);

        // Equation of state for integrated particles; dying keep their frozen pressure.
        f.p.par_iter_mut().zip(f.rho.par_iter()).enumerate().for_each(|(i, (pi, &ri))| {
            if alive[i] && status[i].is_integrated() {
                *pi = materials[material[i]].pressure(ri);
            }
        });

        // Wall dummy particles (Adami et al. 2012). Walls read only fluid neighbours, so the
        // values are computed into scratch first and applied afterwards.
        let vel_seen = &mut self.vel_seen;
        let wall = &mut self.wall_scratch;
        vel_seen.resize(n, Vector::zeros());
        wall.resize(n, (0.0, 0.0));
        {
            let (pr, rho) = (&*f.p, &*f.rho);
            vel_seen.par_iter_mut().zip(wall.par_iter_mut()).enumerate().for_each(|(i, (vs, wl))| {
                *vs = vel[i];
                if !alive[i] || status[i] != LifeStatus::Wall {
                    return;
                }
                let (mut sw, mut spw, mut sv) = (0.0, 0.0, Vector::<D>::zeros());
                for &j in nl.of(i) {
                    let j = j as usize;
                    if !status[j].is_fluid_like() {
                        continue;
                    }
                    let r = pb.min_image(pos[i] - pos[j]);
                    let w = kernel.w(r.norm(), 0.5 * (h[i] + h[j]));
                    sw += w;
                    spw += (pr[j] + rho[j] * g.dot(&r)) * w;
                    sv += vel[j] * w;
                }
                *wl = if sw > 0.0 {
                    let pw = spw / sw;
                    *vs = vel[i] * 2.0 - sv / sw;
                    (pw, materials[material[i]].density(pw))
                } else {
                    (0.0, mat[material[i]].rho0)
                };
            });
        }
        f.p.par_iter_mut().zip(f.rho.par_iter_mut()).enumerate().for_each(|(i, (pi, ri))| {
            if alive[i] && status[i] == LifeStatus::Wall {
                (*pi, *ri) = wall[i];
            }
        });
        let (pr, rho) = (&*f.p, &*f.rho);
        let vs = &*vel_seen;

        // Velocity gradient L = ∇v (Eqs. 7–8, 11) and extra stress where a material asks for it.
        let tau = &mut self.tau;
        tau.clear();
        tau.resize(n, Tensor::zeros());
        let any_grad = mat.iter().any(|m| m.needs_grad);
        {
            let state = &*f.stress;
            tau.par_iter_mut().zip(f.dstress.par_iter_mut()).enumerate().for_each(|(i, (t, ds))| {
                *ds = Tensor::zeros();
                if !alive[i] || status[i].is_marker() {
                    return;
                }
                if status[i] == LifeStatus::Dying {
                    // Frozen: keep the stress it had when it started dying.
                    *t = state[i];
                    return;
                }
                let m = &mat[material[i]];
                if !m.needs_grad {
                    return;
                }
                let mut l = Tensor::<D>::zeros();
                for &j in nl.of(i) {
                    let j = j as usize;
                    if status[j].is_marker() {
                        continue;
                    }
                    let r = pb.min_image(pos[i] - pos[j]);
                    let gw = kernel.grad_w(&r, r.norm(), 0.5 * (h[i] + h[j]));
                    l += (vs[j] - vs[i]) * gw.transpose() * (mass[j] / rho[j]);
                }
                let mi = &materials[material[i]];
                *t = mi.extra_stress(&l, &state[i]);
                if m.has_state && !fixed[i] {
                    *ds = mi.state_rate(&l, &state[i]);
                }
            });
        }
        if any_grad {
            // Stateless materials keep their latest extra stress in the state slot, for output
            // and so that it can be frozen when a particle starts dying.
            f.stress.par_iter_mut().enumerate().for_each(|(i, s)| {
                if alive[i]
                    && status[i] != LifeStatus::Dying
                    && !mat[material[i]].has_state
                    && mat[material[i]].needs_grad
                {
                    *s = tau[i];
                }
            });
        }
        let tau = &*tau;

        // Momentum and continuity.
        f.acc.par_iter_mut().zip(f.drho.par_iter_mut()).enumerate().for_each(|(i, (acc, drho_i))| {
            *acc = Vector::zeros();
            *drho_i = 0.0;
            if !alive[i] || !status[i].is_integrated() || fixed[i] {
                return;
            }
            let mi = &mat[material[i]];
            let (ri, vi) = (rho[i], vs[i]);
            let si = tau[i] / (ri * ri);
            let pi_r = pr[i] / (ri * ri);
            let mut a = g;
            let mut drho = 0.0;
            for &j in nl.of(i) {
                let j = j as usize;
                if status[j].is_marker() {
                    continue;
                }
                let r = pb.min_image(pos[i] - pos[j]);
                let r2 = r.norm_squared();
                let hb = 0.5 * (h[i] + h[j]);
                let rc = support * hb;
                if r2 >= rc * rc || r2 == 0.0 {
                    continue;
                }
                let d = r2.sqrt();
                let gw = r * (kernel.dw_dr(d, hb) / d);
                let (mj, rj) = (mass[j], rho[j]);
                let mjm = &mat[material[j]];
                let vij = vi - vs[j];
                // Total stress σ = −pI + S, symmetric form.
                let sj = tau[j] / (rj * rj);
                a += ((si + sj) * gw - gw * (pi_r + pr[j] / (rj * rj))) * mj;
                let eta2 = 0.01 * hb * hb;
                let mu_sum = mi.mu + mjm.mu;
                if mu_sum > 0.0 {
                    a += vij * (mj * mu_sum / (ri * rj) * r.dot(&gw) / (r2 + eta2));
                }
                if let Some(av) = av {
                    let vr = vij.dot(&r);
                    if vr < 0.0 {
                        let mu_ij = hb * vr / (r2 + eta2);
                        let cbar = 0.5 * (mi.c0 + mjm.c0);
                        let pi_ij = (-av.alpha * cbar * mu_ij + av.beta * mu_ij * mu_ij) / (0.5 * (ri + rj));
                        a -= gw * (mj * pi_ij);
                    }
                }
                // Continuity with the neighbour's true velocity (zero for a fixed wall).
                drho += mj * (vel[i] - vel[j]).dot(&gw);
                if let Some(delta) = delta {
                    if status[j].is_fluid_like() {
                        drho += delta * hb * mi.c0 * 2.0 * (rj - ri) * (-r.dot(&gw)) / (r2 + eta2) * mj / rj;
                    }
                }
            }
            *acc = a;
            *drho_i = drho;
        });
    }

    fn compute_dt(&self) -> f64 {
        let p = &self.particles;
        let prm = &self.params;
        let dt = (0..p.len())
            .into_par_iter()
            .filter(|&i| p.alive()[i] && p.status()[i].is_integrated() && !p.fixed()[i])
            .map(|i| {
                let m = &self.mat[p.material()[i]];
                let h = p.h()[i];
                let mut dt = prm.cfl * h / (m.c0 + p.vel()[i].norm());
                if m.nu > 0.0 {
                    dt = dt.min(prm.viscous_cfl * h * h / m.nu);
                }
                let a = p.acc()[i].norm();
                if a > 0.0 {
                    dt = dt.min(prm.force_cfl * (h / a).sqrt());
                }
                dt
            })
            .reduce(|| f64::INFINITY, f64::min);
        dt.min(prm.max_dt)
    }

    /// Stops a blown-up run: NaN anywhere, or a density outside the band, names step and particle.
    fn check_sanity(&self) -> Result<()> {
        let p = &self.particles;
        let (lo, hi) = self.params.density_band;
        let bad = (0..p.len()).into_par_iter().find_first(|&i| {
            if !p.alive()[i] || p.status()[i].is_marker() {
                return false;
            }
            let ratio = p.rho()[i] / self.mat[p.material()[i]].rho0;
            !(p.pos()[i].iter().all(|x| x.is_finite())
                && p.vel()[i].iter().all(|x| x.is_finite())
                && p.p()[i].is_finite()
                && ratio >= lo
                && ratio <= hi)
        });
        if let Some(i) = bad {
            let ratio = p.rho()[i] / self.mat[p.material()[i]].rho0;
            let reason = if !p.pos()[i].iter().chain(p.vel()[i].iter()).all(|x| x.is_finite()) || !p.p()[i].is_finite()
            {
                "position, velocity or pressure is NaN or infinite".to_string()
            } else {
                format!("density ratio ρ/ρ0 = {ratio:.4} is outside [{lo}, {hi}]")
            };
            return Err(SphError::BlowUp {
                step: self.step,
                time: self.time,
                id: p.id()[i],
                slot: i,
                position: p.pos()[i].as_slice().to_vec(),
                reason: format!("{} particle: {reason}", format!("{:?}", p.status()[i]).to_lowercase()),
            });
        }
        if !self.dt.is_finite() && self.step > 0 {
            return Err(SphError::param("dt", self.dt, "time step is not finite"));
        }
        Ok(())
    }
}
