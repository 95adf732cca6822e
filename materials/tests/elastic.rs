//! Jaumann-rate elastic material: moduli, objectivity of the stress rate under rigid rotation,
//! and Hooke's law under pure shear.

use sphkit::{Material, Tensor};
use sphkit_materials::JaumannElastic;

/// Integrates dS/dt = rate(L, S) with classical RK4 for a fixed velocity gradient.
fn integrate<const D: usize>(m: &JaumannElastic, l: &Tensor<D>, s0: Tensor<D>, t: f64, n: usize) -> Tensor<D> {
    let dt = t / n as f64;
    let f = |s: &Tensor<D>| Material::<D>::state_rate(m, l, s);
    let mut s = s0;
    for _ in 0..n {
        let k1 = f(&s);
        let k2 = f(&(s + k1 * (0.5 * dt)));
        let k3 = f(&(s + k2 * (0.5 * dt)));
        let k4 = f(&(s + k3 * dt));
        s += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    s
}

#[test]
fn moduli_from_youngs_modulus_and_poisson_ratio() {
    // validation.md section 5: E = 2e6, ν = 0.3975 → K = 3.252e6, G = 7.156e5, c0 = 57.03.
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975).unwrap();
    assert!((m.bulk_modulus / 3.252e6 - 1.0).abs() < 1e-3, "K = {}", m.bulk_modulus);
    assert!((m.shear_modulus / 7.156e5 - 1.0).abs() < 1e-3, "G = {}", m.shear_modulus);
    assert!((m.c0 - 57.027).abs() < 0.01, "c0 = {}", m.c0);
    assert!(JaumannElastic::new(1000.0, 2.0e6, 0.5).is_err());
    assert!(JaumannElastic::new(1000.0, -1.0, 0.3).is_err());
}

#[test]
fn rigid_rotation_rotates_the_stress_without_changing_its_magnitude() {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3).unwrap();
    let w = 3.0;
    // 2D: L = ω [[0, −1], [1, 0]]; after time t the stress is R S0 Rᵀ with R the rotation by ωt.
    let l = Tensor::<2>::new(0.0, -w, w, 0.0);
    let s0 = Tensor::<2>::new(5.0, 2.0, 2.0, -5.0);
    let t = 0.4;
    let s = integrate(&m, &l, s0, t, 400);
    let (c, sn) = ((w * t).cos(), (w * t).sin());
    let r = Tensor::<2>::new(c, -sn, sn, c);
    let exact = r * s0 * r.transpose();
    assert!((s - exact).norm() < 1e-8 * s0.norm(), "2D: {s} vs {exact}");
    assert!((s.norm() - s0.norm()).abs() < 1e-9 * s0.norm());
    // 3D: rotation about z, a general deviatoric stress.
    let l3 = Tensor::<3>::new(0.0, -w, 0.0, w, 0.0, 0.0, 0.0, 0.0, 0.0);
    let s0 = Tensor::<3>::new(1.0, 2.0, 3.0, 2.0, -4.0, 0.5, 3.0, 0.5, 3.0);
    let s = integrate(&m, &l3, s0, t, 400);
    let r3 = Tensor::<3>::new(c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0);
    let exact = r3 * s0 * r3.transpose();
    assert!((s - exact).norm() < 1e-8 * s0.norm(), "3D: {s} vs {exact}");
}

#[test]
fn pure_shear_follows_hookes_law() {
    // Simple shear rate γ̇ with S0 = 0: over a short time S_xy ≈ G γ̇ t (ε̇_xy = γ̇/2, 2G ε̇_xy).
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3).unwrap();
    let g = 1e-3;
    let l = Tensor::<3>::new(0.0, g, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let t = 1e-2;
    let s = integrate(&m, &l, Tensor::zeros(), t, 100);
    let expected = m.shear_modulus * g * t;
    assert!((s[(0, 1)] / expected - 1.0).abs() < 1e-6, "S_xy = {} vs {expected}", s[(0, 1)]);
    assert!(s.trace().abs() < 1e-12 * expected, "deviatoric stress has a trace");
}
