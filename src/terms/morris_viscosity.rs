//! Laminar viscosity in the form of Morris, Fox & Zhu (1997):
//! `dv_i/dt = Σ_j m_j (μ_i + μ_j)/(ρ_i ρ_j) · (r_ij·∇_i W_ij)/(r² + 0.01 h̄²) · v_ij`.
//! It needs only first derivatives of the kernel and stays accurate next to walls at 20–40
//! particles across a channel, where differentiating the SPH stress of Eqs. 10–11 of the
//! reference paper twice does not; materials that want the paper's tensor form return the viscous
//! stress from [`crate::Material::extra_stress`] instead. The viscosities are the materials'
//! [`crate::Material::pairwise_viscosity`]; a solid has none of its own, and beside one the
//! fluid's counts twice ([`pair_viscosity`]).

use super::PairGeometry;
use crate::dim::Vector;

/// `μ_i + μ_j` of a pair: the sum between fluids, twice the fluid's between a fluid and a solid
/// (`solid_i`, `solid_j`), for the same no-slip shear as between fluid particles.
#[inline(always)]
pub fn pair_viscosity(mu_i: f64, mu_j: f64, solid_i: bool, solid_j: bool) -> f64 {
    match (solid_i, solid_j) {
        (false, true) => 2.0 * mu_i,
        (true, false) => 2.0 * mu_j,
        _ => mu_i + mu_j,
    }
}

/// The pair's term for `μ_i + μ_j = mu_sum`, the densities, the neighbour's mass and the relative
/// velocity `v_ij` (with the wall's or the solid's mirrored velocity for `j`).
#[inline(always)]
pub fn acceleration<const D: usize>(
    g: &PairGeometry<D>,
    m_j: f64,
    mu_sum: f64,
    rho_i: f64,
    rho_j: f64,
    v_ij: Vector<D>,
) -> Vector<D> {
    // One division for the densities and the distance.
    v_ij * (m_j * mu_sum * g.r.dot(&g.grad_w) / (rho_i * rho_j * g.r2_regularised()))
}
