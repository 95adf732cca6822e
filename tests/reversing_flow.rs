//! Flow through the lifecycle's reversible boundaries, in a 2D channel 1 wide and 2 long,
//! 16 particles across, ν = 0.1, ρ0 = 1, c0 = 20, δ = 0.1, period 4 (α = 1.98), about
//! P0 = 2.5 (the fluid is never in tension).
//!
//! **Outlets** (`Outlet::reversible`): both ends are outlets, the left at `p(t) = P0 + P sin ωt`
//! (P = 2), the right at `P0`, so the fluid oscillates out of and back into both. Checked: fluid
//! re-enters through both, every particle created or deleted is in the counters, the fluid
//! between them keeps its particle count from one period to the next, no two particles pair up,
//! none goes through the walls, and the flow rate at mid-length follows the channel's Womersley
//! solution for the pressure difference (2 % of its amplitude, 5°; the issue asks 5 % and 10°),
//! and the pressure drop over the middle half within 3 % of the prescribed. The fluid starts
//! with the periodic Womersley profile at the density of P0, the zones past the killers with
//! two rows of dying particles.
//!
//! The run has `OpenBoundaryPressure` (the difference form of the pressure gradient for the
//! adults beside the zones) and `ParticleShifting`.
//!
//! Measured (`cargo test --release --test reversing_flow -- --nocapture`): flow amplitude
//! −0.08 %, phase +0.2°; the pressure drop over the middle half 1.013 of the prescribed one;
//! 286 and 326 particles started at the zones' far sides as fluid came back in; 480 and 482
//! adults between the outlets after one and two periods; closest pair 0.494 spacings. With the
//! symmetric pressure term everywhere and no shifting: −3.50 %, +5.8°, drop 0.926 (the rest
//! lost in a layer a kernel support wide beside each zone, in proportion to the absolute
//! pressure there). Without the zone's acoustic velocity jump (and without the two terms) the
//! drop was 0.834 and the flow −9.2 %; with copies allowed on top of a zone's slower particles
//! two particles met at 0.001 spacings; at P0 = 0 the left zone emptied in the first period's
//! tension and the flow stopped.
//!
//! **Inlets** (`Inlet::reversible`): the inlet prescribes the channel's Womersley profile for
//! `Q(t) = Q0 + Q1 cos ωt` with Q0 = 0.2, Q1 = 0.4 (the fluid flows back out through it a third
//! of each period) into a reversible outlet at P0; the same checks against the prescribed flow.
//! Measured: over the second period the flow at mid-length has the mean 0.1967 (0.2) and the
//! first harmonic 0.4010 (0.4000, +0.26 %) at −0.6°; 490 births and 88 new-borns back out
//! through the inlet, 92 particles back in through the outlet; 478 and 476 adults after one and
//! two periods; closest pair 0.589 spacings. Rejoining adults at their own place on the plane of
//! the starts (not at the nearest free start) had put two new-borns a tenth of a spacing apart,
//! both copied at every turn: 21 % more births than the flow, +11.6 % on the amplitude.
//!
//! Runs stopped and restored from a checkpoint while fluid comes back in go on bitwise, and
//! runs on 1 and 2 threads agree bit for bit.

use std::sync::{Arc, Mutex};

use sphkit::nalgebra::Complex;
use sphkit::{
    DensityDiffusion, LifeStatus, OpenBoundaryPressure, ParticleInit, ParticleShifting, Particles, Section, Simulation,
    SimulationBuilder, Vector,
};
use sphkit_boundaries::profiles::{self, Womersley, WomersleyGeometry};
use sphkit_boundaries::{Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_geometry::{Channel, Opening, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const LENGTH: f64 = 2.0;
const NU: f64 = 0.1;
const PERIOD: f64 = 4.0;
const DX: f64 = 1.0 / 16.0;
/// The pressure the ends hold or oscillate about: above the swing, so that the fluid is never
/// in tension (where SPH's pressure term clumps particles).
const P0: f64 = 2.5;
const C0: f64 = 20.0;
/// The left outlet's swing.
const P: f64 = 2.0;
/// The inlet's mean flow and its harmonic.
const Q0: f64 = 0.2;
const Q1: f64 = 0.4;

type Run = (Simulation<2, QuinticSpline>, Arc<Mutex<LifecycleStats>>);

fn omega() -> f64 {
    2.0 * std::f64::consts::PI / PERIOD
}

/// The smallest distance between two fluid-like particles.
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

/// The fluid-like particles' mass.
fn fluid_mass(sim: &Simulation<2, QuinticSpline>) -> f64 {
    let p = sim.particles();
    p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.mass()[i]).sum()
}

/// Mean and first harmonic of samples `(t, q)` over whole periods.
fn harmonic(samples: &[(f64, f64)]) -> (f64, Complex<f64>) {
    let n = samples.len() as f64;
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / n;
    (mean, samples.iter().map(|&(t, q)| Complex::from_polar(2.0 * q / n, -omega() * t)).sum())
}

/// Every particle's id, status, position, velocity, start, density and pressure as bits, in
/// slot order, with the time and the counters.
fn state(sim: &Simulation<2, QuinticSpline>, stats: &LifecycleStats) -> Vec<u64> {
    let p = sim.particles();
    let mut out = vec![sim.time().to_bits(), p.len() as u64, p.next_id()];
    for c in stats.inlets.iter().chain(&stats.outlets) {
        out.extend([c.total_count as u64, c.backflow_count as u64, c.total_dying as u64]);
    }
    for i in p.alive_indices() {
        out.extend([p.id()[i], p.status()[i].code() as u64]);
        let scalars = [p.rho()[i], p.p()[i]];
        let values = p.pos()[i].iter().chain(p.vel()[i].iter()).chain(p.init_pos()[i].iter()).chain(scalars.iter());
        out.extend(values.map(|x| x.to_bits()));
    }
    out
}

/// What two periods of a run give: over the second, the flow rate through mid-length beside
/// the expected one and what `extra` reads, each 32 times; the closest pair over both; `count`
/// at t = 0 and after each period.
struct Record {
    measured: Vec<(f64, f64)>,
    expected: Vec<(f64, f64)>,
    extra: Vec<(f64, f64)>,
    closest: f64,
    counts: Vec<usize>,
}

fn record(
    sim: &mut Simulation<2, QuinticSpline>,
    expected: impl Fn(f64) -> f64,
    count: impl Fn(&Simulation<2, QuinticSpline>) -> usize,
    extra: impl Fn(&Simulation<2, QuinticSpline>) -> f64,
) -> Record {
    let mid = Section::new(Vector::<2>::new(0.5 * LENGTH, 0.0), Vector::<2>::x(), 0.5 + DX).unwrap();
    let samples = 32;
    let mut r = Record {
        measured: Vec::new(),
        expected: Vec::new(),
        extra: Vec::new(),
        closest: f64::INFINITY,
        counts: vec![count(sim)],
    };
    for k in 1..=2 * samples {
        let t = PERIOD * k as f64 / samples as f64;
        sim.run_until(t).unwrap();
        r.closest = r.closest.min(closest_pair(sim));
        if k % samples == 0 {
            r.counts.push(count(sim));
        }
        if k > samples {
            r.measured.push((t, sim.flux(&mid)));
            r.expected.push((t, expected(t)));
            r.extra.push((t, extra(sim)));
        }
    }
    r
}

/// Runs `n1 + n2` steps straight, and `n1` steps, a checkpoint, a restore into a fresh build and
/// `n2` more; returns both states and the straight run's counters, with the first run as it was
/// at the checkpoint.
fn stop_and_go(name: &str, build: impl Fn() -> Run, n1: usize, n2: usize) -> (Vec<u64>, Vec<u64>, LifecycleStats, Run) {
    let (mut straight, straight_stats) = build();
    for _ in 0..n1 + n2 {
        straight.step().unwrap();
    }
    let (mut first, first_stats) = build();
    for _ in 0..n1 {
        first.step().unwrap();
    }
    let path = std::env::temp_dir().join(format!("sphkit-{name}-{}.ck", std::process::id()));
    first.write_checkpoint(&path, &()).unwrap();
    let (mut second, second_stats) = build();
    second.restore_checkpoint::<()>(&path).unwrap();
    for _ in 0..n2 {
        second.step().unwrap();
    }
    std::fs::remove_file(&path).ok();
    let (a, b) = (straight_stats.lock().unwrap().clone(), second_stats.lock().unwrap().clone());
    (state(&straight, &a), state(&second, &b), a, (first, first_stats))
}

// Reversible outlets.

/// `−(1/ρ) ∂p/∂x = (P/L) sin ωt = Re(−i P/L e^{iωt})`.
fn outlet_womersley() -> Womersley {
    let k1 = Complex::new(0.0, -P / LENGTH);
    Womersley::from_pressure_gradient(WomersleyGeometry::Channel { half_width: 0.5 }, NU, omega(), 0.0, vec![k1])
        .unwrap()
}

/// Both ends reversible outlets, the left one's pressure oscillating.
fn build_outlets() -> Run {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let womersley = outlet_womersley();
    let mut particles: Vec<_> = channel.walls(DX, 3, 5.0 * DX).unwrap().iter().map(|s| res.wall(s.pos)).collect();
    let left = Opening::segment(channel.start(), -dir, 0.5, DX).unwrap();
    let right = channel.outlet(DX).unwrap();
    particles.extend(left.outlet(&res, 0));
    particles.extend(right.outlet(&res, 1));
    let u = |x: &Vector<2>| Vector::<2>::new(womersley.velocity(x[1].abs(), 0.0), 0.0);
    // At the density of the mean pressure P0 (linear equation of state), so that the run starts
    // without a pressure wave.
    let at = |x: Vector<2>| sphkit::ParticleInit::new(x, res.mass(), 1.0 + P0 / (C0 * C0), DX).with_velocity(u(&x));
    particles.extend(channel.fluid(DX, 0.0, LENGTH).unwrap().into_iter().map(at));
    // Two rows past each end's killers, dying already, so that fluid can flow back in at once.
    for (opening, group) in [(&left, 0), (&right, 1)] {
        for k in 0..2 {
            for x in opening.section() {
                let x = x + opening.normal() * ((k as f64 + 0.5) * DX);
                particles.push(at(x).with_status(LifeStatus::Dying).with_group(group));
            }
        }
    }
    let lifecycle = Lifecycle::new()
        .outlet(0, Outlet::new("left").with_pressure_fn(|t| P0 + P * (omega() * t).sin()).reversible(-dir))
        .outlet(1, Outlet::new("right").with_pressure(P0).reversible(dir));
    let stats = lifecycle.stats();
    let sim = SimulationBuilder::new(Particles::from_inits(particles).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, C0, NU).unwrap())
        .boundary(lifecycle)
        .term(DensityDiffusion { delta: 0.1 })
        .term(OpenBoundaryPressure::beside_outlets())
        .term(ParticleShifting::default())
        .build()
        .unwrap();
    (sim, stats)
}

/// A dying particle that a reversible outlet's zone loses sideways, through the walls around it
/// (it follows the fluid or, with none about it, goes on in a straight line), is deleted there
/// and counted as the outlet's, rather than flying on forever at the zone's depth.
#[test]
fn a_dying_particle_out_of_its_zone_sideways_is_deleted() {
    let (mut sim, stats) = build_outlets();
    sim.run_until(0.05).unwrap();
    let p = sim.particles_mut();
    let i = p
        .alive_indices()
        .find(|&i| p.status()[i] == LifeStatus::Dying && p.group()[i] == 1)
        .expect("the right zone holds dying particles");
    let id = p.id()[i];
    // Past the channel's wall (half-width 0.5, three layers) at the zone's depth, moving on out.
    p.pos_mut()[i] = Vector::<2>::new(LENGTH + 1.5 * DX, 0.9);
    p.vel_mut()[i] = Vector::<2>::new(0.0, 5.0);
    let deleted = stats.lock().unwrap().outlets[1].total_count;
    sim.step().unwrap();
    let p = sim.particles();
    assert!(p.alive_indices().all(|j| p.id()[j] != id), "the particle outside the zone is still there");
    assert!(stats.lock().unwrap().outlets[1].total_count > deleted, "its deletion was not counted at its outlet");
}

/// Adults between the two outlets' killers.
fn inside(sim: &Simulation<2, QuinticSpline>) -> usize {
    let p = sim.particles();
    p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult && (0.0..LENGTH).contains(&p.pos()[i][0])).count()
}

#[test]
fn fluid_leaves_and_comes_back_through_reversible_outlets() {
    let (mut sim, stats) = build_outlets();
    let womersley = outlet_womersley();
    let mass0 = fluid_mass(&sim);
    // The adults' mean pressure over slabs half a length wide at x = 0.5 and 1.5.
    let drop = |sim: &Simulation<2, QuinticSpline>| {
        let p = sim.particles();
        let slab = |x0: f64| {
            let at: Vec<f64> = p
                .alive_indices()
                .filter(|&i| p.status()[i] == LifeStatus::Adult && (p.pos()[i][0] - x0).abs() < 0.25)
                .map(|i| p.p()[i])
                .collect();
            at.iter().sum::<f64>() / at.len() as f64
        };
        slab(0.25 * LENGTH) - slab(0.75 * LENGTH)
    };
    let Record { measured, expected, extra: drop, closest, counts } =
        record(&mut sim, |t| womersley.flow_rate(t), inside, drop);
    let ((_, q), (_, q_exact)) = (harmonic(&measured), harmonic(&expected));
    let s = stats.lock().unwrap().clone();
    let left = sim.fluid_outside(|x| x[1].abs() < 0.5 + 0.5 * DX);
    let phase = (q.arg() - q_exact.arg()).to_degrees();
    let amplitude = q.norm() / q_exact.norm() - 1.0;
    eprintln!(
        "flow at mid-length over the second period: amplitude {:.4} (Womersley {:.4}, {:+.2} %), phase {phase:+.1}°; \
         pressure drop over the middle half {:.4} (P/2 = {:.4})",
        q.norm(),
        q_exact.norm(),
        100.0 * amplitude,
        harmonic(&drop).1.norm(),
        0.5 * P
    );
    for (name, o) in ["left", "right"].iter().zip(&s.outlets) {
        eprintln!(
            "{name}: {} turned dying, {} deleted, {} started as fluid came back in ({:+.4} mass out net)",
            o.total_dying,
            o.total_count,
            o.backflow_count,
            o.net_mass()
        );
    }
    let created: f64 = s.outlets.iter().map(|o| o.backflow_mass - o.total_mass).sum();
    eprintln!(
        "adults between the outlets at t = 0, 4, 8: {counts:?}; closest pair {:.3} dx; {left} through the walls",
        closest / DX
    );
    assert_eq!(left, 0, "fluid through the walls");
    // Every particle created or deleted is in the counters.
    assert!(
        (fluid_mass(&sim) - mass0 - created).abs() < 1e-9 * mass0,
        "mass {} against {mass0} + {created}",
        fluid_mass(&sim)
    );
    for o in &s.outlets {
        assert!(o.backflow_count > 16, "an outlet let fewer than a row back in: {o:?}");
    }
    let (a, b) = (counts[1] as f64, counts[2] as f64);
    assert!((b / a - 1.0).abs() < 0.02, "adults between the outlets {a} after one period, {b} after two");
    // Pairing (the instability of particles created on top of others) puts two particles a
    // small fraction of a spacing apart; a flowing lattice keeps them about half a spacing.
    assert!(closest > 0.4 * DX, "two particles {:.3} dx apart", closest / DX);
    // The bounds are 5 % and 10°; the difference form of the pressure gradient beside
    // the zones (`OpenBoundaryPressure`) took the flow from −3.5 % and +5.8° to within 0.1 % and
    // 0.2°, and the pressure drop from 0.926 of the prescribed to 1.013.
    assert!(amplitude.abs() < 0.02, "flow amplitude {:.2} % off Womersley's", 100.0 * amplitude);
    assert!(phase.abs() < 5.0, "flow {phase:.1}° off Womersley's phase");
    let drop = harmonic(&drop).1.norm() / (0.5 * P);
    assert!((drop - 1.0).abs() < 0.03, "pressure drop over the middle half {drop:.4} of the prescribed");
}

#[test]
fn a_run_through_reversals_goes_on_bitwise_from_a_checkpoint() {
    // 1200 steps reach t ≈ 0.9: the flow turned at t ≈ 0.6 and fluid is coming back in through
    // the left outlet.
    let (straight, restored, stats, _) = stop_and_go("reversing-outlets", build_outlets, 600, 600);
    assert!(stats.outlets[0].backflow_count > 0, "no fluid came back in before the end: {:?}", stats.outlets[0]);
    assert_eq!(straight, restored, "the restored run differs");
}

#[test]
fn an_outward_direction_that_is_no_direction_is_refused_by_name() {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let channel = Channel::new(Vector::<2>::zeros(), Vector::<2>::x(), LENGTH, 1.0).unwrap();
    let mut particles: Vec<_> = channel.outlet(DX).unwrap().outlet(&res, 1);
    particles.extend(channel.fluid(DX, 0.0, LENGTH).unwrap().into_iter().map(|x| res.fluid(x)));
    let build = |outlet: Outlet| {
        SimulationBuilder::new(Particles::from_inits(particles.clone()).unwrap(), QuinticSpline)
            .material(NewtonianFluid::new(1.0, C0, NU).unwrap())
            .boundary(Lifecycle::new().outlet(1, outlet))
            .build()
    };
    for outlet in [
        Outlet::new("end").reversible(Vector::<2>::zeros()),
        Outlet::new("end").reversible(Vector::<2>::new(f64::NAN, 1.0)),
        Outlet::new("end").reversible(Vector::<3>::x()),
    ] {
        let e = build(outlet).err().expect("refused").to_string();
        assert!(e.contains("outlet `end`") && e.contains("outward direction"), "{e}");
    }
    assert!(build(Outlet::new("end").reversible(Vector::<2>::x())).is_ok());
}

// Reversible inlets.

fn inlet_womersley() -> Womersley {
    let geometry = WomersleyGeometry::Channel { half_width: 0.5 };
    Womersley::from_flow_rate(geometry, NU, omega(), Q0, vec![Complex::new(Q1, 0.0)]).unwrap()
}

/// A (reversible) velocity inlet at the left, a reversible outlet at P0 at the right.
fn build_inlet(reversible: bool) -> sphkit::Result<Run> {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let womersley = inlet_womersley();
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

fn adults(sim: &Simulation<2, QuinticSpline>) -> usize {
    sim.particles().count_status(LifeStatus::Adult)
}

#[test]
fn fluid_flows_back_out_through_a_reversible_inlet() {
    let (mut sim, stats) = build_inlet(true).unwrap();
    let womersley = inlet_womersley();
    let mass0 = fluid_mass(&sim);
    let Record { measured, expected, closest, counts, .. } =
        record(&mut sim, |t| womersley.flow_rate(t), adults, |_| 0.0);
    let ((q0, q), (q0_exact, q_exact)) = (harmonic(&measured), harmonic(&expected));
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
    assert!(
        (fluid_mass(&sim) - mass0 - created).abs() < 1e-9 * mass0,
        "mass {} against {mass0} + {created}",
        fluid_mass(&sim)
    );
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
    // A uniform inflow pointing back at the mothers from the start: refused by the paper's
    // inlet (every birth would flow back out), taken by a reversible one. Its inward direction
    // is checked as an outlet's outward one is.
    let e = build_backwards(None).err().expect("refused").to_string();
    assert!(e.contains("move towards its mothers"), "{e}");
    assert!(build_backwards(Some(Vector::<2>::x())).is_ok());
    for inward in [Vector::<2>::zeros(), Vector::<2>::new(f64::INFINITY, 0.0)] {
        let e = build_backwards(Some(inward)).err().expect("refused").to_string();
        assert!(e.contains("inlet `inlet`") && e.contains("inward direction"), "{e}");
    }
}

fn build_backwards(inward: Option<Vector<2>>) -> sphkit::Result<Simulation<2, QuinticSpline>> {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let back = profiles::uniform(-dir * 0.1);
    let mut particles: Vec<_> = channel.inlet(DX).unwrap().inlet(&res, 0, &QuinticSpline, &back);
    particles.extend(channel.fluid(DX, DX, LENGTH).unwrap().into_iter().map(|x| res.fluid(x)));
    let inlet = Inlet::new("inlet", back, 1.0);
    let inlet = match inward {
        Some(n) => inlet.reversible(n),
        None => inlet,
    };
    SimulationBuilder::new(Particles::from_inits(particles)?, QuinticSpline)
        .material(NewtonianFluid::new(1.0, C0, NU)?)
        .boundary(Lifecycle::new().inlet(0, inlet))
        .build()
}

#[test]
fn a_run_stopped_while_its_inlet_flows_back_goes_on_bitwise() {
    // The flow runs back for 1.33 < t < 2.67: stopped at t ≈ 2.3, when two of the inlet's 16
    // starts have no new-born (theirs went back out and no adult has taken their place yet), and
    // run on to t ≈ 2.5.
    let build = || build_inlet(true).unwrap();
    let (straight, restored, stats, (first, _)) = stop_and_go("reversing-inlet", build, 3001, 300);
    let newborns = first.particles().count_status(LifeStatus::NewBorn);
    assert!(newborns < 16, "every start has its new-born at t = {}", first.time());
    assert!(stats.inlets[0].backflow_count > 0, "nothing went back out through the inlet: {:?}", stats.inlets[0]);
    assert_eq!(straight, restored, "the restored run differs");
}

/// The state after `steps` steps of `build`'s run on a pool of `threads` threads.
fn on_threads(threads: usize, build: impl Fn() -> Run + Send + Sync, steps: usize) -> Vec<u64> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
        let (mut sim, stats) = build();
        for _ in 0..steps {
            sim.step().unwrap();
        }
        let stats = stats.lock().unwrap().clone();
        state(&sim, &stats)
    })
}

#[test]
fn reversing_runs_are_bitwise_the_same_on_1_and_2_threads() {
    // Through the outlets' first reversal (t ≈ 0.9) and the inlet's backflow (t ≈ 2.5).
    assert!(
        on_threads(1, build_outlets, 1200) == on_threads(2, build_outlets, 1200),
        "outlets: 1 and 2 threads differ"
    );
    let inlet = || build_inlet(true).unwrap();
    assert!(on_threads(1, inlet, 3300) == on_threads(2, inlet, 3300), "inlet: 1 and 2 threads differ");
}
