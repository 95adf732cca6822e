use serde::{Deserialize, Serialize};

pub use crate::terms::{
    ArtificialStress, ArtificialViscosity, DensityDiffusion, HourglassControl, OptionalTerm, ParticleShifting,
    RepulsionStrength, Terms, WallContinuity, WallRepulsion, WallViscosity,
};

use crate::dim::Vector;
use crate::error::{check_non_negative, check_positive, Result, SphError};

/// Parameters of the WCSPH solver.
///
/// The integrator's settings and the run-wide choices of method; the optional terms
/// (artificial viscosity, density diffusion, wall repulsion, artificial stress, hourglass
/// control, particle shifting) are values of their own types added to the run
/// ([`Terms`], [`crate::SimulationBuilder::term`]).
///
/// Defaults: no body force, CFL 0.25, viscous number 0.125, force number 0.25, no cap on dt, no
/// Shepard re-initialisation, continuity density everywhere, no gradient correction, density band [0.5, 2] ρ0, sort every 25 steps,
/// extrapolated wall velocity in the viscous term, the wall's own velocity in the continuity equation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverParams<const D: usize> {
    /// Body force per unit mass (gravity, a driving pressure gradient).
    pub body_force: Vector<D>,
    /// Acoustic Courant number: `dt ≤ cfl · h / (c0 + |v|)`.
    pub cfl: f64,
    /// Viscous number: `dt ≤ viscous_cfl · h² / ν`.
    pub viscous_cfl: f64,
    /// Force number: `dt ≤ force_cfl · sqrt(h / |a|)`.
    pub force_cfl: f64,
    /// Upper bound on the time step.
    pub max_dt: f64,
    /// Correct the SPH velocity gradient with the inverse of the kernel's first moment,
    /// `L = [Σ V_j (v_j − v_i) ⊗ ∇W] · [Σ V_j (x_j − x_i) ⊗ ∇W]⁻¹` (Randles & Libersky 1996), so
    /// that it is exact for linear velocity fields even where the support is truncated: at the
    /// free surfaces of a thin solid, whose outer fibres carry the bending stress.
    pub gradient_correction: bool,
    /// Re-initialise the density of fluid adults and new-borns (solids keep theirs, and are
    /// left out of the fluid's sums) every this many steps with the Shepard-filtered
    /// summation `ρ_i = Σ m_j W_ij / Σ (m_j/ρ_j) W_ij` (Colagrossi & Landrini 2003); 0: never.
    /// A new-born's sum runs over the new-borns of its own inlet only, so that the inlet's
    /// density, whose excess over the fluid ahead drives the prescribed inflow, is smoothed
    /// across the inlet but not averaged away.
    /// A kernel average normalised by the particle volumes, exact for a uniform density: it
    /// removes the density noise the continuity equation accumulates when particles are born,
    /// deleted, or fill an empty vessel.
    pub shepard_every: u64,
    /// Give interior fluid adults the summation density `ρ_i = Σ_j m_j W(|x_i − x_j|, h_i)`
    /// (itself included, over fluid and wall neighbours) after every neighbour search, in place
    /// of the continuity density (as the transport-velocity formulation of Adami, Hu & Adams
    /// 2013 does): the density then measures the particle volume, which the continuity equation
    /// does not see once particle shifting moves particles (a shifted open channel spread to
    /// 0.93–0.97 of the lattice at ρ = 1, and its flow ran 5 % fast). Adults with a mother,
    /// new-born, dying, killer or solid neighbour keep the continuity density: at inlets and
    /// outlets the support is irregular or truncated (the gap a new-born leaves behind it, the
    /// end of the outflow), and a solid's density carries its strain.
    pub summation_density: bool,
    /// Relaxation time τ of [`summation_density`](Self::summation_density): each step an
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
    #[serde(default)]
    pub summation_relaxation: f64,
    /// Sane band for `ρ/ρ0`: a particle outside it stops the run with [`SphError::BlowUp`].
    pub density_band: (f64, f64),
    /// Sort the particle store by cell every this many steps (0: never).
    pub sort_every: u64,
    /// The wall velocity that the viscous term sets against a fluid particle.
    #[serde(default)]
    pub wall_viscosity: WallViscosity,
    /// The wall velocity that the continuity equation sets against a fluid particle.
    #[serde(default)]
    pub wall_continuity: WallContinuity,
}

impl<const D: usize> Default for SolverParams<D> {
    fn default() -> Self {
        Self {
            body_force: Vector::zeros(),
            cfl: 0.25,
            viscous_cfl: 0.125,
            force_cfl: 0.25,
            max_dt: f64::INFINITY,
            shepard_every: 0,
            summation_density: false,
            summation_relaxation: 0.0,
            gradient_correction: false,
            density_band: (0.5, 2.0),
            sort_every: 25,
            wall_viscosity: WallViscosity::Extrapolated,
            wall_continuity: WallContinuity::WallVelocity,
        }
    }
}

impl<const D: usize> SolverParams<D> {
    /// Checks every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        for (k, g) in self.body_force.iter().enumerate() {
            if !g.is_finite() {
                return Err(SphError::param(format!("body_force[{k}]"), *g, "must be finite"));
            }
        }
        // Upper bounds past which the explicit leapfrog cannot be stable: a sound wave crossing
        // more than a smoothing length per step, an explicit diffusion step past its limit
        // (ν dt/h² ≤ 1/2 even in 1D), a body crossing more than h/2 from rest per step.
        for (name, value, max) in
            [("cfl", self.cfl, 1.0), ("viscous_cfl", self.viscous_cfl, 0.5), ("force_cfl", self.force_cfl, 1.0)]
        {
            check_positive(name, value)?;
            if value > max {
                return Err(SphError::param(name, value, format!("must be at most {max}: no larger step is stable")));
            }
        }
        if self.max_dt.is_nan() || self.max_dt <= 0.0 {
            return Err(SphError::param("max_dt", self.max_dt, "must be > 0 (may be infinite)"));
        }
        check_non_negative("summation_relaxation", self.summation_relaxation)?;
        let (lo, hi) = self.density_band;
        check_positive("density_band.0", lo)?;
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            return Err(SphError::param("density_band.1", hi, "must be greater than density_band.0"));
        }
        Ok(())
    }
}
