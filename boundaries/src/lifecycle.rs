//! The particle lifecycle inflow/outflow of Topalovic et al. (section 4.3 of the reference paper).

use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use sphkit::{
    Boundary, LifeStatus, Material, NeighbourList, ParticleInit, Particles, Result, SphError, StepContext, Vector,
};

use crate::outlet_pressure::{FixedPressure, OutletPressure};
use crate::profiles::VelocityFn;

/// Births, deaths and mass through one inlet or outlet, in the last step and since the start.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlowCounter {
    /// Particles born (inlet) or deleted (outlet) in the last step.
    pub step_count: usize,
    /// Mass born or deleted in the last step.
    pub step_mass: f64,
    /// Particles born or deleted since the start.
    pub total_count: usize,
    /// Mass born or deleted since the start.
    pub total_mass: f64,
    /// Particles that started dying at this outlet since the start (outlets only).
    pub total_dying: usize,
    /// Fluid that flowed back through this boundary since the start: at an inlet, the adults
    /// deleted behind it (see [`Lifecycle`]) and, at a reversible one ([`Inlet::reversible`]),
    /// the new-borns deleted behind its starts; at a reversible outlet ([`Outlet::reversible`]),
    /// the dying particles started at the far side of its zone as fluid came back in; at a
    /// birth plane ([`crate::Planes`]), the adults deleted upstream of it.
    pub backflow_count: usize,
    /// Mass of those particles.
    pub backflow_mass: f64,
}

impl FlowCounter {
    pub(crate) fn add(&mut self, mass: f64) {
        self.step_count += 1;
        self.step_mass += mass;
        self.total_count += 1;
        self.total_mass += mass;
    }

    /// Mass through since the start, net of what flowed back: for an inlet, births less
    /// backflow; for an outlet, deletions less the particles its zone started as fluid came
    /// back in (the same as `total_mass` unless it is reversible).
    pub fn net_mass(&self) -> f64 {
        self.total_mass - self.backflow_mass
    }

    pub(crate) fn new_step(&mut self) {
        self.step_count = 0;
        self.step_mass = 0.0;
    }
}

/// Bookkeeping of a [`Lifecycle`] boundary, shared through [`Lifecycle::stats`].
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LifecycleStats {
    /// Simulated time of the last update.
    pub time: f64,
    /// Per inlet, in the order added: births and mass in.
    pub inlets: Vec<FlowCounter>,
    /// Per outlet, in the order added: deaths and mass out.
    pub outlets: Vec<FlowCounter>,
}

/// What [`Lifecycle`] does with one particle in a step (see `Lifecycle::fate`).
#[derive(Debug, Clone, Copy)]
enum Fate {
    /// A new-born out of its mothers' reach: copied back to its initial position.
    Copy,
    /// An adult that flowed back through inlet `k`: deleted.
    Backflow(usize),
    /// An adult in contact with the killers of outlet `o`: starts dying.
    Dying(usize),
    /// An adult in the band before outlet `o`'s killers, this far across it.
    Band(usize, f64),
    /// A dying particle out of its outlet's killers' reach, or past a reversible outlet's zone:
    /// deleted.
    Death(usize),
    /// A dying particle carried back inside reversible outlet `o`: an adult again.
    Revive(usize),
    /// An adult in the mothers' reach of reversible inlet `k` while its flow runs back: a
    /// new-born again if a start of the inlet near it has none.
    Rejoin(usize),
    /// A new-born of reversible inlet `k` back behind the plane of its starts: deleted.
    Return(usize),
}

/// The buffer zone of a reversible outlet ([`Outlet::reversible`]): the killers' centroid, the
/// unit outward direction, the killers' largest contact radius and their largest distance from
/// the axis through the centroid along the outward direction.
#[derive(Debug, Clone, Copy)]
struct Zone<const D: usize> {
    centre: Vector<D>,
    outward: Vector<D>,
    reach: f64,
    radius: f64,
}

impl<const D: usize> Zone<D> {
    /// How far `x` lies along the outward direction from the killers' centroid.
    fn depth(&self, periodic: &sphkit::PeriodicBox<D>, x: &Vector<D>) -> f64 {
        periodic.min_image(x - self.centre).dot(&self.outward)
    }

    /// How far `x` lies from the zone's axis.
    fn off_axis(&self, periodic: &sphkit::PeriodicBox<D>, x: &Vector<D>) -> f64 {
        let r = periodic.min_image(x - self.centre);
        (r - self.outward * r.dot(&self.outward)).norm()
    }
}

/// The thickness of a reversible outlet's zone for particle `i`: whole spacings `(m/ρ0)^{1/D}`
/// of it that cover its kernel support.
fn zone_thickness<const D: usize>(p: &Particles<D>, materials: &[Box<dyn Material<D>>], support: f64, i: usize) -> f64 {
    let dx = spacing(p, materials, i);
    (support * p.h()[i] / dx - 1e-9).ceil().max(1.0) * dx
}

/// Refuses a reversible boundary's direction that is not a finite, non-zero vector of `D`
/// components; `what` names it ("outlet `x`: its outward").
fn check_direction<const D: usize>(what: &str, dir: &[f64]) -> Result<()> {
    let length = dir.iter().map(|c| c * c).sum::<f64>().sqrt();
    if dir.len() != D || !(length.is_finite() && length > 0.0) {
        return Err(SphError::IncompatibleBoundary {
            boundary: "lifecycle".into(),
            reason: format!("{what} direction {dir:?} must be a finite, non-zero vector of {D} components"),
        });
    }
    Ok(())
}

/// Particle `i`'s spacing `(m/ρ0)^{1/D}` (its density where its material is unknown).
pub(crate) fn spacing<const D: usize>(p: &Particles<D>, materials: &[Box<dyn Material<D>>], i: usize) -> f64 {
    let rho0 = materials.get(p.material()[i]).map_or(p.rho()[i], |m| m.rest_density());
    (p.mass()[i] / rho0).powf(1.0 / D as f64)
}

/// What a particle's fate is read from: the store, the neighbour table, the kernel's support
/// and the periodic box of the step.
#[derive(Clone, Copy)]
struct Scan<'a, const D: usize> {
    p: &'a Particles<D>,
    nl: &'a NeighbourList,
    support: f64,
    periodic: &'a sphkit::PeriodicBox<D>,
    materials: &'a [Box<dyn Material<D>>],
    time: f64,
}

/// One inlet: the mothers and new-borns that carry its group tag.
pub struct Inlet<const D: usize> {
    /// Name for messages and CSV headers.
    pub name: String,
    /// What it prescribes: the velocity of its new-borns, or the pressure.
    pub prescribed: Prescribed<D>,
    /// Reference density of the inlet fluid (validated; copies take their original's density).
    pub density: f64,
    /// Birth spacing along the flow, if set: see [`Inlet::with_spacing`].
    pub spacing: Option<f64>,
    /// The inward direction of an inlet whose prescribed flow may turn back towards its
    /// mothers: see [`Inlet::reversible`].
    pub inward: Option<Vector<D>>,
    /// The distance from a mother within which a new-born is in contact with it, if set: see
    /// [`Inlet::with_contact_radius`]; otherwise the mother's own `support · h`.
    pub contact: Option<f64>,
}

/// A pressure prescribed over time, `p(t)`.
pub type PressureFn = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// What an [`Inlet`] prescribes: one or the other, never both.
#[derive(Clone)]
pub enum Prescribed<const D: usize> {
    /// The velocity of its new-borns (and of its mothers, which move nowhere but lend the
    /// velocity to the viscous term like a moving wall): the paper's inlet, [`Inlet::new`].
    Velocity(VelocityFn<D>),
    /// The pressure its new-borns and mothers carry, the velocity being what the fluid
    /// develops: [`Inlet::pressure_driven`].
    Pressure(PressureFn),
}

/// One outlet: the killers that carry its group tag.
pub struct Outlet {
    /// Name for messages and CSV headers.
    pub name: String,
    /// How the pressure of its dying particles is set (default: fixed at 0).
    pub pressure: Box<dyn OutletPressure>,
    /// Whether its dying particles move with the fluid behind them rather than with the
    /// velocity they had when they started dying: see [`Outlet::moving_with_the_fluid`].
    pub follows_fluid: bool,
    /// Whether its dying particles are kept until a whole kernel support past every killer
    /// rather than until they leave the killers' contact: see [`Outlet::with_full_buffer`].
    pub full_buffer: bool,
    /// The outward direction of an outlet through which fluid may flow back in, as many
    /// components as the simulation has dimensions: see [`Outlet::reversible`].
    pub outward: Option<Vec<f64>>,
}

impl<const D: usize> Inlet<D> {
    /// An inlet with the given prescribed velocity and fresh-copy density.
    pub fn new(name: &str, velocity: VelocityFn<D>, density: f64) -> Self {
        Self {
            name: name.into(),
            prescribed: Prescribed::Velocity(velocity),
            density,
            spacing: None,
            inward: None,
            contact: None,
        }
    }

    /// The prescribed velocity, for an inlet made by [`Inlet::new`].
    pub fn velocity(&self) -> Option<&VelocityFn<D>> {
        match &self.prescribed {
            Prescribed::Velocity(v) => Some(v),
            Prescribed::Pressure(_) => None,
        }
    }

    /// The prescribed pressure, for an inlet made by [`Inlet::pressure_driven`].
    pub fn pressure(&self) -> Option<&PressureFn> {
        match &self.prescribed {
            Prescribed::Pressure(p) => Some(p),
            Prescribed::Velocity(_) => None,
        }
    }

    /// An inlet that prescribes the pressure `p(t)` rather than the velocity: the flow through
    /// it is what the pressure difference to the outlets drives, as at the inlet of a vessel
    /// fed from a reservoir or a measured pressure trace.
    ///
    /// Each step its new-borns take the density their material's equation of state gives
    /// `p(t)` ([`sphkit::Material::density`]), so they carry that pressure, and the velocity of
    /// the adults just ahead of them (their Wendland-weighted mean): the profile across the
    /// inlet is the one the fluid develops against the walls, not a prescribed one. (Moved by
    /// the momentum equation instead, the new-borns were pushed back into the mothers and the
    /// gradient fell to 0.31 of what the difference drives.) The mothers show the fluid the
    /// weighted mean velocity of their fluid neighbours, so that they drag on nothing, and carry
    /// the inlet's pressure ([`sphkit::StepContext::wall_pressures`]) in place of the
    /// extrapolation from the fluid that walls take: the fluid sees the inlet's pressure over
    /// its whole support behind it, as it would see a reservoir's. A copy starts with its
    /// original's velocity.
    ///
    /// Give the mothers the fluid's smoothing length and judge contact with
    /// [`Inlet::with_contact_radius`], and give the run
    /// [`sphkit::OpenBoundaryPressure::beside_inlets_and_outlets`] with
    /// [`sphkit::ParticleShifting`] [`only_beside`](sphkit::ParticleShifting::only_beside)
    /// [`sphkit::OpenZones::InletsAndOutlets`], and make the outlets
    /// [`Outlet::reversible`] (its buffer holds the outlet's pressure over the fluid's whole
    /// support where the paper's thin dying layer let it swing with the flow). With the
    /// symmetric pressure term alone a 2D channel at `p_in` = 3.2 lost a fifth of it in a jump
    /// at the new-borns' front and carried 18.7 % less than Poiseuille's flow for its pressure
    /// difference; with both terms 3.2 %, and a pulsing `p_in(t)` drove Womersley's flow within
    /// 3.4 % and 0.7° (`tests/pressure_inlet.rs`, `docs/validation.md`).
    ///
    /// The flow must go on out of the inlet: a pressure below the vessel's would push the
    /// new-borns back into the mothers, and the adults carried back across the inlet are deleted
    /// as backflow; a pressure-driven inlet cannot be [`Inlet::reversible`] (refused).
    pub fn pressure_driven(name: &str, pressure: impl Fn(f64) -> f64 + Send + Sync + 'static, density: f64) -> Self {
        Self {
            name: name.into(),
            prescribed: Prescribed::Pressure(Arc::new(pressure)),
            density,
            spacing: None,
            inward: None,
            contact: None,
        }
    }

    /// Keeps the births exactly `spacing` apart along the flow. Contact with the mothers is
    /// checked once per step, so a new-born loses it up to one step's travel past the point
    /// where it is `spacing` from its initial position, and a copy at the initial position
    /// starts that much too far behind it: the rows of new-borns are spaced unevenly by up to
    /// `|v| dt` (2 % of the spacing in the laminar step), and the density of the fluid they
    /// become carries that unevenness as pressure noise at the inlet. With a spacing the copy
    /// starts `spacing` behind its original instead, ahead of the initial position by the
    /// overshoot, as long as that is less than one step's travel; otherwise (a prescribed
    /// velocity oblique to the mothers, say) it starts at the initial position, as in the paper.
    pub fn with_spacing(mut self, spacing: f64) -> Self {
        self.spacing = Some(spacing);
        self
    }

    /// Judges a new-born's contact with the mothers by the distance `radius` rather than by
    /// each mother's `support · h`, so that the mothers can have the fluid's smoothing length.
    ///
    /// The paper tunes the mothers' h to set the birth interval
    /// ([`Lifecycle::mother_h_for_spacing`]); a new-born's pairs with them are then evaluated at
    /// a smaller mean h than its pairs with the fluid, and its kernel gradients no longer sum to
    /// zero over a uniform pressure: in a pressure-driven channel the new-borns at the inlet's
    /// pressure were pushed back into the mothers (−4 to −9 in units of the driving gradient's
    /// acceleration at the start). A velocity inlet does not mind, as it overwrites the
    /// new-borns' velocity; for [`Inlet::pressure_driven`] give the mothers the fluid's h and
    /// this radius `d0 + dx` (the `support · h_m` of `mother_h_for_spacing(d0, dx, support)`).
    pub fn with_contact_radius(mut self, radius: f64) -> Self {
        self.contact = Some(radius);
        self
    }
}

impl<const D: usize> Inlet<D> {
    /// Lets the prescribed velocity turn back towards the mothers over a cycle (a femoral or
    /// aortic-root waveform); `inward` is the way the fluid enters. While it flows in, the
    /// paper's rule holds (a new-born out of its mothers' reach becomes an adult and is copied
    /// back to its start). While the prescribed velocity at a start points back (`v · n < 0`):
    ///
    /// * an adult that comes within a mother's reach becomes a new-born again at the nearest of
    ///   the inlet's starts that has no new-born (it stays an adult where that start has one),
    ///   so that when the flow turns forward it is copied back there as the others are, and the
    ///   inlet keeps one new-born per start (two adults side by side, rejoining where they
    ///   were, would stay a fraction of a spacing apart and both be copied at every turn);
    /// * a new-born moving back behind the plane of the starts (their centroid, normal
    ///   `inward`) is deleted, counted in the inlet's [`FlowCounter::backflow_mass`].
    ///
    /// The new-borns thus keep the layer between the mothers and the adults in both directions
    /// and move as the profile says, and what goes back out is counted. Like a reversible
    /// outlet, this needs the one thing the paper's one-way inlet does not: which way is in.
    /// Without it an inlet refuses a profile that points towards its mothers at t = 0.
    pub fn reversible(mut self, inward: Vector<D>) -> Self {
        self.inward = Some(inward);
        self
    }
}

impl Outlet {
    /// An outlet with zero pressure.
    pub fn new(name: &str) -> Self {
        Self {
            name: name.into(),
            pressure: Box::new(FixedPressure(0.0)),
            follows_fluid: false,
            full_buffer: false,
            outward: None,
        }
    }

    /// Prescribes a constant pressure to the dying particles.
    pub fn with_pressure(mut self, p: f64) -> Self {
        self.pressure = Box::new(FixedPressure(p));
        self
    }

    /// Prescribes a pressure `p(t)` to the dying particles.
    pub fn with_pressure_fn(mut self, p: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        self.pressure = crate::outlet_pressure::prescribed(p);
        self
    }

    /// Lets its dying particles move with the fluid behind them: each step their velocity
    /// becomes the weighted mean of their fluid neighbours' (see `Lifecycle`'s
    /// `follow_the_fluid`), instead of the paper's velocity frozen when they start dying.
    ///
    /// For an outlet whose flow changes over the run, and above all one with a pressure model
    /// that responds to the flow ([`crate::Windkessel`]): a frozen row is a plug when the flow
    /// slows down, the fluid behind must push it out, and the outlet lets through less than
    /// arrives (in `tests/windkessel.rs` 2.4 % of the mean flow was held back and the RCR's
    /// pressure ran 7.1 % of its peak off, 1.55 % with this). Not the default: near a wall the
    /// mean leans towards the faster fluid inside, and in the Womersley pipe (`womersley`
    /// example) the profile error rose from 4.40 to 5.16 % (α 4.7) and 2.21 to 5.98 % (α 1).
    /// The dying particles still only move on: one that the fluid carries back out of the
    /// killers' reach is deleted like the others (flow reversal through an outlet is not yet
    /// supported).
    pub fn moving_with_the_fluid(mut self) -> Self {
        self.follows_fluid = true;
        self
    }

    /// Keeps its dying particles until no killer lies within their own support radius
    /// (`support · h` of the dying particle), instead of the paper's end of contact with every
    /// killer (within the killer's own, small, support radius).
    ///
    /// The killers' small h makes them a thin barrier, so the paper's dying particles form a
    /// layer about two killer radii thick (1.8 spacings in the carotid), thinner than the
    /// fluid's kernel support (3 spacings): the fluid just before the outlet reads the outlet's
    /// pressure from part of its support only, and where the flow is slow and a vessel is only a
    /// few particles across, the next row reaches the killers after the last has gone and the
    /// outlet is empty, so the fluid sees an open end at its own gauge rather than the outlet's
    /// pressure. With a full buffer every fluid particle that touches the killers' band has its
    /// whole support filled with particles at the outlet's pressure, as the buffer zones of open
    /// boundaries are (Tafuni et al. 2018, one kernel support deep). Its particles also carry
    /// the density their material's equation of state gives the outlet's pressure
    /// ([`sphkit::Material::density`]), not the density they arrived with, so that δ-SPH's
    /// density diffusion and the Shepard filter pull the fluid beside the outlet to its
    /// pressure as the pressure term does. The dying particles past the killers feel no force,
    /// so the vessel's walls need not go on past the outlet.
    ///
    /// Opt-in, and not yet a cure: in the carotid with RCR outlets a full buffer alone still
    /// emptied when the flow slowed (its particles leave at the speed they arrived with), and
    /// together with [`Outlet::moving_with_the_fluid`] it stayed full but clogged: the particles
    /// past the killers, averaging only each other's velocities and feeling no pressure, slowed
    /// and piled up, the outlets passed 2.74 of the 3.37 mL that came in over a beat and the
    /// pressurised vessel pushed 0.93 mL back out through the inlet over three beats
    /// (docs/validation.md).
    pub fn with_full_buffer(mut self) -> Self {
        self.full_buffer = true;
        self
    }

    /// Lets fluid flow back in through this outlet when the flow reverses; `outward` is the
    /// direction its buffer of dying particles extends in past the killers (the way the fluid
    /// leaves). The paper's outlet only deletes; this one keeps a buffer zone of dying particles
    /// (moving with the fluid, as [`Outlet::moving_with_the_fluid`], and a kernel support deep,
    /// as [`Outlet::with_full_buffer`]) which the fluid can draw from:
    ///
    /// * the zone runs from the killers' contact on the inside (`s = −r_k`, for `s` the distance
    ///   along `outward` from the killers' centroid and `r_k` their contact radius) to
    ///   `s = −r_k + T`, `T = ⌈support · h / Δx⌉ Δx` (`Δx = (m/ρ0)^{1/D}` of the particle), so
    ///   that an adult in contact with the killers has its whole support filled;
    /// * a dying particle past the zone's far side is deleted (not when it leaves the killers'
    ///   contact), and so is one out of the zone sideways, farther from its axis than the
    ///   outermost killer by their contact radius (gone through the walls around it: a dying
    ///   particle does not answer the walls);
    /// * a dying particle that the fluid carries back inside, across the zone's inner side
    ///   (`s < −r_k`, moving inwards), becomes an adult again, and a copy of it (same mass,
    ///   density and velocity; dying) starts `T` further out, at the far side of the zone, so
    ///   that the zone keeps its particles; rows that enter one spacing apart leave copies one
    ///   spacing apart, as a zone of whole spacings repeats the lattice of the flow through it;
    ///   no copy starts within half a spacing of a zone particle (beside a wall the zone's rows
    ///   lag, and a copy would land on a slower one);
    /// * the zone's particles move with the adults they touch (the Wendland-weighted mean of
    ///   their velocities), less `n (p_zone − p̄)/(ρ c0)` for `p̄` the adults' mean pressure: the
    ///   velocity jump that carries the zone's excess pressure into the fluid as an acoustic
    ///   wave, without which a gap between zone and fluid stays open and holds a pressure drop;
    ///   deeper in, with no adult in reach, they follow each other;
    /// * the copies are counted in the outlet's [`FlowCounter::backflow_mass`], and the volume
    ///   that re-enters is taken off the flow the outlet's pressure model sees.
    ///
    /// A direction is the one thing this needs that the paper's one-way outlet does not: where
    /// outside is, to place the copies. A buffer that has emptied (the flow reversed before any
    /// fluid reached the outlet) has nothing to draw from.
    ///
    /// At a raised pressure, give the run [`sphkit::ParticleShifting`] (everywhere, or
    /// [`only_beside`](sphkit::ParticleShifting::only_beside) the outlets where a free
    /// surface is elsewhere) and, away from curved walls, [`sphkit::OpenBoundaryPressure::beside_outlets`]: with
    /// the symmetric pressure term alone the fluid beside the zone loses part of the pressure the
    /// zone carries, in proportion to it (a channel at 2.5 ± 2 kept 0.926 of its pressure drop
    /// and had its flow 3.5 % low; with both terms 1.013 and 0.1 %; `docs/validation.md`).
    pub fn reversible<const D: usize>(mut self, outward: Vector<D>) -> Self {
        self.outward = Some(outward.iter().copied().collect());
        self.follows_fluid = true;
        self.full_buffer = true;
        self
    }

    /// Sets the pressure by a model that may respond to the outlet's flow, e.g. a
    /// [`crate::Windkessel`]; see [`OutletPressure`].
    pub fn with_model(mut self, model: impl OutletPressure + 'static) -> Self {
        self.pressure = Box::new(model);
        self
    }
}

/// The paper's particle lifecycle (section 4.3), decided from the neighbour lists of each step:
///
/// * a **new-born** (status 0) with no **mother** (−1) in contact copies itself to its initial
///   position — the copy is a new new-born with the prescribed velocity, zero stress, the
///   original's density (so that no pressure hole opens at the inlet) and a new id — and the
///   original becomes an **adult** (1);
/// * an adult in contact with a **killer** (−2) becomes **dying** (2): its density, velocity and
///   stress freeze, its pressure is the outlet's, and it moves on in a straight line while still
///   acting as a neighbour, so the pressure does not drop at the outlet (or, at an outlet
///   [`Outlet::moving_with_the_fluid`], with the fluid behind it);
/// * a dying particle no longer in contact with any killer is deleted (at an outlet
///   [`Outlet::with_full_buffer`], once no killer is within its own support radius);
/// * at a [reversible](Outlet::reversible) outlet the fluid may also come back in: its dying
///   particles fill a zone a kernel support deep past the killers and move with the fluid; one
///   past the zone's far side (or out of it sideways) is deleted, one that the fluid carries
///   back across its inner side (a contact radius inside the killers) becomes an adult again
///   and leaves a dying copy at the zone's far side.
///   The paper's rules are one-way (an inlet only creates, an outlet only deletes, and neither
///   needs to know which side is outside); a boundary that does both needs one direction, the
///   way out, to know where the fluid that comes back in is drawn from;
/// * at a [reversible](Inlet::reversible) inlet the prescribed flow may run back: while it
///   does, an adult in a mother's reach becomes a new-born again at the nearest start of the
///   inlet that has none, and a new-born back behind the plane of the starts is deleted (and
///   counted as backflow), so that the new-borns keep one per start in both directions;
/// * an adult that has drifted back across the inlet, i.e. is nearer to one of its mothers than
///   to the initial position of any of its new-borns (the inlet's surface lies between the two),
///   has flowed out through the inlet: it is deleted and counted in the inlet's
///   [`FlowCounter::backflow_mass`]. The paper has no such rule, but without it adults next to
///   a wall, where the prescribed velocity is nearly zero, can drift in among the fixed
///   mothers, where they have too few neighbours and pair up (the paper-size carotid blew up so
///   at t = 1.30 s). A test against the nearest mother only, however near, would let them
///   through the gaps of the mothers' lattice; adults that linger in the new-borns' start row,
///   as some do next to the laminar step's inlet walls, are left alone.
///
/// "Contact" means a distance below `support · h` of the special particle (mother or killer),
/// i.e. its own smoothing length: killers get a small h so they form a thin barrier, and the
/// mothers' h sets the birth interval (see [`Lifecycle::mother_h_for_spacing`]).
///
/// Inlets and outlets are just sets of particles identified by their group tag: any number, any
/// shape, no plane and no direction keyword, and the prescribed velocity need not be
/// perpendicular to the inlet.
pub struct Lifecycle<const D: usize> {
    inlets: Vec<(u32, Inlet<D>)>,
    outlets: Vec<(u32, Outlet)>,
    stats: Arc<Mutex<LifecycleStats>>,
    copies: Vec<usize>,
    dying: Vec<(usize, usize)>,
    deaths: Vec<(usize, usize)>,
    backflow: Vec<(usize, usize)>,
    /// Volume that turned dying at each outlet in the step (scratch).
    outflow: Vec<f64>,
    /// The dying particles' velocities taken from the fluid in the step (scratch).
    dying_velocity: Vec<(usize, Vector<D>)>,
    /// Per outlet, the adults' volume in the band before its killers, each weighted by how far
    /// across the band it is (see [`Lifecycle::killers`]); in the last step and this one.
    band: Vec<f64>,
    band_last: Option<Vec<f64>>,
    /// Dying particles carried back inside a reversible outlet in the step (scratch).
    revived: Vec<(usize, usize)>,
    /// Per outlet, its zone if it is reversible, from its killers at the first step.
    zones: Vec<Option<Zone<D>>>,
    /// Per inlet, the plane of its new-borns' starts if it is reversible (first step).
    starts: Vec<Option<(Vector<D>, Vector<D>)>>,
    /// Per inlet, its new-borns' starts if it is reversible (first step).
    sites: Vec<Vec<Vector<D>>>,
    /// Adults rejoining and new-borns returning through reversible inlets (scratch).
    rejoined: Vec<(usize, usize)>,
    returned: Vec<(usize, usize)>,
}

impl<const D: usize> Default for Lifecycle<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> Lifecycle<D> {
    /// A lifecycle boundary with no inlet and no outlet yet.
    pub fn new() -> Self {
        Self {
            inlets: Vec::new(),
            outlets: Vec::new(),
            stats: Arc::new(Mutex::new(LifecycleStats::default())),
            copies: Vec::new(),
            dying: Vec::new(),
            deaths: Vec::new(),
            backflow: Vec::new(),
            outflow: Vec::new(),
            dying_velocity: Vec::new(),
            band: Vec::new(),
            band_last: None,
            revived: Vec::new(),
            zones: Vec::new(),
            starts: Vec::new(),
            sites: Vec::new(),
            rejoined: Vec::new(),
            returned: Vec::new(),
        }
    }

    /// Adds an inlet whose mothers and new-borns carry the group tag `group`.
    pub fn inlet(mut self, group: u32, inlet: Inlet<D>) -> Self {
        self.inlets.push((group, inlet));
        self.stats.lock().unwrap().inlets.push(FlowCounter::default());
        self
    }

    /// Adds an outlet whose killers carry the group tag `group`.
    pub fn outlet(mut self, group: u32, outlet: Outlet) -> Self {
        self.outlets.push((group, outlet));
        self.stats.lock().unwrap().outlets.push(FlowCounter::default());
        self
    }

    /// A handle on the bookkeeping, readable while the simulation owns the boundary.
    pub fn stats(&self) -> Arc<Mutex<LifecycleStats>> {
        self.stats.clone()
    }

    /// Mothers' smoothing length for births every `dx` of travel.
    ///
    /// A new-born starting at distance `d0` from the nearest mother (measured along the flow)
    /// loses contact after travelling `support · h_m − d0`, and its copy then starts again from
    /// the initial position, so consecutive new-borns are `support · h_m − d0` apart along the
    /// flow, whatever the speed: `h_m = (d0 + dx) / support`. The spacing is exact up to the
    /// distance travelled in one step (contact is checked once per step).
    pub fn mother_h_for_spacing(d0: f64, dx: f64, support: f64) -> f64 {
        (d0 + dx) / support
    }

    /// A pressure-driven inlet's checks: its pressure is finite at t = 0, and it is not
    /// reversible.
    fn check_pressure_inlet(inlet: &Inlet<D>, p: &PressureFn) -> Result<()> {
        let p0 = p(0.0);
        if !p0.is_finite() {
            return Err(SphError::IncompatibleBoundary {
                boundary: "lifecycle".into(),
                reason: format!("inlet `{}`: the prescribed pressure at t = 0 is {p0}, not finite", inlet.name),
            });
        }
        if inlet.inward.is_some() {
            return Err(SphError::IncompatibleBoundary {
                boundary: "lifecycle".into(),
                reason: format!(
                    "inlet `{}`: a pressure-driven inlet cannot be reversible (its flow turning back is not \
                     supported)",
                    inlet.name
                ),
            });
        }
        Ok(())
    }

    /// Checks that an inlet's prescribed velocity is finite at its particles at t = 0 and that
    /// its new-borns, taken together, move away from the mothers rather than into them (their
    /// births would all be deleted as backflow).
    fn check_inflow(&self, particles: &Particles<D>, g: u32, inlet: &Inlet<D>) -> Result<()> {
        if let Some(r) = inlet.contact.filter(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(SphError::IncompatibleBoundary {
                boundary: "lifecycle".into(),
                reason: format!("inlet `{}`: its contact radius is {r}, not a positive finite distance", inlet.name),
            });
        }
        let velocity = match &inlet.prescribed {
            Prescribed::Velocity(v) => v,
            Prescribed::Pressure(p) => return Self::check_pressure_inlet(inlet, p),
        };
        let of = |kind: LifeStatus| {
            particles
                .alive_indices()
                .filter(move |&i| particles.status()[i] == kind && particles.group()[i] == g)
                .map(|i| particles.pos()[i])
        };
        let mothers: Vec<Vector<D>> = of(LifeStatus::Mother).collect();
        for x in of(LifeStatus::NewBorn).chain(mothers.iter().copied()) {
            let v = velocity(&x, 0.0);
            if !v.iter().all(|c| c.is_finite()) {
                return Err(SphError::IncompatibleBoundary {
                    boundary: "lifecycle".into(),
                    reason: format!(
                        "inlet `{}`: the prescribed velocity at {:?} at t = 0 is {:?}, not finite",
                        inlet.name,
                        x.as_slice(),
                        v.as_slice()
                    ),
                });
            }
        }
        if let Some(n) = inlet.inward {
            check_direction::<D>(&format!("inlet `{}`: its inward", inlet.name), n.as_slice())?;
            // A reversible inlet may start with its flow running back.
            return Ok(());
        }
        let mut flux = 0.0;
        for x in of(LifeStatus::NewBorn) {
            let nearest = mothers.iter().min_by(|a, b| (*a - x).norm_squared().total_cmp(&(*b - x).norm_squared()));
            if let Some(m) = nearest {
                let away = x - m;
                if away.norm() > 0.0 {
                    flux += velocity(&x, 0.0).dot(&away.normalize());
                }
            }
        }
        if flux < 0.0 {
            return Err(SphError::IncompatibleBoundary {
                boundary: "lifecycle".into(),
                reason: format!(
                    "inlet `{}`: at t = 0 its new-borns move towards its mothers, not away from them (mean speed {:.3e} \
                     away from the nearest mother): every birth would flow back through the inlet and be deleted",
                    inlet.name,
                    flux / of(LifeStatus::NewBorn).count().max(1) as f64
                ),
            });
        }
        Ok(())
    }

    /// The zone of outlet `o` if it is reversible (once the first step has read its killers).
    fn zone(&self, o: usize) -> Option<Zone<D>> {
        self.zones.get(o).copied().flatten()
    }

    /// The zones of the reversible outlets from their killers: centroid, largest contact radius
    /// (`support · h`), and the outward direction made a unit vector (checked in `validate`).
    fn read_zones(&mut self, p: &Particles<D>, support: f64) {
        self.zones = self
            .outlets
            .iter()
            .map(|(g, outlet)| {
                let dir = outlet.outward.as_ref()?;
                let outward = Vector::<D>::from_iterator(dir.iter().copied());
                let killers: Vec<usize> =
                    p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Killer && p.group()[i] == *g).collect();
                let centre = killers.iter().fold(Vector::<D>::zeros(), |c, &i| c + p.pos()[i]) / killers.len() as f64;
                let reach = killers.iter().map(|&i| support * p.h()[i]).fold(0.0, f64::max);
                let zone = Zone { centre, outward: outward.normalize(), reach, radius: 0.0 };
                let none = sphkit::PeriodicBox::none();
                let radius = killers.iter().map(|&i| zone.off_axis(&none, &p.pos()[i])).fold(0.0, f64::max);
                Some(Zone { radius, ..zone })
            })
            .collect();
    }

    /// The plane of inlet `k`'s new-borns' starts (centroid, unit inward normal) if it is
    /// reversible (once the first step has read them).
    fn start_plane(&self, k: usize) -> Option<(Vector<D>, Vector<D>)> {
        self.starts.get(k).copied().flatten()
    }

    /// The planes of the reversible inlets' starts, and the starts, from their new-borns'
    /// initial positions.
    fn read_starts(&mut self, p: &Particles<D>) {
        self.sites = self
            .inlets
            .iter()
            .map(|(g, inlet)| match inlet.inward {
                Some(_) => p
                    .alive_indices()
                    .filter(|&i| p.status()[i] == LifeStatus::NewBorn && p.group()[i] == *g)
                    .map(|i| p.init_pos()[i])
                    .collect(),
                None => Vec::new(),
            })
            .collect();
        self.planes_from_sites();
    }

    /// Each reversible inlet's plane from its starts: their centroid, normal `inward`.
    fn planes_from_sites(&mut self) {
        self.starts = self
            .inlets
            .iter()
            .zip(&self.sites)
            .map(|((_, inlet), sites)| {
                let inward = inlet.inward?;
                let centre = sites.iter().fold(Vector::<D>::zeros(), |c, x| c + x) / sites.len() as f64;
                Some((centre, inward.normalize()))
            })
            .collect();
    }

    fn inlet_index(&self, group: u32) -> Option<usize> {
        self.inlets.iter().position(|(g, _)| *g == group)
    }

    fn outlet_index(&self, group: u32) -> Option<usize> {
        self.outlets.iter().position(|(g, _)| *g == group)
    }

    /// The inlet that adult `i` has flowed back through, if any: the inlet of the mother nearest
    /// to `i`, if that mother is nearer than every initial position of the new-borns of its
    /// inlet among `i`'s neighbours.
    fn behind_inlet(
        &self,
        p: &Particles<D>,
        nl: &NeighbourList,
        periodic: &sphkit::PeriodicBox<D>,
        i: usize,
    ) -> Option<usize> {
        let (pos, status, group) = (p.pos(), p.status(), p.group());
        let dist2 = |x: &Vector<D>| periodic.min_image(pos[i] - x).norm_squared();
        let neighbours = || nl.of(i).map(|j| j as usize);
        let (mother, d_mother) = neighbours()
            .filter(|&j| status[j] == LifeStatus::Mother)
            .map(|j| (j, dist2(&pos[j])))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let g = group[mother];
        let k = self.inlet_index(g)?;
        // Each new-born column keeps one new-born within a birth spacing of its start, so the
        // starts next to `i` are among its neighbours' initial positions.
        let d_start = neighbours()
            .filter(|&j| status[j] == LifeStatus::NewBorn && group[j] == g)
            .map(|j| dist2(&p.init_pos()[j]))
            .fold(f64::INFINITY, f64::min);
        (d_mother < d_start).then_some(k)
    }
}

impl<const D: usize> Lifecycle<D> {
    /// What the lifecycle does with live particle `i` this step, from its neighbours: a new-born
    /// out of every mother's reach is copied back; an adult behind an inlet flowed back through
    /// it, one in a killer's reach starts dying, one approaching killers counts in their
    /// outflow band ([`Lifecycle::killers`]); a dying particle out of every killer's reach is
    /// deleted.
    fn fate(&self, scan: Scan<'_, D>, i: usize) -> Option<Fate> {
        let Scan { p, nl, support, periodic, materials, time } = scan;
        match p.status()[i] {
            LifeStatus::NewBorn => {
                let k = self.inlet_index(p.group()[i])?;
                if let Some((centre, inward)) = self.start_plane(k) {
                    // Moving back as well: a new-born that stands at its start (the profile is
                    // zero at a wall) lies on the plane up to round-off, on either side.
                    let behind = periodic.min_image(p.pos()[i] - centre).dot(&inward) < 0.0;
                    if behind && p.vel()[i].dot(&inward) < 0.0 {
                        return Some(Fate::Return(k));
                    }
                }
                let reach = |j: usize| self.inlets[k].1.contact.unwrap_or(support * p.h()[j]);
                within(p, nl, periodic, i, LifeStatus::Mother, reach).is_none().then_some(Fate::Copy)
            }
            LifeStatus::Adult => {
                let reversible = self.starts.iter().any(Option::is_some);
                if let Some(m) = contact(p, nl, support, periodic, i, LifeStatus::Mother).filter(|_| reversible) {
                    let k = self.inlet_index(p.group()[m]);
                    if let Some((k, (centre, inward))) = k.and_then(|k| Some((k, self.start_plane(k)?))) {
                        let x = p.pos()[i];
                        let start = x - inward * periodic.min_image(x - centre).dot(&inward);
                        // The flow the inlet prescribes at the plane behind the adult runs back.
                        let back = self.inlets[k].1.velocity().is_some_and(|v| v(&start, time).dot(&inward) < 0.0);
                        if back {
                            return Some(Fate::Rejoin(k));
                        }
                    }
                }
                if let Some(k) = self.behind_inlet(p, nl, periodic, i) {
                    return Some(Fate::Backflow(k));
                }
                match self.killers(scan, i)? {
                    Ok(k) => self.outlet_index(p.group()[k]).map(Fate::Dying),
                    Err((o, w)) => Some(Fate::Band(o, w)),
                }
            }
            LifeStatus::Dying => {
                let o = self.outlet_index(p.group()[i])?;
                if let Some(z) = self.zones.get(o).copied().flatten() {
                    let s = z.depth(periodic, &p.pos()[i]);
                    // Past the far side, or out of the zone sideways: a dying particle follows the
                    // fluid or, with no fluid about it, goes on in a straight line, through the
                    // walls around the zone if that is where it is headed (in the carotid with
                    // Windkessel outlets one did so at 5.7 m/s and was 2 m away by t = 0.87 s).
                    if s > zone_thickness(p, materials, support, i) - z.reach
                        || z.off_axis(periodic, &p.pos()[i]) > z.radius + z.reach
                    {
                        return Some(Fate::Death(o));
                    }
                    // Back across the zone's inner side, which lies a contact radius inside the
                    // killers (out of every killer's contact, then), so that its copy at `s + T`
                    // starts inside the far side, not past it; and moving inwards, so that one
                    // that grazes the side and turns back out does not leave a copy each time.
                    let back = s < -z.reach && p.vel()[i].dot(&z.outward) < 0.0;
                    return back.then_some(Fate::Revive(o));
                }
                // The paper's reach is the killer's own support; a full buffer's, the dying
                // particle's.
                let full = self.outlets[o].1.full_buffer;
                let reach = |j: usize| support * p.h()[if full { i } else { j }];
                within(p, nl, periodic, i, LifeStatus::Killer, reach).is_none().then_some(Fate::Death(o))
            }
            _ => None,
        }
    }

    /// The killers near adult `i`, in one pass over its neighbours: `Ok(k)` for the first killer
    /// `k` within its own support radius (the paper's contact: `i` starts dying), else
    /// `Err((outlet, w))` for the outlet whose killers `i` is approaching and how far across the
    /// band before them it is, `w = 1 − s²(3 − 2s)`, `s = (d − r_k) / (support · h_i − r_k)` for
    /// `d` the distance to the nearest killer (the first of equals) and `r_k` that killer's
    /// contact radius, so `w` rises smoothly from 0 where the killer comes into the adult's
    /// support to 1 where the adult turns dying; `None` with no killer among its neighbours.
    ///
    /// Counting the volume only when particles turn dying feeds the outlet's pressure model in
    /// lumps of a row each (the Windkessel channel's pressure rippled by 5 % of its peak with a
    /// 0.1 flow filter); counting what enters the band as well spreads each particle over the
    /// time it takes to cross it, two to three spacings, and the rows then arrive as a nearly
    /// steady flow (the same channel: within 1.8 % with a filter of 0.03).
    fn killers(&self, scan: Scan<'_, D>, i: usize) -> Option<std::result::Result<usize, (usize, f64)>> {
        let Scan { p, nl, support, periodic, .. } = scan;
        let (pos, h, status) = (p.pos(), p.h(), p.status());
        let mut nearest: Option<(usize, f64)> = None;
        for j in nl.of(i).map(|j| j as usize).filter(|&j| status[j] == LifeStatus::Killer) {
            let (d2, rk) = (periodic.min_image(pos[i] - pos[j]).norm_squared(), support * h[j]);
            if d2 < rk * rk {
                return Some(Ok(j));
            }
            let s = (d2.sqrt() - rk) / (support * h[i] - rk);
            if nearest.is_none_or(|(_, best)| s.total_cmp(&best).is_lt()) {
                nearest = Some((j, s));
            }
        }
        let (k, s) = nearest?;
        let o = self.outlet_index(p.group()[k])?;
        let s = s.clamp(0.0, 1.0);
        Some(Err((o, 1.0 - s * s * (3.0 - 2.0 * s))))
    }

    /// The pressure-driven inlets' step ([`Inlet::pressure_driven`]): each new-born takes the
    /// density of the inlet's pressure, each mother the inlet's pressure
    /// ([`StepContext::wall_pressures`]) and the weighted mean velocity of its fluid neighbours
    /// (the weight of [`Lifecycle::follow_the_fluid`]; it keeps its velocity where it has none).
    fn drive_by_pressure(&self, ctx: &mut StepContext<'_, D>, nl: &NeighbourList) -> Result<()> {
        if self.inlets.iter().all(|(_, inlet)| inlet.pressure().is_none()) {
            return Ok(());
        }
        let (support, periodic, time, materials) = (ctx.support, ctx.periodic, ctx.time, ctx.materials);
        let (particles, wall_pressures) = (&mut *ctx.particles, &mut *ctx.wall_pressures);
        let driven =
            |p: &Particles<D>, i: usize| self.inlet_index(p.group()[i]).and_then(|k| self.inlets[k].1.pressure());
        let p: &Particles<D> = particles;
        let (vel, h, status) = (p.vel(), p.h(), p.status());
        let mut mothers = Vec::new();
        for i in p.alive_indices().filter(|&i| status[i] == LifeStatus::Mother) {
            if let Some(pressure) = driven(p, i) {
                let v = mean_velocity(p, nl, periodic, i, support * h[i], LifeStatus::is_fluid_like);
                mothers.push((i, v));
                wall_pressures.push((i, pressure(time)));
            }
        }
        let mut pinned = Vec::new();
        for i in p.alive_indices().filter(|&i| status[i] == LifeStatus::NewBorn) {
            let Some(pressure) = driven(p, i) else { continue };
            let pi = pressure(time);
            let material = materials.get(p.material()[i]).ok_or_else(|| SphError::InvalidParticle {
                index: i,
                reason: format!("material {} of a new-born is not in the simulation", p.material()[i]),
            })?;
            // The velocity of the adults just ahead: within 1.5 spacings, the row in front and
            // hardly the diagonals. Over the whole support (3 h) the mean flattened the profile
            // (a new-born by the wall 0.30 against the fluid's 0.24, in the middle 0.90 against
            // 0.93), the flow developed again past the inlet and lost pressure doing so: the
            // channel of `tests/pressure_inlet.rs` (with the paper's outlet) carried 6.0 % less
            // than Poiseuille's flow for its pressure difference, 2.7 % with this.
            let rc = 1.5 * (p.mass()[i] / p.rho()[i]).powf(1.0 / D as f64);
            let v = mean_velocity(p, nl, periodic, i, rc, |s| s == LifeStatus::Adult).unwrap_or(vel[i]);
            pinned.push((i, pi, material.density(pi), v));
        }
        for (i, v) in mothers {
            if let Some(v) = v {
                particles.vel_mut()[i] = v;
            }
        }
        for (i, pi, rho, v) in pinned {
            particles.rho_mut()[i] = rho;
            particles.p_mut()[i] = pi;
            particles.vel_mut()[i] = v;
        }
        Ok(())
    }

    /// The velocity each dying particle of an outlet [`Outlet::moving_with_the_fluid`] moves with
    /// in this step: the weighted mean of its fluid
    /// neighbours' (adults, new-borns and dying, itself included) with the Wendland weight
    /// `(1 − q)⁴ (1 + 4q)`, `q = r / (support · h_i)`, from the velocities of the last step.
    ///
    /// The paper freezes it at the moment a particle starts dying. A frozen row is a plug when the
    /// flow slows down: the fluid behind must push it out, its pressure climbs above the outlet's,
    /// and the outlet lets through less than arrives (2.4 % less over a period in the Windkessel
    /// channel of `tests/windkessel.rs`). Taking the fluid's velocity, as open boundaries that
    /// extrapolate the velocity into their buffer do (Tafuni et al. 2018), lets the outlet pass
    /// what reaches it; since the mean is over the last step's values the dying particles deep in
    /// the outlet follow the fluid's with a lag of a few steps, and the result does not depend on
    /// the order they are visited in.
    fn follow_the_fluid(
        &mut self,
        p: &Particles<D>,
        nl: &NeighbourList,
        support: f64,
        periodic: &sphkit::PeriodicBox<D>,
        materials: &[Box<dyn Material<D>>],
    ) {
        let (pos, vel, h, status) = (p.pos(), p.vel(), p.h(), p.status());
        let mut moved = std::mem::take(&mut self.dying_velocity);
        moved.clear();
        let follows = |i: usize| self.outlet_index(p.group()[i]).is_some_and(|o| self.outlets[o].1.follows_fluid);
        let zone_of = |i: usize| self.outlet_index(p.group()[i]).and_then(|o| self.zone(o));
        for i in p.alive_indices().filter(|&i| status[i] == LifeStatus::Dying && follows(i)) {
            let rc = support * h[i];
            let weight = |j: usize| {
                let q = (periodic.min_image(pos[i] - pos[j]).norm() / rc).min(1.0);
                (1.0 - q).powi(4) * (1.0 + 4.0 * q)
            };
            let (mut sum, mut total) = (vel[i], 1.0);
            let (mut adults, mut adult_total, mut adult_p) = (Vector::<D>::zeros(), 0.0, 0.0);
            for j in nl.of(i).map(|j| j as usize).filter(|&j| j != i && status[j].is_fluid_like()) {
                let w = weight(j);
                sum += vel[j] * w;
                total += w;
                if status[j] == LifeStatus::Adult {
                    adults += vel[j] * w;
                    adult_total += w;
                    adult_p += p.p()[j] * w;
                }
            }
            // A reversible outlet's zone takes the velocity of the adults it touches where it
            // touches any (extrapolated across the killers, as open boundaries do, rather than
            // lagging behind through its own particles), so that a reversal reaches its rows at
            // once; deeper in, its particles follow each other.
            let v = match zone_of(i) {
                Some(zone) if adult_total > 0.0 => {
                    // Plus the velocity jump that carries the zone's excess pressure over the
                    // adults' as an acoustic wave into the fluid, `Δv = −n (p_zone − p̄)/(ρ c0)`
                    // (the outgoing characteristic of the 1D Euler equations): a zone that only
                    // moved with the adults would give way wherever they pressed on it, and a gap
                    // between them would stay open and hold a pressure drop.
                    let c0 = materials.get(p.material()[i]).map_or(0.0, |m| m.sound_speed());
                    let jump = (p.p()[i] - adult_p / adult_total) / (p.rho()[i] * c0);
                    adults / adult_total - zone.outward * if jump.is_finite() { jump } else { 0.0 }
                }
                _ => sum / total,
            };
            moved.push((i, v));
        }
        self.dying_velocity = moved;
    }
}

/// The mean velocity of `i`'s neighbours whose status `include` admits, each weighted by
/// Wendland's `(1 − q)⁴ (1 + 4q)` at `q = r/rc` (nothing beyond `rc`); `None` where none is
/// within it.
fn mean_velocity<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    periodic: &sphkit::PeriodicBox<D>,
    i: usize,
    rc: f64,
    include: impl Fn(LifeStatus) -> bool,
) -> Option<Vector<D>> {
    let (pos, vel, status) = (p.pos(), p.vel(), p.status());
    let (mut sum, mut total) = (Vector::<D>::zeros(), 0.0);
    for j in nl.of(i).map(|j| j as usize).filter(|&j| include(status[j])) {
        let q = (periodic.min_image(pos[i] - pos[j]).norm() / rc).min(1.0);
        let w = (1.0 - q).powi(4) * (1.0 + 4.0 * q);
        sum += vel[j] * w;
        total += w;
    }
    (total > 0.0).then(|| sum / total)
}

/// Whether `i` touches a particle of status `kind` within that particle's own support radius;
/// returns the first such neighbour.
fn contact<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    ctx_support: f64,
    periodic: &sphkit::PeriodicBox<D>,
    i: usize,
    kind: LifeStatus,
) -> Option<usize> {
    within(p, nl, periodic, i, kind, |j| ctx_support * p.h()[j])
}

/// The first neighbour `j` of `i` of status `kind` closer than `radius(j)`.
fn within<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    periodic: &sphkit::PeriodicBox<D>,
    i: usize,
    kind: LifeStatus,
    radius: impl Fn(usize) -> f64,
) -> Option<usize> {
    let (pos, status) = (p.pos(), p.status());
    nl.of(i).map(|j| j as usize).find(|&j| {
        status[j] == kind && {
            let rc = radius(j);
            periodic.min_image(pos[i] - pos[j]).norm_squared() < rc * rc
        }
    })
}

impl<const D: usize> Boundary<D> for Lifecycle<D> {
    fn name(&self) -> &str {
        "lifecycle"
    }

    /// The flow counters: everything else is in the particles' status and group tags.
    fn save_state(&self) -> Result<Vec<u8>> {
        let models: Vec<Vec<f64>> = self.outlets.iter().map(|(_, o)| o.pressure.state()).collect();
        // The reversible inlets' starts, read from the new-borns at the first step: a restored
        // run's new-borns need not hold every start then (those whose new-born has gone back).
        let sites: Vec<Vec<Vec<f64>>> =
            self.sites.iter().map(|s| s.iter().map(|x| x.iter().copied().collect()).collect()).collect();
        let state = (&*self.stats.lock().unwrap(), models, &self.band_last, sites);
        sphkit::checkpoint::encode("lifecycle counters", &state)
    }

    fn restore_state(&mut self, state: &[u8]) -> Result<()> {
        type State = (LifecycleStats, Vec<Vec<f64>>, Option<Vec<f64>>, Vec<Vec<Vec<f64>>>);
        let (stats, models, band, sites): State = sphkit::checkpoint::decode("lifecycle counters", state)?;
        if !sites.is_empty() {
            if sites.len() != self.inlets.len() || sites.iter().flatten().any(|x| x.len() != D) {
                return Err(SphError::IncompatibleBoundary {
                    boundary: "lifecycle".into(),
                    reason: format!(
                        "the checkpoint's inlet starts ({} inlets) do not fit this lifecycle's {} inlets in {D} dimensions",
                        sites.len(),
                        self.inlets.len()
                    ),
                });
            }
            self.sites = sites
                .iter()
                .map(|s| s.iter().map(|x| Vector::<D>::from_iterator(x.iter().copied())).collect())
                .collect();
            self.planes_from_sites();
        }
        restore_counters("lifecycle", &self.stats, stats, |s| (s.inlets.len(), s.outlets.len()))?;
        if band.as_ref().is_some_and(|b| b.len() != self.outlets.len()) {
            return Err(SphError::IncompatibleBoundary {
                boundary: "lifecycle".into(),
                reason: format!("the checkpoint's outflow bands are for {:?} outlets", band.map(|b| b.len())),
            });
        }
        self.band_last = band;
        for ((_, o), m) in self.outlets.iter_mut().zip(&models) {
            o.pressure.set_state(m)?;
        }
        Ok(())
    }

    /// Per inlet: its group, density, birth spacing and prescribed velocity at its mothers and
    /// new-borns at [`sphkit::checkpoint::FINGERPRINT_TIMES`]; per outlet: its group, its
    /// pressure model's name and [`OutletPressure::fingerprint`].
    fn fingerprint(&self, particles: &Particles<D>) -> Vec<(String, Vec<u8>)> {
        let mut parts = Vec::new();
        for (g, inlet) in &self.inlets {
            let mut bytes = g.to_le_bytes().to_vec();
            sphkit::checkpoint::push_f64s(&mut bytes, [inlet.density, inlet.spacing.unwrap_or(-1.0)]);
            if let Some(n) = inlet.inward {
                sphkit::checkpoint::push_f64s(&mut bytes, n.iter().copied());
            }
            let at = particles.alive_indices().filter(|&i| {
                matches!(particles.status()[i], LifeStatus::Mother | LifeStatus::NewBorn) && particles.group()[i] == *g
            });
            match &inlet.prescribed {
                Prescribed::Pressure(p) => {
                    sphkit::checkpoint::push_f64s(&mut bytes, sphkit::checkpoint::FINGERPRINT_TIMES.map(|t| p(t)))
                }
                Prescribed::Velocity(v) => sample_velocity(&mut bytes, v, at.map(|i| particles.pos()[i])),
            }
            parts.push((format!("inlet `{}`", inlet.name), bytes));
        }
        for (g, outlet) in &self.outlets {
            let mut bytes = g.to_le_bytes().to_vec();
            bytes.push(u8::from(outlet.follows_fluid));
            bytes.push(u8::from(outlet.full_buffer));
            if let Some(dir) = &outlet.outward {
                sphkit::checkpoint::push_f64s(&mut bytes, dir.iter().copied());
            }
            bytes.extend_from_slice(outlet.pressure.name().as_bytes());
            sphkit::checkpoint::push_f64s(&mut bytes, outlet.pressure.fingerprint());
            parts.push((format!("outlet `{}`", outlet.name), bytes));
        }
        parts
    }

    fn validate(&self, particles: &Particles<D>, _support: f64) -> Result<()> {
        if self.inlets.is_empty() && self.outlets.is_empty() {
            return Err(SphError::Empty("lifecycle boundary without inlets or outlets".into()));
        }
        let groups: Vec<(u32, &str)> = self
            .inlets
            .iter()
            .map(|(g, i)| (*g, i.name.as_str()))
            .chain(self.outlets.iter().map(|(g, o)| (*g, o.name.as_str())))
            .collect();
        for (k, (g, name)) in groups.iter().enumerate() {
            if let Some((_, other)) = groups[..k].iter().find(|(h, _)| h == g) {
                return Err(SphError::IncompatibleBoundary {
                    boundary: "lifecycle".into(),
                    reason: format!(
                        "`{other}` and `{name}` are both registered under group {g}: each inlet and outlet needs a group of its own"
                    ),
                });
            }
        }
        for (g, inlet) in &self.inlets {
            sphkit::error::check_positive(&format!("inlet `{}` density", inlet.name), inlet.density)?;
            if let Some(a) = inlet.spacing {
                sphkit::error::check_positive(&format!("inlet `{}` spacing", inlet.name), a)?;
            }
            self.check_inflow(particles, *g, inlet)?;
            let mothers = particles
                .alive_indices()
                .filter(|&i| particles.status()[i] == LifeStatus::Mother && particles.group()[i] == *g)
                .count();
            let newborns = particles
                .alive_indices()
                .filter(|&i| particles.status()[i] == LifeStatus::NewBorn && particles.group()[i] == *g)
                .count();
            if mothers == 0 || newborns == 0 {
                return Err(SphError::Empty(format!(
                    "inlet `{}` (group {g}) has {mothers} mother and {newborns} new-born particles; it needs both",
                    inlet.name
                )));
            }
        }
        for (g, outlet) in &self.outlets {
            let killers = particles
                .alive_indices()
                .filter(|&i| particles.status()[i] == LifeStatus::Killer && particles.group()[i] == *g)
                .count();
            if killers == 0 {
                return Err(SphError::Empty(format!("outlet `{}` (group {g}) has no killer particles", outlet.name)));
            }
            if let Some(dir) = &outlet.outward {
                check_direction::<D>(&format!("outlet `{}`: its outward", outlet.name), dir)?;
            }
        }
        for i in particles.alive_indices() {
            let g = particles.group()[i];
            match particles.status()[i] {
                LifeStatus::Mother | LifeStatus::NewBorn if self.inlet_index(g).is_none() => {
                    return Err(SphError::InvalidParticle {
                        index: i,
                        reason: format!("{:?} particle of group {g}, which is no inlet", particles.status()[i]),
                    })
                }
                LifeStatus::Killer if self.outlet_index(g).is_none() => {
                    return Err(SphError::InvalidParticle {
                        index: i,
                        reason: format!("killer particle of group {g}, which is no outlet"),
                    })
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn after_neighbour_search(&mut self, ctx: &mut StepContext<'_, D>, nl: &NeighbourList) -> Result<()> {
        if self.zones.len() != self.outlets.len() {
            self.read_zones(ctx.particles, ctx.support);
        }
        if self.starts.len() != self.inlets.len() {
            self.read_starts(ctx.particles);
        }
        let p = &*ctx.particles;
        self.band.clear();
        self.band.resize(self.outlets.len(), 0.0);
        self.copies.clear();
        self.dying.clear();
        self.deaths.clear();
        self.backflow.clear();
        self.revived.clear();
        self.rejoined.clear();
        self.returned.clear();
        // Each live particle's fate read from its neighbours, in parallel and in slot order; then
        // applied in that order, so that the band's sums add up as one thread would.
        let fates: Vec<(usize, Fate)> = (0..p.len())
            .into_par_iter()
            .filter(|&i| p.alive()[i])
            .filter_map(|i| {
                let scan = Scan {
                    p,
                    nl,
                    support: ctx.support,
                    periodic: ctx.periodic,
                    materials: ctx.materials,
                    time: ctx.time,
                };
                self.fate(scan, i).map(|f| (i, f))
            })
            .collect();
        for (i, fate) in fates {
            match fate {
                Fate::Copy => self.copies.push(i),
                Fate::Backflow(k) => self.backflow.push((i, k)),
                Fate::Dying(o) => self.dying.push((i, o)),
                Fate::Band(o, w) => self.band[o] += w * p.mass()[i] / p.rho()[i],
                Fate::Death(o) => self.deaths.push((i, o)),
                Fate::Revive(o) => self.revived.push((i, o)),
                Fate::Rejoin(k) => self.rejoined.push((i, k)),
                Fate::Return(k) => self.returned.push((i, k)),
            }
        }
        self.follow_the_fluid(p, nl, ctx.support, ctx.periodic, ctx.materials);
        let mut guard = self.stats.lock().unwrap();
        let stats = &mut *guard;
        stats.time = ctx.time;
        stats.inlets.iter_mut().chain(stats.outlets.iter_mut()).for_each(FlowCounter::new_step);
        let particles = &mut *ctx.particles;
        for &(i, v) in &self.dying_velocity {
            particles.vel_mut()[i] = v;
        }
        // An adult rejoins at the start nearest to it that has no new-born (the inlet's
        // columns keep one new-born each, whose copies land at its start); where that start has
        // one, it stays an adult. Without this two adults side by side became new-borns a
        // tenth of a spacing apart, and both were copied at every turn of the flow.
        if !self.rejoined.is_empty() {
            let mut taken: Vec<Vec<Vector<D>>> = vec![Vec::new(); self.inlets.len()];
            for i in particles.alive_indices().filter(|&i| particles.status()[i] == LifeStatus::NewBorn) {
                if let Some(k) = self.inlet_index(particles.group()[i]).filter(|&k| !self.sites[k].is_empty()) {
                    taken[k].push(particles.init_pos()[i]);
                }
            }
            for &(i, k) in &self.rejoined {
                let x = particles.pos()[i];
                let distance = |y: &Vector<D>| ctx.periodic.min_image(x - y).norm_squared();
                let Some(&site) = self.sites[k].iter().min_by(|a, b| distance(a).total_cmp(&distance(b))) else {
                    continue;
                };
                if taken[k].contains(&site) {
                    continue;
                }
                taken[k].push(site);
                particles.status_mut()[i] = LifeStatus::NewBorn;
                particles.group_mut()[i] = self.inlets[k].0;
                particles.init_pos_mut()[i] = site;
                if let Some(v) = self.inlets[k].1.velocity() {
                    particles.vel_mut()[i] = v(&site, ctx.time);
                }
            }
        }
        self.drive_by_pressure(ctx, nl)?;
        let particles = &mut *ctx.particles;
        for &i in &self.copies {
            let g = particles.group()[i];
            let k = self.inlet_index(g).expect("checked above");
            let inlet = &self.inlets[k].1;
            let x0 = particles.init_pos()[i];
            let travel = particles.pos()[i] - x0;
            let s = travel.norm();
            let step_travel = particles.vel()[i].norm() * ctx.dt;
            let start = match inlet.spacing {
                Some(a) if s > a && s - a <= step_travel => x0 + travel * ((s - a) / s),
                _ => x0,
            };
            // The copy takes the original's density (≈ the inlet density a dx downstream): a copy at
            // the rest density would open a pressure hole at the inlet at every birth.
            let rho = particles.rho()[i];
            let copy = ParticleInit::new(start, particles.mass()[i], rho, particles.h()[i])
                .with_init_pos(x0)
                .with_velocity(match &inlet.prescribed {
                    Prescribed::Pressure(_) => particles.vel()[i],
                    Prescribed::Velocity(v) => v(&start, ctx.time),
                })
                .with_status(LifeStatus::NewBorn)
                .with_material(particles.material()[i])
                .with_group(g);
            particles.status_mut()[i] = LifeStatus::Adult;
            let mass = particles.mass()[i];
            particles.spawn(copy)?;
            stats.inlets[k].add(mass);
        }
        // The volume that reached each outlet this step drives its pressure model before the
        // new dying particles take the pressure: what turned dying, plus what moved into the band
        // before the killers less what was there (smooths the lumps of whole rows turning).
        self.outflow.clear();
        match &self.band_last {
            Some(last) => self.outflow.extend(self.band.iter().zip(last).map(|(now, last)| now - last)),
            None => self.outflow.resize(self.outlets.len(), 0.0),
        }
        self.band_last = Some(self.band.clone());
        for &(i, o) in &self.dying {
            self.outflow[o] += particles.mass()[i] / particles.rho()[i];
        }
        for &(i, o) in &self.revived {
            self.outflow[o] -= particles.mass()[i] / particles.rho()[i];
        }

        for ((_, outlet), &v) in self.outlets.iter_mut().zip(&self.outflow) {
            outlet.pressure.advance(ctx.time, ctx.dt, v);
        }
        for &(i, o) in &self.dying {
            particles.status_mut()[i] = LifeStatus::Dying;
            particles.group_mut()[i] = self.outlets[o].0;
            particles.p_mut()[i] = self.outlets[o].1.pressure.pressure(ctx.time);
            stats.outlets[o].total_dying += 1;
        }
        // Where each reversible zone's particles are, so that a copy does not start on top of
        // one: the zone's rows need not move as one (those beside a wall lag behind), and a
        // copy `T` behind a row can land where a slower particle still is. There the zone is
        // full already and the copy is left out; the fluid gains the revived particle all the
        // same.
        let mut occupied: Vec<Vec<Vector<D>>> = vec![Vec::new(); self.outlets.len()];
        if !self.revived.is_empty() {
            for i in particles.alive_indices().filter(|&i| particles.status()[i] == LifeStatus::Dying) {
                if let Some(o) = self.outlet_index(particles.group()[i]).filter(|&o| self.zone(o).is_some()) {
                    occupied[o].push(particles.pos()[i]);
                }
            }
        }
        for &(i, o) in &self.revived {
            let zone = self.zone(o).expect("revived at a reversible outlet");
            let thickness = zone_thickness(particles, ctx.materials, ctx.support, i);
            let x = ctx.periodic.wrap(particles.pos()[i] + zone.outward * thickness);
            particles.status_mut()[i] = LifeStatus::Adult;
            let room = 0.5 * spacing(particles, ctx.materials, i);
            if occupied[o].iter().any(|y| ctx.periodic.min_image(x - y).norm_squared() < room * room) {
                continue;
            }
            occupied[o].push(x);
            let mass = particles.mass()[i];
            let copy = ParticleInit::new(x, mass, particles.rho()[i], particles.h()[i])
                .with_init_pos(x)
                .with_velocity(particles.vel()[i])
                .with_status(LifeStatus::Dying)
                .with_material(particles.material()[i])
                .with_group(self.outlets[o].0);
            let j = particles.spawn(copy)?;
            particles.p_mut()[j] = self.outlets[o].1.pressure.pressure(ctx.time);
            stats.outlets[o].backflow_count += 1;
            stats.outlets[o].backflow_mass += mass;
        }
        if self.outlets.iter().any(|(_, o)| o.full_buffer) {
            // A buffer's particles carry the density their material has at the outlet's pressure,
            // so that the density terms (δ-SPH's diffusion, the Shepard filter) pull the fluid
            // beside it towards that pressure too, not towards the density it had on arrival.
            for i in 0..particles.pos().len() {
                if !particles.alive()[i] || particles.status()[i] != LifeStatus::Dying {
                    continue;
                }
                let Some(o) = self.outlet_index(particles.group()[i]).filter(|&o| self.outlets[o].1.full_buffer) else {
                    continue;
                };
                let p = self.outlets[o].1.pressure.pressure(ctx.time);
                let material = ctx.materials.get(particles.material()[i]).ok_or_else(|| SphError::InvalidParticle {
                    index: i,
                    reason: format!(
                        "material {} of a dying particle is not in the simulation",
                        particles.material()[i]
                    ),
                })?;
                particles.rho_mut()[i] = material.density(p);
            }
        }
        for &(i, o) in &self.deaths {
            let mass = particles.mass()[i];
            particles.delete(i)?;
            stats.outlets[o].add(mass);
        }
        for &(i, k) in self.backflow.iter().chain(&self.returned) {
            let mass = particles.mass()[i];
            particles.delete(i)?;
            stats.inlets[k].backflow_count += 1;
            stats.inlets[k].backflow_mass += mass;
        }
        Ok(())
    }

    fn prescribe(&mut self, particles: &mut Particles<D>, time: f64) {
        let f = particles.fields();
        for i in 0..f.pos.len() {
            if !f.alive[i] {
                continue;
            }
            match f.status[i] {
                LifeStatus::NewBorn | LifeStatus::Mother => {
                    if let Some(v) = self.inlet_index(f.group[i]).and_then(|k| self.inlets[k].1.velocity()) {
                        let x = if f.status[i] == LifeStatus::NewBorn { f.init_pos[i] } else { f.pos[i] };
                        f.vel[i] = v(&x, time);
                    }
                }
                LifeStatus::Dying => {
                    if let Some(o) = self.outlet_index(f.group[i]) {
                        f.p[i] = self.outlets[o].1.pressure.pressure(time);
                    }
                }
                _ => {}
            }
        }
    }
}

/// Appends a prescribed velocity sampled at `points` and [`sphkit::checkpoint::FINGERPRINT_TIMES`]
/// to a fingerprint.
pub(crate) fn sample_velocity<const D: usize>(
    out: &mut Vec<u8>,
    velocity: &VelocityFn<D>,
    points: impl Iterator<Item = Vector<D>>,
) {
    for x in points {
        for t in sphkit::checkpoint::FINGERPRINT_TIMES {
            sphkit::checkpoint::push_f64s(out, velocity(&x, t).iter().copied());
        }
    }
}

/// Distance from `x` to the nearest of `points` (for placing mothers and new-borns).
pub fn nearest_distance<const D: usize>(x: &Vector<D>, points: &[Vector<D>]) -> f64 {
    points.iter().map(|p| (p - x).norm()).fold(f64::INFINITY, f64::min)
}

/// Replaces the counters behind `shared` with `stats` if they count the same inlets and outlets
/// (`shape`), so that a checkpoint of another set-up is refused rather than mislabelled.
pub(crate) fn restore_counters<T>(
    name: &str,
    shared: &Mutex<T>,
    stats: T,
    shape: impl Fn(&T) -> (usize, usize),
) -> Result<()> {
    let mut current = shared.lock().unwrap();
    if shape(&current) != shape(&stats) {
        return Err(SphError::IncompatibleBoundary {
            boundary: name.into(),
            reason: format!(
                "the checkpoint counts {:?} inlets and outlets, this boundary {:?}",
                shape(&stats),
                shape(&current)
            ),
        });
    }
    *current = stats;
    Ok(())
}
