//! Artificial stress against the tensile instability of solids (Monaghan 2000; Gray, Monaghan &
//! Swift 2001) ([`ArtificialStress`]).

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::{symmetric_eigen, Tensor, Vector};
use crate::error::{check_non_negative, Result, SphError};

/// Artificial stress against the tensile instability (Monaghan 2000; Gray, Monaghan & Swift
/// 2001): each solid particle gets `R_i = Σ_a −ε σ_a/ρ_i² e_a ⊗ e_a` over the tensile principal
/// stresses `σ_a > 0` of `σ = −pI + S`, and the momentum equation gains
/// `Σ_j m_j f_ij^n (R_i + R_j)·∇_i W_ij` with `f_ij = W(r_ij)/W(Δp)`, `Δp` the particle spacing.
/// A short-range repulsion that acts only between particles under tension, where the SPH
/// stress force pulls them together and clumps them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArtificialStress {
    /// Strength ε (Gray et al.: 0.3).
    pub epsilon: f64,
    /// Exponent n of `f_ij` (4).
    pub n: i32,
}

impl Default for ArtificialStress {
    fn default() -> Self {
        Self { epsilon: 0.3, n: 4 }
    }
}

impl ArtificialStress {
    /// Checks the strength and the exponent, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        check_non_negative("artificial_stress.epsilon", self.epsilon)?;
        if self.n < 1 {
            return Err(SphError::param("artificial_stress.n", self.n as f64, "must be at least 1"));
        }
        Ok(())
    }

    /// `R_i` of a particle with stress `sigma` and density `rho`: `−ε σ_a/ρ²` along each tensile
    /// principal direction, zero where there is no tension.
    pub fn of_stress<const D: usize>(&self, sigma: &Tensor<D>, rho: f64) -> Tensor<D> {
        let (l, v) = symmetric_eigen(sigma);
        let d = l.map(|s| if s > 0.0 { -self.epsilon * s / (rho * rho) } else { 0.0 });
        if d.iter().any(|x| *x != 0.0) {
            v * Tensor::<D>::from_diagonal(&d) * v.transpose()
        } else {
            Tensor::zeros()
        }
    }

    /// The pair's term `m_j f^n (R_i + R_j)·∇_i W_ij` for `R_i + R_j = r_sum` and
    /// `f = W(r)/W(Δp)` (`f_ratio`).
    #[inline(always)]
    pub fn acceleration<const D: usize>(
        &self,
        g: &PairGeometry<D>,
        r_sum: &Tensor<D>,
        m_j: f64,
        f_ratio: f64,
    ) -> Vector<D> {
        r_sum * g.grad_w * (m_j * f_ratio.powi(self.n))
    }
}
