//! The Lennard-Jones wall force of Monaghan (1994) between fluid and wall (or solid) particles
//! ([`WallRepulsion`]).

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::Vector;
use crate::error::{check_non_negative, check_positive, Result};

/// Repulsive wall force of Lennard-Jones type (Monaghan 1994) between fluid and wall particles:
/// `f/m = D [(r0/r)^12 − (r0/r)^4] r_ij / r²` for `r < r0`, with `r0 = cutoff · Δx_w` and
/// `Δx_w = (m_w/ρ_w)^{1/D}` the wall particle spacing. It keeps fluid out of walls where the
/// pressure extrapolation alone lets particles creep in (inlet corners, elastic walls); zero for
/// particles at least one spacing from every wall particle, so a fluid at rest on a wall lattice
/// does not feel it.
///
/// On by default ([`WallRepulsion::default`]: `D = 0.01 c0²`, `r0` one wall spacing). Without
/// it, and with the wall's own velocity in the continuity equation, a particle that slides into
/// the wall lattice keeps its density, and once its pressure is below its neighbours' they push
/// it through: in `tests/wall_tightness.rs` (lifecycle channels started empty) 19 fluid
/// particles got more than a quarter spacing past the wall surface of a T-junction, beside the
/// corners of its slower inlet, the deepest 3.7 spacings out, and 2 in each of the other three
/// vessels; with the default none does in any of them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallRepulsion {
    /// Strength D.
    pub strength: RepulsionStrength,
    /// Range r0 in units of the wall particle spacing (1.0).
    pub cutoff: f64,
}

impl Default for WallRepulsion {
    /// `D = 0.01 c0²` of the fluid's material, `r0` one wall spacing: Monaghan's "of the order of
    /// the largest v²" for a fluid whose sound speed is ten times its fastest flow, the usual
    /// weakly compressible choice, without the solver knowing the flow.
    fn default() -> Self {
        Self { strength: RepulsionStrength::SoundSpeedSquared(0.01), cutoff: 1.0 }
    }
}

impl WallRepulsion {
    /// `D` for a pair whose fluid side has sound speed `c0`.
    #[inline]
    pub fn strength_for(&self, c0: f64) -> f64 {
        match self.strength {
            RepulsionStrength::Absolute(d) => d,
            RepulsionStrength::SoundSpeedSquared(k) => k * c0 * c0,
        }
    }
}

/// The strength `D` of a [`WallRepulsion`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum RepulsionStrength {
    /// `D` in units of velocity squared (Monaghan: of the order of the largest v²).
    Absolute(f64),
    /// `D = k c0²`, with `c0` the sound speed of the fluid's material for a fluid–wall or a
    /// fluid–solid pair (the same on both sides, so that the pair force is equal and opposite),
    /// and of the solid's for a solid particle against a rigid wall particle.
    SoundSpeedSquared(f64),
}

impl WallRepulsion {
    /// Checks the strength and the range, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        let (RepulsionStrength::Absolute(d) | RepulsionStrength::SoundSpeedSquared(d)) = self.strength;
        check_non_negative("wall_repulsion.strength", d)?;
        check_positive("wall_repulsion.cutoff", self.cutoff)
    }

    /// The range `r0 = cutoff · Δx_w` for a wall particle of mass `m_w` and density `rho_w`, with
    /// `Δx_w = (m_w/ρ_w)^{1/D}` its spacing.
    #[inline(always)]
    pub fn range<const D: usize>(&self, m_w: f64, rho_w: f64) -> f64 {
        let v = m_w / rho_w;
        // A root rather than `powf`: it is taken for every fluid–wall pair.
        let spacing = match D {
            1 => v,
            2 => v.sqrt(),
            3 => v.cbrt(),
            _ => v.powf(1.0 / D as f64),
        };
        self.cutoff * spacing
    }

    /// The pair's acceleration of `i` for range `r0` and strength `strength` (zero beyond `r0`).
    #[inline(always)]
    pub fn acceleration<const D: usize>(g: &PairGeometry<D>, r0: f64, strength: f64) -> Vector<D> {
        if g.d >= r0 {
            return Vector::zeros();
        }
        let q = r0 / g.d;
        let q4 = q * q * q * q;
        g.r * (strength * (q4 * q4 * q4 - q4) / g.r2)
    }
}
