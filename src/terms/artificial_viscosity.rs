//! Artificial viscosity of Monaghan (1992): for approaching pairs (`v_ij·r_ij < 0`) the momentum
//! equation gains `−Σ_j m_j Π_ij ∇_i W_ij` with `Π_ij = (−α c̄ μ_ij + β μ_ij²)/ρ̄`,
//! `μ_ij = h̄ v_ij·r_ij/(r² + 0.01 h̄²)`, `c̄` and `ρ̄` the pair's mean sound speed and density.

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::Vector;
use crate::error::{check_non_negative, Result};

/// Monaghan (1992) artificial viscosity `Π_ij = (−α c̄ μ_ij + β μ_ij²)/ρ̄` for approaching pairs,
/// with `μ_ij = h̄ v_ij·r_ij / (r² + 0.01 h̄²)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArtificialViscosity {
    /// Linear coefficient α (shear and bulk dissipation, ~0.01–0.1 for water).
    pub alpha: f64,
    /// Quadratic coefficient β (against interpenetration in shocks; 0 for slow flows).
    pub beta: f64,
}

impl ArtificialViscosity {
    /// Checks the coefficients, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        check_non_negative("artificial_viscosity.alpha", self.alpha)?;
        check_non_negative("artificial_viscosity.beta", self.beta)
    }

    /// The pair's term for relative velocity `v_ij`, mean sound speed `c_mean`, densities and the
    /// neighbour's mass (zero for receding pairs).
    #[inline(always)]
    pub fn acceleration<const D: usize>(
        &self,
        g: &PairGeometry<D>,
        v_ij: Vector<D>,
        c_mean: f64,
        rho_i: f64,
        rho_j: f64,
        m_j: f64,
    ) -> Vector<D> {
        let vr = v_ij.dot(&g.r);
        if vr >= 0.0 {
            return Vector::zeros();
        }
        let mu = g.h * vr / g.r2_regularised();
        let pi = (-self.alpha * c_mean * mu + self.beta * mu * mu) / (0.5 * (rho_i + rho_j));
        g.grad_w * (-m_j * pi)
    }
}
