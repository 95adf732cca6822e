//! Flow that leaves and re-enters through both ends of a 2D channel: each end is a lifecycle
//! outlet made reversible (`Outlet::reversible`), the left one at `p(t) = P0 + P sin ωt`, the
//! right one at `P0`, so the fluid oscillates through both. Checked: fluid re-enters through
//! both outlets, every particle created or deleted is in the outlets' counters, the fluid
//! between them keeps its particle count from one period to the next, no two particles pair
//! up, none goes through the walls, and the flow rate at mid-length follows the channel's
//! Womersley solution for the pressure difference over the length (5 % of its amplitude, 10°).
//!
//! Width 1, length 2, 16 particles across, ν = 0.1, ρ0 = 1, c0 = 20, δ = 0.1, period 4
//! (α = 1.98), P = 2 about P0 = 2.5 (the fluid is never in tension); the fluid starts with the
//! periodic Womersley profile at the density of P0, the zones past the killers with two rows of
//! dying particles.
//!
//! Measured (`cargo test --release --test reversing_outlet -- --nocapture`): flow amplitude
//! −3.50 %, phase +5.8°; the pressure drop over the middle half 0.926 of the prescribed one
//! (the rest is lost in a layer a kernel support wide beside each zone, in proportion to the
//! absolute pressure there); 362 and 296 particles started at the zones' far sides as fluid came
//! back in; 480 and 474 adults between the outlets after one and two periods; closest pair
//! 0.499 spacings. Without the zone's acoustic velocity jump the drop was 0.834 and the flow
//! −9.2 %; with copies allowed on top of a zone's slower particles two particles met at 0.001
//! spacings; at P0 = 0 the left zone emptied in the first period's tension and the flow stopped.

use sphkit::nalgebra::Complex;
use sphkit::{DensityDiffusion, LifeStatus, Particles, Section, Simulation, SimulationBuilder, Vector};
use sphkit_boundaries::profiles::{Womersley, WomersleyGeometry};
use sphkit_boundaries::{Lifecycle, Outlet};
use sphkit_geometry::{Channel, Opening, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const LENGTH: f64 = 2.0;
const NU: f64 = 0.1;
const PERIOD: f64 = 4.0;
const P: f64 = 2.0;
const DX: f64 = 1.0 / 16.0;
/// The pressure both ends oscillate about: above the swing, so that the fluid is never in
/// tension (where SPH's pressure term clumps particles).
const P0: f64 = 2.5;
const C0: f64 = 20.0;

fn omega() -> f64 {
    2.0 * std::f64::consts::PI / PERIOD
}

/// `−(1/ρ) ∂p/∂x = (P/L) sin ωt = Re(−i P/L e^{iωt})`.
fn exact() -> Womersley {
    let k1 = Complex::new(0.0, -P / LENGTH);
    Womersley::from_pressure_gradient(WomersleyGeometry::Channel { half_width: 0.5 }, NU, omega(), 0.0, vec![k1])
        .unwrap()
}

fn build() -> (Simulation<2, QuinticSpline>, std::sync::Arc<std::sync::Mutex<sphkit_boundaries::LifecycleStats>>) {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let womersley = exact();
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
        .build()
        .unwrap();
    (sim, stats)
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

/// Adults between the two outlets' killers.
fn inside(sim: &Simulation<2, QuinticSpline>) -> usize {
    let p = sim.particles();
    p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult && (0.0..LENGTH).contains(&p.pos()[i][0])).count()
}

fn harmonic(samples: &[(f64, f64)]) -> Complex<f64> {
    let n = samples.len() as f64;
    samples.iter().map(|&(t, q)| Complex::from_polar(2.0 * q / n, -omega() * t)).sum()
}

#[test]
fn fluid_leaves_and_comes_back_through_reversible_outlets() {
    let (mut sim, stats) = build();
    let womersley = exact();
    let mass = |sim: &Simulation<2, QuinticSpline>| {
        let p = sim.particles();
        p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.mass()[i]).sum::<f64>()
    };
    let mass0 = mass(&sim);
    let mid = Section::new(Vector::<2>::new(0.5 * LENGTH, 0.0), Vector::<2>::x(), 0.5 + DX).unwrap();
    let samples = 32;
    let (mut measured, mut analytic, mut drop) = (Vec::new(), Vec::new(), Vec::new());
    let mut closest = f64::INFINITY;
    let mut counts = vec![inside(&sim)];
    for k in 1..=2 * samples {
        let t = PERIOD * k as f64 / samples as f64;
        sim.run_until(t).unwrap();
        closest = closest.min(closest_pair(&sim));
        if k % samples == 0 {
            counts.push(inside(&sim));
        }
        if k > samples {
            measured.push((t, sim.flux(&mid)));
            analytic.push((t, womersley.flow_rate(t)));
            // The adults' mean pressure over slabs half a length wide at x = 0.5 and 1.5.
            let p = sim.particles();
            let slab = |x0: f64| {
                let at: Vec<f64> = p
                    .alive_indices()
                    .filter(|&i| p.status()[i] == LifeStatus::Adult && (p.pos()[i][0] - x0).abs() < 0.25)
                    .map(|i| p.p()[i])
                    .collect();
                at.iter().sum::<f64>() / at.len() as f64
            };
            drop.push((t, slab(0.25 * LENGTH) - slab(0.75 * LENGTH)));
        }
    }
    let (q, q_exact) = (harmonic(&measured), harmonic(&analytic));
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
        harmonic(&drop).norm(),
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
    assert!((mass(&sim) - mass0 - created).abs() < 1e-9 * mass0, "mass {} against {mass0} + {created}", mass(&sim));
    for o in &s.outlets {
        assert!(o.backflow_count > 16, "an outlet let fewer than a row back in: {o:?}");
    }
    let (a, b) = (counts[1] as f64, counts[2] as f64);
    assert!((b / a - 1.0).abs() < 0.02, "adults between the outlets {a} after one period, {b} after two");
    // Pairing (the instability of particles created on top of others) puts two particles a
    // small fraction of a spacing apart; a flowing lattice keeps them about half a spacing.
    assert!(closest > 0.4 * DX, "two particles {:.3} dx apart", closest / DX);
    assert!(amplitude.abs() < 0.05, "flow amplitude {:.2} % off Womersley's", 100.0 * amplitude);
    assert!(phase.abs() < 10.0, "flow {phase:.1}° off Womersley's phase");
}

/// Every particle's id, status, position, velocity, density and pressure as bits, in slot
/// order, with the time and the counters of the zones.
fn state(sim: &Simulation<2, QuinticSpline>, stats: &sphkit_boundaries::LifecycleStats) -> Vec<u64> {
    let p = sim.particles();
    let mut out = vec![sim.time().to_bits(), p.len() as u64, p.next_id()];
    out.extend(
        stats.outlets.iter().flat_map(|o| [o.backflow_count as u64, o.total_count as u64, o.total_dying as u64]),
    );
    for i in p.alive_indices() {
        out.extend([p.id()[i], p.status()[i].code() as u64]);
        out.extend(
            p.pos()[i].iter().chain(p.vel()[i].iter()).chain([p.rho()[i], p.p()[i]].iter()).map(|x| x.to_bits()),
        );
    }
    out
}

#[test]
fn a_run_through_reversals_goes_on_bitwise_from_a_checkpoint() {
    // 1200 steps reach t ≈ 0.9: the flow turned at t ≈ 0.6 and fluid is coming back in through
    // the left outlet.
    let n = 600;
    let (mut straight, straight_stats) = build();
    for _ in 0..2 * n {
        straight.step().unwrap();
    }
    let (mut first, _) = build();
    for _ in 0..n {
        first.step().unwrap();
    }
    let path = std::env::temp_dir().join(format!("sphkit-reversing-outlet-{}.ck", std::process::id()));
    first.write_checkpoint(&path, &()).unwrap();
    let (mut second, second_stats) = build();
    second.restore_checkpoint::<()>(&path).unwrap();
    for _ in 0..n {
        second.step().unwrap();
    }
    std::fs::remove_file(&path).ok();
    let (a, b) = (straight_stats.lock().unwrap().clone(), second_stats.lock().unwrap().clone());
    assert!(a.outlets[0].backflow_count > 0, "no fluid came back in before the end: {:?}", a.outlets[0]);
    assert_eq!(state(&straight, &a), state(&second, &b), "the restored run differs");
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
