//! Typed errors. Every error names the offending input: which parameter, which particle, what value.

use thiserror::Error;

/// Result type used throughout sphkit.
pub type Result<T, E = SphError> = std::result::Result<T, E>;

/// Everything that can go wrong when building or running a simulation.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SphError {
    /// A scalar parameter is out of its valid range (zero, negative, NaN, …).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter.
        name: String,
        /// Offending value.
        value: f64,
        /// What the value must satisfy.
        reason: String,
    },
    /// A particle was given invalid initial data.
    #[error("invalid particle {index}: {reason}")]
    InvalidParticle {
        /// Index of the particle in the order it was given (or its slot).
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A set that must not be empty is empty.
    #[error("empty set: {0}")]
    Empty(String),
    /// Masses, smoothing lengths and particle spacing disagree: a particle's summation density
    /// (the kernel sum over its initial neighbours) is far from the density it was given.
    #[error("particle {index}: summation density {summation:.6e} against its stated density {stated:.6e}: {reason}")]
    InconsistentParticles {
        /// Slot of the particle.
        index: usize,
        /// `ρ_i Σ_j (m_j/ρ_j) W_ij` over its initial neighbours, itself included.
        summation: f64,
        /// The density it was given.
        stated: f64,
        /// What the mismatch means.
        reason: String,
    },
    /// A particle refers to a material that was not registered.
    #[error("particle {index} uses material {material}, but only {count} material(s) are registered")]
    UnknownMaterial {
        /// Slot of the particle.
        index: usize,
        /// Material index it asks for.
        material: usize,
        /// Number of registered materials.
        count: usize,
    },
    /// A particle lies outside a periodic box.
    #[error("particle {index} at {position:?} lies outside the periodic box along axis {axis} [{min}, {max})")]
    OutsidePeriodicBox {
        /// Slot of the particle.
        index: usize,
        /// Its position.
        position: Vec<f64>,
        /// The periodic axis it violates.
        axis: usize,
        /// Lower bound of the box on that axis.
        min: f64,
        /// Upper bound of the box on that axis.
        max: f64,
    },
    /// A boundary strategy cannot be applied to the given geometry.
    #[error("boundary `{boundary}` cannot be used here: {reason}")]
    IncompatibleBoundary {
        /// Name of the boundary strategy.
        boundary: String,
        /// Why not.
        reason: String,
    },
    /// A name in a case description is not known.
    #[error("unknown {kind} `{name}` (known: {known})")]
    UnknownName {
        /// What kind of name (kernel, material, …).
        kind: String,
        /// The unknown name.
        name: String,
        /// Comma-separated list of known names.
        known: String,
    },
    /// The simulation blew up: a NaN or a density far out of range, named at the particle where
    /// it most likely started.
    #[error(
        "simulation blew up at step {step} (t = {time:e} s): {status:?} particle id {id} (slot {slot}) at {position:?} with {neighbours} neighbours: {reason}"
    )]
    BlowUp {
        /// The step in progress when the problem was detected, counting from 1 (0: at build).
        step: u64,
        /// Simulated time.
        time: f64,
        /// Stable id of the particle.
        id: u64,
        /// Slot of the particle in the store.
        slot: usize,
        /// Its position.
        position: Vec<f64>,
        /// Its life status (adult, new-born, wall, …).
        status: crate::status::LifeStatus,
        /// Number of particles in its neighbour list.
        neighbours: usize,
        /// What went wrong.
        reason: String,
    },
    /// An input file or text (a surface mesh, a case description) is malformed.
    #[error("bad input {input}: {reason}")]
    Input {
        /// What was being read (a path, or a name).
        input: String,
        /// What is wrong, with the line where it helps.
        reason: String,
    },
    /// A checkpoint cannot be written, read, or does not fit the simulation it is restored into.
    #[error("checkpoint {path}: {reason}")]
    Checkpoint {
        /// The checkpoint file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// Writing output failed.
    #[error("output error: {0}")]
    Output(String),
}

impl SphError {
    /// Shorthand for [`SphError::InvalidParameter`].
    pub fn param(name: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        SphError::InvalidParameter { name: name.into(), value, reason: reason.into() }
    }
}

/// Checks that `value` is finite and strictly positive, naming `name` otherwise.
pub fn check_positive(name: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        Err(SphError::param(name, value, "must be finite"))
    } else if value <= 0.0 {
        Err(SphError::param(name, value, "must be > 0"))
    } else {
        Ok(())
    }
}

/// Checks that `value` is finite and non-negative, naming `name` otherwise.
pub fn check_non_negative(name: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        Err(SphError::param(name, value, "must be finite"))
    } else if value < 0.0 {
        Err(SphError::param(name, value, "must be >= 0"))
    } else {
        Ok(())
    }
}
