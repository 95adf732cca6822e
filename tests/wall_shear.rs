//! Wall shear stress (`Simulation::wall_shear`, `WallShearAverage`): the quadratic fit is exact
//! for any quadratic velocity field on disordered particles, in 2D and 3D; in the start-up of
//! plane Poiseuille flow (Morris et al. 1997, the `poiseuille` case at 20 across) the wall shear
//! follows the series solution's `μ ∂u/∂y` at the wall once the start-up's viscous layer spans
//! five spacings, and at steady state is within 1 % of `ρ F L/2` and 3 % of `6 μ q / H²` of the
//! measured flow rate `q`; and the time statistics (TAWSS, OSI,
//! RRT) of a shear that reverses are those of their definitions.

use sphkit::geometry::lattice;
use sphkit::{
    LifeStatus, ParticleInit, Particles, Section, Simulation, SimulationBuilder, Tensor, Vector, WallShear,
    WallShearAverage, WallSite,
};
use sphkit_boundaries::Periodic;
use sphkit_cases::poiseuille;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

/// A deterministic jitter in [−a, a) per coordinate (a hash of the lattice index).
fn jitter<const D: usize>(k: usize, a: f64) -> Vector<D> {
    Vector::<D>::from_fn(|c, _| {
        let mut x = (k as u64 * 0x9E37_79B9_7F4A_7C15).wrapping_add(c as u64 * 0xBF58_476D_1CE4_E5B9);
        x ^= x >> 31;
        x = x.wrapping_mul(0x94D0_49BB_1331_11EB);
        x ^= x >> 29;
        a * (2.0 * (x >> 11) as f64 / (1u64 << 53) as f64 - 1.0)
    })
}

/// Fluid above the plane y = 0 (jittered by a quarter spacing), three wall layers below it,
/// with the velocity `v(x) = L x + ½ xᵀ H x` relative to the site at the origin (wall at rest).
fn quadratic_field<const D: usize>(
    l: Tensor<D>,
    hess: impl Fn(&Vector<D>) -> Vector<D>,
) -> Simulation<D, QuinticSpline> {
    let dx = 0.1;
    let mut lo = Vector::<D>::repeat(-0.6);
    let mut hi = Vector::<D>::repeat(0.6);
    (lo[1], hi[1]) = (-0.5, 0.6);
    let mut inits = Vec::new();
    for (k, x) in lattice(lo, hi, dx).into_iter().enumerate() {
        let base = ParticleInit::new(x, dx.powi(D as i32), 1.0, dx);
        if x[1] < 0.0 {
            inits.push(base.with_status(LifeStatus::Wall));
        } else {
            let mut y = x + jitter::<D>(k, 0.25 * dx);
            y[1] = y[1].max(0.05 * dx);
            inits.push(ParticleInit::new(y, dx.powi(D as i32), 1.0, dx).with_velocity(l * y + hess(&y) * 0.5));
        }
    }
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, 0.003).unwrap())
        .build()
        .unwrap()
}

fn expected<const D: usize>(l: &Tensor<D>, mu: f64, n: &Vector<D>) -> Vector<D> {
    let t = (l + l.transpose()) * n * mu;
    t - n * t.dot(n)
}

#[test]
fn the_fit_is_exact_for_a_quadratic_field_on_disordered_particles() {
    // 2D: shear, a little stretching and rotation, and curvature in both directions.
    let l2 = Tensor::<2>::new(0.3, 2.0, -0.1, -0.3);
    let sim = quadratic_field(l2, |x| Vector::<2>::new(-3.0 * x[1] * x[1] + 0.7 * x[0] * x[1], 0.4 * x[0] * x[0]));
    let site = WallSite::new(Vector::<2>::zeros(), Vector::<2>::y()).unwrap();
    let s: WallShear<2> = sim.wall_shear(&site, 0.3).expect("a fit");
    let want = expected(&l2, 0.003, &site.normal);
    assert!((s.stress - want).norm() < 1e-10 * want.norm(), "2D {:?} against {want:?}", s.stress);
    assert!((s.velocity_gradient - l2).norm() < 1e-9, "{}", s.velocity_gradient);
    assert_eq!(s.viscosity, 0.003);
    // 3D, with shear in both tangential directions.
    let l3 = Tensor::<3>::new(0.1, 1.5, 0.0, 0.0, -0.2, 0.0, 0.0, -0.8, 0.1);
    let sim = quadratic_field(l3, |x| {
        Vector::<3>::new(-2.0 * x[1] * x[1] + x[0] * x[2], 0.3 * x[2] * x[2], 1.1 * x[1] * x[1] - 0.5 * x[0] * x[1])
    });
    let site = WallSite::new(Vector::<3>::zeros(), Vector::<3>::y() * 2.0).unwrap();
    let s = sim.wall_shear(&site, 0.3).expect("a fit");
    let want = expected(&l3, 0.003, &site.normal);
    assert!((s.stress - want).norm() < 1e-10 * want.norm(), "3D {:?} against {want:?}", s.stress);
    // Too small a radius reaches too few particles to fit: no answer rather than a wrong one.
    assert!(sim.wall_shear(&site, 0.12).is_none());
    assert!(sim.wall_shear(&site, f64::NAN).is_none());
}

/// `μ ∂u/∂y` at y = 0 of the start-up series (`poiseuille::analytic`), by differentiating the
/// series term by term.
fn series_wall_shear(t: f64) -> f64 {
    use poiseuille::{F, L, NU, RHO0};
    let mu = RHO0 * NU;
    let steady = F * L / (2.0 * NU);
    if t.is_infinite() {
        return mu * steady;
    }
    let pi = std::f64::consts::PI;
    let s: f64 = (0..200)
        .map(|n| {
            let k = (2 * n + 1) as f64;
            4.0 * F * L / (NU * pi * pi * k * k) * (-k * k * pi * pi * NU * t / (L * L)).exp()
        })
        .sum();
    mu * (steady - s)
}

#[test]
fn poiseuille_wall_shear_follows_the_series_and_matches_the_flow_rate() {
    use poiseuille::{L, NU, RHO0};
    let cfg = poiseuille::Config::new(20);
    let dx = cfg.dx();
    // Sites on both plates at every column, normals into the fluid.
    let mut sites = Vec::new();
    for k in 0..12 {
        let x = (k as f64 + 0.5) * dx;
        sites.push(WallSite::new(Vector::<2>::new(x, 0.0), Vector::<2>::y()).unwrap());
        sites.push(WallSite::new(Vector::<2>::new(x, L), -Vector::<2>::y()).unwrap());
    }
    let mut worst: f64 = 0.0;
    let mut steady = None;
    poiseuille::run(&cfg, |sim, c| {
        let shears = sim.wall_shears(&sites, 3.0 * dx);
        // The binned search of many sites (across the periodic ends too) finds what one site's
        // pass over the whole store finds, and the fit adds it up in the same order.
        let one_by_one: Vec<_> = sites.iter().map(|s| sim.wall_shear(s, 3.0 * dx)).collect();
        assert_eq!(shears, one_by_one, "wall_shears against wall_shear at t = {}", c.t_sim);
        // The stress along the flow (+x) on both plates: the fluid drags both walls forward.
        let tx: Vec<f64> = shears.iter().map(|s| s.expect("a fit at every site").stress[0]).collect();
        let mean = tx.iter().sum::<f64>() / tx.len() as f64;
        let spread = tx.iter().map(|t| (t - mean).abs()).fold(0.0, f64::max);
        let exact = series_wall_shear(c.t);
        let err = (mean / exact - 1.0).abs();
        eprintln!(
            "t = {:.4}: wall shear {mean:.5e} Pa (series {exact:.5e}, {:+.2} %), spread over sites {:.2} %",
            c.t_sim,
            100.0 * (mean / exact - 1.0),
            100.0 * spread / exact
        );
        // The quadratic fit over 3 spacings needs the start-up's viscous layer, of thickness
        // √(ν t), to span several spacings: at 3 and 4.2 spacings (t = 0.0225, 0.045) it reads
        // 6.8 % and 3.7 % low; from 6.7 spacings on (t ≥ 0.1125) it is held to 3 %.
        if (NU * c.t_sim).sqrt() >= 5.0 * dx {
            worst = worst.max(err);
        }
        if c.t.is_infinite() {
            let section = Section::new(Vector::<2>::new(0.5 * dx * 12.0, 0.5 * L), Vector::<2>::x(), 0.5 * L).unwrap();
            steady = Some((mean, sim.flux(&section)));
        }
        Ok(())
    })
    .unwrap();
    let (tau, q) = steady.unwrap();
    let from_q = 6.0 * RHO0 * NU * q / (L * L);
    eprintln!(
        "steady: wall shear {tau:.5e} against 6 μ q / H² = {from_q:.5e} ({:+.2} %)",
        100.0 * (tau / from_q - 1.0)
    );
    assert!((tau / from_q - 1.0).abs() < 0.03, "steady {tau} against 6μq/H² {from_q}");
    assert!(worst < 0.03, "largest error against the series once the layer is resolved: {:.2} %", 100.0 * worst);
    assert!((tau / series_wall_shear(f64::INFINITY) - 1.0).abs() < 0.01, "steady {tau} against ρ F L / 2");
}

#[test]
fn shear_statistics_follow_their_definitions() {
    // One site, its shear along x: +3 for three samples and −1 for one.
    let at = |tx: f64| {
        Some(WallShear {
            stress: Vector::<2>::new(tx, 0.0),
            velocity_gradient: Tensor::<2>::zeros(),
            shear_rate: tx.abs(),
            viscosity: 1.0,
            velocity: Vector::<2>::zeros(),
            samples: 20,
        })
    };
    let mut avg = WallShearAverage::<2>::new(2);
    for (k, tx) in [3.0, 3.0, -1.0, 3.0].into_iter().enumerate() {
        avg.add(k as f64 * 0.1, &[at(tx), None]).unwrap();
    }
    assert_eq!(avg.window(), Some((0.0, 0.30000000000000004)));
    assert_eq!(avg.tawss(), vec![Some(2.5), None]);
    // ⟨τ⟩ = 2, ⟨|τ|⟩ = 2.5: OSI = ½ (1 − 2/2.5) = 0.1; RRT = 1/2.
    let osi = avg.osi()[0].unwrap();
    assert!((osi - 0.1).abs() < 1e-15, "{osi}");
    assert_eq!(avg.rrt(), vec![Some(0.5), None]);
    assert_eq!(avg.osi()[1], None);
    // A sample of the wrong length is refused.
    assert!(avg.add(1.0, &[at(1.0)]).is_err());
    // A purely oscillating shear: OSI ½.
    let mut osc = WallShearAverage::<2>::new(1);
    for tx in [1.0, -1.0, 1.0, -1.0] {
        osc.add(0.0, &[at(tx)]).unwrap();
    }
    assert!((osc.osi()[0].unwrap() - 0.5).abs() < 1e-15);
    assert_eq!(osc.rrt()[0], None);
}

#[test]
fn periodic_images_count_in_the_fit() {
    // A plane Couette-like linear shear u = 2y in a box periodic in x: a site at the box's
    // left edge reaches fluid across the boundary, and the fit stays exact.
    let dx = 0.1;
    let lx = 1.2;
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::new(0.0, -0.3), Vector::<2>::new(lx, 0.8), dx) {
        let base = ParticleInit::new(x, dx * dx, 1.0, dx);
        inits.push(if x[1] < 0.0 {
            base.with_status(LifeStatus::Wall)
        } else {
            base.with_velocity(Vector::<2>::new(2.0 * x[1], 0.0))
        });
    }
    let sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, 0.5).unwrap())
        .boundary(Periodic::along(0, 0.0, lx).unwrap())
        .build()
        .unwrap();
    let left = sim.wall_shear(&WallSite::new(Vector::<2>::new(0.0, 0.0), Vector::<2>::y()).unwrap(), 0.3).unwrap();
    let mid = sim.wall_shear(&WallSite::new(Vector::<2>::new(0.6, 0.0), Vector::<2>::y()).unwrap(), 0.3).unwrap();
    assert!((left.stress[0] - 1.0).abs() < 1e-10, "{:?}", left.stress);
    assert_eq!(left.samples, mid.samples, "the site at the edge sees the same number of particles");
    // The binned search of `wall_shears` reaches across the periodic boundary as well.
    let sites = [0.0, 0.6, lx - 1e-12].map(|x| WallSite::new(Vector::<2>::new(x, 0.0), Vector::<2>::y()).unwrap());
    let binned = sim.wall_shears(&sites, 0.3);
    assert_eq!(binned[..2], [Some(left), Some(mid)]);
    assert_eq!(binned[2], sim.wall_shear(&sites[2], 0.3));
}
