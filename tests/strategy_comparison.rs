//! Strategy comparison (issue: boundary strategies). The same straight channel at Poiseuille
//! conditions driven by periodic, birth/death-plane and lifecycle boundaries; an oblique channel;
//! a Y-bifurcation with two outlets that are not parallel.
//!
//! Stated bounds, with the values measured when they were set (16 particles across):
//! * velocity profile over the middle half of the channel within 5 % of u_max of the analytic
//!   parabola (periodic 1.3 %, planes 3.6 %, lifecycle 3.4 %: the inflow strategies carry the
//!   inlet disturbance of a one-layer new-born row);
//! * the three strategies agree with each other within 5 % of u_max;
//! * fluid particle count within 2 % over the last half of the run; mass in equals mass out
//!   within 2 % over the same window;
//! * no fluid particle beyond the first wall layer at any sample, and the store's capacity stops
//!   growing once the channel is full.

use sphkit_cases::bifurcation;
use sphkit_cases::channel;

use channel::{Config, Samples, Strategy};
use sphkit::{LifeStatus, SphError};

const T_END: f64 = 10.0;
const T_HALF: f64 = 5.0;

fn check_run(label: &str, s: &Samples) -> Vec<(f64, f64)> {
    let err = channel::profile_error(&s.profile);
    let late: Vec<_> = s.counts.iter().filter(|c| c.0 >= T_HALF).collect();
    let (mn, mx) = late.iter().fold((usize::MAX, 0), |(a, b), c| (a.min(c.1), b.max(c.1)));
    let mean = late.iter().map(|c| c.1 as f64).sum::<f64>() / late.len() as f64;
    let cap_first = s.counts.iter().filter(|c| c.0 < T_HALF).map(|c| c.2).max().unwrap();
    let cap_last = late.iter().map(|c| c.2).max().unwrap();
    let (_, i0, o0) = *s.mass.iter().find(|m| m.0 >= T_HALF).unwrap();
    let (_, i1, o1) = *s.mass.last().unwrap();
    println!(
        "{label}: profile error {:.2} % of u_max, fluid count {mn}..{mx}, capacity {cap_first} then {cap_last}, mass in {:.4} out {:.4}, through wall {}",
        100.0 * err,
        i1 - i0,
        o1 - o0,
        s.through_wall
    );
    assert!(err < 0.05, "{label}: profile off by {:.2} % of u_max", 100.0 * err);
    assert!((mx - mn) as f64 / mean < 0.02, "{label}: fluid count varies {mn}..{mx}");
    assert_eq!(s.through_wall, 0, "{label}: fluid particles went through a wall");
    assert!(cap_last <= cap_first, "{label}: capacity still grows ({cap_first} → {cap_last})");
    if i1 - i0 > 0.0 {
        let imbalance = ((i1 - i0) - (o1 - o0)).abs() / (i1 - i0);
        assert!(imbalance < 0.02, "{label}: mass in {} vs out {} ({:.2} %)", i1 - i0, o1 - o0, 100.0 * imbalance);
    }
    s.profile.clone()
}

#[test]
fn straight_channel_with_each_strategy() {
    let cfg = Config::new(16);
    let mut profiles = Vec::new();
    for strategy in [Strategy::Periodic, Strategy::Planes, Strategy::Lifecycle] {
        let (_, s) = channel::run(&cfg, strategy, T_END, T_HALF, 0.25, |_, _| Ok(())).unwrap();
        profiles.push((strategy, check_run(&format!("{strategy:?}"), &s)));
    }
    for a in 0..3 {
        for b in a + 1..3 {
            let d = profiles[a].1.iter().zip(&profiles[b].1).map(|(x, y)| (x.1 - y.1).abs()).fold(0.0, f64::max);
            println!("{:?} vs {:?}: {:.2} % of u_max", profiles[a].0, profiles[b].0, 100.0 * d);
            assert!(d < 0.05, "{:?} and {:?} disagree by {:.2} % of u_max", profiles[a].0, profiles[b].0, 100.0 * d);
        }
    }
}

#[test]
fn oblique_lifecycle_channel_delivers_the_same_profile() {
    let aligned = Config::new(16);
    let mut oblique = Config::new(16);
    oblique.angle = 30f64.to_radians();
    let (_, a) = channel::run(&aligned, Strategy::Lifecycle, T_END, T_HALF, 0.25, |_, _| Ok(())).unwrap();
    let (_, o) = channel::run(&oblique, Strategy::Lifecycle, T_END, T_HALF, 0.25, |_, _| Ok(())).unwrap();
    let pa = check_run("lifecycle, aligned", &a);
    let po = check_run("lifecycle, 30° to the x axis", &o);
    let d = pa.iter().zip(&po).map(|(x, y)| (x.1 - y.1).abs()).fold(0.0, f64::max);
    println!("aligned vs oblique: {:.2} % of u_max", 100.0 * d);
    assert!(d < 0.03, "oblique profile differs from the aligned one by {:.2} % of u_max", 100.0 * d);
    // The periodic box is axis-aligned: an oblique channel is refused, not silently wrong.
    assert!(matches!(channel::build(&oblique, Strategy::Periodic), Err(SphError::IncompatibleBoundary { .. })));
}

#[test]
fn y_bifurcation_lifecycle_serves_both_outlets() {
    let n = 16;
    let dx = bifurcation::W / n as f64;
    let (mut sim, stats) = bifurcation::build(n, bifurcation::Outflow::Lifecycle).unwrap();
    let bifurcation::Stats::Lifecycle(stats) = stats else { unreachable!() };
    let mut escaped = 0;
    let mut window_start = None;
    let mut caps = Vec::new();
    for k in 1..=48 {
        sim.run_until(0.25 * k as f64).unwrap();
        let p = sim.particles();
        escaped += p
            .alive_indices()
            .filter(|&i| p.status()[i].is_fluid_like() && !bifurcation::inside(&p.pos()[i], dx))
            .count();
        caps.push(p.len());
        if sim.time() >= 8.0 && window_start.is_none() {
            window_start = Some(stats.lock().unwrap().clone());
        }
    }
    let w0 = window_start.unwrap();
    let w1 = stats.lock().unwrap().clone();
    let mass_in = w1.inlets[0].net_mass() - w0.inlets[0].net_mass();
    let out: Vec<f64> = (0..2).map(|k| w1.outlets[k].total_mass - w0.outlets[k].total_mass).collect();
    println!(
        "bifurcation, lifecycle: mass in {mass_in:.3}, out upper {:.3}, lower {:.3}, escaped {escaped}, deaths {} + {}",
        out[0], out[1], w1.outlets[0].total_count, w1.outlets[1].total_count
    );
    assert_eq!(escaped, 0, "fluid left the vessel");
    for (k, o) in out.iter().enumerate() {
        assert!(*o > 0.2 * mass_in, "outlet {k} gets only {o} of {mass_in}");
    }
    let imbalance = (mass_in - out[0] - out[1]).abs() / mass_in;
    assert!(imbalance < 0.05, "mass in {mass_in} vs out {} ({:.1} %)", out[0] + out[1], 100.0 * imbalance);
    let (cap_mid, cap_end) =
        (caps[caps.len() / 2..].iter().min().unwrap(), caps.iter().skip(caps.len() * 3 / 4).max().unwrap());
    assert!(*cap_end as f64 <= 1.05 * *cap_mid as f64, "capacity still grows: {cap_mid} → {cap_end}");
}

#[test]
fn y_bifurcation_single_death_plane_fails() {
    let n = 16;
    let dx = bifurcation::W / n as f64;
    // Plane at the x of the upper outlet: the lower branch ends before it, so its fluid is never
    // deleted and runs out of the open end of the vessel.
    let (mut sim, _) = bifurcation::build(n, bifurcation::Outflow::DeathPlaneAt(0)).unwrap();
    sim.run_until(9.0).unwrap();
    let p = sim.particles();
    let escaped = p
        .alive_indices()
        .filter(|&i| p.status()[i] == LifeStatus::Adult && !bifurcation::inside(&p.pos()[i], dx))
        .count();
    println!("death plane at the upper outlet: {escaped} fluid particles outside the vessel, never deleted");
    assert!(escaped > 20, "expected fluid to leave the lower branch undeleted, found {escaped}");
    // Plane at the x of the lower outlet: it cuts the upper branch short, deleting fluid inside it.
    let (mut sim, _) = bifurcation::build(n, bifurcation::Outflow::DeathPlaneAt(1)).unwrap();
    sim.run_until(9.0).unwrap();
    let cut = bifurcation::outlet_centre(1)[0];
    // Fluid in the upper branch past the plane's x.
    let beyond = |sim: &sphkit::Simulation<2, sphkit_kernels::QuinticSpline>| {
        let p = sim.particles();
        p.alive_indices()
            .filter(|&i| {
                p.status()[i] == LifeStatus::Adult
                    && p.pos()[i][0] > cut + 2.0 * dx
                    && bifurcation::in_daughter(&p.pos()[i], 0.0, 0.0) == Some(0)
            })
            .count()
    };
    let upper_beyond = beyond(&sim);
    println!("death plane at the lower outlet: {upper_beyond} fluid particles in the upper branch past x = {cut:.3}");
    assert_eq!(upper_beyond, 0, "the upper branch past the plane should have been emptied by deletions");
    // The lifecycle fills the same stretch.
    let (mut sim, _) = bifurcation::build(n, bifurcation::Outflow::Lifecycle).unwrap();
    sim.run_until(9.0).unwrap();
    let filled = beyond(&sim);
    assert!(filled > 20, "lifecycle leaves the upper branch end empty ({filled})");
}

#[test]
fn y_bifurcation_periodic_is_refused() {
    match bifurcation::build(16, bifurcation::Outflow::Periodic) {
        Err(e @ SphError::IncompatibleBoundary { .. }) => {
            println!("{e}");
            assert!(e.to_string().contains("cross-sections"), "{e}");
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("periodic boundary accepted a bifurcation"),
    }
}
