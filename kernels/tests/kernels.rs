//! Every built-in kernel in 1D, 2D and 3D: normalisation `∫ W dV = 1` to 1e-6 by quadrature,
//! `∂W/∂r` against a finite difference, compact support, and the zeroth and first moments on a
//! regular lattice.

use sphkit::dim::sphere_factor;
use sphkit::geometry::lattice;
use sphkit::{Kernel, Vector};
use sphkit_kernels::{AnyKernel, CubicSpline, QuinticSpline, TruncatedGaussian, WendlandC2};

/// Composite Gauss–Legendre (5 points) on `n` panels of [a, b].
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    const X: [f64; 5] =
        [0.0, -0.538_469_310_105_683, 0.538_469_310_105_683, -0.906_179_845_938_664, 0.906_179_845_938_664];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let w = (b - a) / n as f64;
    let mut s = 0.0;
    for k in 0..n {
        let c = a + (k as f64 + 0.5) * w;
        for q in 0..5 {
            s += W[q] * f(c + 0.5 * w * X[q]);
        }
    }
    0.5 * w * s
}

/// `∫ W dV = S_D ∫_0^{support·h} W(r) r^{D−1} dr`, with panels that end on the integers (the
/// spline pieces' breakpoints at q = 1, 2) so the quadrature is exact on each polynomial piece.
fn integral<const D: usize, K: Kernel<D>>(k: &K, h: f64) -> f64 {
    let rmax = k.support() * h;
    sphere_factor::<D>() * gauss(|r| k.w(r, h) * r.powi(D as i32 - 1), 0.0, rmax, 60 * k.support() as usize)
}

fn check_kernel<const D: usize, K: Kernel<D>>(k: &K, name: &str) {
    for h in [0.3, 1.0, 2.7] {
        let i = integral::<D, K>(k, h);
        assert!((i - 1.0).abs() < 1e-6, "{name} D={D} h={h}: ∫W dV = {i}");
    }
    // Compact support: zero at and beyond support·h, positive just inside.
    let h = 0.8;
    let rs = k.support() * h;
    assert_eq!(k.w(rs, h), 0.0, "{name} D={D}: W at the support radius");
    assert_eq!(k.w(1.5 * rs, h), 0.0, "{name} D={D}: W beyond the support");
    assert_eq!(k.dw_dr(rs, h), 0.0, "{name} D={D}: dW/dr at the support radius");
    assert!(k.w(0.99 * rs, h) > 0.0, "{name} D={D}: W just inside the support");
    // Derivative against a central difference, and monotone decrease.
    let eps = 1e-6;
    for s in 1..60 {
        let r = rs * s as f64 / 60.0;
        let fd = (k.w(r + eps, h) - k.w(r - eps, h)) / (2.0 * eps);
        let an = k.dw_dr(r, h);
        let scale = k.w(0.0, h) / h;
        assert!((fd - an).abs() < 1e-6 * scale, "{name} D={D} r={r}: dW/dr {an} vs finite difference {fd}");
        assert!(an <= 0.0, "{name} D={D}: W increases at r = {r}");
    }
    assert_eq!(k.dw_dr(0.0, h), 0.0, "{name} D={D}: dW/dr at 0");
    // Lattice moments: Σ V W ≈ 1, Σ V (x_j − x_i) W ≈ 0, Σ V ∇W ≈ 0, Σ V (x_j − x_i) ⊗ ∇_i W ≈ I.
    // Tolerances are the lattice quadrature error of the moments at support·h = 3 dx (largest for
    // the cubic spline); a mis-normalised kernel or a wrong derivative is off by tens of percent.
    let dx = 0.1;
    // The usual smoothing lengths: support·h ≈ 3 dx.
    let h = 3.0 / k.support() * dx;
    let n = 10.0;
    let pts = lattice(Vector::<D>::repeat(-n * dx), Vector::<D>::repeat(n * dx), dx);
    let xi = Vector::<D>::repeat(0.5 * dx);
    let vol = dx.powi(D as i32);
    let (mut m0, mut m1, mut g0) = (0.0, Vector::<D>::zeros(), Vector::<D>::zeros());
    let mut g1 = nalgebra::SMatrix::<f64, D, D>::zeros();
    for x in &pts {
        let r = xi - x;
        let d = r.norm();
        m0 += vol * k.w(d, h);
        m1 += (x - xi) * (vol * k.w(d, h));
        let gw = k.grad_w(&r, d, h);
        g0 += gw * vol;
        g1 += (x - xi) * gw.transpose() * vol;
    }
    assert!((m0 - 1.0).abs() < 1e-2, "{name} D={D}: zeroth moment {m0}");
    assert!(m1.norm() < 1e-10, "{name} D={D}: first moment {m1:?}");
    assert!(g0.norm() < 1e-9, "{name} D={D}: Σ V ∇W = {g0:?}");
    let err = (g1 - nalgebra::SMatrix::<f64, D, D>::identity()).norm();
    assert!(err < 3e-2, "{name} D={D}: Σ V (x_j − x_i) ⊗ ∇W − I = {err}");
}

fn all<const D: usize>() {
    check_kernel::<D, _>(&CubicSpline, "cubic");
    check_kernel::<D, _>(&QuinticSpline, "quintic");
    check_kernel::<D, _>(&WendlandC2, "wendland");
    check_kernel::<D, _>(&TruncatedGaussian, "gaussian");
    for name in AnyKernel::NAMES {
        check_kernel::<D, _>(&AnyKernel::from_name(name).unwrap(), name);
    }
}

#[test]
fn kernels_1d() {
    all::<1>();
}

#[test]
fn kernels_2d() {
    all::<2>();
}

#[test]
fn kernels_3d() {
    all::<3>();
}

#[test]
fn unknown_kernel_name_is_a_typed_error() {
    let err = AnyKernel::from_name("spline5").unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("spline5") && msg.contains("quintic"), "{msg}");
}
