//! Taylor–Green vortex at Re = 100: the velocity amplitude at t = 1 must be within 5 % of the
//! analytic decay exp(−8π²t/Re) = 0.454 (validation.md section 4).

use sphkit_cases::taylor_green as case;

#[test]
fn taylor_green_decay_re100() {
    let cfg = case::Config::new(40);
    let mut sim = case::build(&cfg).unwrap();
    let a0 = case::amplitude(&sim);
    assert!((a0 - 1.0).abs() < 1e-3, "initial amplitude {a0}");
    sim.run_until(1.0).unwrap();
    let a = case::amplitude(&sim);
    let exact = case::decay(cfg.re, 1.0);
    let err = (a - exact).abs() / exact;
    println!("Taylor-Green t=1: amplitude {a:.5}, exact {exact:.5}, error {:.2} %", 100.0 * err);
    assert!(err < 0.05, "amplitude {a} vs exact {exact}: {:.2} % off", 100.0 * err);
}
