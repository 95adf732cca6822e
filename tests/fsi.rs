//! Fluid–structure interaction: a channel whose walls are free elastic layers on fixed ones
//! (cases/src/elastic_channel.rs, coarse). The fluid pressure compresses each wall by the
//! thin-layer amount `p t / M` (measured 0.92 and 1.10 times it at 10 across, E = 30 and 60;
//! 1.21 at 20), no fluid particle gets through, and the flow stays Poiseuille; a wall twice as
//! stiff gives the deflection its own modulus predicts, so the solid's stiffness, not the
//! repulsive force, holds the fluid. A lone free wall particle, the carotid's probe, stays put.

use sphkit_cases::elastic_channel as case;

#[test]
fn elastic_walls_deflect_by_thin_layer_theory() {
    for youngs in [30.0, 60.0] {
        let mut cfg = case::Config::new(10);
        cfg.youngs = youngs;
        let (_, out) = case::run(&cfg, 2.0, |_| Ok(())).unwrap();
        println!("E = {youngs}: {out:?}");
        let ratio = out.deflection / out.theory;
        assert!((0.75..=1.33).contains(&ratio), "E = {youngs}: deflection {} vs theory {}", out.deflection, out.theory);
        assert_eq!(out.crossed, 0, "E = {youngs}: fluid particles through the wall");
        assert!((out.u_centre - case::U_MAX).abs() < 0.1, "E = {youngs}: centreline velocity {}", out.u_centre);
    }
}

#[test]
fn rigid_walls_hold_the_same_flow() {
    let mut cfg = case::Config::new(10);
    cfg.rigid = true;
    let (_, out) = case::run(&cfg, 2.0, |_| Ok(())).unwrap();
    println!("rigid: {out:?}");
    assert_eq!(out.crossed, 0);
    assert!((out.u_centre - case::U_MAX).abs() < 0.1, "centreline velocity {}", out.u_centre);
}

/// A lone free particle of a stiff wall behind a single layer of dummy particles, held only by
/// the fixed wall-material sites within 1.5 spacings (the carotid's `--elastic-wall` probe), under
/// fluid at rest with a background pressure. Most of its kernel support is dummy wall and
/// fluid, which its solid-only continuity does not see. When its own stress acted against them,
/// a tension pulled it towards the fluid, its density fell further and it ran away: here it
/// blew up at step 830 of 1601, and so did the carotid probe at t = 0.056 s.
#[test]
fn lone_free_wall_particle_stays_put() {
    use sphkit::{LifeStatus, ParticleInit, Particles, SimulationBuilder, SolverParams, Vector, WallRepulsion};
    use sphkit_boundaries::Periodic;
    use sphkit_kernels::QuinticSpline;
    use sphkit_materials::{JaumannElastic, NewtonianFluid};
    let (dx, nx, ny): (f64, i32, i32) = (0.05, 10, 6);
    let length = nx as f64 * dx;
    let (rho_f, c0, p_b) = (1.0, 10.0, 1.0);
    // P-wave speed 17 times the fluid's sound speed, ν = 0.49, as the carotid wall's.
    let (rho_s, nu) = (1.05, 0.49);
    let m_over_e = (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let youngs = rho_s * (17.0 * c0) * (17.0 * c0) / m_over_e;
    let at = |i: i32, j: i32, k: i32| Vector::<3>::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * dx;
    let vol = dx * dx * dx;
    let mut inits = Vec::new();
    for i in 0..nx {
        for k in 0..nx {
            for j in 0..ny {
                inits.push(ParticleInit::new(at(i, j, k), rho_f * vol, rho_f, dx));
            }
            // One dummy layer below the fluid, three above it.
            for j in [-1, ny, ny + 1, ny + 2] {
                inits.push(ParticleInit::new(at(i, j, k), rho_f * vol, rho_f, dx).with_status(LifeStatus::Wall));
            }
        }
    }
    let (c, depth): (i32, i32) = (nx / 2, -2);
    for i in c - 1..=c + 1 {
        for k in c - 1..=c + 1 {
            for j in depth - 1..=depth {
                if (i - c).pow(2) + (j - depth).pow(2) + (k - c).pow(2) > 2 {
                    continue;
                }
                let p = ParticleInit::new(at(i, j, k), rho_s * vol, rho_s, dx).with_material(1);
                inits.push(if (i, j, k) == (c, depth, c) { p.with_group(1) } else { p.with_fixed(true) });
            }
        }
    }
    let periodic =
        Periodic::new(Vector::<3>::new(0.0, -1.0, 0.0), Vector::<3>::new(length, 1.0, length), [true, false, true]);
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(rho_f, c0, 0.01).unwrap().with_background_pressure(p_b).unwrap())
        .material(JaumannElastic::new(rho_s, youngs, nu).unwrap())
        .boundary(periodic.unwrap())
        .params(SolverParams::default())
        .term(WallRepulsion { strength: sphkit::RepulsionStrength::Absolute(1.0), cutoff: 1.0 })
        .build()
        .unwrap();
    // 400 P-wave transits of a spacing: about 1600 steps.
    let t_end = 400.0 * dx / (17.0 * c0);
    let mut largest = 0.0f64;
    while sim.time() < t_end {
        sim.step().unwrap();
        let p = sim.particles();
        let i = p.alive_indices().find(|&i| p.group()[i] == 1).unwrap();
        largest = largest.max((p.pos()[i] - p.init_pos()[i]).norm());
    }
    println!("{} steps, largest displacement of the free particle {:.3e} dx", sim.step_count(), largest / dx);
    assert!(largest < 0.01 * dx, "the free wall particle moved {:.3e} dx", largest / dx);
}
