//! Strategy comparison: the same channel driven by periodic, birth/death planes and lifecycle
//! boundaries; an oblique channel; a Y-bifurcation with two outlets that are not parallel.

#[path = "../examples/cases/channel.rs"]
mod channel;

use channel::{Config, Strategy};

#[test]
fn straight_channel_all_strategies() {
    let cfg = Config::new(16);
    for strategy in [Strategy::Periodic, Strategy::Planes, Strategy::Lifecycle] {
        let (sim, s) = channel::run(&cfg, strategy, 8.0, 5.0, 0.25).unwrap();
        let err = channel::profile_error(&s.profile);
        let last: Vec<_> = s.counts.iter().filter(|c| c.0 >= 4.0).collect();
        let (mn, mx) = last.iter().fold((usize::MAX, 0), |(a, b), c| (a.min(c.1), b.max(c.1)));
        let cap = s.counts.iter().map(|c| c.2).max().unwrap();
        println!(
            "{strategy:?}: profile error {:.2} %, fluid count {mn}..{mx}, capacity {cap}, through wall {}, steps {}",
            100.0 * err,
            s.through_wall,
            sim.step_count()
        );
        let m = &s.mass;
        let (t0, i0, o0) = m[m.len() / 2];
        let (t1, i1, o1) = m[m.len() - 1];
        println!("   mass in {:.4} out {:.4} over t = {t0}..{t1}", i1 - i0, o1 - o0);
        for (j, (n, u)) in s.profile.iter().enumerate() {
            if j % 4 == 0 {
                println!("   n = {n:+.3}: u = {u:.4} (exact {:.4})", channel::analytic(*n));
            }
        }
    }
}
