//! Which optional terms a run has, each configured by its own type.
//!
//! The integrator's settings are [`crate::SolverParams`]; the physics that a run may have or not
//! (artificial viscosity, density diffusion, wall repulsion, …) is added to it as a value of the
//! term's own type, which owns its parameters and checks them:
//!
//! ```
//! use sphkit::terms::{ArtificialViscosity, DensityDiffusion, Terms, WallRepulsion};
//! let terms = Terms::default()
//!     .with(ArtificialViscosity { alpha: 0.02, beta: 0.0 })
//!     .with(DensityDiffusion { delta: 0.1 })
//!     .without::<WallRepulsion>();
//! assert_eq!(terms.get::<DensityDiffusion>(), Some(DensityDiffusion { delta: 0.1 }));
//! assert!(terms.get::<WallRepulsion>().is_none());
//! ```
//!
//! [`crate::SimulationBuilder::term`] and [`crate::SimulationBuilder::without`] do the same on a
//! run being built. Besides the pair terms, the density re-initialisations ([`ShepardFilter`],
//! [`SummationDensity`]), the particle shifting and the [`GradientCorrection`] of the velocity
//! gradient are switched the same way, and the Morris viscosity carries its regularisation
//! ([`MorrisViscosity`]). The terms every run has (continuity, pressure, the walls of Adami et
//! al.) are not switched here.

use serde::{Deserialize, Serialize};

use super::{
    ArtificialStress, ArtificialViscosity, DensityDiffusion, GradientCorrection, HourglassControl, MorrisViscosity,
    OpenBoundaryPressure, ParticleShifting, ShepardFilter, SummationDensity, WallRepulsion,
};
use crate::error::Result;

/// The optional terms of a run. The default has the wall repulsion, which keeps fluid out of
/// walls (`docs/wall-tightness.md`), and the Morris viscous term with its default
/// regularisation; [`Terms::none`] has none (and refuses a viscous material).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Terms {
    pub(crate) density_diffusion: Option<DensityDiffusion>,
    pub(crate) artificial_viscosity: Option<ArtificialViscosity>,
    pub(crate) wall_repulsion: Option<WallRepulsion>,
    pub(crate) artificial_stress: Option<ArtificialStress>,
    pub(crate) hourglass_control: Option<HourglassControl>,
    pub(crate) particle_shifting: Option<ParticleShifting>,
    pub(crate) shepard_filter: Option<ShepardFilter>,
    pub(crate) summation_density: Option<SummationDensity>,
    pub(crate) gradient_correction: Option<GradientCorrection>,
    pub(crate) morris_viscosity: Option<MorrisViscosity>,
    /// Absent from checkpoints written before the term existed: those runs had none.
    #[serde(default)]
    pub(crate) open_boundary_pressure: Option<OpenBoundaryPressure>,
}

impl Default for Terms {
    fn default() -> Self {
        Self::none().with(WallRepulsion::default()).with(MorrisViscosity::default())
    }
}

impl Terms {
    /// No optional term at all (not even the wall repulsion).
    pub fn none() -> Self {
        Self {
            density_diffusion: None,
            artificial_viscosity: None,
            wall_repulsion: None,
            artificial_stress: None,
            hourglass_control: None,
            particle_shifting: None,
            shepard_filter: None,
            summation_density: None,
            gradient_correction: None,
            morris_viscosity: None,
            open_boundary_pressure: None,
        }
    }

    /// These terms with `term` added (replacing one of its type).
    pub fn with<T: OptionalTerm>(mut self, term: T) -> Self {
        self.set(Some(term));
        self
    }

    /// These terms without the one of type `T`.
    pub fn without<T: OptionalTerm>(mut self) -> Self {
        self.set::<T>(None);
        self
    }

    /// Adds (`Some`) or removes (`None`) the term of type `T`.
    pub fn set<T: OptionalTerm>(&mut self, term: Option<T>) {
        *T::slot(self) = term;
    }

    /// The term of type `T`, if the run has it.
    pub fn get<T: OptionalTerm>(&self) -> Option<T> {
        T::of(self)
    }

    /// Checks each term present, naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        fn check<T: OptionalTerm>(t: &Option<T>) -> Result<()> {
            t.as_ref().map_or(Ok(()), |t| t.validate())
        }
        check(&self.density_diffusion)?;
        check(&self.artificial_viscosity)?;
        check(&self.wall_repulsion)?;
        check(&self.artificial_stress)?;
        check(&self.hourglass_control)?;
        check(&self.particle_shifting)?;
        check(&self.shepard_filter)?;
        check(&self.summation_density)?;
        check(&self.gradient_correction)?;
        check(&self.morris_viscosity)?;
        check(&self.open_boundary_pressure)
    }
}

/// A built-in term that a run may have or not ([`Terms`]): its type is its name, its value its
/// parameters. Implemented by the built-in terms, which [`Terms`] has a place for; a term of the
/// user's own joins the run as a [`super::PairForce`] instead.
pub trait OptionalTerm: Copy + std::fmt::Debug + 'static {
    /// Where a set of terms keeps this one.
    fn slot(terms: &mut Terms) -> &mut Option<Self>;

    /// This term in a set of terms, if there.
    fn of(terms: &Terms) -> Option<Self>;

    /// Checks the parameters, naming the first bad one.
    fn validate(&self) -> Result<()>;
}

macro_rules! optional_term {
    ($($ty:ty => $field:ident),* $(,)?) => {
        $(
            impl OptionalTerm for $ty {
                fn slot(terms: &mut Terms) -> &mut Option<Self> {
                    &mut terms.$field
                }

                fn of(terms: &Terms) -> Option<Self> {
                    terms.$field
                }

                fn validate(&self) -> Result<()> {
                    <$ty>::validate(self)
                }
            }
        )*
    };
}

optional_term!(
    DensityDiffusion => density_diffusion,
    ArtificialViscosity => artificial_viscosity,
    WallRepulsion => wall_repulsion,
    ArtificialStress => artificial_stress,
    HourglassControl => hourglass_control,
    ParticleShifting => particle_shifting,
    ShepardFilter => shepard_filter,
    SummationDensity => summation_density,
    GradientCorrection => gradient_correction,
    MorrisViscosity => morris_viscosity,
    OpenBoundaryPressure => open_boundary_pressure,
);
