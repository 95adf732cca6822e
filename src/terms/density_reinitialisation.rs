//! Density re-initialisations applied between the pair passes: the Shepard filter (Colagrossi &
//! Landrini 2003) and the summation density of the transport-velocity formulation (Adami, Hu &
//! Adams 2013). The solver applies them in `Simulation::shepard_density` and
//! `Simulation::summation_density` (`src/solver/mod.rs`).

use serde::{Deserialize, Serialize};

use crate::error::{check_non_negative, Result, SphError};

/// Re-initialise the density of fluid adults and new-borns (solids keep theirs, and are
/// left out of the fluid's sums) every [`every`](Self::every) steps with the Shepard-filtered
/// summation `ρ_i = Σ m_j W_ij / Σ (m_j/ρ_j) W_ij` (Colagrossi & Landrini 2003).
/// A new-born's sum runs over the new-borns of its own inlet only, so that the inlet's
/// density, whose excess over the fluid ahead drives the prescribed inflow, is smoothed
/// across the inlet but not averaged away.
/// A kernel average normalised by the particle volumes, exact for a uniform density: it
/// removes the density noise the continuity equation accumulates when particles are born,
/// deleted, or fill an empty vessel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShepardFilter {
    /// Steps between two re-initialisations (at least 1).
    pub every: u64,
}

impl ShepardFilter {
    /// Checks the interval, which must be at least one step.
    pub fn validate(&self) -> Result<()> {
        if self.every == 0 {
            return Err(SphError::param("shepard_filter.every", 0.0, "must be at least 1 step"));
        }
        Ok(())
    }
}

/// Give interior fluid adults the summation density `ρ_i = Σ_j m_j W(|x_i − x_j|, h_i)`
/// (itself included, over fluid and wall neighbours) after every neighbour search, in place
/// of the continuity density (as the transport-velocity formulation of Adami, Hu & Adams
/// 2013 does): the density then measures the particle volume, which the continuity equation
/// does not see once particle shifting moves particles (a shifted open channel spread to
/// 0.93–0.97 of the lattice at ρ = 1, and its flow ran 5 % fast). Adults with a mother,
/// new-born, dying, killer or solid neighbour keep the continuity density: at inlets and
/// outlets the support is irregular or truncated (the gap a new-born leaves behind it, the
/// end of the outflow), and a solid's density carries its strain.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SummationDensity {
    /// Relaxation time τ: each step an
    /// interior adult's density, advanced by the continuity equation (and δ-SPH) as any other,
    /// moves `dt/τ` of the way to its summation value; 0 replaces it outright.
    ///
    /// Replaced outright, the pressure is a function of the particle positions alone: every
    /// irregularity of the particle distribution becomes a pressure kick at once, and the
    /// density diffusion no longer acts in the interior. In a periodic channel at Re 400
    /// started from a jittered lattice (`tests/summation_relaxation.rs`, 16 h/U) the vertical
    /// velocity noise then grows to 0.0185 U and the flow loses 1.3 % of its rate (8 % by
    /// 36 h/U); relaxed over τ = 0.1 h/U (about 60 steps) the noise is 0.0038 U and the rate
    /// within 0.2 %, while the density still follows the particle volume (r.m.s. error 1.6e-4),
    /// which plain continuity does not (7.4e-3). It delays the disorder's growth rather than
    /// removing it: the same channel's rate falls to 0.95 by 64 h/U (0.92 by 36 replaced
    /// outright), unless the shifting keeps its anti-clumping term (R = 0.2: 1.007 at 64 h/U).
    /// In the laminar backward-facing step it moves the reattachment downstream at every Re
    /// (the README's step section).
    pub relaxation: f64,
}

impl SummationDensity {
    /// Checks the relaxation time, naming it if bad.
    pub fn validate(&self) -> Result<()> {
        check_non_negative("summation_density.relaxation", self.relaxation)
    }
}
