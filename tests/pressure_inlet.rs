//! A pressure-driven lifecycle inlet (`Inlet::pressure_driven`): a 2D channel between an inlet
//! held at `p_in` and an outlet at 0 carries the plane Poiseuille flow of the gradient that the
//! difference drives. The fluid's pressure falls linearly from the inlet's to the outlet's, the
//! velocity profile in the middle is the parabola of that gradient, `u = G y (H − y) / (2 μ)`,
//! and what comes in goes out. With `p_in(t) = 3.2 + 1.6 sin ωt` (period 4, α = 1.98) the flow
//! is Poiseuille's mean plus the channel's Womersley flow for the oscillating gradient.
//!
//! Width 1, length 4, 16 particles across, ν = 0.1, ρ0 = 1, c0 = 40, δ = 0.1, `p_in` = 3.2
//! (a centreline velocity of 1 for the gradient `p_in / L`); the channel starts full of the
//! developed flow of that speed and is measured over t = 3..8 (the viscous time `H²/(π² ν)` is
//! 1), every 0.05; the pulsing run over its second period, 32 times.
//!
//! The run has `OpenBoundaryPressure::beside_inlets_and_outlets()`, shifting beside the
//! inlet's and the outlet's particles, and a reversible outlet (its buffer zone a kernel support
//! deep holds the outlet's pressure over the fluid's whole support). Measured
//! (`cargo test --release --test pressure_inlet -- --nocapture`; `docs/validation.md`, "A
//! pressure-driven inlet"):
//!
//! | | steady: gradient / p_in/L | flow / Poiseuille's | pulsing: mean | harmonic, phase |
//! |---|---|---|---|---|
//! | symmetric pressure term, no shifting | 0.819 | −18.7 % | −18.6 % | −18.7 %, +0.5° |
//! | both terms | 0.973 | −3.2 % | −3.3 % | −3.4 %, +0.7° |
//!
//! With the paper's outlet (a dying layer two killer radii thick) the steady flow was within
//! 2.7 % but the fluid by the outlet swung 0.20 with the inlet's 1.6 (0.03 with the buffer) and
//! the harmonic was 12 % low.

use sphkit::nalgebra::Complex;
use sphkit::{
    DensityDiffusion, LifeStatus, OpenBoundaryPressure, OpenZones, ParticleShifting, Particles, Section, Simulation,
    SimulationBuilder, Vector,
};
use sphkit_boundaries::profiles::{self, Womersley, WomersleyGeometry};
use sphkit_boundaries::{Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_geometry::{Channel, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

const LENGTH: f64 = 4.0;
const NU: f64 = 0.1;
const P_IN: f64 = 3.2;
const DX: f64 = 1.0 / 16.0;

type Run = (Simulation<2, QuinticSpline>, Arc<Mutex<LifecycleStats>>);

fn build(inlet: Inlet<2>) -> sphkit::Result<Run> {
    build_with(inlet, |_| 0.0)
}

/// The channel full of the developed flow of `p_in / L` plus `extra(y)` along it.
fn build_with(inlet: Inlet<2>, extra: impl Fn(f64) -> f64) -> sphkit::Result<Run> {
    let res = Resolution::<2>::new(DX, DX, 1.0)?;
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0)?;
    // The developed flow for a gradient P_IN / LENGTH: u_max = G H² / (8 μ) = 1.
    let steady = profiles::parabolic_channel(channel.start(), dir, 0.5, 1.0)?;
    let mut particles: Vec<_> = channel.walls(DX, 3, 5.0 * DX)?.iter().map(|s| res.wall(s.pos)).collect();
    // The mothers at the fluid's h (`Inlet::with_contact_radius`: pairs with them then sum to
    // nothing over a uniform pressure), contact judged at the distance the paper's tuned h
    // would give.
    particles.extend(channel.inlet(DX)?.inlet(&res, 0, &QuinticSpline, &steady).into_iter().map(|mut q| {
        if q.status == LifeStatus::Mother {
            q.h = res.h;
        }
        q
    }));
    particles.extend(channel.outlet(DX)?.outlet(&res, 1));
    particles.extend(channel.fluid(DX, DX, LENGTH)?.into_iter().map(|x| {
        let u = steady(&x, 0.0) + Vector::<2>::new(extra(x[1]), 0.0);
        res.fluid(x).with_velocity(u)
    }));
    let lifecycle = Lifecycle::new().inlet(0, inlet).outlet(1, Outlet::new("outlet").reversible(dir));
    let stats = lifecycle.stats();
    let sim = SimulationBuilder::new(Particles::from_inits(particles)?, QuinticSpline)
        .material(NewtonianFluid::new(1.0, 40.0, NU)?)
        .boundary(lifecycle)
        .term(DensityDiffusion { delta: 0.1 })
        .term(OpenBoundaryPressure::beside_inlets_and_outlets())
        .term(ParticleShifting { only_beside: Some(OpenZones::InletsAndOutlets), ..Default::default() })
        .build()?;
    Ok((sim, stats))
}

fn pressure_inlet() -> Inlet<2> {
    Inlet::pressure_driven("inlet", |_| P_IN, 1.0).with_spacing(DX).with_contact_radius(2.0 * DX)
}

/// Least-squares line `p = a + b x` through `(x, p)`: (mean x, mean p, slope).
fn line(pts: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = pts.len() as f64;
    let (sx, sy) = (pts.iter().map(|q| q.0).sum::<f64>() / n, pts.iter().map(|q| q.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|q| (q.0 - sx) * (q.1 - sy)).sum();
    let sxx: f64 = pts.iter().map(|q| (q.0 - sx) * (q.0 - sx)).sum();
    (sx, sy, sxy / sxx)
}

#[test]
fn a_pressure_inlet_drives_the_poiseuille_flow_of_its_pressure_difference() {
    let (mut sim, stats) = build(pressure_inlet()).unwrap();
    sim.run_until(3.0).unwrap();
    let (in0, out0) = {
        let s = stats.lock().unwrap();
        (s.inlets[0].net_mass(), s.outlets[0].total_mass)
    };
    let (mut grad, mut p_front, mut p_back, mut u_mid, mut samples) = (0.0, 0.0, 0.0, [0.0; 8], 0);
    let mut closest = f64::MAX;
    for k in 1..=100 {
        sim.run_until(3.0 + 0.05 * k as f64).unwrap();
        let p = sim.particles();
        let adults = || p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult);
        // The line p(x) through the adults of the middle, 0.75 < x < 3.25.
        let pts: Vec<(f64, f64)> =
            adults().filter(|&i| (p.pos()[i][0] - 2.0).abs() < 1.25).map(|i| (p.pos()[i][0], p.p()[i])).collect();
        let (sx, sy, slope) = line(&pts);
        grad += -slope;
        // The line taken to the new-borns' front and to the first dying particles.
        let of = |k: LifeStatus| p.alive_indices().filter(move |&i| p.status()[i] == k).map(|i| p.pos()[i][0]);
        let front = of(LifeStatus::NewBorn).fold(f64::MIN, f64::max);
        let back = of(LifeStatus::Dying).fold(f64::MAX, f64::min);
        p_front += sy + slope * (front - sx);
        p_back += sy + slope * (back - sx);
        // Velocity along x in 8 bands across, over the middle slab 1.5 < x < 2.5.
        let mut band = [(0.0, 0usize); 8];
        for i in adults().filter(|&i| (p.pos()[i][0] - 2.0).abs() < 0.5) {
            let b = ((p.pos()[i][1] + 0.5) * 8.0).floor().clamp(0.0, 7.0) as usize;
            band[b].0 += p.vel()[i][0];
            band[b].1 += 1;
        }
        for (u, (s, c)) in u_mid.iter_mut().zip(band) {
            *u += s / c.max(1) as f64;
        }
        samples += 1;
        if k % 10 == 0 {
            let fluid: Vec<Vector<2>> =
                p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.pos()[i]).collect();
            for (a, x) in fluid.iter().enumerate() {
                closest = fluid[a + 1..].iter().map(|y| (x - y).norm()).fold(closest, f64::min);
            }
        }
    }
    let m = samples as f64;
    let (grad, p_front, p_back) = (grad / m, p_front / m, p_back / m);
    // The parabola of the measured gradient, averaged over each band's width.
    let band_mean = |b: usize| {
        let (a, c) = (b as f64 / 8.0, (b + 1) as f64 / 8.0);
        let prim = |y: f64| y * y / 2.0 - y * y * y / 3.0;
        grad / (2.0 * NU) * (prim(c) - prim(a)) / (c - a)
    };
    let u_max = grad / (8.0 * NU);
    let worst = (0..8).map(|b| (u_mid[b] / m - band_mean(b)).abs()).fold(0.0, f64::max);
    // The shape alone: the parabola scaled to the measured flow.
    let scale = (0..8).map(|b| u_mid[b] / m).sum::<f64>() / (0..8).map(band_mean).sum::<f64>();
    let shape = (0..8).map(|b| (u_mid[b] / m - scale * band_mean(b)).abs()).fold(0.0, f64::max) / (scale * u_max);
    let (in1, out1) = {
        let s = stats.lock().unwrap();
        (s.inlets[0].net_mass(), s.outlets[0].total_mass)
    };
    let (mass_in, mass_out) = (in1 - in0, out1 - out0);
    // Poiseuille's flow of the prescribed difference, per unit depth: G H³ / (12 μ), over 5.
    let poiseuille = 5.0 * (P_IN / LENGTH) / (12.0 * NU);
    let left = sim.fluid_outside(|x| x[1].abs() < 0.5 + 0.5 * DX);
    eprintln!(
        "gradient {grad:.4} (p_in / length {:.4}); the line at the new-borns' front {p_front:.4} (inlet {P_IN}), at the \
         first dying {p_back:.4} (outlet 0); profile within {:.2} % of the parabola's peak {u_max:.4}, its shape within {:.2} % (flow {:.4} of the \
         parabola's); mass in {mass_in:.4}, out {mass_out:.4} over t = 3..8 (Poiseuille's for p_in / length {poiseuille:.4}); closest pair {:.3} \
         spacings; {left} through the walls",
        P_IN / LENGTH,
        100.0 * worst / u_max,
        100.0 * shape,
        scale,
        closest / DX
    );
    for (b, u) in u_mid.iter().enumerate() {
        eprintln!("  band {b}: u {:.4}, parabola {:.4}", u / m, band_mean(b));
    }
    assert_eq!(left, 0, "fluid through the walls");
    // The pressure the inlet prescribes reaches the fluid: without the open-boundary terms the
    // gradient was 0.655 of 0.80 (−18 %).
    let lost = 1.0 - grad / (P_IN / LENGTH);
    assert!(lost.abs() < 0.05, "gradient {grad:.4} against {:.4}: {:.1} % lost", P_IN / LENGTH, 100.0 * lost);
    // The flow is the one its own gradient drives (force balance with the walls' shear), and
    // developed: the parabola across the whole width.
    assert!(worst < 0.02 * u_max, "profile {:.2} % off the parabola of its gradient", 100.0 * worst / u_max);
    assert!(shape < 0.02, "profile's shape {:.2} % off the parabola", 100.0 * shape);
    // What comes in goes out, and it is the flow the prescribed difference drives, less what
    // the ends lose (6.0 % below it while the new-borns took the mean velocity over their whole
    // support, which flattened the profile at the inlet; 18.7 % without the open-boundary terms).
    assert!((mass_in - mass_out).abs() < 0.02 * mass_in, "mass in {mass_in:.4}, out {mass_out:.4}");
    assert!((1.0 - mass_in / poiseuille).abs() < 0.05, "flow {mass_in:.4} against Poiseuille's {poiseuille:.4}");
    // Kept ordered: no pairing.
    assert!(closest > 0.3 * DX, "two fluid particles {:.3} spacings apart", closest / DX);
}

#[test]
fn a_pressure_inlet_refuses_what_it_cannot_do() {
    // Refused when the run is set up or at its first step, with the inlet named.
    let error = |inlet: Inlet<2>| match build(inlet) {
        Err(e) => Some(e.to_string()),
        Ok((mut sim, _)) => sim.run_until(1e-3).err().map(|e| e.to_string()),
    };
    let nan = Inlet::pressure_driven("inlet", |_| f64::NAN, 1.0).with_spacing(DX);
    assert!(error(nan).is_some_and(|e| e.contains("inlet `inlet`") && e.contains("not finite")));
    let back = pressure_inlet().reversible(Vector::<2>::x());
    assert!(error(back).is_some_and(|e| e.contains("cannot be reversible")));
    let radius = Inlet::pressure_driven("inlet", |_| P_IN, 1.0).with_contact_radius(0.0);
    assert!(error(radius).is_some_and(|e| e.contains("contact radius")));
}

// A pressure that varies: p(t) = P_IN + P1 sin ωt, period 4 (α = 1.98), never below 1.6.

const P1: f64 = 1.6;
const PERIOD: f64 = 4.0;

fn omega() -> f64 {
    2.0 * std::f64::consts::PI / PERIOD
}

/// The channel's Womersley flow for the oscillating part of the gradient,
/// `−(1/ρ) ∂p/∂x = (P1/L) sin ωt = Re(−i P1/L e^{iωt})`.
fn womersley() -> Womersley {
    let k1 = Complex::new(0.0, -P1 / LENGTH);
    Womersley::from_pressure_gradient(WomersleyGeometry::Channel { half_width: 0.5 }, NU, omega(), 0.0, vec![k1])
        .unwrap()
}

fn pulsing() -> Run {
    let inlet = Inlet::pressure_driven("inlet", |t| P_IN + P1 * (omega() * t).sin(), 1.0)
        .with_spacing(DX)
        .with_contact_radius(2.0 * DX);
    let w = womersley();
    build_with(inlet, move |y| w.velocity(y.abs(), 0.0)).unwrap()
}

/// Mean and first harmonic of samples `(t, q)` over whole periods.
fn harmonic(samples: &[(f64, f64)]) -> (f64, Complex<f64>) {
    let n = samples.len() as f64;
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / n;
    (mean, samples.iter().map(|&(t, q)| Complex::from_polar(2.0 * q / n, -omega() * t)).sum())
}

#[test]
fn a_pulsing_pressure_inlet_drives_womersleys_flow() {
    let (mut sim, stats) = pulsing();
    let mid = Section::new(Vector::<2>::new(0.5 * LENGTH, 0.0), Vector::<2>::x(), 0.5 + DX).unwrap();
    let w = womersley();
    let samples = 32;
    let (mut measured, mut expected) = (Vec::new(), Vec::new());
    let (mut grads, mut front_p, mut back_p) = (Vec::new(), Vec::new(), Vec::new());
    let mut in0 = 0.0;
    for k in 1..=2 * samples {
        let t = PERIOD * k as f64 / samples as f64;
        sim.run_until(t).unwrap();
        if k == samples {
            in0 = stats.lock().unwrap().inlets[0].net_mass();
        }
        if k > samples {
            measured.push((t, sim.flux(&mid)));
            let p = sim.particles();
            let pts: Vec<(f64, f64)> = p
                .alive_indices()
                .filter(|&i| p.status()[i] == LifeStatus::Adult && (p.pos()[i][0] - 2.0).abs() < 1.25)
                .map(|i| (p.pos()[i][0], p.p()[i]))
                .collect();
            let (sx, sy, slope) = line(&pts);
            grads.push((t, -slope));
            let of = |k: LifeStatus| p.alive_indices().filter(move |&i| p.status()[i] == k).map(|i| p.pos()[i][0]);
            let front = of(LifeStatus::NewBorn).fold(f64::MIN, f64::max);
            let back = of(LifeStatus::Dying).fold(f64::MAX, f64::min);
            front_p.push((t, sy + slope * (front - sx)));
            back_p.push((t, sy + slope * (back - sx)));

            expected.push((t, w.flow_rate(t)));
        }
    }
    let ((mean, q), (_, q_exact)) = (harmonic(&measured), harmonic(&expected));
    let (g0, g1) = harmonic(&grads);
    let ((f0, f1), (b0, b1)) = (harmonic(&front_p), harmonic(&back_p));
    eprintln!(
        "gradient: mean {g0:.4}, first harmonic {:.4} at {:+.1}° (prescribed {:.4}, {:.4} at -90°); the line at the \
         new-borns' front: {f0:.4}, {:.4} at {:+.1}°; at the first dying: {b0:.4}, {:.4}",
        g1.norm(),
        g1.arg().to_degrees(),
        P_IN / LENGTH,
        P1 / LENGTH,
        f1.norm(),
        f1.arg().to_degrees(),
        b1.norm()
    );
    let steady = (P_IN / LENGTH) / (12.0 * NU);
    let amplitude = q.norm() / q_exact.norm() - 1.0;
    let phase = (q.arg() - q_exact.arg()).to_degrees();
    let mass_in = stats.lock().unwrap().inlets[0].net_mass() - in0;
    let left = sim.fluid_outside(|x| x[1].abs() < 0.5 + 0.5 * DX);
    eprintln!(
        "flow at mid-length over the second period: mean {mean:.4} (Poiseuille {steady:.4}, {:+.2} %), first harmonic \
         {:.4} (Womersley {:.4}, {:+.2} %) at {phase:+.1}°; in through the inlet {mass_in:.4} ({:.4} per period at \
         mid-length); {left} through the walls",
        100.0 * (mean / steady - 1.0),
        q.norm(),
        q_exact.norm(),
        100.0 * amplitude,
        mean * PERIOD
    );
    assert_eq!(left, 0, "fluid through the walls");
    assert!((mean / steady - 1.0).abs() < 0.05, "mean flow {mean:.4} against {steady:.4}");
    assert!(amplitude.abs() < 0.05, "flow amplitude {:.2} % off Womersley's", 100.0 * amplitude);
    assert!(phase.abs() < 10.0, "flow {phase:.1}° off Womersley's phase");
    assert!((mass_in / (mean * PERIOD) - 1.0).abs() < 0.01, "in {mass_in:.4} against {:.4}", mean * PERIOD);
}

/// Every particle's id, status, position, velocity, density and pressure as bits, in slot
/// order, with the time and the inlet's and outlet's counters.
fn state(run: &Run) -> Vec<u64> {
    let (sim, stats) = run;
    let p = sim.particles();
    let mut out = vec![sim.time().to_bits(), p.len() as u64, p.next_id()];
    let stats = stats.lock().unwrap();
    for c in stats.inlets.iter().chain(&stats.outlets) {
        out.extend([c.total_count as u64, c.backflow_count as u64, c.total_mass.to_bits()]);
    }
    for i in p.alive_indices() {
        out.extend([p.id()[i], p.status()[i].code() as u64]);
        let scalars = [p.rho()[i], p.p()[i]];
        out.extend(p.pos()[i].iter().chain(p.vel()[i].iter()).chain(scalars.iter()).map(|x| x.to_bits()));
    }
    out
}

#[test]
fn a_pressure_driven_run_goes_on_bitwise_from_a_checkpoint_and_on_any_thread_count() {
    let steps = |run: &mut Run, n: usize| (0..n).for_each(|_| run.0.step().unwrap());
    let mut straight = pulsing();
    steps(&mut straight, 1300);
    let mut first = pulsing();
    steps(&mut first, 1000);
    let path = std::env::temp_dir().join(format!("sphkit-pressure-inlet-{}.ck", std::process::id()));
    first.0.write_checkpoint(&path, &()).unwrap();
    let mut second = pulsing();
    second.0.restore_checkpoint::<()>(&path).unwrap();
    std::fs::remove_file(&path).ok();
    steps(&mut second, 300);
    assert!(first.1.lock().unwrap().inlets[0].total_count > 0, "no birth before the checkpoint");
    assert_eq!(state(&straight), state(&second), "the restored run differs");
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut run = pulsing();
            steps(&mut run, 600);
            state(&run)
        })
    };
    assert_eq!(on(1), on(2), "1 and 2 threads differ");
}
