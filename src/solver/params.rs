use serde::{Deserialize, Serialize};

pub use crate::terms::{
    ArtificialStress, ArtificialViscosity, DensityDiffusion, GradientCorrection, HourglassControl, MorrisViscosity,
    OpenBoundaryPressure, OpenZones, OptionalTerm, ParticleShifting, RepulsionStrength, ShepardFilter,
    SummationDensity, Terms, WallContinuity, WallRepulsion, WallViscosity,
};

use crate::dim::Vector;
use crate::error::{check_positive, Result, SphError};

/// Parameters of the WCSPH solver.
///
/// The integrator's settings (time-step limits, the blow-up band, the store's re-sorting) and
/// how the always-present wall terms see a wall's velocity; the optional terms (artificial
/// viscosity, density diffusion, wall repulsion, artificial stress, hourglass control, particle
/// shifting, Shepard filter, summation density, gradient correction) are values of their own
/// types added to the run ([`Terms`], [`crate::SimulationBuilder::term`]).
///
/// Defaults: no body force, CFL 0.25, viscous number 0.125, force number 0.25, no cap on dt,
/// density band [0.5, 2] ρ0, sort every 25 steps, extrapolated wall velocity in the viscous
/// term, the wall's own velocity in the continuity equation.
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
        let (lo, hi) = self.density_band;
        check_positive("density_band.0", lo)?;
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            return Err(SphError::param("density_band.1", hi, "must be greater than density_band.0"));
        }
        Ok(())
    }
}
