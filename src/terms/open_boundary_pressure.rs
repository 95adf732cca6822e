//! The pressure gradient beside an open boundary in its difference form,
//! `dv_i/dt = −Σ_j m_j (p_j − p_i)/(ρ_i ρ_j) ∇_i W_ij` (the gradient that is exact for a uniform
//! pressure whatever the particles' arrangement; Monaghan 2005, Rep. Prog. Phys. 68, 1703), for
//! an adult beside an open boundary's particles ([`OpenZones`]: a dying neighbour, an outlet's
//! buffer or reversible zone; and, where asked, a new-born one, an inlet's); everywhere else the
//! symmetric form of [`super::pressure`].
//!
//! Why: the symmetric form `Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij` gives a uniform pressure
//! `p` the force `−(2p/ρ) Σ_j V_j ∇_i W_ij`, which vanishes only on a regular arrangement. In the
//! fluid that force is what keeps the particles ordered (it pulls them into gaps), but beside an
//! open boundary its particles do not answer it (they move as the boundary says), the gap
//! between them and the adults stays, and it holds a pressure drop in proportion to the absolute
//! pressure the boundary carries: a reversible outlet at 4.5 lost 0.1 of it across a kernel
//! support, a pressure-driven inlet at 3.2 about 0.65 (`docs/validation.md`, "The pressure
//! beside reversible outlets" and "A pressure-driven inlet").
//!
//! The difference form does not see the gap; it also does not order the particles, so a run
//! with it wants [`super::ParticleShifting`] to keep them from pairing up (alone, two adults
//! closed to 0.22 spacings). Nor does it push a particle off a wall whose dummies carry the
//! fluid's own pressure: in the carotid at 1.25 mm with reversible outlets and Windkessel
//! pressures it let 47 particles through the walls beside the outlets over a beat, where
//! shifting beside the outlets alone let none. It conserves momentum only approximately; at an
//! open boundary, where mass and momentum enter or leave, that is no loss.
//!
//! Beside a velocity inlet ([`OpenZones::Inlets`]) it is what a raised pressure needs: the
//! new-borns move on in one row while the mothers stay, the gap that opens behind the row pulls
//! the adults just past it back in at a force in proportion to the pressure, the new-borns pass
//! through them, and each copy lands among adults whose continuity density does not see it
//! appear. A channel whose outlet holds 5 % of `ρ0 c0²` grew by half in 8 time units and its
//! middle packed to 1.58 of its lattice with the symmetric form; with the difference form beside
//! the new-borns it stays within 0.4 % of its lattice and 0.1 % of its flow
//! (`tests/inlet_background_pressure.rs`). It is for a pressure that stays raised: at a free
//! surface or in tension it does not hold the fluid together. The carotid with Windkessel
//! outlets filled from empty with it blew up within 17 ms (the adults ahead of the new-borns
//! spread until a density fell to half); given it once full ([`crate::Simulation::set_term`]),
//! at 0.81 s, where the blood by the inlet went into tension as the inflow slowed.

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::Vector;
use crate::neighbour::NeighbourList;
use crate::status::LifeStatus;

/// Which open boundaries' particles put an adult "beside" one, for [`OpenBoundaryPressure`] and
/// [`super::ParticleShifting::only_beside`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum OpenZones {
    /// Outlets: a dying neighbour, whose state the outlet sets rather than the momentum
    /// equation.
    #[default]
    Outlets,
    /// Inlets and outlets: a dying or a new-born neighbour. For a pressure-driven inlet, whose
    /// new-borns carry the inlet's pressure (`Inlet::pressure_driven` in `sphkit-boundaries`).
    InletsAndOutlets,
    /// Inlets only: a new-born neighbour. For a velocity inlet under a raised pressure (a
    /// Windkessel or a fixed pressure well above zero at the outlets), where the symmetric form
    /// lets the adults pile up at the new-borns (see the [module](self)).
    Inlets,
}

impl OpenZones {
    /// Whether a particle of this status belongs to one of these open boundaries.
    #[inline(always)]
    pub fn holds(self, status: LifeStatus) -> bool {
        match self {
            Self::Outlets => status == LifeStatus::Dying,
            Self::InletsAndOutlets => matches!(status, LifeStatus::Dying | LifeStatus::NewBorn),
            Self::Inlets => status == LifeStatus::NewBorn,
        }
    }

    /// Whether particle `i` is an adult with a neighbour of one of these open boundaries.
    #[inline]
    pub fn adult_beside(self, nl: &NeighbourList, status: &[LifeStatus], i: usize) -> bool {
        status[i] == LifeStatus::Adult && nl.of(i).any(|j| self.holds(status[j as usize]))
    }
}

/// Switches the difference form of the pressure gradient on for the adults beside open
/// boundaries ([`OpenZones`]); see the [module](self) for the formula, why, and where it fails.
/// Off by default: the paper's boundaries were validated with the symmetric form everywhere.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OpenBoundaryPressure {
    /// The open boundaries whose adults take the difference form.
    pub zones: OpenZones,
}

impl OpenBoundaryPressure {
    /// The difference form beside outlets only (the default).
    pub fn beside_outlets() -> Self {
        Self { zones: OpenZones::Outlets }
    }

    /// The difference form beside inlets and outlets, as a pressure-driven inlet wants.
    pub fn beside_inlets_and_outlets() -> Self {
        Self { zones: OpenZones::InletsAndOutlets }
    }

    /// The difference form beside inlets only, as a velocity inlet under a raised pressure wants.
    pub fn beside_inlets() -> Self {
        Self { zones: OpenZones::Inlets }
    }

    /// Nothing to check: every choice of zones is valid.
    pub fn validate(&self) -> crate::error::Result<()> {
        Ok(())
    }
}

/// `−m_j (p_j − p_i)/(ρ_i ρ_j) ∇_i W_ij`.
#[inline(always)]
pub fn difference<const D: usize>(
    g: &PairGeometry<D>,
    m_j: f64,
    p_i: f64,
    p_j: f64,
    rho_i: f64,
    rho_j: f64,
) -> Vector<D> {
    (-(g.grad_w * ((p_j - p_i) / (rho_i * rho_j)))) * m_j
}
