//! The pressure gradient beside an outlet in its difference form,
//! `dv_i/dt = −Σ_j m_j (p_j − p_i)/(ρ_i ρ_j) ∇_i W_ij` (the gradient that is exact for a uniform
//! pressure whatever the particles' arrangement; Monaghan 2005, Rep. Prog. Phys. 68, 1703), for
//! an adult that has a dying neighbour (an outlet's buffer or reversible zone); everywhere else
//! the symmetric form of [`super::pressure`].
//!
//! Why: the symmetric form `Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij` gives a uniform pressure
//! `p` the force `−(2p/ρ) Σ_j V_j ∇_i W_ij`, which vanishes only on a regular arrangement. In the
//! fluid that force is what keeps the particles ordered (it pulls them into gaps), but beside an
//! outlet the dying particles do not answer it (they move as the outlet says), the gap between
//! them and the adults stays, and it holds a pressure drop in proportion to the absolute pressure
//! the outlet carries: a reversible outlet at 4.5 lost 0.1 of it across a kernel support
//! (`docs/validation.md`, "The pressure beside reversible outlets").
//!
//! The difference form does not see the gap; it also does not order the particles, so a run
//! with it wants [`super::ParticleShifting`] to keep them from pairing up (alone, two adults
//! closed to 0.22 spacings). Nor does it push a particle off a wall whose dummies carry the
//! fluid's own pressure: in the carotid at 1.25 mm with reversible outlets and Windkessel
//! pressures it let 47 particles through the walls beside the outlets over a beat, where
//! shifting beside the outlets alone let none. It conserves momentum only approximately; at an
//! outlet, where mass and momentum leave, that is no loss. New-borns (inlets) do not switch it
//! on: not measured there.

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::Vector;
use crate::status::LifeStatus;

/// Switches the difference form of the pressure gradient on for the adults beside outlets (a
/// dying neighbour); see the [module](self) for the formula, why, and where it fails. Off by
/// default: the paper's boundaries were validated with the symmetric form everywhere.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OpenBoundaryPressure;

impl OpenBoundaryPressure {
    /// Nothing to check: the term has no parameter.
    pub fn validate(&self) -> crate::error::Result<()> {
        Ok(())
    }

    /// Whether a neighbour of this status puts an adult beside an outlet: a dying particle,
    /// whose state the outlet sets rather than the momentum equation (also what
    /// [`super::ParticleShifting::only_beside_outlets`] goes by).
    #[inline(always)]
    pub fn is_outlet(status: LifeStatus) -> bool {
        status == LifeStatus::Dying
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
