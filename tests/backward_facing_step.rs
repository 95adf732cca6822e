//! Coarse laminar backward-facing step at Re = 100 (examples/cases/step.rs: 10 particles per
//! step height, lifecycle inlet at the step edge, killers 12 h downstream): the flow separates
//! at the step and reattaches within 10 % of Erturk's (2008) x_r/h = 2.922.

#[path = "../examples/cases/step.rs"]
mod step;

#[test]
fn laminar_step_reattaches_where_erturk_says() {
    let cfg = step::Config::new(100.0);
    let mut sim = step::build(&cfg).unwrap();
    let wall = step::run(&cfg, &mut sim, 0.25, |_| Ok(())).unwrap().wall;
    let xr = wall.reattachment().expect("no recirculation behind the step");
    let reference = step::erturk(100.0).unwrap();
    println!("Re 100: x_r/h = {xr:.3} (Erturk {reference})");
    // A recirculation must exist: the near-wall flow right behind the step runs backwards.
    let back = wall.profile().iter().filter(|&&(x, u)| x < 0.5 * reference && u < 0.0).count();
    assert!(back > 5, "no backward flow behind the step");
    assert!((xr / reference - 1.0).abs() <= 0.10, "x_r/h = {xr} vs Erturk {reference}");
}
