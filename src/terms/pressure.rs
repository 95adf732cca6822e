//! The momentum equation's stress term in its symmetric form (Monaghan 1992; Eqs. 4 and 9 of
//! the reference paper): `dv_i/dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²)·∇_i W_ij` with
//! `σ = −pI + S`, which conserves momentum pair by pair. Split into its pressure part and the
//! extra stress `S` of the materials that have one, so that a fluid without extra stress pays
//! for the pressure alone; between solid particles with the kernel-gradient correction, each side
//! is corrected by its own matrix ([`corrected`]).

use super::PairGeometry;
use crate::dim::{Tensor, Vector};

/// The pressure part `−m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij`, with `prs = p/ρ²` computed once per
/// particle.
#[inline(always)]
pub fn pressure<const D: usize>(g: &PairGeometry<D>, m_j: f64, prs_i: f64, prs_j: f64) -> Vector<D> {
    // This association, (−∇W (P_i + P_j)) m_j, is the one the validation figures were measured
    // with: the lifecycle channels amplify round-off, and ∇W (−m_j (P_i + P_j)) moved the
    // α = 4.7 Womersley profile error of `tests/womersley.rs` from 4.47 % to 5.46 % of the peak.
    (-(g.grad_w * (prs_i + prs_j))) * m_j
}

/// The extra-stress part `m_j (S_i/ρ_i² + S_j/ρ_j²)·∇_i W_ij`, with `s = S/ρ²`.
#[inline(always)]
pub fn extra_stress<const D: usize>(g: &PairGeometry<D>, m_j: f64, s_i: &Tensor<D>, s_j: &Tensor<D>) -> Vector<D> {
    (s_i + s_j) * g.grad_w * m_j
}

/// Between solid particles with the kernel-gradient correction: `m_j (T_i B_i + T_j B_j) ∇_i W_ij`
/// with `T = σ/ρ²` and `B` each side's correction (the correction matrix of `velocity_gradient`).
/// Applying to each side the correction of its own velocity gradient keeps the force
/// antisymmetric (momentum is conserved) and its power equal to the stress power of the corrected
/// strain rate.
#[inline(always)]
pub fn corrected<const D: usize>(
    g: &PairGeometry<D>,
    m_j: f64,
    t_i: &Tensor<D>,
    t_j: &Tensor<D>,
    b_i: &Tensor<D>,
    b_j: &Tensor<D>,
) -> Vector<D> {
    (t_i * (b_i * g.grad_w) + t_j * (b_j * g.grad_w)) * m_j
}
