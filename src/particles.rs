//! The particle store: one struct-of-arrays owning all per-particle state.
//!
//! Spawning, deleting and reordering happen here and nowhere else. Slots of deleted particles are
//! reused by later spawns, so the capacity stops growing once inflow and outflow balance. Every
//! particle has a stable id that never changes (not even when the store is reordered) and is never
//! handed out twice.

use serde::{Deserialize, Serialize};

use crate::dim::{Tensor, Vector};
use crate::error::{Result, SphError};
use crate::status::LifeStatus;

/// Initial data of one particle, validated by [`Particles::spawn`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleInit<const D: usize> {
    /// Position.
    pub pos: Vector<D>,
    /// Velocity.
    pub vel: Vector<D>,
    /// Density.
    pub rho: f64,
    /// Mass.
    pub mass: f64,
    /// Smoothing length.
    pub h: f64,
    /// Material state (deviatoric stress of a solid; unused by a Newtonian fluid).
    pub stress: Tensor<D>,
    /// Life status.
    pub status: LifeStatus,
    /// Index into the simulation's list of materials.
    pub material: usize,
    /// A fixed particle is not moved by the integrator (walls, mothers, killers, clamped solid
    /// particles); a boundary may move it (a moving wall: `sphkit_boundaries::MovingWall`).
    pub fixed: bool,
    /// Free user tag, e.g. which inlet or outlet a particle belongs to.
    pub group: u32,
    /// Initial position, the reference point of lifecycle copies. Defaults to `pos`.
    pub init_pos: Option<Vector<D>>,
}

impl<const D: usize> ParticleInit<D> {
    /// An adult, free particle of material 0 at rest.
    pub fn new(pos: Vector<D>, mass: f64, rho: f64, h: f64) -> Self {
        Self {
            pos,
            vel: Vector::zeros(),
            rho,
            mass,
            h,
            stress: Tensor::zeros(),
            status: LifeStatus::Adult,
            material: 0,
            fixed: false,
            group: 0,
            init_pos: None,
        }
    }

    /// Sets the velocity.
    pub fn with_velocity(mut self, vel: Vector<D>) -> Self {
        self.vel = vel;
        self
    }

    /// Sets the life status; walls, mothers and killers are made fixed.
    pub fn with_status(mut self, status: LifeStatus) -> Self {
        self.status = status;
        if matches!(status, LifeStatus::Wall | LifeStatus::Mother | LifeStatus::Killer) {
            self.fixed = true;
        }
        self
    }

    /// Sets the material index.
    pub fn with_material(mut self, material: usize) -> Self {
        self.material = material;
        self
    }

    /// Sets the fixed flag.
    pub fn with_fixed(mut self, fixed: bool) -> Self {
        self.fixed = fixed;
        self
    }

    /// Sets the group tag.
    pub fn with_group(mut self, group: u32) -> Self {
        self.group = group;
        self
    }

    /// Sets the material state.
    pub fn with_stress(mut self, stress: Tensor<D>) -> Self {
        self.stress = stress;
        self
    }

    /// Sets the initial (reference) position, if it differs from `pos`.
    pub fn with_init_pos(mut self, init_pos: Vector<D>) -> Self {
        self.init_pos = Some(init_pos);
        self
    }

    fn validate(&self, index: usize) -> Result<()> {
        let bad = |reason: String| Err(SphError::InvalidParticle { index, reason });
        if self.pos.iter().any(|x| !x.is_finite()) {
            return bad(format!("position {:?} is not finite", self.pos.as_slice()));
        }
        if self.vel.iter().any(|x| !x.is_finite()) {
            return bad(format!("velocity {:?} is not finite", self.vel.as_slice()));
        }
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return bad(format!("mass = {} must be finite and > 0", self.mass));
        }
        if !(self.rho.is_finite() && self.rho > 0.0) {
            return bad(format!("density = {} must be finite and > 0", self.rho));
        }
        if !(self.h.is_finite() && self.h > 0.0) {
            return bad(format!("smoothing length h = {} must be finite and > 0", self.h));
        }
        if self.stress.iter().any(|x| !x.is_finite()) {
            return bad("stress is not finite".into());
        }
        if let Some(p) = self.init_pos {
            if p.iter().any(|x| !x.is_finite()) {
                return bad("initial position is not finite".into());
            }
        }
        Ok(())
    }
}

/// Simultaneous access to every field of the store: rates and integrated quantities mutable,
/// identity and topology (status, material, ids, liveness) read-only. Lets a solver or boundary
/// update one field from others without copying.
pub struct ParticleFields<'a, const D: usize> {
    /// Positions.
    pub pos: &'a mut [Vector<D>],
    /// Velocities.
    pub vel: &'a mut [Vector<D>],
    /// Accelerations.
    pub acc: &'a mut [Vector<D>],
    /// Densities.
    pub rho: &'a mut [f64],
    /// Density rates.
    pub drho: &'a mut [f64],
    /// Pressures.
    pub p: &'a mut [f64],
    /// Material states (empty where the store carries none, see [`Particles::carries_stress`]).
    pub stress: &'a mut [Tensor<D>],
    /// Material state rates (empty with `stress`).
    pub dstress: &'a mut [Tensor<D>],
    /// Masses.
    pub mass: &'a [f64],
    /// Smoothing lengths.
    pub h: &'a [f64],
    /// Life statuses.
    pub status: &'a [LifeStatus],
    /// Material indices.
    pub material: &'a [usize],
    /// Initial positions.
    pub init_pos: &'a [Vector<D>],
    /// Fixed flags.
    pub fixed: &'a [bool],
    /// Group tags.
    pub group: &'a [u32],
    /// Ids.
    pub id: &'a [u64],
    /// Liveness.
    pub alive: &'a [bool],
}

/// Struct-of-arrays store of all particles.
///
/// Slices returned by the `*_mut` accessors let boundaries and users change values but never the
/// number of slots: spawning and deleting go through [`Particles::spawn`] and
/// [`Particles::delete`]. Dead slots keep their last values and are skipped by the solver.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Particles<const D: usize> {
    pos: Vec<Vector<D>>,
    vel: Vec<Vector<D>>,
    acc: Vec<Vector<D>>,
    rho: Vec<f64>,
    drho: Vec<f64>,
    p: Vec<f64>,
    mass: Vec<f64>,
    h: Vec<f64>,
    stress: Vec<Tensor<D>>,
    dstress: Vec<Tensor<D>>,
    status: Vec<LifeStatus>,
    material: Vec<usize>,
    init_pos: Vec<Vector<D>>,
    fixed: Vec<bool>,
    group: Vec<u32>,
    id: Vec<u64>,
    alive: Vec<bool>,
    free: Vec<usize>,
    next_id: u64,
    generation: u64,
    /// No `stress` and `dstress` arrays (both empty): no material of the run has a state or an
    /// extra stress, and two tensors per particle would be a third of the store.
    stressless: bool,
}

macro_rules! accessors {
    ($($field:ident, $field_mut:ident: $ty:ty, $doc:literal;)*) => {
        $(
            #[doc = concat!("Per-slot ", $doc, ".")]
            pub fn $field(&self) -> &[$ty] {
                &self.$field
            }
            #[doc = concat!("Per-slot ", $doc, ", mutable (the number of slots cannot change).")]
            pub fn $field_mut(&mut self) -> &mut [$ty] {
                &mut self.$field
            }
        )*
    };
}

impl<const D: usize> Particles<D> {
    /// An empty store.
    pub fn new() -> Self {
        const { crate::dim::assert_dim::<D>() };
        Self::default()
    }

    /// Builds a store from initial data, validating every particle. The store carries
    /// stresses only if some particle has a non-zero one ([`carries_stress`](Self::carries_stress));
    /// a simulation whose materials need them adds them when it is built.
    pub fn from_inits(inits: impl IntoIterator<Item = ParticleInit<D>>) -> Result<Self> {
        let mut p = Self::new();
        p.stressless = true;
        for init in inits {
            p.spawn(init)?;
        }
        // Grown by doubling: up to half of each array's room would stay unused for the run.
        p.shrink_to_fit();
        Ok(p)
    }

    accessors! {
        pos, pos_mut: Vector<D>, "position";
        vel, vel_mut: Vector<D>, "velocity";
        acc, acc_mut: Vector<D>, "acceleration from the last force evaluation";
        rho, rho_mut: f64, "density";
        drho, drho_mut: f64, "density rate from the last evaluation";
        p, p_mut: f64, "pressure";
        mass, mass_mut: f64, "mass";
        h, h_mut: f64, "smoothing length";
        stress, stress_mut: Tensor<D>, "material state: deviatoric (solid) or viscous (fluid) stress \
            (empty where the store carries none, see [`Particles::carries_stress`])";
        dstress, dstress_mut: Tensor<D>, "rate of the material state (empty with `stress`)";
        status, status_mut: LifeStatus, "life status";
        material, material_mut: usize, "material index";
        init_pos, init_pos_mut: Vector<D>, "initial (reference) position";
        fixed, fixed_mut: bool, "fixed flag";
        group, group_mut: u32, "user group tag";
    }

    /// Borrows all fields at once (see [`ParticleFields`]).
    pub fn fields(&mut self) -> ParticleFields<'_, D> {
        ParticleFields {
            pos: &mut self.pos,
            vel: &mut self.vel,
            acc: &mut self.acc,
            rho: &mut self.rho,
            drho: &mut self.drho,
            p: &mut self.p,
            stress: &mut self.stress,
            dstress: &mut self.dstress,
            mass: &self.mass,
            h: &self.h,
            status: &self.status,
            material: &self.material,
            init_pos: &self.init_pos,
            fixed: &self.fixed,
            group: &self.group,
            id: &self.id,
            alive: &self.alive,
        }
    }

    /// Stable unique ids per slot.
    pub fn id(&self) -> &[u64] {
        &self.id
    }

    /// Whether each slot holds a live particle.
    pub fn alive(&self) -> &[bool] {
        &self.alive
    }

    /// Whether slot `i` holds a live particle.
    pub fn is_alive(&self, i: usize) -> bool {
        self.alive.get(i).copied().unwrap_or(false)
    }

    /// Number of slots (live and dead): the store's capacity in use.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether the store has no slots at all.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Number of live particles.
    pub fn n_alive(&self) -> usize {
        self.len() - self.free.len()
    }

    /// Number of live particles with the given status.
    pub fn count_status(&self, status: LifeStatus) -> usize {
        (0..self.len()).filter(|&i| self.alive[i] && self.status[i] == status).count()
    }

    /// Slots of live particles, in storage order.
    pub fn alive_indices(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(move |&i| self.alive[i])
    }

    /// Changes whenever slots are spawned, deleted or reordered, so that neighbour lists built
    /// before can be recognised as stale.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Checks that a store read back from a checkpoint is whole: every per-slot array as long as
    /// the others, the free list exactly the dead slots, materials and ids in range.
    pub(crate) fn check_layout(&self, n_materials: usize) -> std::result::Result<(), String> {
        let n = self.len();
        let tensors = if self.stressless { 0 } else { n };
        if self.stress.len() != tensors || self.dstress.len() != tensors {
            return Err(format!(
                "stress arrays of length {} and {}, {tensors} expected",
                self.stress.len(),
                self.dstress.len()
            ));
        }
        let lens = [
            self.vel.len(),
            self.acc.len(),
            self.rho.len(),
            self.drho.len(),
            self.p.len(),
            self.mass.len(),
            self.h.len(),
            self.status.len(),
            self.material.len(),
            self.init_pos.len(),
            self.fixed.len(),
            self.group.len(),
            self.id.len(),
            self.alive.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(format!("particle arrays of unequal length ({n} positions, others {lens:?})"));
        }
        let mut dead: Vec<usize> = (0..n).filter(|&i| !self.alive[i]).collect();
        let mut free = self.free.clone();
        free.sort_unstable();
        dead.sort_unstable();
        if free != dead {
            return Err("the free-slot list does not match the dead slots".into());
        }
        if let Some(i) = self.alive_indices().find(|&i| self.material[i] >= n_materials) {
            return Err(format!("slot {i} uses material {}, {n_materials} registered", self.material[i]));
        }
        if let Some(i) = self.alive_indices().find(|&i| self.id[i] >= self.next_id) {
            return Err(format!("slot {i} has id {}, not below the next id {}", self.id[i], self.next_id));
        }
        Ok(())
    }

    /// Whether the store holds a material state and its rate per slot ([`stress`](Self::stress),
    /// [`dstress`](Self::dstress)); where it does not, both are empty slices. A simulation
    /// drops them when none of its materials has a state or an extra stress
    /// ([`Material::has_state`](crate::Material::has_state),
    /// [`Material::needs_velocity_gradient`](crate::Material::needs_velocity_gradient)) and
    /// every particle's stress is zero (64 bytes per particle in 2D, 144 in 3D), and adds them
    /// when one does.
    pub fn carries_stress(&self) -> bool {
        !self.stressless
    }

    /// Keeps (`true`, zeros for every slot where there were none) or drops (`false`, freeing
    /// the arrays) the per-slot material state and its rate. Spawning a particle with a
    /// non-zero stress into a store without them brings them back.
    pub fn set_carries_stress(&mut self, carry: bool) {
        self.stressless = !carry;
        if carry {
            self.stress.resize(self.len(), Tensor::zeros());
            self.dstress.resize(self.len(), Tensor::zeros());
        } else {
            self.stress = Vec::new();
            self.dstress = Vec::new();
        }
    }

    /// Frees the room of every per-slot array beyond its slots.
    pub fn shrink_to_fit(&mut self) {
        self.pos.shrink_to_fit();
        self.vel.shrink_to_fit();
        self.acc.shrink_to_fit();
        self.rho.shrink_to_fit();
        self.drho.shrink_to_fit();
        self.p.shrink_to_fit();
        self.mass.shrink_to_fit();
        self.h.shrink_to_fit();
        self.stress.shrink_to_fit();
        self.dstress.shrink_to_fit();
        self.status.shrink_to_fit();
        self.material.shrink_to_fit();
        self.init_pos.shrink_to_fit();
        self.fixed.shrink_to_fit();
        self.group.shrink_to_fit();
        self.id.shrink_to_fit();
        self.alive.shrink_to_fit();
    }

    /// The id the next spawned particle will get.
    pub fn next_id(&self) -> u64 {
        self.next_id
    }

    /// Adds a particle (reusing a dead slot if there is one) and returns its slot.
    pub fn spawn(&mut self, init: ParticleInit<D>) -> Result<usize> {
        let slot = self.free.last().copied().unwrap_or(self.len());
        init.validate(slot)?;
        if self.stressless && init.stress != Tensor::<D>::zeros() {
            // A state given is a state kept: the store carries stresses again.
            self.set_carries_stress(true);
        }
        let id = self.next_id;
        self.next_id += 1;
        self.generation += 1;
        let init_pos = init.init_pos.unwrap_or(init.pos);
        if let Some(slot) = self.free.pop() {
            self.pos[slot] = init.pos;
            self.vel[slot] = init.vel;
            self.acc[slot] = Vector::zeros();
            self.rho[slot] = init.rho;
            self.drho[slot] = 0.0;
            self.p[slot] = 0.0;
            self.mass[slot] = init.mass;
            self.h[slot] = init.h;
            if !self.stressless {
                self.stress[slot] = init.stress;
                self.dstress[slot] = Tensor::zeros();
            }
            self.status[slot] = init.status;
            self.material[slot] = init.material;
            self.init_pos[slot] = init_pos;
            self.fixed[slot] = init.fixed;
            self.group[slot] = init.group;
            self.id[slot] = id;
            self.alive[slot] = true;
            Ok(slot)
        } else {
            self.pos.push(init.pos);
            self.vel.push(init.vel);
            self.acc.push(Vector::zeros());
            self.rho.push(init.rho);
            self.drho.push(0.0);
            self.p.push(0.0);
            self.mass.push(init.mass);
            self.h.push(init.h);
            if !self.stressless {
                self.stress.push(init.stress);
                self.dstress.push(Tensor::zeros());
            }
            self.status.push(init.status);
            self.material.push(init.material);
            self.init_pos.push(init_pos);
            self.fixed.push(init.fixed);
            self.group.push(init.group);
            self.id.push(id);
            self.alive.push(true);
            Ok(self.len() - 1)
        }
    }

    /// Reads slot `i` back as initial data (same position, velocity, state, status, …), e.g. to
    /// copy a particle. The copy gets a new id when spawned.
    pub fn to_init(&self, i: usize) -> ParticleInit<D> {
        ParticleInit {
            pos: self.pos[i],
            vel: self.vel[i],
            rho: self.rho[i],
            mass: self.mass[i],
            h: self.h[i],
            stress: self.stress.get(i).copied().unwrap_or_else(Tensor::zeros),
            status: self.status[i],
            material: self.material[i],
            fixed: self.fixed[i],
            group: self.group[i],
            init_pos: Some(self.init_pos[i]),
        }
    }

    /// Deletes the particle in slot `i`; the slot is reused by a later spawn. Deleting a dead or
    /// missing slot is an error, so that double deletion is caught.
    pub fn delete(&mut self, i: usize) -> Result<()> {
        if !self.is_alive(i) {
            return Err(SphError::InvalidParticle {
                index: i,
                reason: "deleting a slot that holds no live particle".into(),
            });
        }
        self.alive[i] = false;
        self.free.push(i);
        self.generation += 1;
        Ok(())
    }

    /// Rebuilds the store with the live particles in the order `order` (slots of live particles,
    /// each exactly once), dropping dead slots. Used to sort particles by cell for memory locality.
    /// Slots are `u32`, as in the neighbour table.
    pub fn reorder(&mut self, order: &[u32]) -> Result<()> {
        if order.len() != self.n_alive() {
            return Err(SphError::InvalidParameter {
                name: "order".into(),
                value: order.len() as f64,
                reason: format!("must list all {} live particles", self.n_alive()),
            });
        }
        // One mark per slot: 1 for the slots listed (checked once each), then the pass number
        // of each field's permutation below.
        let mut mark = vec![0u8; self.len()];
        for &i in order {
            let i = i as usize;
            if !self.is_alive(i) || mark[i] != 0 {
                return Err(SphError::InvalidParticle {
                    index: i,
                    reason: "reorder lists a dead or repeated slot".into(),
                });
            }
            mark[i] = 1;
        }
        // The permutation of all slots whose first `order.len()` entries are `order`, the dead
        // slots after them (then cut off), applied to each field in place along its cycles:
        // gathering into new arrays instead would hold a second copy of the largest field.
        let dead: Vec<usize> = (0..self.len()).filter(|&i| mark[i] == 0).collect();
        let m = order.len();
        let source = |k: usize| if k < m { order[k] as usize } else { dead[k - m] };
        let mut pass = 1u8;
        macro_rules! permute_fields {
            ($($field:ident),*) => {
                $(
                    pass += 1;
                    permute(&mut self.$field, &source, &mut mark, pass);
                    self.$field.truncate(m);
                )*
            };
        }
        permute_fields!(
            pos, vel, acc, rho, drho, p, mass, h, stress, dstress, status, material, init_pos, fixed, group, id
        );
        self.alive.clear();
        self.alive.resize(m, true);
        self.free.clear();
        self.generation += 1;
        Ok(())
    }

    /// Slot of the live particle with the given id, if any (linear scan).
    pub fn slot_of_id(&self, id: u64) -> Option<usize> {
        (0..self.len()).find(|&i| self.alive[i] && self.id[i] == id)
    }

    /// Largest smoothing length among live particles (0 if none).
    pub fn max_h(&self) -> f64 {
        self.alive_indices().map(|i| self.h[i]).fold(0.0, f64::max)
    }
}

/// Applies the permutation `source` (slot `k` takes what slot `source(k)` held) to `v` in place,
/// swapping along each cycle; `mark` records the slots done in this `pass`.
fn permute<T>(v: &mut [T], source: &impl Fn(usize) -> usize, mark: &mut [u8], pass: u8) {
    for k in 0..v.len() {
        if mark[k] == pass {
            continue;
        }
        let mut j = k;
        loop {
            mark[j] = pass;
            let src = source(j);
            if src == k {
                break;
            }
            v.swap(j, src);
            j = src;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn store<const D: usize>(n: usize) -> Particles<D> {
        Particles::from_inits((0..n).map(|k| ParticleInit::new(Vector::<D>::repeat(k as f64), 1.0, 1.0, 0.5))).unwrap()
    }

    fn spawn_delete_reuse<const D: usize>() {
        let mut p = store::<D>(5);
        assert_eq!((p.len(), p.n_alive()), (5, 5));
        let ids: Vec<u64> = p.id().to_vec();
        p.delete(1).unwrap();
        p.delete(3).unwrap();
        assert!(p.delete(3).is_err(), "double delete must be refused");
        assert_eq!((p.len(), p.n_alive()), (5, 3));
        // Spawns reuse the freed slots before growing, and get fresh ids.
        let a = p.spawn(ParticleInit::new(Vector::<D>::repeat(9.0), 2.0, 1.0, 0.5)).unwrap();
        let b = p.spawn(ParticleInit::new(Vector::<D>::repeat(8.0), 2.0, 1.0, 0.5)).unwrap();
        let c = p.spawn(ParticleInit::new(Vector::<D>::repeat(7.0), 2.0, 1.0, 0.5)).unwrap();
        let mut reused = [a, b];
        reused.sort();
        assert_eq!(reused, [1, 3]);
        assert_eq!(c, 5);
        let new_ids = [p.id()[a], p.id()[b], p.id()[c]];
        for id in new_ids {
            assert!(!ids.contains(&id), "id {id} handed out twice");
        }
        assert_eq!(p.mass()[a], 2.0);
        assert_eq!(p.acc()[a], Vector::<D>::zeros());
    }

    fn reorder_keeps_identity<const D: usize>() {
        let mut p = store::<D>(6);
        p.vel_mut()[4] = Vector::<D>::repeat(3.0);
        p.delete(2).unwrap();
        let id4 = p.id()[4];
        let ids: Vec<u64> = [5, 4, 3, 1, 0].iter().map(|&i| p.id()[i]).collect();
        let xs: Vec<Vector<D>> = [5, 4, 3, 1, 0].iter().map(|&i| p.pos()[i]).collect();
        let gen = p.generation();
        p.reorder(&[5, 4, 3, 1, 0]).unwrap();
        assert!(p.generation() != gen);
        assert_eq!((p.len(), p.n_alive()), (5, 5));
        assert_eq!(p.id(), &ids[..], "every slot takes the one its order names (in-place cycles)");
        assert_eq!(p.pos(), &xs[..]);
        assert_eq!(p.id()[1], id4);
        assert_eq!(p.vel()[1], Vector::<D>::repeat(3.0));
        assert_eq!(p.pos()[1], Vector::<D>::repeat(4.0));
        assert!(p.reorder(&[0, 1, 2]).is_err(), "incomplete order must be refused");
        assert!(p.reorder(&[0, 0, 1, 2, 3]).is_err(), "repeated slot must be refused");
        let next = p.next_id();
        let s = p.spawn(ParticleInit::new(Vector::<D>::zeros(), 1.0, 1.0, 0.5)).unwrap();
        assert_eq!(p.id()[s], next);
    }

    #[test]
    fn store_in_1d_2d_3d() {
        spawn_delete_reuse::<1>();
        spawn_delete_reuse::<2>();
        spawn_delete_reuse::<3>();
        reorder_keeps_identity::<1>();
        reorder_keeps_identity::<2>();
        reorder_keeps_identity::<3>();
    }

    #[test]
    fn copies_read_back_as_inits() {
        let mut p = store::<2>(3);
        p.status_mut()[1] = LifeStatus::NewBorn;
        let init = p.to_init(1);
        assert_eq!(init.status, LifeStatus::NewBorn);
        assert_eq!(init.init_pos, Some(p.init_pos()[1]));
        let s = p.spawn(init).unwrap();
        assert_eq!(p.pos()[s], p.pos()[1]);
        assert_ne!(p.id()[s], p.id()[1]);
    }

    #[test]
    fn status_codes_round_trip() {
        for s in [
            LifeStatus::Mother,
            LifeStatus::NewBorn,
            LifeStatus::Adult,
            LifeStatus::Dying,
            LifeStatus::Killer,
            LifeStatus::Wall,
        ] {
            assert_eq!(LifeStatus::from_code(s.code()), Some(s));
        }
        assert_eq!(LifeStatus::Mother.code(), -1);
        assert_eq!(LifeStatus::Killer.code(), -2);
        assert_eq!(LifeStatus::Dying.code(), 2);
        assert_eq!(LifeStatus::from_code(7), None);
    }
}
