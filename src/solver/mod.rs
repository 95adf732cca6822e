//! The weakly compressible SPH solver and its time integration.
//!
//! Equations (per particle `i`, sums over neighbours `j`, `∇_i W_ij` evaluated with `h̄ = (h_i+h_j)/2`):
//!
//! * continuity: `dρ_i/dt = Σ m_j (v_i − v_j)·∇_i W_ij` (+ δ-SPH diffusion
//!   `δ h̄ c0 Σ 2 (ρ_j − ρ_i) (x_j − x_i)·∇_i W_ij / (r² + 0.01h̄²) · m_j/ρ_j`, fluid pairs only);
//!   optionally replaced for interior fluid adults by the summation density `Σ m_j W_ij`
//!   ([`SummationDensity`]), outright or relaxed towards it over a time
//!   ([`SummationDensity::relaxation`]);
//! * momentum: `dv_i/dt = Σ m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I)·∇_i W_ij + F_visc + g` with
//!   `σ = −pI + S` (Eqs. 4 and 9 of the reference paper) and the Monaghan term `Π_ij` if enabled;
//! * laminar viscosity, when a material gives [`Material::pairwise_viscosity`]: the Morris, Fox &
//!   Zhu (1997) form `Σ m_j (μ_i + μ_j)/(ρ_i ρ_j) · (r_ij·∇_i W_ij)/(r² + ε) · (v_i − v_j)`
//!   ([`MorrisViscosity::regularisation`] `ε`, 0 by default; `4 μ_i μ_j/(μ_i + μ_j)` for the
//!   pair where the viscosity varies from particle to particle).
//!   It is used instead of differentiating the SPH stress of Eqs. 10–11 twice because it needs
//!   only first derivatives of the kernel and stays accurate next to walls at 20–40 particles
//!   across a channel; materials that want the paper's tensor form return the viscous stress from
//!   [`Material::extra_stress`] instead;
//! * walls: fixed [`LifeStatus::Wall`] particles get the pressure, density and velocity of Adami,
//!   Hu & Adams (2012): `p_w = (Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f r_wf W_wf)/Σ_f W_wf` and the dummy
//!   velocity `2 v_w − ṽ_f`, which gives no-slip through the viscous term.
//!
//! Time integration is a kick–drift–kick leapfrog with one force evaluation per step:
//! `v += dt/2·a; (ρ, S) += dt·rate(x + dt/2·v, v); x += dt·v; search; a = f(x, v, ρ, S); v += dt/2·a`.
//! Density and material state advance like positions, from the half-step velocity at the
//! midpoint configuration, which makes the acoustic (ρ, v) pair a Störmer–Verlet pair; kicking ρ
//! alongside v instead amplifies sound waves every step (see `tests/acoustic_wave.rs`). The step
//! is the minimum of the acoustic, viscous and force limits. Every loop is a rayon parallel loop in
//! which each particle sums its own interactions in the sorted order of its neighbour list, so results are bitwise identical for any thread count.

mod checkpoint;
mod params;
mod point_grid;
mod probes;
mod rates;
mod sampled;
mod setup_check;
mod wall_shear;

pub use params::{
    ArtificialStress, ArtificialViscosity, DensityDiffusion, GradientCorrection, HourglassControl, MorrisViscosity,
    OpenBoundaryPressure, OpenZones, OptionalTerm, ParticleShifting, RepulsionStrength, ShepardFilter, SolverParams,
    SummationDensity, Terms, WallContinuity, WallRepulsion, WallViscosity,
};
pub use probes::{GridAverage, NearWallAverage, RegionAverage, Section};
pub use sampled::Resume;
pub use wall_shear::{WallShear, WallShearAverage, WallSite};

use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::boundary::{Boundary, PeriodicBox, StepContext};
use crate::dim::{Tensor, Vector};
use crate::error::{check_positive, Result, SphError};
use crate::kernel::Kernel;
use crate::material::{LocalFlow, Material, MaterialKind};
use crate::neighbour::{CellList, NeighbourList, NeighbourSearch};
use crate::particles::Particles;
use crate::status::LifeStatus;
use crate::terms::{MatInfo, PairForce};

/// Wall-clock time spent, for throughput reports.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timings {
    /// Time in neighbour searches (including re-searches after spawns and sorting).
    pub search: Duration,
    /// Time in the pass of continuity, density diffusion and material state rates.
    pub rates: Duration,
    /// Time in the pass of pressure, wall values, stresses and accelerations.
    pub forces: Duration,
    /// Time in [`Simulation::step`] altogether.
    pub total: Duration,
    /// Steps taken (since the simulation was built or restored from a checkpoint).
    pub steps: u64,
    /// Sum over steps of the number of integrated (adult and new-born) particles.
    pub particle_steps: u64,
}

/// A running SPH simulation in `D` dimensions with kernel `K`.
pub struct Simulation<const D: usize, K: Kernel<D>> {
    particles: Particles<D>,
    kernel: K,
    materials: Vec<Box<dyn Material<D>>>,
    mat: Vec<MatInfo>,
    boundaries: Vec<Box<dyn Boundary<D>>>,
    /// The user's pair forces, after the built-in terms.
    pair_forces: Vec<Box<dyn PairForce<D>>>,
    search: Box<dyn NeighbourSearch<D>>,
    neighbours: NeighbourList,
    params: SolverParams<D>,
    terms: Terms,
    periodic: PeriodicBox<D>,
    time: f64,
    step: u64,
    dt: f64,
    timings: Timings,
    /// Velocity seen by neighbours: the dummy velocity for walls, the velocity otherwise.
    vel_seen: Vec<Vector<D>>,
    /// Velocity corrections of a shift, applied after every shift is known.
    shift_dv: Vec<Vector<D>>,
    /// Density changes of a shift (the change of each particle's kernel sum).
    shift_drho: Vec<f64>,
    /// Velocity a solid particle shows its fluid neighbours: mirrored for no-slip, as a wall's.
    solid_seen: Vec<Vector<D>>,
    /// Extra stress over ρ², as the momentum equation takes it (empty where no material has one).
    tau: Vec<Tensor<D>>,
    /// `p/ρ²` of each particle at the last force evaluation.
    prs: Vec<f64>,
    /// Range `r0` of each particle's wall repulsion at the last force evaluation (empty without
    /// repulsion): a root per particle rather than per fluid–wall pair.
    repulsion_range: Vec<f64>,
    /// Per-particle sums of the Shepard filter and of the summation density (scratch).
    wall_scratch: Vec<(f64, f64)>,
    /// The live walls and mothers, and their dummy pressure, density and velocity (scratch of
    /// the force pass: one entry per wall, not per particle).
    wall_slots: Vec<u32>,
    wall_values: Vec<(f64, f64, Vector<D>)>,
    /// Pressures the boundaries prescribe for walls and mothers in this step, in place of their
    /// extrapolation from the fluid ([`StepContext::wall_pressures`]), sorted by slot.
    wall_pressures: Vec<(usize, f64)>,
    /// Each particle's pairwise viscosity of the step where a material's varies (empty
    /// otherwise); read by the time step too.
    mu: Vec<f64>,
    /// Artificial stress `R_i` of solid particles (zero elsewhere).
    art_stress: Vec<Tensor<D>>,
    /// Kernel-gradient correction of solid particles (identity elsewhere).
    bmat: Vec<Tensor<D>>,
    /// Deformation gradient of solid particles from their reference configuration (hourglass
    /// control; identity elsewhere).
    defgrad: Vec<Tensor<D>>,
    /// The particles and boundaries it was built with, for checkpoints.
    fingerprint: checkpoint::Fingerprint,
}

/// Builds a [`Simulation`], validating everything it is given.
pub struct SimulationBuilder<const D: usize, K: Kernel<D>> {
    particles: Particles<D>,
    kernel: K,
    materials: Vec<Box<dyn Material<D>>>,
    boundaries: Vec<Box<dyn Boundary<D>>>,
    pair_forces: Vec<Box<dyn PairForce<D>>>,
    search: Option<Box<dyn NeighbourSearch<D>>>,
    params: SolverParams<D>,
    terms: Terms,
}

impl<const D: usize, K: Kernel<D>> SimulationBuilder<D, K> {
    /// Starts a builder with the particles and the kernel. Defaults: no material (add at least one),
    /// no boundary, a [`CellList`] search, [`SolverParams::default`], [`Terms::default`] (the
    /// wall repulsion and no other optional term).
    pub fn new(particles: Particles<D>, kernel: K) -> Self {
        Self {
            particles,
            kernel,
            materials: Vec::new(),
            boundaries: Vec::new(),
            pair_forces: Vec::new(),
            search: None,
            params: SolverParams::default(),
            terms: Terms::default(),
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

    /// Adds a pair force of the user's own to the momentum equation (see [`PairForce`]);
    /// several are summed in the order added.
    pub fn pair_force(mut self, t: impl PairForce<D> + 'static) -> Self {
        self.pair_forces.push(Box::new(t));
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

    /// Adds an optional term (artificial viscosity, density diffusion, …: see [`Terms`]),
    /// replacing one of its type; its parameters are checked by [`build`](Self::build).
    pub fn term(mut self, t: impl OptionalTerm) -> Self {
        self.terms.set(Some(t));
        self
    }

    /// Removes the optional term of type `T` (the default wall repulsion, say).
    pub fn without<T: OptionalTerm>(mut self) -> Self {
        self.terms.set::<T>(None);
        self
    }

    /// Sets the whole set of optional terms.
    pub fn terms(mut self, t: Terms) -> Self {
        self.terms = t;
        self
    }

    /// Validates the set-up and computes the initial rates and time step.
    pub fn build(self) -> Result<Simulation<D, K>> {
        let SimulationBuilder { mut particles, kernel, materials, boundaries, pair_forces, search, params, terms } =
            self;
        params.validate()?;
        terms.validate()?;
        check_positive("kernel support", kernel.support())?;
        if particles.n_alive() == 0 {
            return Err(SphError::Empty("the simulation has no particles".into()));
        }
        if materials.is_empty() {
            return Err(SphError::Empty("no material registered".into()));
        }
        let mut mat = Vec::with_capacity(materials.len());
        for m in &materials {
            m.validate()?;
            check_positive(&format!("{}: rest density", m.name()), m.rest_density())?;
            check_positive(&format!("{}: sound speed", m.name()), m.sound_speed())?;
            // The acoustic limit of the time step divides by it: a NaN would be ignored by the
            // minimum and leave the step unbounded.
            check_positive(&format!("{}: signal speed", m.name()), m.signal_speed())?;
            // A variable viscosity is checked at rest here and its values of each step by the
            // blow-up check of the step (a NaN μ makes NaN accelerations).
            let mu = m.pairwise_viscosity(&LocalFlow::at_rest(m.rest_density()));
            crate::error::check_non_negative(&format!("{}: viscosity", m.name()), mu)?;
            crate::error::check_non_negative(&format!("{}: kinematic viscosity", m.name()), m.kinematic_viscosity())?;
            if (mu > 0.0 || m.variable_viscosity()) && terms.morris_viscosity.is_none() {
                return Err(SphError::param(
                    format!("{}: viscosity", m.name()),
                    mu,
                    "the material has a pairwise viscosity but the run is without the Morris viscous term \
                     (add terms::MorrisViscosity)",
                ));
            }
            mat.push(MatInfo {
                rho0: m.rest_density(),
                c0: m.sound_speed(),
                c_max: m.signal_speed(),
                mu,
                variable_mu: m.variable_viscosity(),
                nu: m.kinematic_viscosity(),
                needs_grad: m.needs_velocity_gradient(),
                solid: m.kind() == MaterialKind::Solid,
                state: m.has_state(),
            });
        }
        for i in particles.alive_indices() {
            let m = particles.material()[i];
            if m >= materials.len() {
                return Err(SphError::UnknownMaterial { index: i, material: m, count: materials.len() });
            }
        }
        // The tensor form of a fluid's viscous stress (the SPH divergence of a stress made from
        // the SPH velocity gradient) does not see the highest lattice mode: Σ_j sin(π y_j/dx)
        // ∇W vanishes, so a profile that alternates row by row is not damped, and walls excite
        // it. Steady Poiseuille at 24 across through it: 11.9 % of v0, the rows beside the wall
        // +11.9, −10.2, +9.8, −8.2 % (with the walls' stress taken from the fluid instead of
        // their one-sided gradient: 10.7 %). Refused beside walls; periodic flows keep it.
        if particles.alive_indices().any(|i| particles.status()[i] == LifeStatus::Wall) {
            for m in &materials {
                if m.kind() == MaterialKind::Fluid && m.needs_velocity_gradient() {
                    return Err(SphError::Input {
                        input: format!("material `{}`", m.name()),
                        reason: "a fluid whose stress needs the SPH velocity gradient (the tensor viscous form) \
                                 cannot sit beside wall particles: the divergence of an SPH gradient does not damp \
                                 the row-by-row mode that walls excite (11.9 % of v0 in steady Poiseuille flow at \
                                 24 across); use the Morris form (a shear-dependent viscosity goes through \
                                 Material::pairwise_viscosity)"
                            .into(),
                    });
                }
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
        // Two tensors per particle that nothing reads: dropped (a third of a fluid's store).
        let stress_used = mat.iter().any(|m| m.state || m.needs_grad);
        if stress_used {
            particles.set_carries_stress(true);
        } else if particles.stress().iter().all(|s| *s == Tensor::<D>::zeros()) {
            particles.set_carries_stress(false);
        }
        let fingerprint = checkpoint::Fingerprint::new(&particles, &boundaries);
        let mut sim = Simulation {
            fingerprint,
            particles,
            kernel,
            materials,
            mat,
            boundaries,
            pair_forces,
            search: search.unwrap_or_else(|| Box::new(CellList::<D>::new())),
            neighbours: NeighbourList::new(),
            params,
            terms,
            periodic,
            time: 0.0,
            step: 0,
            dt: 0.0,
            timings: Timings::default(),
            vel_seen: Vec::new(),
            shift_dv: Vec::new(),
            shift_drho: Vec::new(),
            solid_seen: Vec::new(),
            tau: Vec::new(),
            prs: Vec::new(),
            repulsion_range: Vec::new(),
            wall_scratch: Vec::new(),
            wall_slots: Vec::new(),
            wall_values: Vec::new(),
            wall_pressures: Vec::new(),
            mu: Vec::new(),
            art_stress: Vec::new(),
            bmat: Vec::new(),
            defgrad: Vec::new(),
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

    /// Each particle's pairwise viscosity `μ_i` of the last force evaluation, by slot, where a
    /// material's viscosity varies with the flow ([`Material::variable_viscosity`]); empty
    /// otherwise (the materials' constant viscosities apply).
    pub fn viscosities(&self) -> &[f64] {
        &self.mu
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

    /// The optional terms of the run.
    pub fn terms(&self) -> &Terms {
        &self.terms
    }

    /// Adds an optional term to a running simulation, replacing one of its type, from the next
    /// step on; its parameters are checked first, and a refused term leaves the run as it was.
    /// For a term that suits only part of a run: one that does not hold a free surface
    /// together ([`OpenBoundaryPressure`]), say, in a vessel filled from empty, once it is full.
    /// A checkpoint records the terms in force, and is restored only into a simulation that has
    /// the same.
    pub fn set_term(&mut self, t: impl OptionalTerm) -> Result<()> {
        let mut terms = self.terms.clone();
        terms.set(Some(t));
        terms.validate()?;
        self.terms = terms;
        Ok(())
    }

    /// The periodic box in force (merged from the boundaries).
    pub fn periodic(&self) -> &PeriodicBox<D> {
        &self.periodic
    }

    /// Fluid particles (adults, new-borns and dying of materials without a state) whose centre
    /// `inside` says is not in the fluid domain: the count of fluid that left it, through a wall
    /// or past an open end undeleted. `inside` is the caller's geometry (a lumen, a tank, a
    /// mesh); the solver has none of its own.
    pub fn fluid_outside(&self, inside: impl Fn(&Vector<D>) -> bool) -> usize {
        let p = &self.particles;
        p.alive_indices()
            .filter(|&i| p.status()[i].is_fluid_like() && !self.mat[p.material()[i]].solid && !inside(&p.pos()[i]))
            .count()
    }

    /// Energy held by the hourglass-control springs at the last force evaluation,
    /// `Σ_pairs c_ij (δ_ij + δ_ji)²/4` (see [`HourglassControl`]); the pair force is its
    /// gradient with the deformation gradients held fixed. Zero without hourglass control.
    pub fn hourglass_energy(&self) -> f64 {
        let Some(hg) = self.terms.hourglass_control else {
            return 0.0;
        };
        let p = &self.particles;
        let (pos, x0, mass, h, status, material) = (p.pos(), p.init_pos(), p.mass(), p.h(), p.status(), p.material());
        let support = self.kernel.support();
        let per_particle: Vec<f64> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let mi = &self.mat[material[i]];
                if !p.is_alive(i) || !mi.solid || status[i].is_marker() {
                    return 0.0;
                }
                let mut e = 0.0;
                for j in self.neighbours.of(i) {
                    let j = j as usize;
                    let mj = &self.mat[material[j]];
                    if j == i || !mj.solid || status[j].is_marker() {
                        continue;
                    }
                    let r = self.periodic.min_image(pos[i] - pos[j]);
                    let r0 = self.periodic.min_image(x0[i] - x0[j]);
                    let hb = 0.5 * (h[i] + h[j]);
                    let (fi, fj) = (&self.defgrad[i], &self.defgrad[j]);
                    if let Some((c, s, _)) = crate::terms::hourglass::spring(
                        &self.kernel,
                        support,
                        hg,
                        r,
                        r0,
                        hb,
                        [mi, mj],
                        [mass[i], mass[j]],
                        fi,
                        fj,
                    ) {
                        // Each pair is met from both ends.
                        e += 0.5 * 0.25 * c * s * s;
                    }
                }
                e
            })
            .collect();
        per_particle.iter().sum()
    }

    /// Timings accumulated so far.
    pub fn timings(&self) -> &Timings {
        &self.timings
    }

    fn initialize(&mut self) -> Result<()> {
        self.wrap_positions();
        self.search_neighbours()?;
        self.check_initial_density()?;
        self.prescribe();
        self.forces();
        self.dt = self.compute_dt();
        self.check_sanity(0)?;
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
        if after_search {
            self.wall_pressures.clear();
        }
        let mut ctx = StepContext {
            particles: &mut self.particles,
            time: self.time,
            dt: self.dt,
            step: self.step,
            periodic: &self.periodic,
            support: self.kernel.support(),
            materials: &self.materials,
            wall_pressures: &mut self.wall_pressures,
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
        // The last word per slot, looked up by slot in the force pass.
        self.wall_pressures.reverse();
        self.wall_pressures.sort_by_key(|&(i, _)| i);
        self.wall_pressures.dedup_by_key(|&mut (i, _)| i);
        res
    }

    /// Advances by one step of the current time step.
    pub fn step(&mut self) -> Result<()> {
        let dt = self.dt;
        self.step_with(dt)
    }

    /// Advances until `t_end`, shortening the last step to land on it exactly. A `t_end` at or
    /// before the current time takes no step and returns `Ok` (the run is already there); a NaN
    /// or infinite one is refused with [`SphError::InvalidParameter`].
    pub fn run_until(&mut self, t_end: f64) -> Result<()> {
        if !t_end.is_finite() {
            return Err(SphError::param("t_end", t_end, "must be finite"));
        }
        while self.time < t_end - 1e-12 * t_end.abs().max(self.dt) {
            let dt = self.dt.min(t_end - self.time);
            self.step_with(dt)?;
        }
        Ok(())
    }

    /// Advances by one step of the given size (≤ the stable step is the caller's responsibility).
    pub fn step_with(&mut self, dt: f64) -> Result<()> {
        check_positive("dt", dt)?;
        // Before anything moves: a state changed between steps (a NaN put into one particle)
        // is named where it is, before it spreads to the neighbours.
        self.check_sanity(self.step + 1)?;
        let t0 = Instant::now();
        self.kick(0.5 * dt);
        self.time += 0.5 * dt;
        self.prescribe();
        // Density and material state advance like positions, with the rates of the half-step
        // velocity at the midpoint configuration: Störmer–Verlet for the acoustic (ρ, v) pair.
        let t1 = Instant::now();
        self.midpoint_rates(dt);
        self.timings.rates += t1.elapsed();
        self.drift(dt);
        // Before the boundaries copy or classify a broken particle (a lifecycle copy of a NaN
        // density would be refused as bad input).
        self.check_sanity(self.step + 1)?;
        self.time += 0.5 * dt;
        self.dt = dt;
        self.run_hooks(false)?;

        self.search_neighbours()?;
        let sort = self.params.sort_every > 0 && (self.step + 1).is_multiple_of(self.params.sort_every);
        if sort {
            if let Some(order) = self.search.cell_order(&self.particles) {
                self.particles.reorder(order)?;
                self.search_neighbours()?;
            }
        }
        self.run_hooks(true)?;
        // The hooks spawned or deleted particles (an inlet's copies, an outlet's deaths: a
        // handful per step). The cell list's candidate lists take the few changed slots in and
        // the search only filters them again.
        if self.neighbours.generation() != self.particles.generation() {
            self.search_neighbours()?;
        }
        if let Some(shift) = self.terms.particle_shifting {
            self.shift_particles(shift, dt);
        }
        if self.terms.shepard_filter.is_some_and(|s| (self.step + 1).is_multiple_of(s.every)) {
            self.shepard_density();
        }
        if let Some(s) = self.terms.summation_density {
            self.summation_density(s.relaxation, dt);
        }
        let t1 = Instant::now();
        self.forces();
        self.timings.forces += t1.elapsed();
        self.kick(0.5 * dt);
        self.prescribe();
        self.step += 1;
        self.check_sanity(self.step)?;
        self.dt = self.compute_dt();
        let integrated = self.particles.alive_indices().filter(|&i| self.particles.status()[i].is_integrated()).count();
        self.timings.steps += 1;
        self.timings.particle_steps += integrated as u64;
        self.timings.total += t0.elapsed();
        Ok(())
    }

    /// Velocity half kick of integrated particles.
    fn kick(&mut self, h: f64) {
        let f = self.particles.fields();
        let acc = &*f.acc;
        f.vel.par_iter_mut().enumerate().for_each(|(i, v)| {
            if f.alive[i] && !f.fixed[i] && f.status[i].is_integrated() {
                *v += acc[i] * h;
            }
        });
    }

    /// Full drift of positions (dying particles included), density and material state.
    fn drift(&mut self, dt: f64) {
        let pb = self.periodic;
        let mat = &self.mat;
        let f = self.particles.fields();
        let (vel, drho, dstress) = (&*f.vel, &*f.drho, &*f.dstress);
        let (alive, status, material) = (f.alive, f.status, f.material);
        f.pos.par_iter_mut().zip(f.rho.par_iter_mut()).enumerate().for_each(|(i, (x, r))| {
            if !alive[i] {
                return;
            }
            if !f.fixed[i] {
                *x = pb.wrap(*x + vel[i] * dt);
            }
            if status[i].is_integrated() {
                *r += drho[i] * dt;
            }
        });
        // Empty where no material has a state (the store then carries none).
        f.stress.par_iter_mut().enumerate().for_each(|(i, s)| {
            if alive[i] && status[i].is_integrated() && mat[material[i]].state {
                *s += dstress[i] * dt;
            }
        });
    }

    fn shepard_density(&mut self) {
        let kernel = &self.kernel;
        let pb = self.periodic;
        let nl = &self.neighbours;
        let shifts = &mut self.wall_scratch;
        let p = &self.particles;
        let (pos, rho, mass, h, status, alive) = (p.pos(), p.rho(), p.mass(), p.h(), p.status(), p.alive());
        let (mat, material, group) = (&self.mat, p.material(), p.group());
        shifts.resize(p.len(), (0.0, 0.0));
        shifts.par_iter_mut().enumerate().for_each(|(i, out)| {
            *out = (rho[i], 0.0);
            // Fluids only: a solid's density carries its strain, and the solid's neighbours
            // (another rest density) would pollute a fluid's average.
            // New-borns too: they integrate the continuity equation as adults do, and each copy
            // inherits its original's density, so without the filter an inlet's density error
            // accumulates over the generations (in the carotid at 0.5 mm a slow new-born by
            // the wall reached ρ/ρ0 = 1.94 by t = 0.46 s and the run blew up).
            let new_born = status[i] == LifeStatus::NewBorn;
            if !alive[i] || !(new_born || status[i] == LifeStatus::Adult) || mat[material[i]].solid {
                return;
            }
            let w0 = kernel.w(0.0, h[i]);
            let (mut num, mut den) = (mass[i] * w0, mass[i] / rho[i] * w0);
            for j in nl.of(i) {
                let j = j as usize;
                if status[j].is_marker() || mat[material[j]].solid {
                    continue;
                }
                // A new-born is averaged with its own inlet's new-borns only. Its density
                // above the adults' ahead of it is the pressure that pushes the prescribed
                // inflow into the vessel: averaged with those adults (and the mothers, which
                // mirror them) it bled away every filter, and the 3D pipe filled from empty
                // ran 14 % slow with 11 % more mass in than out (lifecycle_3d: 0.0 % and
                // 2.5 % with the inlet's own average).
                if new_born && (status[j] != LifeStatus::NewBorn || group[j] != group[i]) {
                    continue;
                }
                let w = kernel.w(pb.min_image(pos[i] - pos[j]).norm(), 0.5 * (h[i] + h[j]));
                num += mass[j] * w;
                den += mass[j] / rho[j] * w;
            }
            if den > 0.0 {
                out.0 = num / den;
            }
        });
        let filtered = &*shifts;
        let f = self.particles.fields();
        f.rho.par_iter_mut().enumerate().for_each(|(i, r)| *r = filtered[i].0);
    }

    fn summation_density(&mut self, tau: f64, dt: f64) {
        // A step longer than τ cannot overshoot the summation value.
        let k = if tau > 0.0 { (dt / tau).min(1.0) } else { 1.0 };
        let kernel = &self.kernel;
        let pb = self.periodic;
        let nl = &self.neighbours;
        let sums = &mut self.wall_scratch;
        let p = &self.particles;
        let (pos, rho, mass, h, status, alive) = (p.pos(), p.rho(), p.mass(), p.h(), p.status(), p.alive());
        let (mat, material) = (&self.mat, p.material());
        sums.resize(p.len(), (0.0, 0.0));
        sums.par_iter_mut().enumerate().for_each(|(i, out)| {
            *out = (rho[i], 0.0);
            if !alive[i] || status[i] != LifeStatus::Adult || mat[material[i]].solid {
                return;
            }
            // A gather sum with the particle's own h. Wall particles count: their lattice
            // continues the fluid's, so a support cut by a wall is still complete.
            let mut sum = mass[i] * kernel.w(0.0, h[i]);
            for j in nl.of(i) {
                let j = j as usize;
                if !matches!(status[j], LifeStatus::Adult | LifeStatus::Wall) || mat[material[j]].solid {
                    return;
                }
                sum += mass[j] * kernel.w(pb.min_image(pos[i] - pos[j]).norm(), h[i]);
            }
            out.0 = rho[i] + k * (sum - rho[i]);
        });
        let sums = &*sums;
        let f = self.particles.fields();
        f.rho.par_iter_mut().enumerate().for_each(|(i, r)| *r = sums[i].0);
    }

    fn shift_particles(&mut self, s: ParticleShifting, dt: f64) {
        let kernel = &self.kernel;
        let pb = self.periodic;
        let nl = &self.neighbours;
        let shifts = &mut self.vel_seen;
        let dvs = &mut self.shift_dv;
        let p = &self.particles;
        let (pos, vel, rho, mass, h, status, alive, fixed) =
            (p.pos(), p.vel(), p.rho(), p.mass(), p.h(), p.status(), p.alive(), p.fixed());
        let (mat, material) = (&self.mat, p.material());
        shifts.resize(p.len(), Vector::zeros());
        dvs.resize(p.len(), Vector::zeros());
        let u_max = (0..p.len())
            .into_par_iter()
            .filter(|&i| alive[i] && !fixed[i] && status[i].is_integrated())
            .map(|i| vel[i].norm())
            .reduce(|| 0.0, f64::max);
        shifts.par_iter_mut().zip(dvs.par_iter_mut()).enumerate().for_each(|(i, (dr, dv))| {
            *dr = Vector::zeros();
            *dv = Vector::zeros();
            // Fluids only: a shifted solid particle would carry its stress to a place it was
            // never strained to.
            if !alive[i] || fixed[i] || status[i] != LifeStatus::Adult || mat[material[i]].solid {
                return;
            }
            if s.only_beside.is_some_and(|zones| !zones.adult_beside(nl, status, i)) {
                return;
            }
            let dx = (mass[i] / rho[i]).powf(1.0 / D as f64);
            let w_ref = kernel.w(dx, h[i]);
            let mut grad_c = Vector::<D>::zeros();
            let (mut l, mut mm) = (Tensor::<D>::zeros(), Tensor::<D>::zeros());
            let mut interior = true;
            for j in nl.of(i) {
                let j = j as usize;
                if status[j].is_marker() {
                    continue;
                }
                let r = pb.min_image(pos[i] - pos[j]);
                let d = r.norm();
                let hb = 0.5 * (h[i] + h[j]);
                let w = kernel.w(d, hb);
                let clump = 1.0 + s.r * (w / w_ref).powi(s.n);
                let gw = kernel.grad_w(&r, d, hb);
                let v = mass[j] / rho[j];
                grad_c += gw * (clump * v);
                if s.correct_velocity {
                    // Interior particles only: wall dummies carry a mirrored velocity meant for
                    // the viscous term, and a gradient from a truncated support (corners, open
                    // ends) kicked particles at the step edge until the flow blew up.
                    interior &= status[j] == LifeStatus::Adult && !mat[material[j]].solid;
                    l += (vel[j] - vel[i]) * gw.transpose() * v;
                    mm -= r * gw.transpose() * v;
                }
            }
            let mut d = grad_c * (-s.a * h[i] * u_max * dt);
            let cap = s.max_shift * h[i];
            if d.norm() > cap {
                d *= cap / d.norm();
            }
            *dr = d;
            if s.correct_velocity && interior {
                *dv = mm.try_inverse().map_or(Vector::zeros(), |inv| l * inv * d);
            }
        });
        let (shifts, dvs) = (&*shifts, &*dvs);
        // The continuity density follows the particle volumes as the flow moves the particles
        // (its rate is the time derivative of the kernel sum along the velocity), so it must
        // also follow them as the shift moves them: otherwise it records every disordering by
        // the flow, which raises the kernel sum, and none of the shift's regularisation, which
        // lowers it. A closed lid-driven cavity (Re 100, 40 across, δ-SPH 0.1) gained 0.75 %
        // of mean density per L/U; the linearised change (−ρ ∇·δr) overshot to −0.3 % per L/U.
        // The exact change of the kernel sum keeps it within 0.1 % (tests/shifting_mass.rs).
        // With the summation density the interior adults' density follows the kernel sum
        // already (relaxed over τ); adding the shift's change as well made a disordered periodic
        // channel (tests/summation_relaxation.rs) 3.6 times noisier (0.0136 U against 0.0038).
        let summation = self.terms.summation_density.is_some();
        let mirrored = self.params.wall_continuity == WallContinuity::Mirrored;
        let drho = &mut self.shift_drho;
        drho.resize(p.len(), 0.0);
        drho.par_iter_mut().enumerate().for_each(|(i, dr)| {
            *dr = 0.0;
            let mi = material[i];
            if !alive[i] || !status[i].is_integrated() || mat[mi].solid {
                return;
            }
            // Where the support holds particles that the continuity equation does not treat as
            // moving fluid (dying particles, frozen at an outlet; mothers; new-borns of a
            // prescribed velocity; solids), the kernel sum is not what the density integrates,
            // and a particle beside the laminar step's outlet was driven to ρ/ρ0 = 0.49 (t = 3.3
            // h/U): the summation density's rule, interior adults only.
            let interior = nl.of(i).all(|j| {
                let j = j as usize;
                status[j].is_marker()
                    || (matches!(status[j], LifeStatus::Adult | LifeStatus::Wall) && material[j] == mi)
            });
            if status[i] != LifeStatus::Adult || !interior || summation {
                return;
            }
            for j in nl.of(i) {
                let j = j as usize;
                // Against a wall, the continuity equation's mirror image of i moves as i does,
                // the other way (`WallContinuity::Mirrored`): the shift changes the pair's
                // separation twice over.
                let moved =
                    if mirrored && status[j] == LifeStatus::Wall { shifts[i] * 2.0 } else { shifts[i] - shifts[j] };
                if status[j].is_marker() || moved == Vector::<D>::zeros() {
                    continue;
                }
                let r = pb.min_image(pos[i] - pos[j]);
                let hb = 0.5 * (h[i] + h[j]);
                let dw = kernel.w(pb.min_image(r + moved).norm(), hb) - kernel.w(r.norm(), hb);
                // The continuity equation's weights: a neighbour of another material by its volume.
                let weight = if material[j] == mi { mass[j] } else { rho[i] * mass[j] / rho[j] };
                *dr += weight * dw;
            }
        });
        let drho = &*drho;
        let f = self.particles.fields();
        f.rho.par_iter_mut().zip(drho.par_iter()).for_each(|(r, d)| *r += d);
        f.pos.par_iter_mut().enumerate().for_each(|(i, x)| *x = pb.wrap(*x + shifts[i]));
        if s.correct_velocity {
            f.vel.par_iter_mut().zip(dvs.par_iter()).for_each(|(v, dv)| *v += dv);
        }
    }

    fn compute_dt(&self) -> f64 {
        let p = &self.particles;
        let prm = &self.params;
        let dt = (0..p.len())
            .into_par_iter()
            // Fixed particles count: they keep their place but integrate density and state.
            .filter(|&i| p.alive()[i] && p.status()[i].is_integrated())
            .map(|i| {
                let m = &self.mat[p.material()[i]];
                let h = p.h()[i];
                let mut dt = prm.cfl * h / (m.c_max + p.vel()[i].norm());
                let nu = if m.variable_mu && !self.mu.is_empty() { m.nu.max(self.mu[i] / p.rho()[i]) } else { m.nu };
                if nu > 0.0 {
                    dt = dt.min(prm.viscous_cfl * h * h / nu);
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

    /// Stops a blown-up run: NaN anywhere, or a density outside the band, naming step, time and
    /// the particle where it most likely started.
    ///
    /// A NaN spreads within one step from the particle that carries it to its neighbours'
    /// densities and to the wall dummies that extrapolate from them, so the first bad slot is
    /// often a wall particle far down the chain. The culprit is chosen by how it failed, most
    /// telling first: a non-finite position or velocity (the origin: its neighbours only catch
    /// a NaN density or pressure from it), then a non-finite density or pressure, then the
    /// density furthest outside the band; integrated particles (adults, new-borns) and dying
    /// ones before walls and mothers, whose values are copied from the fluid; the lowest slot
    /// among equals.
    fn check_sanity(&self, step: u64) -> Result<()> {
        let p = &self.particles;
        let (lo, hi) = self.params.density_band;
        let finite = |v: &Vector<D>| v.iter().all(|x| x.is_finite());
        // Lower is worse: (severity class, how far out of the band, negated, slot).
        let rank = |i: usize| -> Option<(u8, u8, f64, usize)> {
            if !p.alive()[i] || p.status()[i].is_marker() {
                return None;
            }
            let ratio = p.rho()[i] / self.mat[p.material()[i]].rho0;
            let derived = u8::from(p.status()[i].is_wall_like());
            if !finite(&p.pos()[i]) || !finite(&p.vel()[i]) {
                Some((0, derived, 0.0, i))
            } else if !p.p()[i].is_finite() || !ratio.is_finite() {
                Some((1, derived, 0.0, i))
            } else if ratio < lo || ratio > hi {
                Some((2, derived, -(ratio / lo).ln().abs().max((ratio / hi).ln().abs()), i))
            } else {
                None
            }
        };
        let worst = (0..p.len())
            .into_par_iter()
            .filter_map(rank)
            .min_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.total_cmp(&b.2)).then(a.3.cmp(&b.3)));
        if let Some((class, _, _, i)) = worst {
            let ratio = p.rho()[i] / self.mat[p.material()[i]].rho0;
            let reason = match class {
                0 => format!(
                    "position {:?} or velocity {:?} is NaN or infinite",
                    p.pos()[i].as_slice(),
                    p.vel()[i].as_slice()
                ),
                1 => format!("density {} or pressure {} is NaN or infinite", p.rho()[i], p.p()[i]),
                _ => format!("density ratio ρ/ρ0 = {ratio:.4} is outside [{lo}, {hi}]"),
            };
            return Err(SphError::BlowUp {
                step,
                time: self.time,
                id: p.id()[i],
                slot: i,
                position: p.pos()[i].as_slice().to_vec(),
                status: p.status()[i],
                neighbours: self.neighbours.of(i).len(),
                reason,
            });
        }
        if !self.dt.is_finite() && self.step > 0 {
            return Err(SphError::param("dt", self.dt, "time step is not finite"));
        }
        Ok(())
    }
}
