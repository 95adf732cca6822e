//! `Kernel::gradient_factor` is `(∂W/∂r)/r` for every built-in kernel in 1D, 2D and 3D, inside the
//! support and outside it (where it must vanish): the Wendland kernel's own form, which spares the
//! division by r, is checked against its derivative.

use sphkit::Kernel;
use sphkit_kernels::{CubicSpline, QuinticSpline, TruncatedGaussian, WendlandC2};

fn check<const D: usize, K: Kernel<D>>(k: &K, name: &str) {
    let h = 0.37;
    let rc = k.support() * h;
    for s in 1..=200 {
        let r = rc * s as f64 / 160.0;
        let (got, want) = (k.gradient_factor(r, h), k.dw_dr(r, h) / r);
        let scale = (k.dw_dr(0.5 * rc, h) / (0.5 * rc)).abs();
        assert!(
            (got - want).abs() <= 1e-12 * scale,
            "{name} {D}D at r = {r:.4} (support {rc:.4}): {got:e} against {want:e}"
        );
        // Beyond the support (at its edge, r/h may round to just below it: the first check holds).
        if r > rc * (1.0 + 1e-12) {
            assert_eq!(got, 0.0, "{name} {D}D outside the support");
        }
    }
}

fn all<const D: usize>() {
    check::<D, _>(&CubicSpline, "cubic spline");
    check::<D, _>(&QuinticSpline, "quintic spline");
    check::<D, _>(&WendlandC2, "Wendland C2");
    check::<D, _>(&TruncatedGaussian, "truncated Gaussian");
}

#[test]
fn gradient_factor_is_the_derivative_over_r() {
    all::<1>();
    all::<2>();
    all::<3>();
}
