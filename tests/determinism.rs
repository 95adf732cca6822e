//! Results do not depend on the number of threads: each particle sums its own interactions in
//! the sorted order of its neighbour list, so runs with 1 and 2 threads agree bit for bit.

use sphkit_cases::poiseuille;
use sphkit_cases::taylor_green;

fn snapshot<const D: usize, K: sphkit::Kernel<D>>(sim: &sphkit::Simulation<D, K>) -> Vec<(u64, Vec<u64>)> {
    let p = sim.particles();
    let mut out: Vec<(u64, Vec<u64>)> = p
        .alive_indices()
        .map(|i| {
            let bits = p.pos()[i]
                .iter()
                .chain(p.vel()[i].iter())
                .chain([p.rho()[i], p.p()[i]].iter())
                .map(|x| x.to_bits())
                .collect();
            (p.id()[i], bits)
        })
        .collect();
    out.sort();
    out
}

fn with_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap().install(f)
}

#[test]
fn channel_with_walls_is_bitwise_identical_for_1_and_2_threads() {
    let run = || {
        let mut sim = poiseuille::build(&poiseuille::Config::new(20)).unwrap();
        for _ in 0..120 {
            sim.step().unwrap();
        }
        snapshot(&sim)
    };
    let one = with_threads(1, run);
    let two = with_threads(2, run);
    assert_eq!(one.len(), two.len());
    assert!(one == two, "1-thread and 2-thread runs differ");
}

#[test]
fn periodic_vortex_with_shifting_and_diffusion_is_bitwise_identical() {
    let run = || {
        let mut cfg = taylor_green::Config::new(24);
        cfg.delta = Some(0.1);
        let mut sim = taylor_green::build(&cfg).unwrap();
        for _ in 0..80 {
            sim.step().unwrap();
        }
        snapshot(&sim)
    };
    assert!(with_threads(1, run) == with_threads(2, run), "1-thread and 2-thread runs differ");
}
