//! Coarse cantilever plate (cases/src/plate.rs) with the example's set-up (V_f = 0.01,
//! hourglass control α = 5, no artificial stress): the clamp carries the bending moment, the
//! plate rings at a period within the example's bounds of thin-plate theory already at 6
//! particles across, the period error shrinks as the plate gets more particles across, and the
//! amplitude is the linear theory's.

use sphkit_cases::plate;

/// Relative errors of the period and the amplitude against thin-plate theory.
fn errors(n: usize) -> (f64, f64) {
    let cfg = plate::Config::new(n);
    let (mut sim, m, tip) = plate::build(&cfg).unwrap();
    let theory = plate::theory_period(&m);
    let hist = plate::run(&mut sim, tip, 1.2 * theory, |_| Ok(())).unwrap();
    let period = hist.period().expect("the tip must swing back within 1.2 theory periods");
    let amplitude = cfg.vf * m.c0 * theory / (2.0 * std::f64::consts::PI);
    (period / theory - 1.0, hist.amplitude() / amplitude - 1.0)
}

#[test]
fn coarse_cantilever_rings_at_the_theory_period() {
    let (e4, a4) = errors(4);
    let (e6, a6) = errors(6);
    println!(
        "period error: 4 across {:.2} %, 6 across {:.2} %; amplitude error {:.2} %, {:.2} %",
        100.0 * e4,
        100.0 * e6,
        100.0 * a4,
        100.0 * a6
    );
    // The example's bounds: 5 % in period, 10 % in amplitude.
    assert!(e6.abs() < 0.05, "6 across: period {:.2} % off", 100.0 * e6);
    assert!(a6.abs() < 0.10, "6 across: amplitude {:.2} % off", 100.0 * a6);
    assert!(e6.abs() < e4.abs(), "no convergence: {e4} then {e6}");
}
