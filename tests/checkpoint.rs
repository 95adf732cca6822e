//! Checkpoints: a run stopped, written to disk and restored into a freshly built simulation goes
//! on bitwise as the run that never stopped, in the cases whose state is richest (the 3D carotid
//! with its lifecycle inlet, outlets and Shepard filter; the laminar step with the relaxed
//! summation density and shifting; the step with an elastic steel wall, whose particles carry
//! stress); a checkpoint of another set-up, another dimension or no checkpoint at all is refused.

#[path = "../examples/cases/carotid.rs"]
mod carotid;
#[path = "../examples/cases/step.rs"]
mod step;

use sphkit::{Kernel, Simulation, SphError};

/// What the caller keeps beside the simulation: here a step count and a few samples.
type User = (u64, Vec<f64>);

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sphkit-checkpoint-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Every per-particle value as bits, in slot order.
fn fingerprint<const D: usize>(sim: &Simulation<D, impl Kernel<D>>) -> Vec<u64> {
    let p = sim.particles();
    let mut out = vec![sim.time().to_bits(), sim.dt().to_bits(), sim.step_count(), p.len() as u64, p.next_id()];
    for i in p.alive_indices() {
        out.push(p.id()[i]);
        out.push(p.status()[i].code() as u64);
        out.extend(p.pos()[i].iter().chain(p.vel()[i].iter()).chain(p.acc()[i].iter()).map(|x| x.to_bits()));
        out.extend([p.rho()[i], p.p()[i]].iter().map(|x| x.to_bits()));
        out.extend(p.stress()[i].iter().map(|x| x.to_bits()));
    }
    out
}

/// Runs `2 n` steps straight, and `n` steps, a checkpoint, a restore into a fresh build and `n`
/// more; both must agree bit for bit.
fn stop_and_go<const D: usize, K: Kernel<D>>(
    name: &str,
    build: impl Fn() -> Simulation<D, K>,
    n: usize,
) -> Simulation<D, K> {
    let mut straight = build();
    for _ in 0..2 * n {
        straight.step().unwrap();
    }
    let mut first = build();
    for _ in 0..n {
        first.step().unwrap();
    }
    let path = tmp(&format!("{name}.ck"));
    let samples = vec![first.time(), 1.0 / 3.0];
    first.write_checkpoint(&path, &(first.step_count(), samples.clone())).unwrap();
    drop(first);
    let mut second = build();
    let user: User = second.restore_checkpoint(&path).unwrap();
    assert_eq!(user, (n as u64, samples), "{name}: the caller's state came back changed");
    for _ in 0..n {
        second.step().unwrap();
    }
    assert_eq!(fingerprint(&straight), fingerprint(&second), "{name}: the restored run differs");
    second
}

#[test]
fn carotid_goes_on_bitwise_with_its_flow_counters() {
    let cfg = carotid::Config::new();
    let counters = std::cell::RefCell::new(Vec::new());
    let build = || {
        let (sim, stats, _) = carotid::build(&cfg).unwrap();
        counters.borrow_mut().push(stats);
        sim
    };
    // 60 steps each side: across Shepard filters (every 20) and re-sorts of the store (every 25).
    let sim = stop_and_go("carotid", build, 60);
    let stats = counters.borrow();
    let (straight, restored) = (stats[0].lock().unwrap().clone(), stats[2].lock().unwrap().clone());
    assert_eq!(straight, restored, "flow counters differ");
    // Blood was born on both sides of the stop, so the lifecycle's records were exercised.
    assert!(restored.inlets[0].total_count > 0 && sim.step_count() == 120);
}

#[test]
fn laminar_step_goes_on_bitwise() {
    let cfg = step::Config::new(100.0);
    stop_and_go("step", || step::build(&cfg).unwrap(), 80);
}

#[test]
fn elastic_wall_step_goes_on_bitwise() {
    let mut cfg = step::Config::paper();
    cfg.elastic = Some(step::ElasticWall::paper_steel());
    let sim = stop_and_go("elastic", || step::build(&cfg).unwrap(), 40);
    let p = sim.particles();
    let stressed = p.alive_indices().filter(|&i| p.stress()[i].norm() > 0.0).count();
    assert!(stressed > 0, "no particle carries stress: the solid's state was not exercised");
}

#[test]
fn checkpoint_of_another_set_up_is_refused() {
    let cfg = step::Config::new(100.0);
    let mut sim = step::build(&cfg).unwrap();
    sim.step().unwrap();
    let path = tmp("re100.ck");
    sim.write_checkpoint(&path, &()).unwrap();
    let before = fingerprint(&sim);

    // Another viscosity: the materials differ.
    let mut other = step::build(&step::Config::new(200.0)).unwrap();
    let e = other.restore_checkpoint::<()>(&path).unwrap_err();
    assert!(matches!(&e, SphError::Checkpoint { reason, .. } if reason.contains("materials")), "{e}");
    // Another solver parameter.
    let mut cfg2 = step::Config::new(100.0);
    cfg2.summation_relaxation = 0.2;
    let mut other = step::build(&cfg2).unwrap();
    let e = other.restore_checkpoint::<()>(&path).unwrap_err();
    assert!(matches!(&e, SphError::Checkpoint { reason, .. } if reason.contains("solver parameters")), "{e}");
    // Another dimension.
    let (mut vessel, _, _) = carotid::build(&carotid::Config::new()).unwrap();
    let e = vessel.restore_checkpoint::<()>(&path).unwrap_err();
    assert!(matches!(&e, SphError::Checkpoint { reason, .. } if reason.contains("2D")), "{e}");
    // The caller's state of another type.
    let mut same = step::build(&cfg).unwrap();
    let e = same.restore_checkpoint::<(u64, Vec<f64>)>(&path).unwrap_err();
    assert!(matches!(e, SphError::Checkpoint { .. }), "{e}");
    // Not a checkpoint, and a truncated one.
    let junk = tmp("junk.ck");
    std::fs::write(&junk, b"SPHKITCK but not really").unwrap();
    assert!(matches!(same.restore_checkpoint::<()>(&junk), Err(SphError::Checkpoint { .. })));
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&junk, &bytes[..bytes.len() / 2]).unwrap();
    assert!(matches!(same.restore_checkpoint::<()>(&junk), Err(SphError::Checkpoint { .. })));
    std::fs::write(&junk, b"hello").unwrap();
    assert!(matches!(same.restore_checkpoint::<()>(&junk), Err(SphError::Checkpoint { .. })));
    // A refused restore leaves the simulation as it was.
    assert_eq!(fingerprint(&sim), before);
    let fresh = fingerprint(&step::build(&cfg).unwrap());
    assert_eq!(fingerprint(&same), fresh, "a refused restore changed the simulation");
}
