//! Coarse laminar backward-facing step at Re = 100 (examples/cases/step.rs: 10 particles per
//! step height, lifecycle inlet at the step edge, killers 12 h downstream, the summation
//! scheme): the flow separates at the step and reattaches within 10 % of Erturk's (2008)
//! x_r/h = 2.922, and the channel keeps its particles.

#[path = "../examples/cases/step.rs"]
mod step;

#[test]
fn laminar_step_reattaches_where_erturk_says() {
    let cfg = step::Config::new(100.0);
    let mut sim = step::build(&cfg).unwrap();
    let rec = step::run(&cfg, &mut sim, 0.25, |_| Ok(())).unwrap();
    let wall = rec.wall;
    let xr = wall.reattachment().expect("no recirculation behind the step");
    let reference = step::erturk(100.0).unwrap();
    println!("Re 100: x_r/h = {xr:.3} (Erturk {reference})");
    // A recirculation must exist: the near-wall flow right behind the step runs backwards.
    let back = wall.profile().iter().filter(|&&(x, u)| x < 0.5 * reference && u < 0.0).count();
    assert!(back > 5, "no backward flow behind the step");
    assert!((xr / reference - 1.0).abs() <= 0.10, "x_r/h = {xr} vs Erturk {reference}");
    // Density that measures particle volume keeps the channel full: with shifting on the
    // continuity density the fluid spread unseen and the channel lost 2.9 % of its adults
    // between 6 and 24 h/U (0.6 % without shifting).
    let count_at = |t: f64| rec.fluid.iter().find(|f| f.0 >= t - 1e-9).expect("sampled").1 as f64;
    let (start, end) = (count_at(6.0), rec.fluid.last().unwrap().1 as f64);
    println!("fluid particles: {start} at 6 h/U, {end} at {} h/U", cfg.t_end);
    assert!((end / start - 1.0).abs() <= 0.005, "fluid particles {start} -> {end}");
}
