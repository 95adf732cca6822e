//! Coarse Womersley channel (cases/src/womersley.rs), four cycles, at α = 4.7 (the paper's
//! carotid value; 20 across, since at 16 across the centreline amplitude is 6.8 % of the peak
//! too large) and α = 1 (20 across: at 16 across, since the Morris term lost its `0.01 h̄²`
//! regularisation, the profile error is 11.4 % of the peak, and that coarse channel answers
//! out of proportion to the viscous weights: 10.6 % with `ε = 1e-6`, 7.7 % with 0.001, 4.6 %
//! with 0.003, 3.6 % with 0.01; at 20 across 3.6 %): driven only by the lifecycle inlet with the analytic
//! profile, the middle of the channel carries the analytic profile at ωt = 0 and π/2 and the
//! centreline oscillation within 5 % of the peak velocity. Without the background pressure the
//! α = 4.7 channel lagged its inlet (voids opened behind it while the flow decelerated) and
//! missed by 14 % of the peak.

use sphkit_cases::womersley;

fn check(alpha: f64, n_across: usize) {
    let out = womersley::run(
        &womersley::Config { shape: womersley::Shape::Channel, n_across, alpha, cycles: 4, summation: None },
        |_| {},
    )
    .unwrap();
    let amp_err = (out.amplitude.0 - out.amplitude.1).abs() / out.u_peak;
    println!(
        "alpha {alpha}: profile error {:.2} % of the peak, centreline amplitude {:.4} vs {:.4} ({:.2} %)",
        100.0 * out.profile_error,
        out.amplitude.0,
        out.amplitude.1,
        100.0 * amp_err
    );
    assert!(out.min_inlet > 0.0);
    assert!(out.profile_error <= 0.05, "alpha {alpha}: profile error {:.2} % of the peak", 100.0 * out.profile_error);
    assert!(amp_err <= 0.05, "alpha {alpha}: centreline amplitude error {:.2} % of the peak", 100.0 * amp_err);
}

#[test]
fn womersley_alpha_4_7_through_the_lifecycle_inlet() {
    check(4.7, 20);
}

#[test]
fn womersley_alpha_1_through_the_lifecycle_inlet() {
    check(1.0, 20);
}
