//! The Jaumann elastic solid in the SPH solver, in 2D and 3D:
//! - objectivity: a body carried through a rigid rotation keeps the magnitude of its stress,
//!   which turns with it (`S → R S0 Rᵀ`);
//! - energy: a free elastic body without damping conserves kinetic + elastic energy;
//! - tensile instability: a lattice under uniform tension clumps without artificial stress and
//!   stays regular with it, or with hourglass control;
//! - hourglass control: no force for an affine deformation, a restoring force against a zigzag.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{
    ArtificialStress, HourglassControl, Kernel, ParticleInit, Particles, Simulation, SimulationBuilder, SolverParams,
    Tensor, Terms, Vector,
};
use sphkit_boundaries::Periodic;
use sphkit_kernels::CubicSpline;
use sphkit_materials::JaumannElastic;

/// Kinetic and elastic energy, `Σ m v²/2` and `Σ V (p²/2K + S:S/4G)`; in 2D (plane strain) the
/// out-of-plane deviatoric stress `S_zz = −(S_xx + S_yy)` is part of `S:S`.
fn energies<const D: usize, K: Kernel<D>>(sim: &Simulation<D, K>, m: &JaumannElastic) -> (f64, f64) {
    let p = sim.particles();
    let (mut ke, mut pe) = (0.0, 0.0);
    for i in p.alive_indices() {
        ke += 0.5 * p.mass()[i] * p.vel()[i].norm_squared();
        let pr = m.c0 * m.c0 * (p.rho()[i] - m.rho0);
        let s = p.stress()[i];
        let szz = if D == 2 { s.trace() } else { 0.0 };
        let vol = p.mass()[i] / p.rho()[i];
        pe += vol * (pr * pr / (2.0 * m.bulk_modulus) + (s.norm_squared() + szz * szz) / (4.0 * m.shear_modulus));
    }
    (ke, pe)
}

/// A traceless symmetric stress with all components set.
fn deviatoric<const D: usize>(scale: f64) -> Tensor<D> {
    let mut s = Tensor::<D>::from_fn(|a, b| if a == b { 0.0 } else { 0.4 * (1 + a + b) as f64 });
    s[(0, 0)] = 1.0;
    s[(D - 1, D - 1)] = -1.0;
    s * scale
}

/// Rotation by `theta` about the last axis (2D: the plane's normal; 3D: z).
fn rotation<const D: usize>(theta: f64) -> Tensor<D> {
    let mut r = Tensor::<D>::identity();
    let (s, c) = theta.sin_cos();
    r[(0, 0)] = c;
    r[(0, 1)] = -s;
    r[(1, 0)] = s;
    r[(1, 1)] = c;
    r
}

/// A ball of the elastic solid with a uniform deviatoric stress `S0`, carried through a quarter
/// turn: every step the positions are rotated exactly and the velocities set to the rigid field
/// `ω × x`; the solver integrates density and stress from its SPH velocity gradient. Returns the
/// largest relative change of `|S|` and the largest relative distance from `R S0 Rᵀ`.
fn rigid_rotation<const D: usize>(correct: bool) -> (f64, f64) {
    let m = JaumannElastic::new(1000.0, 2.0e4, 0.3975).unwrap();
    let dx = 0.05;
    let radius = 0.5;
    let s0 = deviatoric::<D>(1.0e4);
    let omega = 1.0;
    let mut spin = Tensor::<D>::zeros();
    spin[(0, 1)] = -omega;
    spin[(1, 0)] = omega;
    let inits: Vec<_> = lattice(Vector::<D>::repeat(-radius), Vector::<D>::repeat(radius), dx)
        .into_iter()
        .filter(|x| x.norm() < radius)
        .map(|x| {
            ParticleInit::new(x, m.rho0 * dx.powi(D as i32), m.rho0, 1.3 * dx)
                .with_stress(s0)
                .with_velocity(spin * x)
                .with_fixed(true)
        })
        .collect();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), CubicSpline)
        .material(m)
        .terms({
            let mut t = sphkit::Terms::default();
            t.set(correct.then_some(sphkit::GradientCorrection));
            t
        })
        .build()
        .unwrap();
    let t_end = 0.5 * PI / omega;
    let steps = (t_end / sim.dt()).ceil() as usize;
    let dt = t_end / steps as f64;
    let turn = rotation::<D>(omega * dt);
    for _ in 0..steps {
        sim.step_with(dt).unwrap();
        let p = sim.particles_mut();
        for i in 0..p.len() {
            let x = turn * p.pos()[i];
            p.pos_mut()[i] = x;
            p.vel_mut()[i] = spin * x;
        }
    }
    let r = rotation::<D>(omega * sim.time());
    let expected = r * s0 * r.transpose();
    let p = sim.particles();
    let (mut d_mag, mut d_rot) = (0.0f64, 0.0f64);
    for i in p.alive_indices() {
        let s = p.stress()[i];
        d_mag = d_mag.max((s.norm() / s0.norm() - 1.0).abs());
        d_rot = d_rot.max((s - expected).norm() / s0.norm());
    }
    (d_mag, d_rot)
}

#[test]
fn rigid_rotation_keeps_stress_magnitude_2d_3d() {
    let (m2, r2) = rigid_rotation::<2>(true);
    let (m3, r3) = rigid_rotation::<3>(true);
    println!("quarter turn: 2D |S| change {m2:.2e}, distance from R S0 Rᵀ {r2:.2e}; 3D {m3:.2e}, {r3:.2e}");
    // Without the rotation terms S would stay S0: a distance of order 1 from R S0 Rᵀ.
    for (mag, rot) in [(m2, r2), (m3, r3)] {
        assert!(mag < 1e-3, "stress magnitude changed by {mag}");
        assert!(rot < 5e-3, "stress did not turn with the body: {rot}");
    }
}

/// A free block of the elastic solid (no walls, no damping) set ringing by a smooth velocity
/// field; returns the largest relative drift of the total energy (kinetic, elastic and that of
/// the hourglass springs) over `periods` transits of a P wave across the block, and its largest
/// relative gain.
fn free_body_energy<const D: usize>(correct: bool, hourglass: Option<f64>, periods: f64) -> (f64, f64) {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975).unwrap();
    let n = if D == 2 { 16 } else { 10 };
    let dx = 0.1 / n as f64;
    let side = 0.1;
    let inits: Vec<_> = lattice(Vector::<D>::zeros(), Vector::<D>::repeat(side), dx)
        .into_iter()
        .map(|x| {
            let c = x / side - Vector::<D>::repeat(0.5);
            // Stretch along x, shear across the others: both bulk and deviatoric stress.
            let mut v = Vector::<D>::zeros();
            v[0] = 0.05 * (PI * c[0]).sin();
            v[1] = 0.05 * (PI * c[0]).cos() * c[1];
            ParticleInit::new(x, m.rho0 * dx.powi(D as i32), m.rho0, 1.3 * dx).with_velocity(v)
        })
        .collect();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), CubicSpline)
        .material(m)
        .terms({
            let mut t = Terms::default();
            t.set(correct.then_some(sphkit::GradientCorrection));
            t.set(hourglass.map(|alpha| HourglassControl { alpha }));
            t
        })
        .build()
        .unwrap();
    let (k0, p0) = energies(&sim, &m);
    let e0 = k0 + p0;
    let t_end = periods * side / m.longitudinal_wave_speed();
    let mut drift = 0.0f64;
    let mut gain = f64::NEG_INFINITY;
    let mut exchanged = 0.0f64;
    for q in 1..=20 {
        sim.run_until(q as f64 * t_end / 20.0).unwrap();
        let (k, p) = energies(&sim, &m);
        let e = k + p + sim.hourglass_energy();
        drift = drift.max((e / e0 - 1.0).abs());
        gain = gain.max(e / e0 - 1.0);
        exchanged = exchanged.max(p / e0);
    }
    // The check means something only if energy actually moves between kinetic and elastic.
    assert!(exchanged > 0.3, "elastic energy reached only {exchanged} of the total");
    (drift, gain)
}

#[test]
fn free_elastic_body_conserves_energy_2d_3d() {
    for correct in [false, true] {
        let (d2, _) = free_body_energy::<2>(correct, None, 6.0);
        let (d3, _) = free_body_energy::<3>(correct, None, 4.0);
        println!("gradient correction {correct}: energy drift 2D {:.3} %, 3D {:.3} %", 100.0 * d2, 100.0 * d3);
        assert!(d2 < 5e-3 && d3 < 5e-3, "energy drift 2D {d2}, 3D {d3}");
    }
}

#[test]
fn hourglass_control_never_adds_energy_2d_3d() {
    // Its pair force holds the deformation gradients fixed, so it is not the exact gradient of
    // its spring energy and the total is not conserved: it may only take energy out.
    let (d2, g2) = free_body_energy::<2>(true, Some(5.0), 6.0);
    let (d3, g3) = free_body_energy::<3>(true, Some(5.0), 4.0);
    println!(
        "hourglass control α = 5: energy drift 2D {:.2} % (largest gain {:.3} %), 3D {:.2} % ({:.3} %)",
        100.0 * d2,
        100.0 * g2,
        100.0 * d3,
        100.0 * g3
    );
    assert!(g2 < 5e-3 && g3 < 5e-3, "hourglass control added energy: 2D {g2}, 3D {g3}");
}

/// A periodic lattice under uniform tension `σ_xx` with a small random velocity; returns the
/// smallest particle distance (in dx) and the growth of the largest speed after 100 acoustic
/// crossings of a particle spacing.
fn tension_lattice<const D: usize>(artificial_stress: bool, hourglass: bool) -> (f64, f64) {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975).unwrap();
    let dx = 0.01;
    let n = if D == 2 { 20.0 } else { 10.0 };
    let hi = Vector::<D>::repeat(n * dx);
    let tension = 2.0e4;
    // σ = −pI + S = diag(T, 0, …): the mean stress carried by the pressure, the rest by S.
    let p = -tension / D as f64;
    let mut s = Tensor::<D>::zeros();
    for k in 0..D {
        s[(k, k)] = if k == 0 { tension + p } else { p };
    }
    let rho = m.rho0 + p / (m.c0 * m.c0);
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let v0 = 1e-3;
    let inits: Vec<_> = lattice(Vector::<D>::zeros(), hi, dx)
        .into_iter()
        .map(|x| {
            let v = Vector::<D>::from_fn(|_, _| rnd()) * v0;
            ParticleInit::new(x, m.rho0 * dx.powi(D as i32), rho, 1.3 * dx).with_stress(s).with_velocity(v)
        })
        .collect();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), CubicSpline)
        .material(m)
        .boundary(Periodic::all(Vector::<D>::zeros(), hi).unwrap())
        .params(SolverParams { density_band: (0.5, 1.5), ..Default::default() })
        .terms({
            let mut t = Terms::default();
            t.set(artificial_stress.then(ArtificialStress::default));
            t.set(hourglass.then_some(HourglassControl { alpha: 5.0 }));
            t
        })
        .build()
        .unwrap();
    sim.run_until(100.0 * dx / m.c0).unwrap();
    let p = sim.particles();
    let pb = sim.periodic();
    let mut dmin = f64::INFINITY;
    for i in p.alive_indices() {
        for j in sim.neighbours().of(i) {
            let j = j as usize;
            if j != i {
                dmin = dmin.min(pb.min_image(p.pos()[i] - p.pos()[j]).norm());
            }
        }
    }
    let vmax = p.vel().iter().map(|v| v.norm()).fold(0.0, f64::max);
    (dmin / dx, vmax / v0)
}

#[test]
fn artificial_stress_removes_the_tensile_instability_2d_3d() {
    for (dim, off, on) in [
        (2, tension_lattice::<2>(false, false), tension_lattice::<2>(true, false)),
        (3, tension_lattice::<3>(false, false), tension_lattice::<3>(true, false)),
    ] {
        println!(
            "{dim}D under tension: without artificial stress min distance {:.3} dx, speed ×{:.0}; with it {:.3} dx, ×{:.1}",
            off.0, off.1, on.0, on.1
        );
        // Measured: without, 0.84 / 0.78 dx and ×340 / ×250 (2D / 3D); with ε = 0.3, 0.998 /
        // 0.996 dx and ×7 / ×29 (the 3D lattice still grows slowly, without clumping).
        assert!(off.0 < 0.9 && off.1 > 100.0, "{dim}D: no tensile instability without artificial stress: {off:?}");
        assert!(on.0 > 0.98 && on.1 < 50.0, "{dim}D: lattice not kept regular with artificial stress: {on:?}");
    }
}

#[test]
fn hourglass_control_keeps_the_tensile_lattice_regular_2d_3d() {
    for (dim, hg) in [(2, tension_lattice::<2>(false, true)), (3, tension_lattice::<3>(false, true))] {
        println!("{dim}D under tension with hourglass control α = 5: min distance {:.3} dx, speed ×{:.1}", hg.0, hg.1);
        assert!(hg.0 > 0.98 && hg.1 < 50.0, "{dim}D: lattice not kept regular by hourglass control: {hg:?}");
    }
}

/// Accelerations of a resting block at `x = A X + zigzag` with no stress, so that only
/// hourglass control acts: returns the largest |a| and the power `Σ m a·u` of the forces on the
/// zigzag displacement `u`.
fn hourglass_response<const D: usize>(zigzag: f64) -> (f64, f64) {
    let m = JaumannElastic::new(1000.0, 2.0e6, 0.3975).unwrap();
    let dx = 0.01;
    let mut a = Tensor::<D>::identity();
    a[(0, 0)] = 1.01;
    a[(0, 1)] = 0.02;
    a[(1, 0)] = -0.01;
    a[(D - 1, D - 1)] -= 0.01;
    let inits: Vec<_> = lattice(Vector::<D>::zeros(), Vector::<D>::repeat(8.0 * dx), dx)
        .into_iter()
        .map(|x0| {
            // Alternating from one column to the next: no SPH velocity gradient sees it.
            let column = (x0[0] / dx).floor() as i64;
            let mut du = Vector::<D>::zeros();
            du[1] = if column % 2 == 0 { zigzag * dx } else { -zigzag * dx };
            ParticleInit::new(a * x0 + du, m.rho0 * dx.powi(D as i32), m.rho0, 1.3 * dx).with_init_pos(x0)
        })
        .collect();
    let sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), CubicSpline)
        .material(m)
        .term(sphkit::GradientCorrection)
        .term(HourglassControl { alpha: 5.0 })
        .build()
        .unwrap();
    let p = sim.particles();
    let (mut amax, mut power) = (0.0f64, 0.0);
    for i in p.alive_indices() {
        amax = amax.max(p.acc()[i].norm());
        // Slots may be reordered: find the zigzag of this particle from its reference column.
        let column = (p.init_pos()[i][0] / dx).floor() as i64;
        let du = if column % 2 == 0 { 1.0 } else { -1.0 } * zigzag * dx;
        power += p.mass()[i] * p.acc()[i][1] * du;
    }
    (amax, power)
}

#[test]
fn hourglass_control_ignores_affine_motion_and_resists_zigzags_2d_3d() {
    for dim in [2, 3] {
        let ((a_affine, _), (a_zig, power)) = if dim == 2 {
            (hourglass_response::<2>(0.0), hourglass_response::<2>(1e-3))
        } else {
            (hourglass_response::<3>(0.0), hourglass_response::<3>(1e-3))
        };
        println!("{dim}D: affine max |a| {a_affine:.2e}, zigzag max |a| {a_zig:.2e}, power {power:.2e}");
        assert!(a_affine < 1e-6 * a_zig, "{dim}D: hourglass force on an affine deformation: {a_affine} vs {a_zig}");
        assert!(power < 0.0, "{dim}D: hourglass force does not resist the zigzag: power {power}");
    }
}
