//! After an inlet's copies and an outlet's deaths, the search updates the candidate lists of the
//! changed slots only; the neighbours in them must be exactly those of a full search. A laminar step with the
//! plain continuity scheme (lifecycle inlet and outlet, no shifting, so no particle moves after
//! the search) is compared with a brute-force search after every step, from the moment its
//! first particles reach the outlet.

use sphkit_cases::step;

use sphkit::{BruteForce, Kernel, NeighbourList, NeighbourSearch};

#[test]
fn lists_after_spawns_and_deaths_are_those_of_a_full_search() {
    let mut cfg = step::Config::new(100.0);
    (cfg.summation, cfg.regularise) = (false, false);
    cfg.geometry.length = 3.0;
    let mut sim = step::build(&cfg).unwrap();
    // The channel, 3 h long, fills in about 3 h/U: deaths and births from then on.
    sim.run_until(3.5).unwrap();
    let support = Kernel::<2>::support(sim.kernel());
    let (mut births, mut deaths) = (0, 0);
    for step in 0..400 {
        let (next_id, alive) = (sim.particles().next_id(), sim.particles().n_alive() as u64);
        sim.step().unwrap();
        let born = sim.particles().next_id() - next_id;
        births += born;
        deaths += alive + born - sim.particles().n_alive() as u64;
        let mut fresh = NeighbourList::new();
        BruteForce.search(sim.particles(), support, sim.periodic(), &mut fresh).unwrap();
        let p = sim.particles();
        for i in 0..p.len() {
            assert!(sim.neighbours().of(i).eq(fresh.of(i)), "step {step}: slot {i}'s neighbours differ");
        }
    }
    // Births and deaths both happened, so the update was exercised, not bypassed.
    assert!(births > 20 && deaths > 20, "{births} births, {deaths} deaths");
    println!("{births} births and {deaths} deaths in 400 steps");
}
