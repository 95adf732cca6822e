//! The continuity equation `dρ_i/dt = Σ_j w_j v_ij·∇_i W_ij` (Monaghan 1992; Eq. 3 of the
//! reference paper), with the weight `w_j = m_j` between particles of one material and the
//! neighbour's volume times the particle's density, `w_j = ρ_i m_j/ρ_j`, across materials, so that
//! a fluid beside steel does not count the wall 7.83 times over. Against a rigid wall particle the
//! relative velocity `v_ij` is that of the wall particle or of the fluid's mirror image
//! ([`WallContinuity`]).

use serde::{Deserialize, Serialize};

use super::PairGeometry;
use crate::dim::Vector;

/// The wall velocity that the continuity equation sets against a fluid particle beside a rigid
/// wall (wall dummy particles).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum WallContinuity {
    /// The wall particle's own velocity (zero for a fixed wall), as in Adami, Hu & Adams (2012):
    /// the density follows the kernel sum over fluid and wall particles.
    #[default]
    WallVelocity,
    /// Each fluid particle sees the wall particle as its own mirror image, moving at
    /// `2 v_w − v_i`, so that the pair's relative velocity in `dρ_i/dt = Σ_j m_j v_ij·∇_i W_ij`
    /// is `2 (v_i − v_w)` (the wall continuity of SPHinXsys). A fluid particle moving into the wall is
    /// then compressed, and its pressure pushes it back, at first order in its approach: with the
    /// wall's own velocity the wall particles cancel the fluid neighbours it leaves behind, a
    /// particle slides into the wall lattice with no density change, and once its pressure falls
    /// below its neighbours' they push it through (beside the corners of lifecycle inlets, 19
    /// fluid particles past the wall surface of a T-junction, the deepest 3.7 spacings out, in
    /// `tests/wall_tightness.rs`; none with this form, nor within 0.13 spacings of the surface
    /// away from the open ends; mirroring only the velocity's normal part left 10, up to 0.81
    /// spacings past it). Not the default yet: the density no
    /// longer follows the kernel sum over the particles, and with it as the default three tests
    /// failed: the pre-filled 3D pipe of `tests/lifecycle_dims.rs` (4 particles per radius,
    /// wall repulsion on) varied its fluid count by more than a row of births over t = 4–12
    /// (852..908); a disordered periodic channel's velocity noise rose from 0.0038 U to 0.0061 U
    /// (`tests/summation_relaxation.rs`, bound 0.006); a closed cavity with shifting lost 0.6 %
    /// of its mean density in 5 L/U (`tests/shifting_mass.rs`, bound 0.5 %), and gained 0.9 %
    /// once the shift's density change counted the mirror image's move too (as it does now).
    Mirrored,
}

/// The weight `w_j` of neighbour `j` in the continuity sum of particle `i`.
#[inline(always)]
pub fn weight(same_material: bool, rho_i: f64, m_j: f64, rho_j: f64) -> f64 {
    if same_material {
        m_j
    } else {
        rho_i * m_j / rho_j
    }
}

/// The pair's term `w_j v_ij·∇_i W_ij`.
#[inline(always)]
pub fn rate<const D: usize>(g: &PairGeometry<D>, weight: f64, v_ij: Vector<D>) -> f64 {
    weight * v_ij.dot(&g.grad_w)
}
