//! A velocity inlet (the paper's lifecycle inlet) feeding a channel whose outlet holds a raised
//! pressure: 5 % of ρ0 c0², as a Windkessel outlet holds the blood's pressure well above the
//! fluid's dynamic pressure. The flow is plane Poiseuille's whatever the pressure level: the
//! incompressible equations see only its gradient. In the weakly compressible fluid the level
//! enters the discrete pressure term.
//!
//! The symmetric pressure term gives a uniform pressure `p` the force `−(2p/ρ) Σ_j V_j ∇_i W_ij`,
//! zero only on a regular arrangement. The inlet's arrangement is not regular: its new-borns
//! move on in one row while the mothers stay, so a gap opens behind the row and closes at each
//! birth, and at a raised pressure that force pulls the adults just past the row back into it.
//! The new-borns, whose velocity is prescribed, pass through them; each copy then lands among
//! adults whose continuity density does not see it appear, and the channel fills up without its
//! density rising: here the fluid grew by half in 8 time units, the new-borns' row packed to a
//! kernel sum of 1.6 times the lattice's while the adults there carried 1.02 ρ0. The difference
//! form beside the new-borns (`OpenBoundaryPressure::beside_inlets()`), which no uniform
//! pressure moves, keeps the channel at its lattice's fill, its flow and its pressure.
//!
//! Width 1, length 4, 16 particles across, ν = 0.1, ρ0 = 1, c0 = 40, inlet profile the parabola
//! of centreline speed 1 (mean 2/3), reversible outlet at 80, Shepard filter every 20 steps (as in
//! the carotid); the channel starts full of the developed flow at the density of the outlet's
//! pressure and is measured over t = 3..8 (the viscous time `H²/(π² ν)` is 1), every 0.25.
//! `cargo test --release --test inlet_background_pressure -- --nocapture`; docs/validation.md,
//! "A velocity inlet under a raised pressure".

use sphkit::{LifeStatus, Material, OpenBoundaryPressure, Particles, ShepardFilter, SimulationBuilder, Vector};
use sphkit_boundaries::profiles;
use sphkit_boundaries::{Inlet, Lifecycle, Outlet};
use sphkit_geometry::{Channel, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const LENGTH: f64 = 4.0;
const DX: f64 = 1.0 / 16.0;
const NU: f64 = 0.1;
const P_OUT: f64 = 80.0;

/// What the channel did over t = 3..8.
#[derive(Debug)]
struct Run {
    /// Fluid particles (the outlet's zone included) at t = 3 and at the end.
    fluid: (usize, usize),
    /// Adults in the middle slab 1 < x < 3 over the lattice's count there, mean and largest.
    fill: (f64, f64),
    /// Mean velocity along the channel of the middle slab's adults, over the inlet's mean.
    flow: f64,
    /// Mean pressure of the middle slab's adults less the outlet's, over the Poiseuille drop from
    /// the slab's middle to the outlet.
    excess: f64,
    /// Mass born over t = 3..8, net of backflow, over the inlet's prescribed mass flux.
    births: f64,
}

fn run(open_pressure: bool) -> Run {
    let res = Resolution::<2>::new(DX, DX, 1.0).unwrap();
    let dir = Vector::<2>::x();
    let channel = Channel::new(Vector::<2>::zeros(), dir, LENGTH, 1.0).unwrap();
    let fluid = NewtonianFluid::new(1.0, 40.0, NU).unwrap();
    let rho = Material::<2>::density(&fluid, P_OUT);
    let steady = profiles::parabolic_channel(channel.start(), dir, 0.5, 1.0).unwrap();
    let mut particles: Vec<_> = channel.walls(DX, 3, 5.0 * DX).unwrap().iter().map(|s| res.wall(s.pos)).collect();
    particles.extend(channel.inlet(DX).unwrap().inlet(&res, 0, &QuinticSpline, &steady).into_iter().map(|mut q| {
        if q.status == LifeStatus::NewBorn {
            q.rho = rho;
        }
        q
    }));
    particles.extend(channel.outlet(DX).unwrap().outlet(&res, 1));
    particles.extend(channel.fluid(DX, DX, LENGTH).unwrap().into_iter().map(|x| {
        let mut q = res.fluid(x).with_velocity(steady(&x, 0.0));
        q.rho = rho;
        q
    }));
    let inflow = profiles::parabolic_channel(channel.start(), dir, 0.5, 1.0).unwrap();
    let lifecycle = Lifecycle::new()
        .inlet(0, Inlet::new("inlet", inflow, 1.0))
        .outlet(1, Outlet::new("outlet").with_pressure(P_OUT).reversible(dir));
    let stats = lifecycle.stats();
    let mut builder = SimulationBuilder::new(Particles::from_inits(particles).unwrap(), QuinticSpline)
        .material(fluid)
        .boundary(lifecycle)
        .term(ShepardFilter { every: 20 });
    if open_pressure {
        builder = builder.term(OpenBoundaryPressure::beside_inlets());
    }
    let mut sim = builder.build().unwrap();
    let count = |sim: &sphkit::Simulation<2, QuinticSpline>| {
        let p = sim.particles();
        p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count()
    };
    sim.run_until(3.0).unwrap();
    let start = count(&sim);
    let born0 = stats.lock().unwrap().inlets[0].net_mass();
    // Lattice sites in the slab: 16 across, 32 along.
    let sites = (1.0 / DX) * (2.0 / DX);
    let (mut fill, mut fill_max, mut u, mut p_mean, mut samples) = (0.0, 0.0f64, 0.0, 0.0, 0);
    for k in 1..=20 {
        sim.run_until(3.0 + 0.25 * k as f64).unwrap();
        let p = sim.particles();
        let mid: Vec<usize> = p
            .alive_indices()
            .filter(|&i| p.status()[i] == LifeStatus::Adult && (p.pos()[i][0] - 2.0).abs() < 1.0)
            .collect();
        let n = mid.len() as f64;
        fill += n / sites;
        fill_max = fill_max.max(n / sites);
        u += mid.iter().map(|&i| p.vel()[i][0]).sum::<f64>() / n;
        p_mean += mid.iter().map(|&i| p.p()[i]).sum::<f64>() / n;
        samples += 1;
    }
    let s = samples as f64;
    let born = stats.lock().unwrap().inlets[0].net_mass() - born0;
    // Mean speed 2/3 across a width 1 at the lattice's density (the births' spacing): mass flux
    // 2/3 per unit time; the Poiseuille gradient 8 μ u_max / H² = 0.8, over the 2 from the slab's
    // middle to the outlet.
    let run = Run {
        fluid: (start, count(&sim)),
        fill: (fill / s, fill_max),
        flow: u / s / (2.0 / 3.0),
        excess: (p_mean / s - P_OUT) / (0.8 * 2.0),
        births: born / (5.0 * 2.0 / 3.0),
    };
    println!("{} form beside the new-borns: {run:?}", if open_pressure { "difference" } else { "symmetric" });
    run
}

#[test]
fn the_difference_form_beside_a_velocity_inlet_keeps_a_channel_at_a_raised_pressure_full_and_flowing() {
    let r = run(true);
    let grown = r.fluid.1 as f64 / r.fluid.0 as f64 - 1.0;
    assert!(grown.abs() < 0.01, "the fluid changed by {:.1} % ({} → {})", 100.0 * grown, r.fluid.0, r.fluid.1);
    assert!(
        (r.fill.0 - 1.0).abs() < 0.02 && r.fill.1 < 1.03,
        "the middle holds {:.3} (at most {:.3}) of its lattice",
        r.fill.0,
        r.fill.1
    );
    assert!((r.flow - 1.0).abs() < 0.03, "the middle's flow is {:.4} of the inlet's", r.flow);
    assert!((r.births - 1.0).abs() < 0.01, "births {:.4} of the prescribed flux", r.births);
    // Within 1 % of the pressure level (0.8 of 80, half a Poiseuille drop).
    assert!(
        (r.excess - 1.0).abs() < 0.5,
        "the middle's pressure stands {:.2} Poiseuille drops above the outlet's",
        r.excess
    );
}

#[test]
fn the_symmetric_form_lets_the_adults_pile_up_at_a_velocity_inlet_under_a_raised_pressure() {
    let r = run(false);
    let grown = r.fluid.1 as f64 / r.fluid.0 as f64 - 1.0;
    assert!(
        grown > 0.1 && r.fill.1 > 1.3,
        "the fluid grew by {:.1} % ({} → {}), the middle to {:.3} of its lattice",
        100.0 * grown,
        r.fluid.0,
        r.fluid.1,
        r.fill.1
    );
}
