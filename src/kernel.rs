//! The smoothing-kernel trait.

use crate::dim::Vector;

/// A radially symmetric smoothing kernel `W(r, h)` in `D` dimensions, normalised so that
/// `∫ W dV = 1` over its compact support `r < support() · h`.
///
/// Implementations are small pure functions of `r` and `h`; the solver evaluates a pair with the
/// mean smoothing length `h̄ = (h_i + h_j)/2`, which keeps interactions symmetric.
pub trait Kernel<const D: usize>: Send + Sync {
    /// Support radius in units of `h`: `W(r, h) = 0` for `r ≥ support() · h`.
    fn support(&self) -> f64;

    /// Kernel value `W(r, h)` at distance `r ≥ 0`.
    fn w(&self, r: f64, h: f64) -> f64;

    /// Radial derivative `∂W/∂r` at distance `r ≥ 0` (zero at `r = 0`).
    fn dw_dr(&self, r: f64, h: f64) -> f64;

    /// `(∂W/∂r)/r` at distance `r > 0`, zero outside the support, so that
    /// `∇_i W = (x_i − x_j) · gradient_factor(r, h)`: what the pair sums take. The default
    /// divides [`dw_dr`](Self::dw_dr) by `r`; a kernel whose derivative carries a factor `r`
    /// (the Wendland functions) overrides it to spare the pair loops a division.
    #[inline]
    fn gradient_factor(&self, r: f64, h: f64) -> f64 {
        self.dw_dr(r, h) / r
    }

    /// Gradient `∇_i W(x_i − x_j)` for separation `rij = x_i − x_j` with length `r > 0`.
    #[inline]
    fn grad_w(&self, rij: &Vector<D>, r: f64, h: f64) -> Vector<D> {
        if r <= 0.0 {
            Vector::zeros()
        } else {
            rij * (self.dw_dr(r, h) / r)
        }
    }
}
