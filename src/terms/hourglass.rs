//! Hourglass control for solids (Ganzenmüller 2015) ([`HourglassControl`]).

use serde::{Deserialize, Serialize};

use super::velocity_gradient::SolidOnly;
use super::MatInfo;
use crate::boundary::PeriodicBox;
use crate::dim::{Tensor, Vector};
use crate::error::{check_non_negative, Result};
use crate::kernel::Kernel;
use crate::neighbour::NeighbourList;
use crate::status::LifeStatus;

/// Hourglass control for solids (Ganzenmüller 2015), against the zero-energy modes of the SPH
/// strain: a particle pattern that alternates from one neighbour to the next (a zigzag) has no
/// SPH velocity gradient, so nothing resists it, and near a free surface a smooth bending mode
/// leaks into such patterns and comes out too soft. Each solid particle `i` predicts where its
/// solid neighbour `j` should be from its deformation gradient `F_i` (measured on the reference,
/// initial configuration `X`): the error along the pair, `δ_ij = (F_i X_ij − x_ij)·x̂_ij` with
/// `X_ij = X_j − X_i`, `x_ij = x_j − x_i`, drives a spring-like pair force
/// `m_i a_i = −α/2 · M̄ V0_i V0_j W(|X_ij|) / |X_ij|² · (δ_ij + δ_ji) x̂_ij`, with `M̄` the mean
/// P-wave modulus `ρ0 c²` of the pair (`c` the material's signal speed) and `V0 = m/ρ0`. The
/// force is equal and opposite (momentum is conserved) and vanishes for any affine motion.
/// Reference separations are evaluated for the pairs of the current neighbour list, so a solid's
/// neighbourhood is assumed not to change, as in small-strain elasticity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HourglassControl {
    /// Strength α (Ganzenmüller: of order 1–10).
    pub alpha: f64,
}

impl HourglassControl {
    /// Checks the strength.
    pub fn validate(&self) -> Result<()> {
        check_non_negative("hourglass_control.alpha", self.alpha)
    }
}

/// The spring of a solid pair for `r = x_i − x_j` and its reference `r0 = X_i − X_j`: the spring
/// constant `c = α/2 · M̄ V0_i V0_j W(|r0|)/|r0|²`, the summed prediction error
/// `s = δ_ij + δ_ji` and the unit vector `e = r/|r|`; the force on `i` is `c s e`. `None` outside
/// the reference support or for coincident particles.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn spring<const D: usize, K: Kernel<D>>(
    kernel: &K,
    support: f64,
    hg: HourglassControl,
    r: Vector<D>,
    r0: Vector<D>,
    h: f64,
    mats: [&MatInfo; 2],
    masses: [f64; 2],
    f_i: &Tensor<D>,
    f_j: &Tensor<D>,
) -> Option<(f64, f64, Vector<D>)> {
    let (d, d0) = (r.norm(), r0.norm());
    if d == 0.0 || d0 == 0.0 || d0 >= support * h {
        return None;
    }
    let e = r / d;
    // With r = −x_ij and r0 = −X_ij: (F_i + F_j) X_ij − 2 x_ij = −((F_i + F_j) r0 − 2 r).
    let s = ((f_i + f_j) * r0 - r * 2.0).dot(&e);
    let [a, b] = mats;
    let modulus = 0.5 * (a.rho0 * a.c_max * a.c_max + b.rho0 * b.c_max * b.c_max);
    let volumes = masses[0] / a.rho0 * masses[1] / b.rho0;
    Some((0.5 * hg.alpha * modulus * volumes * kernel.w(d0, h) / (d0 * d0), s, e))
}

/// Deformation gradient `F_i = Σ_j V0_j (x_j − x_i) ⊗ ∇W(X_i − X_j) · M0_i⁻¹` of a solid particle
/// measured on the reference configuration `X` (solid neighbours only), with
/// `M0_i = −Σ_j V0_j (X_i − X_j) ⊗ ∇W(X_i − X_j)` so that `F` is exact for affine motions.
#[allow(clippy::too_many_arguments)]
pub(crate) fn reference_deformation_gradient<const D: usize, K: Kernel<D>>(
    i: usize,
    kernel: &K,
    nl: &NeighbourList,
    pb: &PeriodicBox<D>,
    pos: &[Vector<D>],
    x0: &[Vector<D>],
    mass: &[f64],
    h: &[f64],
    status: &[LifeStatus],
    solid: SolidOnly<'_>,
) -> Tensor<D> {
    let (mut a, mut m) = (Tensor::<D>::zeros(), Tensor::<D>::zeros());
    for j in nl.of(i) {
        let j = j as usize;
        if status[j].is_marker() || !solid.is_solid(j) {
            continue;
        }
        let r0 = pb.min_image(x0[i] - x0[j]);
        let d0 = r0.norm();
        if d0 == 0.0 {
            continue;
        }
        let gw = kernel.grad_w(&r0, d0, 0.5 * (h[i] + h[j]));
        let v0 = mass[j] / solid.mat[solid.material[j]].rho0;
        a -= pb.min_image(pos[i] - pos[j]) * gw.transpose() * v0;
        m -= r0 * gw.transpose() * v0;
    }
    m.try_inverse().map_or_else(Tensor::identity, |inv| a * inv)
}
