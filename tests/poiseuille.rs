//! Coarse start-up Poiseuille flow (20 particles across): the profile stays within 2 % of v0 of
//! the series solution at every comparison time and at steady state.
//!
//! Bound: good SPH codes reach 1–2 % of v0 with 20–40 particles across (validation.md section 1);
//! sphkit measures 0.41 % at 20 across (0.99 % with the Morris denominator's old `0.01 h̄²`,
//! `terms::morris_viscosity`). A viscosity off by 10 % would leave the steady profile 10 % off,
//! a missing no-slip condition far more.

use sphkit_cases::poiseuille as case;

#[test]
fn poiseuille_startup_20_across() {
    let cfg = case::Config::new(20);
    let results = case::run(&cfg, |_, _| Ok(())).unwrap();
    assert_eq!(results.len(), 5);
    for c in &results {
        println!("t = {:>8}: max error {:.3} % of v0", c.t, 100.0 * c.error);
        assert!(c.error < 0.02, "t = {}: max error {:.3} % of v0", c.t, 100.0 * c.error);
    }
    // The flow did start up: the steady centreline is reached within the bound too.
    let steady = results.last().unwrap();
    let centre = steady.profile[steady.profile.len() / 2].1;
    assert!((centre / case::V0 - 1.0).abs() < 0.03, "steady centreline {centre}");
}

/// The per-pair wall no-slip ([`sphkit::WallViscosity::PerPair`]): each fluid particle sees the
/// wall move as its own mirror image. At 20 across it measures 0.40 % of v0 at steady state
/// (0.41 % with the extrapolated wall velocity; 0.42 % and 0.99 % with the Morris
/// denominator's old regularisation, which the per-pair form had hidden).
#[test]
fn poiseuille_per_pair_wall_20_across() {
    let mut cfg = case::Config::new(20);
    cfg.wall_viscosity = sphkit::WallViscosity::PerPair;
    let results = case::run(&cfg, |_, _| Ok(())).unwrap();
    for c in &results {
        println!("t = {:>8}: max error {:.3} % of v0", c.t, 100.0 * c.error);
        assert!(c.error < 0.007, "t = {}: max error {:.3} % of v0", c.t, 100.0 * c.error);
    }
}

/// Kernel-independent viscous accuracy: steady Poiseuille at 24 across within 1 % of v0 for
/// every built-in kernel at its documented smoothing length. With the old regularisation of
/// the Morris denominator (`0.01 h̄²`) Wendland C2 gave 1.86 % and the Gaussian 1.12 %: the
/// viscosity came out 1.5 % low; without it 0.30 % (quintic), 0.58 % (Wendland C2), 0.70 %
/// (cubic), 0.43 % (Gaussian) on the example's run.
#[test]
fn steady_poiseuille_every_kernel_24_across() {
    for kernel in sphkit_kernels::AnyKernel::ALL {
        let mut cfg = case::Config::new(24);
        cfg.kernel = kernel;
        cfg.h_factor = kernel.h_factor();
        let mut sim = case::build(&cfg).unwrap();
        sim.run_until(cfg.t_steady).unwrap();
        let err = case::max_error(&case::profile(&sim, cfg.n_across), f64::INFINITY);
        println!("{kernel:?} at h = {} dx: steady error {:.3} % of v0", cfg.h_factor, 100.0 * err);
        assert!(err < 0.01, "{kernel:?}: steady error {:.3} % of v0", 100.0 * err);
    }
}
