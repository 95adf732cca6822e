//! δ-SPH density diffusion (Molteni & Colagrossi 2009): the continuity equation gains
//! `δ h̄ c0 Σ_j 2 (ρ_j − ρ_i) (x_j − x_i)·∇_i W_ij / (r² + 0.01 h̄²) · m_j/ρ_j`, a Laplacian of
//! the density that damps the high-frequency pressure noise of weakly compressible SPH. Between
//! particles of one material only: across an interface the density jump is physical (blood
//! against a steel wall: 1 against 7.83), not noise. `δ ≈ 0.1`.

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::error::{check_non_negative, Result};

/// δ-SPH density diffusion, switched on by adding it to a run
/// ([`crate::SimulationBuilder::term`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DensityDiffusion {
    /// The coefficient δ (0.1 in Molteni & Colagrossi 2009 and in most later uses).
    pub delta: f64,
}

impl Default for DensityDiffusion {
    fn default() -> Self {
        Self { delta: 0.1 }
    }
}

impl DensityDiffusion {
    /// Checks the coefficient, naming it if bad.
    pub fn validate(&self) -> Result<()> {
        check_non_negative("density_diffusion.delta", self.delta)
    }
}

/// The pair's term for coefficient `delta`, sound speed `c0`, densities `rho_i`, `rho_j` and the
/// neighbour's mass `m_j`.
#[inline(always)]
pub fn rate<const D: usize>(g: &PairGeometry<D>, delta: f64, c0: f64, rho_i: f64, rho_j: f64, m_j: f64) -> f64 {
    // −r·∇W = (x_j − x_i)·∇_i W ≥ 0; one division for the distance and the volume.
    delta * g.h * c0 * 2.0 * (rho_j - rho_i) * (-g.r.dot(&g.grad_w)) * m_j / (g.r2_regularised() * rho_j)
}
