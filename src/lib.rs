//! # sphkit
//!
//! A dimension-generic, trait-based Smoothed Particle Hydrodynamics (SPH) engine aimed at blood flow
//! through vessels of real, complex shape.
//!
//! The engine is generic over the spatial dimension `D` (1, 2 or 3) and over three plug-in traits:
//!
//! * [`Kernel`]: the smoothing kernel `W(r, h)` and its radial derivative;
//! * [`Material`]: equation of state, stress from the velocity gradient and the material state,
//!   and the rate of that state;
//! * [`Boundary`]: hooks around the position update and after the neighbour search, where a strategy
//!   may change life status, spawn and delete particles, prescribe velocities or declare periodic axes.
//!
//! All per-particle state lives in one struct-of-arrays, [`Particles`]. The solver
//! ([`Simulation`]) integrates weakly compressible SPH with a kick–drift–kick leapfrog, finds
//! neighbours with a cell-linked list ([`CellList`]) or a k-d tree ([`KdTreeSearch`]), treats fixed
//! wall particles with the dummy-particle no-slip scheme of Adami et al. (2012), and writes ParaView
//! files ([`output::VtkSeries`]).
//!
//! The built-in kernels, materials and boundaries live in the member crates `sphkit-kernels`,
//! `sphkit-materials` and `sphkit-boundaries`, written against this crate's public API only, as a
//! user's own crate would be.

#![warn(missing_docs)]

pub mod boundary;
pub mod checkpoint;
pub mod dim;
pub mod error;
pub mod geometry;
pub mod kernel;
pub mod material;
pub mod neighbour;
pub mod output;
pub mod particles;
pub mod solver;
pub mod status;
pub mod terms;

// The README's quick start is compiled and run with the doctests, so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The linear-algebra crate sphkit's vectors and tensors come from.
pub use nalgebra;

pub use boundary::{Boundary, PeriodicBox, StepContext};
pub use dim::{Tensor, Vector};
pub use error::{Result, SphError};
pub use kernel::Kernel;
pub use material::{shear_rate, LocalFlow, Material, MaterialKind};
pub use neighbour::{BruteForce, CellList, KdTreeSearch, NeighbourList, NeighbourSearch};
pub use particles::{ParticleFields, ParticleInit, Particles};
pub use solver::{
    ArtificialStress, ArtificialViscosity, DensityDiffusion, GradientCorrection, GridAverage, HourglassControl,
    MorrisViscosity, NearWallAverage, OpenBoundaryPressure, OpenZones, OptionalTerm, ParticleShifting, RegionAverage,
    RepulsionStrength, Resume, Section, ShepardFilter, Simulation, SimulationBuilder, SolverParams, SummationDensity,
    Terms, Timings, WallContinuity, WallRepulsion, WallShear, WallShearAverage, WallSite, WallViscosity,
};
pub use status::LifeStatus;
pub use terms::{PairContext, PairForce, PairGeometry};
