//! The pressure gradient beside an open boundary in its difference form,
//! `dv_i/dt = −Σ_j m_j (p_j − p_i)/(ρ_i ρ_j) ∇_i W_ij` (the gradient that is exact for a uniform
//! pressure whatever the particles' arrangement; Monaghan 2005, Rep. Prog. Phys. 68, 1703), for an adult that has a dying or new-born neighbour; everywhere
//! else the symmetric form of [`super::pressure`].
//!
//! Why: the symmetric form `Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij` gives a uniform pressure
//! `p` the force `−(2p/ρ) Σ_j V_j ∇_i W_ij`, which vanishes only on a regular arrangement. In the
//! fluid that force is what keeps the particles ordered (it pushes them into gaps), but beside an
//! open boundary the boundary's particles do not answer it (their velocity is prescribed or
//! copied from the fluid), the gap between them and the adults stays, and it holds a pressure
//! drop in proportion to the absolute pressure the boundary carries: a reversible outlet at 4.5
//! lost 0.1 of it across a kernel support (`docs/validation.md`, "Reversible outlets").
//! The difference form does not see the gap; it also does not order the particles, so a run
//! with it wants [`super::ParticleShifting`] (at least beside the boundaries) to keep them from
//! pairing up. The form conserves momentum only approximately; at an open boundary, where mass
//! and momentum come and go, that is no loss.

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::Vector;
use crate::status::LifeStatus;

/// Switches the difference form of the pressure gradient on for the adults beside open
/// boundaries (a dying or new-born neighbour); see the [module](self) for the formula and why.
/// Off by default: the paper's boundaries were validated with the symmetric form everywhere.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OpenBoundaryPressure;

impl OpenBoundaryPressure {
    /// Nothing to check: the term has no parameter.
    pub fn validate(&self) -> crate::error::Result<()> {
        Ok(())
    }

    /// Whether a neighbour of this status makes an adult take the difference form: the
    /// particles of an open boundary, whose state the boundary sets rather than the momentum
    /// equation.
    #[inline(always)]
    pub fn is_open_boundary(status: LifeStatus) -> bool {
        matches!(status, LifeStatus::Dying | LifeStatus::NewBorn)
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
