//! A pressure-driven lifecycle inlet (`Inlet::pressure_driven`): a 2D channel between an inlet
//! held at `p_in` and an outlet at 0 carries the plane Poiseuille flow of the gradient that the
//! difference drives. The fluid's pressure falls linearly from the inlet's to the outlet's, the
//! velocity profile in the middle is the parabola of that gradient, `u = G y (H − y) / (2 μ)`,
//! and what comes in goes out.
//!
//! Width 1, length 4, 16 particles across, ν = 0.1, ρ0 = 1, c0 = 40, δ = 0.1, `p_in` = 3.2
//! (a centreline velocity of 1 for the gradient `p_in / L`); the channel starts full of the
//! developed flow of that speed and is measured over t = 3..8 (the viscous time `H²/(π² ν)` is
//! 1), every 0.05.
//!
//! The run has `OpenBoundaryPressure::beside_inlets_and_outlets()` and shifting beside the
//! inlet's and the outlet's particles: with the symmetric pressure term alone the fluid lost a
//! fifth of the inlet's pressure in a jump at the new-borns' front (the gap behind them, which
//! they do not close, biases the symmetric form by `2p/ρ ΣV∇W`: `docs/validation.md`, "A
//! pressure-driven inlet"); the gradient was 0.648 of 0.80. Measured with both terms: see the
//! assertions and docs/validation.md.

use sphkit::{
    DensityDiffusion, LifeStatus, OpenBoundaryPressure, OpenZones, ParticleShifting, Particles, Simulation,
    SimulationBuilder, Vector,
};
use sphkit_boundaries::{profiles, Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_geometry::{Channel, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;
use std::sync::{Arc, Mutex};

const LENGTH: f64 = 4.0;
const NU: f64 = 0.1;
const P_IN: f64 = 3.2;
const DX: f64 = 1.0 / 16.0;

fn build(inlet: Inlet<2>) -> sphkit::Result<(Simulation<2, QuinticSpline>, Arc<Mutex<LifecycleStats>>)> {
    let res = Resolution::<2>::new(DX, DX, 1.0)?;
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0)?;
    // The developed flow for a gradient P_IN / LENGTH: u_max = G H² / (8 μ) = 1.
    let steady = profiles::parabolic_channel(channel.start(), dir, 0.5, 1.0)?;
    let mut particles: Vec<_> = channel.walls(DX, 3, 3.0 * DX)?.iter().map(|s| res.wall(s.pos)).collect();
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
    particles.extend(channel.fluid(DX, DX, LENGTH)?.into_iter().map(|x| res.fluid(x).with_velocity(steady(&x, 0.0))));
    let lifecycle = Lifecycle::new().inlet(0, inlet).outlet(1, Outlet::new("outlet"));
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
         parabola's); mass in {mass_in:.4}, out {mass_out:.4} over t = 3..8 (Poiseuille's for p_in / length {poiseuille:.4}); {left} through \
         the walls",
        P_IN / LENGTH,
        100.0 * worst / u_max,
        100.0 * shape,
        scale
    );
    for (b, u) in u_mid.iter().enumerate() {
        eprintln!("  band {b}: u {:.4}, parabola {:.4}", u / m, band_mean(b));
    }
    assert_eq!(left, 0, "fluid through the walls");
    // The pressure the inlet prescribes reaches the fluid: without the open-boundary terms the
    // gradient was 0.648 of 0.80 (−19 %).
    let lost = 1.0 - grad / (P_IN / LENGTH);
    assert!(lost.abs() < 0.05, "gradient {grad:.4} against {:.4}: {:.1} % lost", P_IN / LENGTH, 100.0 * lost);
    // The flow is developed: a parabola across the whole width.
    assert!(shape < 0.02, "profile's shape {:.2} % off the parabola", 100.0 * shape);
    // What comes in goes out, and it is near the flow the prescribed difference drives (the
    // flow runs a few per cent below the parabola of its own gradient: docs/validation.md).
    assert!((mass_in - mass_out).abs() < 0.02 * mass_in, "mass in {mass_in:.4}, out {mass_out:.4}");
    assert!((1.0 - mass_in / poiseuille).abs() < 0.1, "flow {mass_in:.4} against Poiseuille's {poiseuille:.4}");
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
