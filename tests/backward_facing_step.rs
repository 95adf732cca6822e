//! Coarse laminar backward-facing step at Re = 100 (cases/src/step.rs: 10 particles per
//! step height, lifecycle inlet released half a spacing before the step edge, killers 12 h
//! downstream, the relaxed summation scheme): the flow separates at the step, reattaches
//! downstream of it within 10 % of Erturk's (2008) x_r/h = 2.922 (3.138, +7.4 %), and the
//! channel keeps its particles. Both tests read one run.

use sphkit_cases::step;

/// The coarse Re 100 step, run once for both tests: its config, records and x_r/h.
fn run_re_100() -> &'static (step::Config, step::Records, f64) {
    static RUN: std::sync::OnceLock<(step::Config, step::Records, f64)> = std::sync::OnceLock::new();
    RUN.get_or_init(|| {
        let cfg = step::Config::new(100.0);
        let mut sim = step::build(&cfg).unwrap();
        let rec = step::run(&cfg, &mut sim, 0.25, |_| Ok(())).unwrap();
        let xr = rec.wall.reattachment(3).expect("no recirculation behind the step");
        println!("Re 100: x_r/h = {xr:.3} (Erturk {})", step::erturk(100.0).unwrap());
        (cfg, rec, xr)
    })
}

#[test]
fn laminar_step_separates_reattaches_and_keeps_its_particles() {
    let (cfg, rec, xr) = run_re_100();
    let xr = *xr;
    let reference = step::erturk(100.0).unwrap();
    // A recirculation must exist: the near-wall flow right behind the step runs backwards,
    // and it reattaches between one and two step heights either side of Erturk's point.
    let back = rec.wall.profile().iter().filter(|&&(x, u)| x < 0.5 * reference && u < 0.0).count();
    assert!(back > 5, "no backward flow behind the step");
    assert!(xr > 0.5 * reference && xr < 1.5 * reference, "x_r/h = {xr} vs Erturk {reference}");
    // Density that measures particle volume keeps the channel full: with shifting on the
    // continuity density the fluid spread unseen and the channel lost 2.9 % of its adults
    // between 6 and 24 h/U (0.6 % without shifting).
    let count_at = |t: f64| rec.fluid.iter().find(|f| f.0 >= t - 1e-9).expect("sampled").1 as f64;
    let (start, end) = (count_at(6.0), rec.fluid.last().unwrap().1 as f64);
    println!("fluid particles: {start} at 6 h/U, {end} at {} h/U", cfg.t_end);
    assert!((end / start - 1.0).abs() <= 0.005, "fluid particles {start} -> {end}");
}

/// The acceptance bound of issue 5 at the coarse resolution. The reattachment is taken from the
/// near-wall velocity smoothed over the kernel's support; the unsmoothed first sign change came
/// early where the particle noise crosses zero as the backflow fades. With the new-borns in the
/// first column past the step edge, which held the inlet profile 1.5 spacings into the
/// expansion, this read 3.216 (+10.1 %; 3.379 with the relaxed summation).
#[test]
fn laminar_step_reattaches_within_10_percent_of_erturk() {
    let (_, _, xr) = run_re_100();
    let xr = *xr;
    let reference = step::erturk(100.0).unwrap();
    assert!((xr / reference - 1.0).abs() <= 0.10, "x_r/h = {xr} vs Erturk {reference}");
}
