//! The set-up a new user tried by hand in about 70 lines of geometry and 260 of measuring code:
//! a 2D channel at 30° to the axes, a lifecycle inlet and outlet, started empty. With this crate
//! and the engine's probes the set-up is [`rotated_channel`] (under 25 lines), and the run fills
//! the channel and reaches Poiseuille flow: no fluid through the walls, the fluid count steady,
//! the flux through a section and the centreline velocity those of the parabola.

use std::sync::{Arc, Mutex};

use sphkit::{LifeStatus, Particles, Section, Simulation, SimulationBuilder, Vector, WallRepulsion};
use sphkit_boundaries::{profiles, Inlet, Lifecycle, LifecycleStats, Outlet};
use sphkit_geometry::{Channel, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

type Run = (Simulation<2, QuinticSpline>, Arc<Mutex<LifecycleStats>>, Channel);

/// Width 1, length 4, 16 across, ν = 0.1, centreline velocity 1 (Re ≈ 6.7), c0 = 10.
fn rotated_channel() -> sphkit::Result<Run> {
    let dx = 1.0 / 16.0;
    let res = Resolution::<2>::new(dx, dx, 1.0)?;
    let dir = Vector::<2>::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
    let channel = Channel::new(Vector::<2>::zeros(), dir, 4.0, 1.0)?;
    let velocity = profiles::parabolic_channel(channel.start(), dir, 0.5, 1.0)?;
    let mut particles: Vec<_> = channel.walls(dx, 3, 3.0 * dx)?.iter().map(|s| res.wall(s.pos)).collect();
    particles.extend(channel.inlet(dx)?.inlet(&res, 0, &QuinticSpline, &velocity));
    particles.extend(channel.outlet(dx)?.outlet(&res, 1));
    let lifecycle = Lifecycle::new().inlet(0, Inlet::new("inlet", velocity, 1.0)).outlet(1, Outlet::new("outlet"));
    let stats = lifecycle.stats();
    let sim = SimulationBuilder::new(Particles::from_inits(particles)?, QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, 0.1)?)
        .boundary(lifecycle)
        .term(WallRepulsion::default())
        .build()?;
    Ok((sim, stats, channel))
}

#[test]
fn a_channel_at_thirty_degrees_fills_from_empty_and_carries_poiseuille_flow() {
    let (mut sim, stats, channel) = rotated_channel().unwrap();
    let dx = 1.0 / 16.0;
    let mid = Section::new(channel.start() + channel.dir() * 2.0, channel.dir(), 0.5).unwrap();
    let (mut counts, mut fluxes, mut centre) = (Vec::new(), Vec::new(), Vec::new());
    let mut mass = Vec::new();
    let mut t = 0.0;
    while t < 12.0 - 1e-9 {
        t += 0.25;
        sim.run_until(t).unwrap();
        // Nothing beyond half a spacing behind either wall face.
        let beyond = sim.fluid_outside(|x| channel.to_channel(x).1.abs() <= 0.5 + 0.5 * dx);
        assert_eq!(beyond, 0, "fluid through a wall at t = {t}");
        if t > 8.0 - 1e-9 {
            let p = sim.particles();
            counts.push(p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count());
            fluxes.push(sim.flux(&mid));
            let v = sim.probe_velocity(&(channel.start() + channel.dir() * 2.0)).unwrap();
            centre.push(v.dot(&channel.dir()));
            let s = stats.lock().unwrap();
            mass.push((s.inlets[0].net_mass(), s.outlets[0].total_mass));
        }
    }
    let n = counts.len() as f64;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    // Full: the lattice holds 16 × 63 adults behind the new-borns' column.
    let (lo, hi) = (*counts.iter().min().unwrap(), *counts.iter().max().unwrap());
    let full = 16.0 * 63.0;
    assert!((lo as f64 / full - 1.0).abs() < 0.05 && (hi - lo) <= 32, "fluid count {lo}..{hi} against {full}");
    // Flux through the middle section: U_mean W = 2/3 per unit depth (ρ = 1), to 3 %.
    let q = mean(&fluxes);
    assert!((q / (2.0 / 3.0) - 1.0).abs() < 0.03, "flux {q} against 2/3 over {n} samples");
    // Centreline velocity at mid-length: 1, to 3 %.
    let u = mean(&centre);
    assert!((u - 1.0).abs() < 0.03, "centreline velocity {u}");
    eprintln!("rotated channel: fluid {lo}..{hi} of {full}, flux {q:.5} (2/3), centreline {u:.5} (1)");
    // Mass in and out over the last 4 s within 2 % of what came in.
    let ((i0, o0), (i1, o1)) = (mass[0], mass[mass.len() - 1]);
    eprintln!("rotated channel: mass in {:.4}, out {:.4} over t = 8 … 12", i1 - i0, o1 - o0);
    assert!(((i1 - i0) - (o1 - o0)).abs() < 0.02 * (i1 - i0), "in {} out {}", i1 - i0, o1 - o0);
    assert_eq!(sim.particles().count_status(LifeStatus::NewBorn), 16);
}
