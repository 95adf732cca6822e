//! Wall dummy particles after Adami, Hu & Adams (2012): each fixed wall particle `w` takes the
//! pressure and velocity that continue the fluid around it,
//! `p_w = Σ_f (p_f + ρ_f (g − a_w)·r_wf) W_wf / Σ_f W_wf` and the dummy velocity `2 v_w − ṽ_f`
//! with `ṽ_f = Σ_f v_f W_wf / Σ_f W_wf`, where `v_w` and `a_w` are the wall particle's velocity
//! and acceleration (zero for a wall at rest; a moving wall's boundary prescribes them), and the
//! density of that pressure by its material's
//! equation of state. The pair sums then treat it as any other neighbour: the pressure term keeps
//! the fluid out, the viscous term gives no-slip ([`WallViscosity`]). Mothers (inlets) take the
//! pressure in the same way but show their prescribed velocity as it is.

use serde::{Deserialize, Serialize};

use crate::dim::Vector;

/// No-slip of the viscous term at rigid walls (wall dummy particles): which velocity a wall
/// particle shows a fluid particle `i`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum WallViscosity {
    /// Adami, Hu & Adams (2012): every fluid neighbour sees the wall particle's velocity
    /// `2 v_w − ṽ`, the mirror of the kernel average `ṽ` of the fluid around it.
    #[default]
    Extrapolated,
    /// Each fluid particle sees the wall particle as its own mirror image, moving at
    /// `2 v_w − v_i`, so that the pair's relative velocity is `2 (v_i − v_w)` (the wall form
    /// of SPHinXsys). Beside a convex corner the extrapolated average mixes fluid from both
    /// sides of the corner (at the laminar step's edge, the jet above with the slow eddy
    /// below); this form sees only the particle's own velocity. Plane Poiseuille flow,
    /// 20 across, steady: 0.42 % of v0 against 0.99 % extrapolated.
    PerPair,
}

/// The kernel-weighted sums over a wall particle's fluid neighbours: `Σ W`, `Σ (p + ρ g·r) W`
/// and `Σ v W`.
#[derive(Debug, Clone, Copy)]
pub struct FluidSums<const D: usize> {
    /// `Σ_f W_wf`.
    pub w: f64,
    /// `Σ_f (p_f + ρ_f g·r_wf) W_wf`.
    pub pw: f64,
    /// `Σ_f v_f W_wf`.
    pub vw: Vector<D>,
}

impl<const D: usize> FluidSums<D> {
    /// Nothing summed yet.
    pub fn new() -> Self {
        Self { w: 0.0, pw: 0.0, vw: Vector::zeros() }
    }

    /// Adds fluid neighbour `f` with weight `w`, pressure `p`, density `rho`, velocity `v` and
    /// the wall's separation from it `r_wf = x_w − x_f`, under body force `g`.
    #[inline(always)]
    pub fn add(&mut self, w: f64, p: f64, rho: f64, v: Vector<D>, r_wf: Vector<D>, g: Vector<D>) {
        self.w += w;
        self.pw += (p + rho * g.dot(&r_wf)) * w;
        self.vw += v * w;
    }

    /// The wall pressure (zero with no fluid near).
    pub fn pressure(&self) -> Option<f64> {
        (self.w > 0.0).then(|| self.pw / self.w)
    }

    /// The dummy velocity `2 v_w − ṽ_f` of a wall particle moving at `v_w` (its own velocity with
    /// no fluid near).
    pub fn dummy_velocity(&self, v_w: Vector<D>) -> Vector<D> {
        if self.w > 0.0 {
            v_w * 2.0 - self.vw / self.w
        } else {
            v_w
        }
    }
}

impl<const D: usize> Default for FluidSums<D> {
    fn default() -> Self {
        Self::new()
    }
}
