//! The physics of a step as named terms, one file each, with the formula and where it comes
//! from. The solver ([`crate::Simulation`]) only orchestrates: it visits each particle's
//! neighbours once per pass, computes the pair's geometry once ([`PairGeometry`]) and adds up
//! the terms that apply to the pair.
//!
//! Density rate (the midpoint pass):
//! * [`continuity`]: `dρ_i/dt = Σ_j m_j v_ij·∇_i W_ij`, with the wall's velocity or its mirror
//!   ([`WallContinuity`]);
//! * [`delta_sph`]: density diffusion of Molteni & Colagrossi (2009) ([`DensityDiffusion`]).
//!
//! Acceleration (the force pass):
//! * [`adami_wall`]: wall dummy pressure and velocity of Adami, Hu & Adams (2012)
//!   ([`WallViscosity`]), computed before the pair sums;
//! * [`pressure`]: the symmetric stress gradient `Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²)·∇_i W_ij`;
//! * [`open_boundary_pressure`]: its difference form beside open boundaries
//!   ([`OpenBoundaryPressure`]);
//! * [`fluid_solid`]: the traction across a fluid–solid interface;
//! * [`morris_viscosity`]: laminar viscosity of Morris, Fox & Zhu (1997) ([`MorrisViscosity`]);
//! * [`artificial_viscosity`]: Monaghan (1992) ([`ArtificialViscosity`]);
//! * [`wall_repulsion`]: Lennard-Jones wall force of Monaghan (1994) ([`WallRepulsion`]);
//! * [`artificial_stress`]: Monaghan (2000) and Gray, Monaghan & Swift (2001)
//!   ([`ArtificialStress`]);
//! * [`hourglass`]: hourglass control of Ganzenmüller (2015) ([`HourglassControl`]);
//! * [`velocity_gradient`]: the SPH velocity gradient and its first-order correction (Randles &
//!   Libersky 1996), for the materials' stress and state rates.
//!
//! Particle shifting ([`particle_shifting`]) corrects positions after each drift; the Shepard
//! filter and the summation density ([`density_reinitialisation`]) reset densities between the
//! passes.
//!
//! The optional terms are switched on by adding a value of their type to a run ([`Terms`],
//! [`crate::SimulationBuilder::term`]), which owns their parameters and checks them.
//!
//! A term of the user's own joins the momentum sum through [`PairForce`]
//! ([`crate::SimulationBuilder::pair_force`]).

pub mod adami_wall;
pub mod artificial_stress;
pub mod artificial_viscosity;
pub mod continuity;
pub mod delta_sph;
pub mod density_reinitialisation;
pub mod fluid_solid;
pub mod hourglass;
pub mod morris_viscosity;
pub mod open_boundary_pressure;
pub mod particle_shifting;
pub mod pressure;
pub mod set;
pub mod velocity_gradient;
pub mod wall_repulsion;

pub use adami_wall::WallViscosity;
pub use artificial_stress::ArtificialStress;
pub use artificial_viscosity::ArtificialViscosity;
pub use continuity::WallContinuity;
pub use delta_sph::DensityDiffusion;
pub use density_reinitialisation::{ShepardFilter, SummationDensity};
pub use hourglass::HourglassControl;
pub use morris_viscosity::MorrisViscosity;
pub use open_boundary_pressure::{OpenBoundaryPressure, OpenZones};
pub use particle_shifting::ParticleShifting;
pub use set::{OptionalTerm, Terms};
pub use velocity_gradient::GradientCorrection;
pub use wall_repulsion::{RepulsionStrength, WallRepulsion};

use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::status::LifeStatus;

/// Material constants copied out of the trait objects once, so that the pair loops make no
/// virtual call.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MatInfo {
    pub(crate) rho0: f64,
    pub(crate) c0: f64,
    /// Signal speed for the time step.
    pub(crate) c_max: f64,
    /// The pairwise viscosity at rest (the constant one where it does not vary).
    pub(crate) mu: f64,
    /// Whether each particle has its own pairwise viscosity of the step.
    pub(crate) variable_mu: bool,
    pub(crate) nu: f64,
    pub(crate) needs_grad: bool,
    /// Treated as a solid ([`crate::MaterialKind`]).
    pub(crate) solid: bool,
    /// Carries a state integrated in time ([`crate::Material::has_state`]).
    pub(crate) state: bool,
}

/// Geometry of one interacting pair `(i, j)`, computed once per pair and pass and shared by the
/// terms: the separation `r = x_i − x_j` (minimum image), `r²`, `|r|`, the mean smoothing length
/// `h̄ = (h_i + h_j)/2` at which the pair is evaluated, and `∇_i W_ij`.
#[derive(Debug, Clone, Copy)]
pub struct PairGeometry<const D: usize> {
    /// Separation `x_i − x_j`.
    pub r: Vector<D>,
    /// `|r|²`.
    pub r2: f64,
    /// `|r|`.
    pub d: f64,
    /// Mean smoothing length `h̄`.
    pub h: f64,
    /// Kernel gradient `∇_i W(r, h̄)`.
    pub grad_w: Vector<D>,
}

impl<const D: usize> PairGeometry<D> {
    /// The geometry of a pair with separation `r` and smoothing lengths `hi`, `hj`; `None` outside
    /// the kernel's support or for coincident particles, which no term acts between.
    #[inline(always)]
    pub fn new<K: Kernel<D>>(kernel: &K, support: f64, r: Vector<D>, hi: f64, hj: f64) -> Option<Self> {
        let r2 = r.norm_squared();
        let h = 0.5 * (hi + hj);
        let rc = support * h;
        if r2 >= rc * rc || r2 == 0.0 {
            return None;
        }
        let d = r2.sqrt();
        Some(Self { r, r2, d, h, grad_w: r * kernel.gradient_factor(d, h) })
    }

    /// `r² + η²` with `η² = 0.01 h̄²`: the regularised square distance of the terms that divide
    /// by it (viscosity, δ-SPH), finite for particles that come close.
    #[inline(always)]
    pub fn r2_regularised(&self) -> f64 {
        self.r2 + 0.01 * self.h * self.h
    }
}

/// A pair force of the user's own: its acceleration of particle `i` by each neighbour `j` joins
/// the momentum sum of every integrated particle, after the built-in terms, in the same pass and
/// order (so results stay bitwise the same for any thread count). A term that should conserve
/// momentum gives `m_i a_ij = −m_j a_ji`.
pub trait PairForce<const D: usize>: Send + Sync {
    /// A short name for messages.
    fn name(&self) -> &str;

    /// The acceleration of `pair.i` by `pair.j`.
    fn acceleration(&self, pair: &PairContext<'_, D>) -> Vector<D>;
}

/// One interacting pair as a [`PairForce`] sees it: the two slots, the pair's geometry, and the
/// particle fields at the force evaluation (the walls' dummy values included).
#[derive(Clone, Copy)]
pub struct PairContext<'a, const D: usize> {
    /// The particle whose acceleration is summed.
    pub i: usize,
    /// Its neighbour.
    pub j: usize,
    /// Separation, distance, mean smoothing length and kernel gradient.
    pub geometry: &'a PairGeometry<D>,
    /// Velocities as neighbours see them: walls show their no-slip dummy velocity.
    pub vel: &'a [Vector<D>],
    /// Densities.
    pub rho: &'a [f64],
    /// Pressures.
    pub p: &'a [f64],
    /// Masses.
    pub mass: &'a [f64],
    /// Life statuses.
    pub status: &'a [LifeStatus],
    /// Material indices.
    pub material: &'a [usize],
}
