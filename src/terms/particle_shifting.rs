//! Fickian particle shifting (Lind et al. 2012; Skillen et al. 2013; the velocity scale of
//! δ⁺-SPH, Sun et al. 2017): a correction applied after each drift rather than a pair force; the
//! solver applies it in `Simulation::shift_particles` (`src/solver/mod.rs`).

use serde::{Deserialize, Serialize};

use super::OpenZones;
use crate::error::{check_non_negative, check_positive, Result};

/// Fickian particle shifting (Lind et al. 2012, with the anti-clumping term of Skillen et al.
/// 2013): after each drift, fluid adults (materials without a state; solids keep their place)
/// move by `δr_i = −A h U dt Σ_j V_j (1 + R (W_ij/W(Δx_i))^n) ∇_i W_ij`,
/// with `Δx_i = (m_i/ρ_i)^{1/D}`. As in δ⁺-SPH (Sun et al. 2017) the velocity scale `U` is the
/// largest particle speed, not the local one, so that particles are also kept regular at
/// stagnation points, where the flow stretches the distribution most and the local speed is nil.
/// Each particle's density changes by what the shift does to its kernel sum,
/// `Δρ_i = Σ_j m_j [W(|r_ij + δr_i − δr_j|) − W(|r_ij|)]`, as the continuity equation changes it
/// when the flow moves the particles; without it a closed cavity gained 0.75 % of mean density
/// per L/U. Every fluid adult, or only those beside open boundaries ([`Self::only_beside`]); not
/// with [`crate::SummationDensity`], whose density follows the kernel sum already. Not for
/// free surfaces, where it would push particles out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParticleShifting {
    /// Diffusion coefficient A. With `dt = CFL h/c0`, A = 4 is the δ⁺-SPH strength
    /// `CFL·Ma·(2h)²` of Sun et al. (2017).
    pub a: f64,
    /// Anti-clumping coefficient R (0.2).
    pub r: f64,
    /// Anti-clumping exponent n (4).
    pub n: i32,
    /// Cap on |δr| per step, in units of h (keeps neighbour lists valid).
    pub max_shift: f64,
    /// Carry the velocity along with the shift, `v_i += (∇v)_i δr_i` (Xu, Stansby & Laurence
    /// 2009; Lind et al. 2012), with the first-order corrected SPH gradient. A shifted particle
    /// otherwise keeps a velocity that belongs a little way off: across a shear layer that
    /// mixes momentum like a viscosity of its own. Only particles whose neighbours are all
    /// fluid adults are corrected: wall dummies carry a mirrored velocity meant for the viscous
    /// term, and one-sided gradients at the laminar step's edge kicked particles until the
    /// flow blew up (t = 4 h/U at Re 400).
    #[serde(default)]
    pub correct_velocity: bool,
    /// Shift only the adults beside these open boundaries ([`crate::terms::OpenZones`], as
    /// [`crate::OpenBoundaryPressure`] judges them; `None`: every fluid adult): they keep the
    /// fluid ordered against the boundary's particles, which do not answer the pressure term,
    /// so that the gap between them and the adults does not hold a pressure drop; a run with a
    /// free surface elsewhere (a vessel being filled) is not pushed out at it.
    #[serde(default)]
    pub only_beside: Option<OpenZones>,
}

impl Default for ParticleShifting {
    fn default() -> Self {
        Self { a: 4.0, r: 0.2, n: 4, max_shift: 0.05, correct_velocity: false, only_beside: None }
    }
}

impl ParticleShifting {
    /// Checks every coefficient, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        check_non_negative("particle_shifting.a", self.a)?;
        check_non_negative("particle_shifting.r", self.r)?;
        check_positive("particle_shifting.max_shift", self.max_shift)
    }
}
