//! Steady Poiseuille flow in a 3D pipe 10 particles across, periodic along its axis and driven
//! by a body force, with its particles cut from the lattice (a staircase wall), packed
//! (`sphkit_geometry::Packing`) and in body-fitted rings (`pipe_rings`): the packed pipe is
//! closer to the analytic profile `u = F (R² − r²) / (4ν)` than the lattice.
//!
//! R = 0.5, ν = 0.1, ρ0 = 1, F = 1.6 (centreline velocity 1), c0 = 10, 12 spacings of axis,
//! three wall layers, run to t = 5 (the slowest mode of the start-up decays as
//! `exp(−5.78 ν t / R²)`, to 1e-5 by then).
//!
//! The wall shear stress (`Simulation::wall_shears`, 64 sites on the cylinder) of the ring pipe
//! is within 1 % of the force balance `ρ F R/2`; the packed and lattice pipes' are printed (7.5 %
//! and 20 % below it, `docs/validation.md`: their walls are rough at the scale of a spacing, and
//! the velocity gradient at the geometric cylinder need not carry the whole friction there; not
//! yet measured term by term).
//!
//! The ring pipe's wall shear against `4 μ Q/(π R³)` of its measured flow rate, 10 and 20
//! across (those two pipes started from Poiseuille's profile): the ring pipe carries more flow
//! than Poiseuille's for the same wall shear (its no-slip surface sits a little outside the
//! cylinder), by an amount that falls as the square of the spacing; 20 across it is within the
//! 3 % the hemodynamics issue asks.
//!
//! In the ring pipe, a reversing Womersley flow (α = 2, the oscillating force five times the
//! mean): the wall shear's mean, first-harmonic amplitude and phase against the analytic
//! `−μ ∂u/∂r` at the wall (bounds 5 % and 10°), its OSI printed beside the exact one.
//!
//! And Womersley flow in the same pipes, driven by `F(t) = F0 + F1 cos ωt` at α = 2 (applied by
//! a user's boundary that adds `F(t) dt` to the fluid's velocities each step: the engine's
//! body force is constant), against the analytic profile over the second cycle: the packed
//! pipe closer again.

use sphkit::geometry::lattice;
use sphkit::nalgebra::Complex;
use sphkit::{
    Boundary, LifeStatus, ParticleInit, Particles, PeriodicBox, Section, Simulation, SimulationBuilder, SolverParams,
    StepContext, Vector, WallSite,
};
use sphkit_boundaries::profiles::{Womersley, WomersleyGeometry};
use sphkit_boundaries::Periodic;
use sphkit_geometry::{pipe_rings, Packing, Resolution, Sample, TaperedTube};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const R: f64 = 0.5;
const DX: f64 = 0.1;
const NU: f64 = 0.1;
const F: f64 = 1.6;
const LX: f64 = 12.0 * DX;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Layout {
    Lattice,
    Packed,
    Rings,
}

fn radius(x: &Vector<3>) -> f64 {
    (x[1] * x[1] + x[2] * x[2]).sqrt()
}

fn exact(r: f64) -> f64 {
    F * (R * R - r * r).max(0.0) / (4.0 * NU)
}

fn build(layout: Layout, pulse: Option<Pulse>) -> Simulation<3, QuinticSpline> {
    let axis = Vector::<3>::new(1.0, 0.0, 0.0);
    let (fluid, wall): (Vec<Sample<3>>, Vec<Sample<3>>) = match layout {
        Layout::Lattice => {
            let b = R + 3.0 * DX;
            let sites = lattice(Vector::<3>::new(0.0, -b, -b), Vector::<3>::new(LX, b, b), DX);
            let at = |x: Vector<3>| Sample { pos: x, volume: DX.powi(3) };
            (
                sites.iter().filter(|x| radius(x) < R).map(|&x| at(x)).collect(),
                sites.iter().filter(|x| radius(x) >= R && radius(x) < b).map(|&x| at(x)).collect(),
            )
        }
        Layout::Packed => {
            let tube = TaperedTube::new(-axis, axis * (LX + 1.0), R, R).unwrap();
            let periodic = PeriodicBox {
                min: Vector::<3>::zeros(),
                max: Vector::<3>::new(LX, 9.0, 9.0),
                axes: [true, false, false],
            };
            let res = Resolution::<3>::new(DX, DX, 1.0).unwrap();
            let packed = Packing { periodic, ..Packing::default() }.pack(&tube, &res, &QuinticSpline).unwrap();
            let mut fluid = packed.fluid.clone();
            if std::env::var("NUMBER_VOLUME").is_ok() {
                let periodic = PeriodicBox {
                    min: Vector::<3>::zeros(),
                    max: Vector::<3>::new(LX, 9.0, 9.0),
                    axes: [true, false, false],
                };
                for s in fluid.iter_mut() {
                    let sum: f64 = packed
                        .fluid
                        .iter()
                        .chain(&packed.wall)
                        .map(|t| sphkit::Kernel::<3>::w(&QuinticSpline, periodic.min_image(s.pos - t.pos).norm(), DX))
                        .sum();
                    s.volume = 1.0 / sum;
                }
            }
            (fluid, packed.wall)
        }
        Layout::Rings => {
            let pipe = pipe_rings(Vector::<3>::zeros(), axis, R, LX, DX, 3).unwrap();
            (pipe.fluid, pipe.wall)
        }
    };
    let init = |s: &Sample<3>| ParticleInit::new(s.pos, s.volume, 1.0, DX);
    let inits = fluid.iter().map(init).chain(wall.iter().map(|s| init(s).with_status(LifeStatus::Wall)));
    let builder = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, NU).unwrap())
        .boundary(Periodic::along(0, 0.0, LX).unwrap());
    match pulse {
        None => builder.params(SolverParams { body_force: axis * F, ..Default::default() }),
        Some(p) => builder.boundary(p),
    }
    .build()
    .unwrap()
}

/// A body force along the axis that varies in time, `F0 + F1 cos ωt`, as a user's boundary:
/// after each drift it adds `F(t) dt` to the fluid's velocities (first order in dt; dt/T is
/// below 1e-3 here).
#[derive(Debug, Clone, Copy)]
struct Pulse {
    f0: f64,
    f1: f64,
    omega: f64,
}

impl Boundary<3> for Pulse {
    fn name(&self) -> &str {
        "pulsatile body force"
    }

    fn after_drift(&mut self, ctx: &mut StepContext<'_, 3>) -> sphkit::Result<()> {
        let f = self.f0 + self.f1 * (self.omega * ctx.time).cos();
        let fields = ctx.particles.fields();
        for (v, s) in fields.vel.iter_mut().zip(fields.status.iter()) {
            if *s == LifeStatus::Adult {
                v[0] += f * ctx.dt;
            }
        }
        Ok(())
    }
}

/// (largest error of the mean velocity over bins one spacing wide in the distance from the
/// wall, root-mean-square error over the particles), both over the centreline velocity 1.
fn errors(sim: &Simulation<3, QuinticSpline>) -> (f64, f64) {
    let p = sim.particles();
    let bins = (R / DX).round() as usize;
    let mut sum = vec![(0.0, 0.0, 0usize); bins];
    let (mut sq, mut n) = (0.0, 0usize);
    for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
        let r = radius(&p.pos()[i]);
        let (u, e) = (p.vel()[i][0], exact(r));
        let b = ((((R - r) / DX).max(0.0)) as usize).min(bins - 1);
        sum[b].0 += u;
        sum[b].1 += e;
        sum[b].2 += 1;
        sq += (u - e).powi(2);
        n += 1;
    }
    let bins: Vec<String> =
        sum.iter().map(|b| format!("{:.3}/{:.3}", b.0 / b.2.max(1) as f64, b.1 / b.2.max(1) as f64)).collect();
    eprintln!("  SPH/exact by bin from the wall: {}", bins.join(", "));
    let worst = sum.iter().filter(|b| b.2 > 0).map(|b| (b.0 - b.1).abs() / b.2 as f64).fold(0.0, f64::max);
    (worst, (sq / n as f64).sqrt())
}

#[test]
fn a_packed_pipe_is_closer_to_poiseuille_than_the_lattice() {
    let mut result = Vec::new();
    for layout in [Layout::Lattice, Layout::Packed, Layout::Rings] {
        let mut sim = build(layout, None);
        sim.run_until(5.0).unwrap();
        let (worst, rms) = errors(&sim);
        let left = sim.fluid_outside(|x| radius(x) < R + 0.5 * DX);
        eprintln!(
            "{layout:?}: {} fluid, profile error {:.2} % (bins), {:.2} % (rms over particles) of the centreline velocity; {left} outside",
            sim.particles().count_status(LifeStatus::Adult),
            100.0 * worst,
            100.0 * rms
        );
        assert_eq!(left, 0, "{layout:?}: fluid through the wall");
        // Wall shear on the cylinder against ρ F R/2 (the force balance) and 4 μ Q/(π R³) of the
        // measured flow rate.
        let sites = cylinder_sites();
        let tau: Vec<f64> = sim.wall_shears(&sites, 3.0 * DX).iter().map(|s| s.expect("a fit").stress[0]).collect();
        let mean = tau.iter().sum::<f64>() / tau.len() as f64;
        let spread = tau.iter().map(|t| (t / mean - 1.0).abs()).fold(0.0, f64::max);
        let q = sim.flux(&Section::new(Vector::<3>::new(0.5 * LX, 0.0, 0.0), Vector::<3>::x(), R + DX).unwrap());
        let (balance, from_q) = (F * R / 2.0, 4.0 * NU * q / (std::f64::consts::PI * R.powi(3)));
        eprintln!(
            "  wall shear {mean:.4} (ρFR/2 {balance:.4}: {:+.2} %; 4μQ/πR³ {from_q:.4}: {:+.2} %), largest site off the mean {:.1} %",
            100.0 * (mean / balance - 1.0),
            100.0 * (mean / from_q - 1.0),
            100.0 * spread
        );
        if layout == Layout::Rings {
            // The smooth wall: the viscous stress at the wall carries the whole friction.
            assert!((mean / balance - 1.0).abs() < 0.01, "rings: wall shear {mean} against ρFR/2 {balance}");
            assert!(spread < 0.03, "rings: a site {:.1} % off the mean", 100.0 * spread);
        }
        result.push((layout, worst, rms));
    }
    let (lattice, packed) = (result[0], result[1]);
    assert!(packed.1 < lattice.1 && packed.2 < lattice.2, "packed {packed:?} against lattice {lattice:?}");
}

/// The ring pipe `across` spacings wide, 12 spacings long, started from Poiseuille's profile
/// and run to t = 2 (what the start leaves off the SPH steady state decays as
/// `exp(−5.78 ν t / R²)`, 1e-2 by then); returns (wall shear over `ρ F R/2`, wall shear over
/// `4 μ Q/(π R³)`, Q over Poiseuille's `π F R⁴/(8ν)`).
fn ring_pipe_at(across: usize) -> (f64, f64, f64) {
    let dx = 2.0 * R / across as f64;
    let lx = 12.0 * dx;
    let axis = Vector::<3>::x();
    let pipe = pipe_rings(Vector::<3>::zeros(), axis, R, lx, dx, 3).unwrap();
    let init = |s: &Sample<3>| ParticleInit::new(s.pos, s.volume, 1.0, dx);
    let fluid = pipe.fluid.iter().map(|s| init(s).with_velocity(axis * exact(radius(&s.pos))));
    let inits = fluid.chain(pipe.wall.iter().map(|s| init(s).with_status(LifeStatus::Wall)));
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, NU).unwrap())
        .boundary(Periodic::along(0, 0.0, lx).unwrap())
        .params(SolverParams { body_force: axis * F, ..Default::default() })
        .build()
        .unwrap();
    sim.run_until(2.0).unwrap();
    assert_eq!(sim.fluid_outside(|x| radius(x) < R + 0.5 * dx), 0, "{across} across: fluid through the wall");
    let sites = cylinder_sites_along(lx, dx);
    let tau: Vec<f64> = sim.wall_shears(&sites, 3.0 * dx).iter().map(|s| s.expect("a fit").stress[0]).collect();
    let mean = tau.iter().sum::<f64>() / tau.len() as f64;
    let q = sim.flux(&Section::new(axis * (0.5 * lx), axis, R + dx).unwrap());
    let pi = std::f64::consts::PI;
    (mean / (F * R / 2.0), mean / (4.0 * NU * q / (pi * R.powi(3))), q / (pi * F * R.powi(4) / (8.0 * NU)))
}

#[test]
fn the_ring_pipes_wall_shear_converges_to_that_of_its_flow_rate() {
    let [coarse, fine] = [10, 20].map(|across| {
        let (balance, from_q, q) = ring_pipe_at(across);
        eprintln!(
            "ring pipe {across} across: wall shear {:+.2} % of ρFR/2, {:+.2} % of 4μQ/πR³; Q {:+.2} % of Poiseuille's",
            100.0 * (balance - 1.0),
            100.0 * (from_q - 1.0),
            100.0 * (q - 1.0)
        );
        assert!((balance - 1.0).abs() < 0.01, "{across} across: wall shear {balance} of the force balance");
        from_q - 1.0
    });
    assert!(fine.abs() < 0.03, "20 across: wall shear {:+.2} % of 4μQ/πR³", 100.0 * fine);
    // First order in the spacing would halve the error; the slip of a smooth wall's mirrored
    // velocities goes as its square.
    assert!(fine.abs() < 0.4 * coarse.abs(), "10 → 20 across: {coarse:.4} → {fine:.4}");
}

#[test]
fn womersley_flow_in_the_packed_and_the_lattice_pipe() {
    // α = R √(ω/ν) = 2; the oscillating force as large as the mean.
    let omega = 4.0 * NU / (R * R);
    let pulse = Pulse { f0: F, f1: F, omega };
    let exact = Womersley::from_pressure_gradient(
        WomersleyGeometry::Pipe { radius: R },
        NU,
        omega,
        F,
        vec![Complex::new(F, 0.0)],
    )
    .unwrap();
    let period = 2.0 * std::f64::consts::PI / omega;
    let peak = (0..64).map(|k| exact.velocity(0.0, period * k as f64 / 64.0)).fold(0.0, f64::max);
    let mut result = Vec::new();
    for layout in [Layout::Lattice, Layout::Packed] {
        let mut sim = build(layout, Some(pulse));
        // The second cycle, at 16 phases: the largest error of the bins' mean velocity.
        let mut worst: f64 = 0.0;
        for k in 0..=16 {
            let t = period * (1.0 + k as f64 / 16.0);
            sim.run_until(t).unwrap();
            let e = bin_error(&sim, &exact);
            worst = worst.max(e / peak);
        }
        let left = sim.fluid_outside(|x| radius(x) < R + 0.5 * DX);
        eprintln!("Womersley α = 2, {layout:?}: profile error {:.2} % of the peak {peak:.3} over the second cycle; {left} outside", 100.0 * worst);
        assert_eq!(left, 0);
        assert!(worst < 0.05, "{layout:?}: {worst}");
        result.push(worst);
    }
    assert!(result[1] < result[0], "packed {} against lattice {}", result[1], result[0]);
}

/// The largest error of the mean axial velocity over bins one spacing wide in the distance from
/// the wall, against the analytic Womersley profile at the simulation's time.
fn bin_error(sim: &Simulation<3, QuinticSpline>, exact: &Womersley) -> f64 {
    let p = sim.particles();
    let bins = (R / DX).round() as usize;
    let mut sum = vec![(0.0, 0.0, 0usize); bins];
    for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
        let r = radius(&p.pos()[i]);
        let b = ((((R - r) / DX).max(0.0)) as usize).min(bins - 1);
        sum[b].0 += p.vel()[i][0];
        sum[b].1 += exact.velocity(r, sim.time());
        sum[b].2 += 1;
    }
    sum.iter().filter(|b| b.2 > 0).map(|b| (b.0 - b.1).abs() / b.2 as f64).fold(0.0, f64::max)
}

/// 64 wall shear sites on the cylinder, at four stations along the axis.
fn cylinder_sites() -> Vec<WallSite<3>> {
    cylinder_sites_along(LX, DX)
}

/// 64 wall shear sites on the cylinder of a pipe `lx` long of spacing `dx`, at four stations
/// along the axis.
fn cylinder_sites_along(lx: f64, dx: f64) -> Vec<WallSite<3>> {
    (0..64)
        .map(|k| {
            let (x, th) = ((k / 16) as f64 * 0.25 * lx + 0.1 * dx, (k % 16) as f64 * std::f64::consts::PI / 8.0);
            let out = Vector::<3>::new(0.0, th.cos(), th.sin());
            WallSite::new(Vector::<3>::new(x, 0.0, 0.0) + out * R, -out).unwrap()
        })
        .collect()
}

/// The first harmonic `(2/N) Σ f_k e^{−iωt_k}` of samples over one period.
fn harmonic(samples: &[(f64, f64)], omega: f64) -> Complex<f64> {
    let n = samples.len() as f64;
    samples.iter().map(|&(t, f)| Complex::from_polar(2.0 * f / n, -omega * t)).sum()
}

#[test]
fn wall_shear_of_a_reversing_womersley_flow_in_the_ring_pipe() {
    // α = 2; the oscillating force five times the mean, so that the flow reverses at the
    // centreline and at the wall over part of the cycle.
    let omega = 4.0 * NU / (R * R);
    let (f0, f1) = (0.4, 2.0);
    let exact = Womersley::from_pressure_gradient(
        WomersleyGeometry::Pipe { radius: R },
        NU,
        omega,
        f0,
        vec![Complex::new(f1, 0.0)],
    )
    .unwrap();
    // μ = ρν = ν here. The analytic wall shear −μ ∂u/∂r at r = R, one-sided second order.
    let eps = 1e-4 * R;
    let tau_exact = |t: f64| {
        -NU * (3.0 * exact.velocity(R, t) - 4.0 * exact.velocity(R - eps, t) + exact.velocity(R - 2.0 * eps, t))
            / (2.0 * eps)
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let peak = (0..64).map(|k| exact.velocity(0.0, period * k as f64 / 64.0).abs()).fold(0.0, f64::max);
    let lowest = (0..64).map(|k| exact.velocity(0.0, period * k as f64 / 64.0)).fold(f64::INFINITY, f64::min);
    assert!(lowest < 0.0, "the set-up should reverse the flow: lowest centreline velocity {lowest}");
    let mut sim = build(Layout::Rings, Some(Pulse { f0, f1, omega }));
    let sites = cylinder_sites();
    let (mut sph, mut analytic, mut worst_profile) = (Vec::new(), Vec::new(), 0.0f64);
    let mut stats = sphkit::WallShearAverage::<3>::new(sites.len());
    for k in 0..32 {
        let t = period * (1.0 + k as f64 / 32.0);
        sim.run_until(t).unwrap();
        let shears = sim.wall_shears(&sites, 3.0 * DX);
        stats.add(t, &shears).unwrap();
        let mean = shears.iter().map(|s| s.expect("a fit").stress[0]).sum::<f64>() / sites.len() as f64;
        sph.push((t, mean));
        analytic.push((t, tau_exact(t)));
        worst_profile = worst_profile.max(bin_error(&sim, &exact) / peak);
    }
    let (a_sph, a_exact) = (harmonic(&sph, omega), harmonic(&analytic, omega));
    let mean = |v: &[(f64, f64)]| v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64;
    let amplitude = a_sph.norm() / a_exact.norm() - 1.0;
    let phase = ((a_sph / a_exact).arg()).to_degrees();
    let tau_peak = analytic.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
    let worst = sph.iter().zip(&analytic).map(|(a, b)| (a.1 - b.1).abs()).fold(0.0, f64::max) / tau_peak;
    let osi = stats.osi().iter().map(|o| o.unwrap()).sum::<f64>() / sites.len() as f64;
    let osi_exact = {
        let (s, a): (f64, f64) = analytic.iter().fold((0.0, 0.0), |(s, a), x| (s + x.1, a + x.1.abs()));
        0.5 * (1.0 - s.abs() / a)
    };
    let left = sim.fluid_outside(|x| radius(x) < R + 0.5 * DX);
    eprintln!(
        "reversing Womersley α = 2, rings: wall shear mean {:.4} (exact {:.4}), first harmonic amplitude {:+.2} %, phase {phase:+.1}°, largest error {:.2} % of the peak {tau_peak:.3}; OSI {osi:.4} (exact {osi_exact:.4}); profile {:.2} % of the peak velocity {peak:.3}; {left} outside",
        mean(&sph),
        mean(&analytic),
        100.0 * amplitude,
        100.0 * worst,
        100.0 * worst_profile
    );
    assert_eq!(left, 0);
    assert!(amplitude.abs() < 0.05, "wall shear amplitude {:.2} % off", 100.0 * amplitude);
    assert!(phase.abs() < 10.0, "wall shear phase {phase:.1}° off");
    assert!(worst_profile < 0.05, "profile {:.2} % of the peak", 100.0 * worst_profile);
}
