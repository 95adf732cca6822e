//! A lifecycle inlet whose prescribed flow turns back over the cycle (`Inlet::reversible`),
//! into a 2D channel that ends in a reversible outlet at a fixed pressure: the channel's
//! Womersley profile for `Q(t) = Q0 + Q1 cos ωt` with `Q1 = 2 Q0`, so that for a third of each
//! period the fluid flows back out through the inlet. Checked: fluid goes back out through the
//! inlet and back in through the outlet, every particle created or deleted is in the counters,
//! the flow rate at mid-length follows the prescribed one (5 % of its amplitude, 10°), the
//! fluid between inlet and outlet keeps its particle count from one period to the next, no two
//! particles pair up, none goes through the walls.
//!
//! Width 1, length 2, 16 particles across, ν = 0.1, ρ0 = 1, c0 = 20, δ = 0.1, period 4
//! (α = 1.98), Q0 = 0.2, Q1 = 0.4 (peak centreline velocity about 1), outlet at P0 = 2.5
//! (the fluid is never in tension); the fluid starts with the profile of t = 0 at the density
//! of P0.
//!
//! Measured (`cargo test --release --test reversing_inlet -- --nocapture`): over the second
//! period the flow at mid-length has the mean 0.1967 (0.2 prescribed) and the first harmonic
//! 0.4010 (0.4000, +0.26 %) at −0.6°; 490 births and 88 new-borns back out through the inlet,
//! 92 particles back in through the outlet; 478 and 476 adults after one and two periods;
//! closest pair 0.589 spacings. Rejoining adults at their own place on the plane of the starts
//! (not at the nearest free start) had put two new-borns a tenth of a spacing apart, both copied
//! at every turn: 21 % more births than the flow, +11.6 % on the amplitude.

use sphkit::nalgebra::Complex;
use sphkit::{DensityDiffusion, LifeStatus, ParticleInit, Particles, Section, Simulation, SimulationBuilder, Vector};
use sphkit_boundaries::profiles::{self, Womersley, WomersleyGeometry};
use sphkit_boundaries::{Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_geometry::{Channel, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

const LENGTH: f64 = 2.0;
const NU: f64 = 0.1;
const PERIOD: f64 = 4.0;
const Q0: f64 = 0.2;
const Q1: f64 = 0.4;
const DX: f64 = 1.0 / 16.0;
const P0: f64 = 2.5;
const C0: f64 = 20.0;

fn omega() -> f64 {
    2.0 * std::f64::consts::PI / PERIOD
}

fn exact() -> Womersley {
    let geometry = WomersleyGeometry::Channel { half_width: 0.5 };
    Womersley::from_flow_rate(geometry, NU, omega(), Q0, vec![Complex::new(Q1, 0.0)]).unwrap()
}

fn build(reversible: bool) -> sphkit::Result<(Simulation<2, QuinticSpline>, Arc<Mutex<LifecycleStats>>)> {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let womersley = exact();
    let profile = womersley.clone().into_velocity_fn(channel.start(), dir).unwrap();
    let rho = 1.0 + P0 / (C0 * C0);
    let at_p0 = |mut init: ParticleInit<2>| {
        if init.status != LifeStatus::Wall {
            init.rho = rho;
        }
        init
    };
    let mut particles: Vec<_> = channel.walls(DX, 3, 5.0 * DX).unwrap().iter().map(|s| res.wall(s.pos)).collect();
    particles.extend(channel.inlet(DX).unwrap().inlet(&res, 0, &QuinticSpline, &profile).into_iter().map(at_p0));
    let outlet = channel.outlet(DX).unwrap();
    particles.extend(outlet.outlet(&res, 1));
    let fluid = channel.fluid(DX, DX, LENGTH).unwrap();
    particles.extend(fluid.into_iter().map(|x| at_p0(res.fluid(x).with_velocity(profile(&x, 0.0)))));
    // Two rows of the outlet's zone past its killers.
    for k in 0..2 {
        for x in outlet.section() {
            let x = x + dir * ((k as f64 + 0.5) * DX);
            particles.push(at_p0(res.fluid(x).with_status(LifeStatus::Dying).with_group(1)));
        }
    }
    let inlet = Inlet::new("inlet", profiles::custom(move |x, t| profile(x, t)), 1.0).with_spacing(DX);
    let inlet = if reversible { inlet.reversible(dir) } else { inlet };
    let lifecycle = Lifecycle::new().inlet(0, inlet).outlet(1, Outlet::new("outlet").with_pressure(P0).reversible(dir));
    let stats = lifecycle.stats();
    let sim = SimulationBuilder::new(Particles::from_inits(particles)?, QuinticSpline)
        .material(NewtonianFluid::new(1.0, C0, NU)?)
        .boundary(lifecycle)
        .term(DensityDiffusion { delta: 0.1 })
        .build()?;
    Ok((sim, stats))
}

fn closest_pair(sim: &Simulation<2, QuinticSpline>) -> f64 {
    let p = sim.particles();
    let fluid: Vec<Vector<2>> =
        p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.pos()[i]).collect();
    let mut best = f64::INFINITY;
    for (k, a) in fluid.iter().enumerate() {
        for b in &fluid[k + 1..] {
            best = best.min((a - b).norm());
        }
    }
    best
}

fn adults(sim: &Simulation<2, QuinticSpline>) -> usize {
    sim.particles().count_status(LifeStatus::Adult)
}

fn harmonic(samples: &[(f64, f64)]) -> (f64, Complex<f64>) {
    let n = samples.len() as f64;
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / n;
    (mean, samples.iter().map(|&(t, q)| Complex::from_polar(2.0 * q / n, -omega() * t)).sum())
}

#[test]
fn fluid_flows_back_out_through_a_reversible_inlet() {
    let (mut sim, stats) = build(true).unwrap();
    let womersley = exact();
    let mass = |sim: &Simulation<2, QuinticSpline>| {
        let p = sim.particles();
        p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.mass()[i]).sum::<f64>()
    };
    let mass0 = mass(&sim);
    let mid = Section::new(Vector::<2>::new(0.5 * LENGTH, 0.0), Vector::<2>::x(), 0.5 + DX).unwrap();
    let samples = 32;
    let (mut measured, mut prescribed) = (Vec::new(), Vec::new());
    let mut closest = f64::INFINITY;
    let mut counts = vec![adults(&sim)];
    for k in 1..=2 * samples {
        let t = PERIOD * k as f64 / samples as f64;
        sim.run_until(t).unwrap();
        closest = closest.min(closest_pair(&sim));
        if k % samples == 0 {
            counts.push(adults(&sim));
        }
        if k > samples {
            measured.push((t, sim.flux(&mid)));
            prescribed.push((t, womersley.flow_rate(t)));
        }
    }
    let ((q0, q), (q0_exact, q_exact)) = (harmonic(&measured), harmonic(&prescribed));
    let s = stats.lock().unwrap().clone();
    let left = sim.fluid_outside(|x| x[1].abs() < 0.5 + 0.5 * DX);
    let phase = (q.arg() - q_exact.arg()).to_degrees();
    let amplitude = q.norm() / q_exact.norm() - 1.0;
    eprintln!(
        "flow at mid-length over the second period: mean {q0:.4} (prescribed {q0_exact:.4}), first harmonic {:.4} \
         ({:.4}, {:+.2} %), phase {phase:+.1}°",
        q.norm(),
        q_exact.norm(),
        100.0 * amplitude
    );
    let (inlet, outlet) = (s.inlets[0], s.outlets[0]);
    eprintln!(
        "inlet: {} born, {} back out; outlet: {} turned dying, {} deleted, {} came back in; adults at t = 0, 4, 8: \
         {counts:?}; closest pair {:.3} dx; {left} through the walls",
        inlet.total_count,
        inlet.backflow_count,
        outlet.total_dying,
        outlet.total_count,
        outlet.backflow_count,
        closest / DX
    );
    assert_eq!(left, 0, "fluid through the walls");
    let created = inlet.net_mass() - outlet.net_mass();
    assert!((mass(&sim) - mass0 - created).abs() < 1e-9 * mass0, "mass {} against {mass0} + {created}", mass(&sim));
    assert!(inlet.backflow_count > 16 && outlet.backflow_count > 16, "{inlet:?} {outlet:?}");
    let (a, b) = (counts[1] as f64, counts[2] as f64);
    assert!((b / a - 1.0).abs() < 0.02, "adults {a} after one period, {b} after two");
    assert!(closest > 0.4 * DX, "two particles {:.3} dx apart", closest / DX);
    assert!(amplitude.abs() < 0.05, "flow amplitude {:.2} % off the prescribed", 100.0 * amplitude);
    assert!(phase.abs() < 10.0, "flow {phase:.1}° off the prescribed phase");
    assert!((q0 - q0_exact).abs() < 0.05 * q_exact.norm(), "mean flow {q0} against {q0_exact}");
}

#[test]
fn a_one_way_inlet_still_refuses_a_flow_that_starts_backwards() {
    // The profile runs back at t = 0 when shifted by half a period; built through the same
    // set-up with Q(t) of the opposite sign is simplest: reuse `build` on a reversed inlet.
    let e = build_backwards(false).err().expect("refused").to_string();
    assert!(e.contains("move towards its mothers"), "{e}");
    assert!(build_backwards(true).is_ok());
}

fn build_backwards(reversible: bool) -> sphkit::Result<Simulation<2, QuinticSpline>> {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let back = profiles::uniform(-dir * 0.1);
    let mut particles: Vec<_> = channel.inlet(DX).unwrap().inlet(&res, 0, &QuinticSpline, &back);
    particles.extend(channel.fluid(DX, DX, LENGTH).unwrap().into_iter().map(|x| res.fluid(x)));
    let inlet = Inlet::new("inlet", back, 1.0);
    let inlet = if reversible { inlet.reversible(dir) } else { inlet };
    SimulationBuilder::new(Particles::from_inits(particles)?, QuinticSpline)
        .material(NewtonianFluid::new(1.0, C0, NU)?)
        .boundary(Lifecycle::new().inlet(0, inlet))
        .build()
}

/// Every particle's id, status, position, velocity, density and start as bits, with the time
/// and the counters.
fn state(sim: &Simulation<2, QuinticSpline>, stats: &LifecycleStats) -> Vec<u64> {
    let p = sim.particles();
    let mut out = vec![sim.time().to_bits(), p.len() as u64, p.next_id()];
    for c in stats.inlets.iter().chain(&stats.outlets) {
        out.extend([c.total_count as u64, c.backflow_count as u64, c.total_dying as u64]);
    }
    for i in p.alive_indices() {
        out.extend([p.id()[i], p.status()[i].code() as u64]);
        let rho = [p.rho()[i]];
        let values = p.pos()[i].iter().chain(p.vel()[i].iter()).chain(p.init_pos()[i].iter()).chain(rho.iter());
        out.extend(values.map(|x| x.to_bits()));
    }
    out
}

#[test]
fn a_run_stopped_while_its_inlet_flows_back_goes_on_bitwise() {
    // The flow runs back for 1.33 < t < 2.67: stopped at t ≈ 2.3, when two of the inlet's 16
    // starts have no new-born (theirs went back out and no adult has taken their place yet), and
    // run on to t ≈ 2.5.
    let (n1, n2) = (3001, 300);
    let (mut straight, straight_stats) = build(true).unwrap();
    for _ in 0..n1 + n2 {
        straight.step().unwrap();
    }
    let (mut first, _) = build(true).unwrap();
    for _ in 0..n1 {
        first.step().unwrap();
    }
    let newborns = first.particles().count_status(LifeStatus::NewBorn);
    assert!(newborns < 16, "every start has its new-born at t = {}", first.time());
    let path = std::env::temp_dir().join(format!("sphkit-reversing-inlet-{}.ck", std::process::id()));
    first.write_checkpoint(&path, &()).unwrap();
    let (mut second, second_stats) = build(true).unwrap();
    second.restore_checkpoint::<()>(&path).unwrap();
    for _ in 0..n2 {
        second.step().unwrap();
    }
    std::fs::remove_file(&path).ok();
    let (a, b) = (straight_stats.lock().unwrap().clone(), second_stats.lock().unwrap().clone());
    assert!(a.inlets[0].backflow_count > 0, "nothing went back out through the inlet: {:?}", a.inlets[0]);
    assert_eq!(state(&straight, &a), state(&second, &b), "the restored run differs");
}
