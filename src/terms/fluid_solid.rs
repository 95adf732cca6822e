//! Coupling of a fluid and a solid across their interface (both are particles of the same pair
//! sums; the solid is a material with a state).
//!
//! * **Traction.** Across a fluid–solid pair only the fluid's pressure acts, on both sides (the
//!   traction the solid carries there): `dv_i/dt = −p_f (V_i² + V_j²)/m_i ∇_i W_ij` with the
//!   volumes `V = m/ρ`. The solid's own stress is made of solid neighbours alone; set against
//!   fluid neighbours that its continuity does not see, a tension in it pulled a free wall
//!   particle into the blood and grew without bound. Volumes, not masses, so that a dense solid
//!   (steel: 7.83 times the fluid) weighs as the space it fills.
//! * **No-slip.** A solid shows the fluid the mirror of the fluid's velocity about its own, as a
//!   wall does ([`mirrored_velocity`]). Shown its true velocity alone, the fluid slipped: in the
//!   elastic channel the row next to the wall ran at 0.40 of the centreline speed (Poiseuille:
//!   0.17).
//! * **Viscosity.** A solid has no viscosity of its own; beside one, the fluid's counts twice, as
//!   it does between fluid particles, for the same no-slip shear ([`super::morris_viscosity`]).

use super::PairGeometry;
use crate::dim::Vector;

/// The traction term on `i` for the fluid pressure `p_f`, the volumes `vol_i`, `vol_j` and the
/// mass `m_i`.
#[inline(always)]
pub fn traction<const D: usize>(g: &PairGeometry<D>, p_f: f64, vol_i: f64, vol_j: f64, m_i: f64) -> Vector<D> {
    g.grad_w * (-p_f * (vol_i * vol_i + vol_j * vol_j) / m_i)
}

/// The velocity a solid particle moving at `v` shows its fluid neighbours, given the
/// kernel-weighted sum `sum_wv` of their velocities and the sum `sum_w` of the weights:
/// `2 v − Σ W v_f / Σ W` (its own velocity where no fluid is near).
#[inline]
pub fn mirrored_velocity<const D: usize>(v: Vector<D>, sum_wv: Vector<D>, sum_w: f64) -> Vector<D> {
    if sum_w > 0.0 {
        v * 2.0 - sum_wv / sum_w
    } else {
        v
    }
}
