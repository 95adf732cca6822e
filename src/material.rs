//! The material trait: equation of state, stress and the rate of the material state.

use crate::dim::Tensor;

/// A material model for SPH particles in `D` dimensions.
///
/// The total stress is `σ = −p I + S`, with `p` from [`Material::pressure`] and the extra stress `S`
/// from [`Material::extra_stress`] (the viscous stress of a fluid, Eqs. 9–11 of the reference
/// paper, or the deviatoric stress of an elastic solid, Eq. 4). The per-particle state is a tensor
/// stored in [`crate::Particles::stress`] and advanced with [`Material::state_rate`], so that a
/// Newtonian fluid and a Jaumann-rate solid share one interface and can sit side by side in one
/// simulation.
pub trait Material<const D: usize>: Send + Sync {
    /// A short name for messages and output.
    fn name(&self) -> &str;

    /// Checks the material's own parameters, naming the first bad one; called once when the
    /// simulation is built, so that a material changed through public fields after its
    /// validating constructor is still checked. Defaults to accepting.
    fn validate(&self) -> crate::Result<()> {
        Ok(())
    }

    /// Reference density `ρ0`.
    fn rest_density(&self) -> f64;

    /// Reference sound speed `c0` of the equation of state (also used by artificial viscosity
    /// and δ-SPH).
    fn sound_speed(&self) -> f64;

    /// Fastest signal speed of the material, which sets the acoustic time-step limit. The
    /// equation-of-state sound speed for a fluid; a solid's longitudinal wave, stiffened by its
    /// shear modulus, outruns it.
    fn signal_speed(&self) -> f64 {
        self.sound_speed()
    }

    /// Pressure from density (equation of state).
    fn pressure(&self, rho: f64) -> f64;

    /// Density from pressure (inverse equation of state); used for wall dummy particles.
    fn density(&self, p: f64) -> f64;

    /// Dynamic viscosity `μ` used by the solver's pairwise (Morris et al. 1997) laminar viscosity.
    /// Zero for materials that carry their viscosity in [`Material::extra_stress`] or have none.
    fn pairwise_viscosity(&self) -> f64 {
        0.0
    }

    /// Kinematic viscosity that limits the time step (`dt ≤ C h²/ν`), whichever form is used.
    fn kinematic_viscosity(&self) -> f64 {
        0.0
    }

    /// Whether the solver must compute the SPH velocity gradient for this material.
    fn needs_velocity_gradient(&self) -> bool {
        false
    }

    /// Extra stress `S` from the velocity gradient `L = ∇v` (`L[(a, b)] = ∂v_a/∂x_b`) and the
    /// current state. Defaults to zero.
    fn extra_stress(&self, _grad_v: &Tensor<D>, _state: &Tensor<D>) -> Tensor<D> {
        Tensor::zeros()
    }

    /// Rate of the material state. Defaults to zero (a state-less material).
    fn state_rate(&self, _grad_v: &Tensor<D>, _state: &Tensor<D>) -> Tensor<D> {
        Tensor::zeros()
    }

    /// Whether the material state is carried by the particle and integrated in time (a solid's
    /// deviatoric stress); otherwise the state slot holds the latest extra stress for output.
    fn has_state(&self) -> bool {
        false
    }
}
