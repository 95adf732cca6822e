//! Inlet velocity profiles against the check values of validation.md section 2.

use std::f64::consts::PI;

use sphkit::nalgebra::Complex;
use sphkit::Vector;
use sphkit_boundaries::profiles::{self, bessel_j0_j1, Womersley, WomersleyGeometry};

const PIPE: [(f64, f64, [f64; 7]); 4] = [
    (1.0, 0.0, [0.967976, 0.929771, 0.814873, 0.622468, 0.351327, 0.185779, 0.0]),
    (1.0, PI / 2.0, [0.181943, 0.172358, 0.144752, 0.102575, 0.051608, 0.025281, 0.0]),
    (4.7, 0.0, [0.007991, 0.015366, 0.035722, 0.060333, 0.064637, 0.044917, 0.0]),
    (4.7, PI / 2.0, [0.214951, 0.212775, 0.201467, 0.168234, 0.099468, 0.051667, 0.0]),
];
const CHANNEL: [(f64, f64, [f64; 7]); 4] = [
    (1.0, 0.0, [0.854472, 0.821568, 0.722182, 0.554343, 0.314941, 0.167186, 0.0]),
    (1.0, PI / 2.0, [0.357659, 0.340679, 0.291058, 0.212778, 0.112562, 0.057109, 0.0]),
    (4.7, 0.0, [-0.001175, 0.001689, 0.010367, 0.022870, 0.028609, 0.021138, 0.0]),
    (4.7, PI / 2.0, [0.096948, 0.097258, 0.095642, 0.084554, 0.053691, 0.029055, 0.0]),
];
const S: [f64; 7] = [0.0, 0.2, 0.4, 0.6, 0.8, 0.9, 1.0];

fn check(geometry: WomersleyGeometry, table: &[(f64, f64, [f64; 7])], scale: f64) {
    for &(alpha, wt, values) in table {
        // Unit length and viscosity: ω = α².
        let omega = alpha * alpha;
        let w = Womersley::from_pressure_gradient(geometry, 1.0, omega, 0.0, vec![Complex::new(1.0, 0.0)]).unwrap();
        assert!((w.alpha() - alpha).abs() < 1e-12);
        for (s, expected) in S.iter().zip(values) {
            let u = w.velocity(*s, wt / omega) / scale;
            assert!((u - expected).abs() < 2e-6, "{geometry:?} α={alpha} ωt={wt} s={s}: {u} vs {expected}");
        }
    }
}

#[test]
fn womersley_pipe_matches_check_values() {
    check(WomersleyGeometry::Pipe { radius: 1.0 }, &PIPE, 0.25);
}

#[test]
fn womersley_channel_matches_check_values() {
    check(WomersleyGeometry::Channel { half_width: 1.0 }, &CHANNEL, 0.5);
}

#[test]
fn flow_rate_series_round_trips() {
    // Build from a flow-rate series and recover it by integrating the velocity over the section.
    for geometry in [WomersleyGeometry::Pipe { radius: 0.5 }, WomersleyGeometry::Channel { half_width: 0.5 }] {
        let q = vec![Complex::new(0.3, -0.2), Complex::new(0.05, 0.1)];
        let w = Womersley::from_flow_rate(geometry, 3.5e-2, 2.0 * PI / 0.8, 1.0, q.clone()).unwrap();
        for t in [0.0, 0.13, 0.4, 0.71] {
            let exact = 1.0
                + (0..2)
                    .map(|n| (q[n] * Complex::from_polar(1.0, (n + 1) as f64 * 2.0 * PI / 0.8 * t)).re)
                    .sum::<f64>();
            let n = 4000;
            let integral: f64 = (0..n)
                .map(|k| {
                    let s = 0.5 * (k as f64 + 0.5) / n as f64;
                    let ds = 0.5 / n as f64;
                    match geometry {
                        WomersleyGeometry::Pipe { .. } => 2.0 * PI * s * w.velocity(s, t) * ds,
                        WomersleyGeometry::Channel { .. } => 2.0 * w.velocity(s, t) * ds,
                    }
                })
                .sum();
            assert!((w.flow_rate(t) - exact).abs() < 1e-12 * exact.abs().max(1.0), "{geometry:?} t={t}");
            assert!((integral - exact).abs() < 1e-5, "{geometry:?} t={t}: ∫u dA = {integral} vs Q = {exact}");
        }
    }
}

#[test]
fn bessel_series_matches_known_values() {
    let (j0, j1) = bessel_j0_j1(Complex::new(2.404825557695773, 0.0));
    assert!(j0.norm() < 1e-14, "first zero of J0");
    assert!((j1.re - 0.519_147_497_289_466).abs() < 1e-12);
}

#[test]
fn parabolic_profiles_and_oblique_directions() {
    let dir = Vector::<2>::new(1.0, 1.0);
    let f = profiles::parabolic_channel(Vector::<2>::zeros(), dir, 1.0, 2.0).unwrap();
    let across = Vector::<2>::new(-1.0, 1.0).normalize();
    let v = f(&(across * 0.5), 0.0);
    assert!((v.norm() - 1.5).abs() < 1e-12 && (v.normalize() - dir.normalize()).norm() < 1e-12);
    assert_eq!(f(&(across * 1.5), 0.0), Vector::<2>::zeros());
    let pipe = profiles::parabolic_pipe(Vector::<3>::zeros(), Vector::<3>::new(0.0, 0.0, 2.0), 2.0, 1.0).unwrap();
    assert!((pipe(&Vector::<3>::new(1.0, 0.0, 7.0), 0.0)[2] - 0.75).abs() < 1e-12);
    assert!(profiles::parabolic_pipe(Vector::<3>::zeros(), Vector::<3>::zeros(), 1.0, 1.0).is_err());
    assert!(profiles::parabolic_channel(Vector::<2>::zeros(), dir, -1.0, 1.0).is_err());
}
