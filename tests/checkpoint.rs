//! Checkpoints: a run stopped, written to disk and restored into a freshly built simulation goes
//! on bitwise as the run that never stopped, in the cases whose state is richest (the 3D carotid
//! with its lifecycle inlet, outlets and Shepard filter; the laminar step with the relaxed
//! summation density and shifting; the step with an elastic steel wall, whose particles carry
//! stress); a checkpoint of another set-up, another dimension or no checkpoint at all is refused.

use sphkit_cases::carotid;
use sphkit_cases::step;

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
    out.push(p.carries_stress() as u64);
    for i in p.alive_indices() {
        out.push(p.id()[i]);
        out.push(p.status()[i].code() as u64);
        out.extend(p.pos()[i].iter().chain(p.vel()[i].iter()).chain(p.acc()[i].iter()).map(|x| x.to_bits()));
        out.extend([p.rho()[i], p.p()[i]].iter().map(|x| x.to_bits()));
        // A fluid-only store carries no stresses (the slice is empty).
        out.extend(p.stress().get(i).into_iter().flat_map(|s| s.iter()).map(|x| x.to_bits()));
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
    cfg2.wall_viscosity = sphkit::WallViscosity::PerPair;
    let mut other = step::build(&cfg2).unwrap();
    let e = other.restore_checkpoint::<()>(&path).unwrap_err();
    assert!(matches!(&e, SphError::Checkpoint { reason, .. } if reason.contains("solver parameters")), "{e}");
    // An optional term with another parameter (the shifting's anti-clumping term).
    let mut cfg3 = step::Config::new(100.0);
    cfg3.shifting.r = 0.2;
    let mut other = step::build(&cfg3).unwrap();
    let e = other.restore_checkpoint::<()>(&path).unwrap_err();
    assert!(matches!(&e, SphError::Checkpoint { reason, .. } if reason.contains("optional terms")), "{e}");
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

/// A 2D lifecycle channel `n` particles across, its inlet at `speed`, started empty.
fn channel(n: usize, speed: f64) -> Simulation<2, sphkit_kernels::WendlandC2> {
    use sphkit::geometry::lattice;
    use sphkit::{LifeStatus, ParticleInit, Particles, SimulationBuilder, Vector};
    use sphkit_boundaries::{profiles, Inlet, Lifecycle, Outlet};
    let dx = 1.0 / n as f64;
    let (h, m) = (1.3 * dx, dx * dx);
    let h_m = Lifecycle::<2>::mother_h_for_spacing(dx, dx, 2.0);
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::new(-3.0 * dx, -3.0 * dx), Vector::<2>::new(2.0 + 3.0 * dx, 1.0 + 3.0 * dx), dx) {
        if x[1] < 0.0 || x[1] > 1.0 {
            inits.push(ParticleInit::new(x, m, 1.0, h).with_status(LifeStatus::Wall));
        } else if x[0] < 0.0 {
            inits.push(ParticleInit::new(x, m, 1.0, h_m).with_status(LifeStatus::Mother).with_group(0));
        } else if x[0] < dx {
            inits.push(ParticleInit::new(x, m, 1.0, h).with_status(LifeStatus::NewBorn).with_group(0));
        } else if x[0] >= 2.0 && x[0] < 2.0 + dx {
            inits.push(ParticleInit::new(x, m, 1.0, 0.3 * dx).with_status(LifeStatus::Killer).with_group(1));
        }
    }
    let inlet = Inlet::new("inlet", profiles::uniform(Vector::<2>::new(speed, 0.0)), 1.0);
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), sphkit_kernels::WendlandC2)
        .material(sphkit_materials::NewtonianFluid::new(1.0, 10.0, 0.01).unwrap())
        .boundary(Lifecycle::new().inlet(0, inlet).outlet(1, Outlet::new("outlet")))
        .build()
        .unwrap()
}

fn refusal(sim: &mut Simulation<2, impl Kernel<2>>, path: &std::path::Path) -> String {
    match sim.restore_checkpoint::<()>(path) {
        Err(SphError::Checkpoint { reason, .. }) => reason,
        other => panic!("expected a Checkpoint error, got {:?}", other.err()),
    }
}

/// A flipped bit, a truncated file, a channel of another width and an inlet of another speed:
/// each used to restore without complaint (the flipped bit moved a particle from y = 0.114 to
/// y = 1.83); each is refused, saying which.
#[test]
fn corrupt_truncated_and_foreign_checkpoints_are_refused_saying_which() {
    let mut sim = channel(8, 1.0);
    sim.run_until(0.1).unwrap();
    let path = tmp("channel8.ck");
    sim.write_checkpoint(&path, &()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let bad = tmp("channel8-bad.ck");

    // Every byte of the body, one bit each (a sample of them, the file is long).
    for k in (28..bytes.len()).step_by(bytes.len() / 50 + 1) {
        let mut flipped = bytes.clone();
        flipped[k] ^= 1 << (k % 8);
        std::fs::write(&bad, &flipped).unwrap();
        let why = refusal(&mut channel(8, 1.0), &bad);
        assert!(why.contains("checksum"), "byte {k}: {why}");
    }
    for keep in [bytes.len() - 1, bytes.len() / 2, 20, 3] {
        std::fs::write(&bad, &bytes[..keep]).unwrap();
        let why = refusal(&mut channel(8, 1.0), &bad);
        assert!(why.contains("truncated"), "{keep} bytes: {why}");
    }
    let why = refusal(&mut channel(10, 1.0), &path);
    assert!(why.contains("other particles") && why.contains("geometry"), "{why}");
    let why = refusal(&mut channel(8, 1.5), &path);
    assert!(why.contains("inlet `inlet` is set up differently"), "{why}");
    // The same set-up restores, and goes on.
    let mut same = channel(8, 1.0);
    same.restore_checkpoint::<()>(&path).unwrap();
    same.run_until(0.15).unwrap();
}

/// A channel at rest, started by a body force: small enough to sample many times.
fn small_channel() -> Simulation<2, sphkit_kernels::QuinticSpline> {
    use sphkit::{LifeStatus, ParticleInit, Particles, SimulationBuilder, SolverParams, Vector};
    let dx = 0.1;
    let v = Vector::<2>::new;
    let fluid = sphkit::geometry::lattice(v(0.0, 0.0), v(1.2, 1.0), dx)
        .into_iter()
        .map(|x| ParticleInit::new(x, dx * dx, 1.0, dx));
    let walls = sphkit::geometry::lattice(v(0.0, -0.3), v(1.2, 0.0), dx)
        .into_iter()
        .chain(sphkit::geometry::lattice(v(0.0, 1.0), v(1.2, 1.3), dx))
        .map(|x| ParticleInit::new(x, dx * dx, 1.0, dx).with_status(LifeStatus::Wall));
    SimulationBuilder::new(Particles::from_inits(fluid.chain(walls)).unwrap(), sphkit_kernels::QuinticSpline)
        .material(sphkit_materials::NewtonianFluid::new(1.0, 10.0, 0.1).unwrap())
        .boundary(sphkit_boundaries::Periodic::along(0, 0.0, 1.2).unwrap())
        .params(SolverParams { body_force: v(1.0, 0.0), ..Default::default() })
        .build()
        .unwrap()
}

#[test]
fn a_sampled_run_stopped_and_resumed_ends_as_the_run_that_never_stopped() {
    // The state: each sample's time and mean velocity.
    let sample = |sim: &Simulation<2, _>, k: usize, s: &mut Vec<(usize, f64, f64)>| {
        let p = sim.particles();
        let u = p.alive_indices().map(|i| p.vel()[i][0]).sum::<f64>() / p.n_alive() as f64;
        s.push((k, sim.time(), u));
        Ok(())
    };
    let mut straight = small_channel();
    let mut all = Vec::new();
    straight.run_sampled(0.02, 6, &sphkit::Resume::default(), &mut all, sample).unwrap();
    // Stopped after four samples (a checkpoint every two), then resumed in a fresh build.
    let path = tmp("sampled.ck");
    let resume = sphkit::Resume { path: Some(path.clone()), every: 2, restart: None, key: "a".into() };
    let mut first = small_channel();
    let mut part = Vec::new();
    first.run_sampled(0.02, 4, &resume, &mut part, sample).unwrap();
    let mut again = small_channel();
    let mut rest = Vec::new();
    let go_on = sphkit::Resume { path: None, every: 0, restart: Some(path.clone()), key: "a".into() };
    again.run_sampled(0.02, 6, &go_on, &mut rest, sample).unwrap();
    assert_eq!(fingerprint(&again), fingerprint(&straight));
    assert_eq!(rest.len(), 6);
    for (a, b) in rest.iter().zip(&all) {
        assert_eq!((a.0, a.1.to_bits(), a.2.to_bits()), (b.0, b.1.to_bits(), b.2.to_bits()));
    }
    // Another key, or fewer samples than the checkpoint has done, is refused.
    let other = sphkit::Resume { key: "b".into(), ..go_on.clone() };
    assert!(matches!(
        small_channel().run_sampled(0.02, 6, &other, &mut Vec::new(), sample),
        Err(SphError::Checkpoint { .. })
    ));
    assert!(matches!(
        small_channel().run_sampled(0.02, 3, &go_on, &mut Vec::new(), sample),
        Err(SphError::Checkpoint { .. })
    ));
    let no_every = sphkit::Resume { path: Some(path), every: 0, restart: None, key: "a".into() };
    assert!(matches!(
        small_channel().run_sampled(0.02, 6, &no_every, &mut Vec::new(), sample),
        Err(SphError::InvalidParameter { .. })
    ));
}

/// A 2D channel full of Poiseuille flow with a Windkessel outlet, whose capacitor and filtered
/// flow are state a checkpoint must carry.
fn windkessel_channel() -> Simulation<2, sphkit_kernels::QuinticSpline> {
    use sphkit::{Particles, SimulationBuilder, Vector};
    use sphkit_boundaries::{profiles, Inlet, Lifecycle, Outlet, Windkessel};
    use sphkit_geometry::{Channel, Resolution};
    use sphkit_kernels::QuinticSpline;
    let dx = 1.0 / 12.0;
    let res = Resolution::<2>::new(dx, dx, 1.0).unwrap();
    let channel = Channel::new(Vector::<2>::zeros(), Vector::<2>::x(), 1.5, 1.0).unwrap();
    let velocity = profiles::parabolic_channel(channel.start(), Vector::<2>::x(), 0.5, 1.0).unwrap();
    let mut particles: Vec<_> = channel.walls(dx, 3, 3.0 * dx).unwrap().iter().map(|s| res.wall(s.pos)).collect();
    particles.extend(channel.inlet(dx).unwrap().inlet(&res, 0, &QuinticSpline, &velocity));
    particles.extend(channel.outlet(dx).unwrap().outlet(&res, 1));
    particles
        .extend(channel.fluid(dx, dx, 1.5).unwrap().into_iter().map(|x| res.fluid(x).with_velocity(velocity(&x, 0.0))));
    let rcr = Windkessel::new(0.5, 0.2, 2.0, 0.0).unwrap().with_flow_filter(0.05).unwrap();
    let lifecycle =
        Lifecycle::new().inlet(0, Inlet::new("inlet", velocity, 1.0)).outlet(1, Outlet::new("outlet").with_model(rcr));
    SimulationBuilder::new(Particles::from_inits(particles).unwrap(), QuinticSpline)
        .material(sphkit_materials::NewtonianFluid::new(1.0, 10.0, 0.1).unwrap())
        .boundary(lifecycle)
        .build()
        .unwrap()
}

#[test]
fn windkessel_outlet_goes_on_bitwise() {
    let sim = stop_and_go("windkessel", windkessel_channel, 150);
    let p = sim.particles();
    let dying: Vec<f64> =
        p.alive_indices().filter(|&i| p.status()[i] == sphkit::LifeStatus::Dying).map(|i| p.p()[i]).collect();
    assert!(
        !dying.is_empty() && dying.iter().all(|&x| x > 0.0),
        "the Windkessel's pressure was not exercised: {dying:?}"
    );
}
