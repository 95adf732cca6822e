use serde::{Deserialize, Serialize};

pub use crate::terms::{
    ArtificialStress, ArtificialViscosity, HourglassControl, RepulsionStrength, WallContinuity, WallRepulsion,
    WallViscosity,
};

use crate::dim::Vector;
use crate::error::{check_non_negative, check_positive, Result, SphError};

/// Fickian particle shifting (Lind et al. 2012, with the anti-clumping term of Skillen et al.
/// 2013): after each drift, fluid adults (materials without a state; solids keep their place)
/// move by `δr_i = −A h U dt Σ_j V_j (1 + R (W_ij/W(Δx_i))^n) ∇_i W_ij`,
/// with `Δx_i = (m_i/ρ_i)^{1/D}`. As in δ⁺-SPH (Sun et al. 2017) the velocity scale `U` is the
/// largest particle speed, not the local one, so that particles are also kept regular at
/// stagnation points, where the flow stretches the distribution most and the local speed is nil.
/// Each particle's density changes by what the shift does to its kernel sum,
/// `Δρ_i = Σ_j m_j [W(|r_ij + δr_i − δr_j|) − W(|r_ij|)]`, as the continuity equation changes it
/// when the flow moves the particles; without it a closed cavity gained 0.75 % of mean density
/// per L/U. Interior adults only (neighbours adults and walls), and not with
/// [`SolverParams::summation_density`], whose density follows the kernel sum already. Not for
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
}

impl Default for ParticleShifting {
    fn default() -> Self {
        Self { a: 4.0, r: 0.2, n: 4, max_shift: 0.05, correct_velocity: false }
    }
}

/// Parameters of the WCSPH solver.
///
/// Defaults: no body force, CFL 0.25, viscous number 0.125, force number 0.25, no cap on dt,
/// no artificial viscosity, no artificial stress, no hourglass control, no density diffusion, no particle shifting, wall repulsion of 0.01 c0², no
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
    /// Monaghan artificial viscosity; `None` switches it off.
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// Artificial stress in solids (materials with a state); `None` switches it off.
    pub artificial_stress: Option<ArtificialStress>,
    /// Hourglass control in solids (materials with a state); `None` switches it off.
    pub hourglass_control: Option<HourglassControl>,
    /// δ-SPH density diffusion coefficient (Molteni & Colagrossi 2009; δ ≈ 0.1); `None` switches
    /// it off.
    pub density_diffusion: Option<f64>,
    /// Particle shifting; `None` switches it off.
    pub particle_shifting: Option<ParticleShifting>,
    /// Lennard-Jones wall repulsion; `None` switches it off.
    pub wall_repulsion: Option<WallRepulsion>,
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
            artificial_viscosity: None,
            artificial_stress: None,
            hourglass_control: None,
            density_diffusion: None,
            particle_shifting: None,
            wall_repulsion: Some(WallRepulsion::default()),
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
        if let Some(av) = self.artificial_viscosity {
            av.validate()?;
        }
        if let Some(s) = self.artificial_stress {
            s.validate()?;
        }
        if let Some(hg) = self.hourglass_control {
            hg.validate()?;
        }
        if let Some(d) = self.density_diffusion {
            check_non_negative("density_diffusion", d)?;
        }
        if let Some(s) = self.particle_shifting {
            check_non_negative("particle_shifting.a", s.a)?;
            check_non_negative("particle_shifting.r", s.r)?;
            check_positive("particle_shifting.max_shift", s.max_shift)?;
        }
        check_non_negative("summation_relaxation", self.summation_relaxation)?;
        if let Some(w) = self.wall_repulsion {
            w.validate()?;
        }
        let (lo, hi) = self.density_band;
        check_positive("density_band.0", lo)?;
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            return Err(SphError::param("density_band.1", hi, "must be greater than density_band.0"));
        }
        Ok(())
    }
}
