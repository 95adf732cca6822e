//! Probes: the flux through a section, the velocity at a point and along a line.
//!
//! A uniform flow through a lattice gives its flux `U L` exactly (to the weight's 5e-4) wherever
//! the section's plane lies and whatever the smoothing length; in steady plane Poiseuille flow
//! the flux is `2/3 v0 L` and the velocity probes follow the parabola. The near-wall average
//! finds where an analytic near-wall velocity changes sign, and the grid average gives a
//! linear field's value at its cells' centres, over time.

use sphkit::geometry::lattice;
use sphkit::{
    GridAverage, LifeStatus, NearWallAverage, ParticleInit, Particles, Section, Simulation, SimulationBuilder,
    SolverParams, Vector,
};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

const RHO0: f64 = 1000.0;

fn v(x: f64, y: f64) -> Vector<2> {
    Vector::<2>::new(x, y)
}

#[test]
fn a_uniform_flow_has_its_flux_through_any_section() {
    let (l, dx, u) = (1.0, 0.05, 0.3);
    for h_factor in [1.0, 1.3, 1.5] {
        let inits = lattice(v(0.0, 0.0), v(l, l), dx)
            .into_iter()
            .map(|x| ParticleInit::new(x, RHO0 * dx * dx, RHO0, h_factor * dx).with_velocity(v(u * 0.6, u * 0.8)));
        let sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
            .material(NewtonianFluid::new(RHO0, 10.0, 0.0).unwrap())
            .boundary(Periodic::all(v(0.0, 0.0), v(l, l)).unwrap())
            .build()
            .unwrap();
        for k in 0..7 {
            // Vertical sections at offsets across a spacing: the flux of u_x through height l.
            let x0 = 0.5 + k as f64 * dx / 7.0;
            let q = sim.flux(&Section::new(v(x0, 0.5), v(1.0, 0.0), 0.5).unwrap());
            assert!((q / (0.6 * u * l) - 1.0).abs() < 5e-4, "h = {h_factor} dx, x = {x0}: {q} against {}", 0.6 * u * l);
        }
        // A section of half the height takes half the flux; the normal's sign, the flux's.
        let q = sim.flux(&Section::new(v(0.5, 0.5), v(0.0, -2.0), 0.25).unwrap());
        assert!((q / (-0.8 * u * 0.5 * l) - 1.0).abs() < 2.0 * dx / l, "{q}");
        let probe = sim.probe_velocity(&v(0.31, 0.77)).unwrap();
        assert!((probe - v(0.6 * u, 0.8 * u)).norm() < 1e-12, "{probe:?}");
    }
}

fn channel(n: usize) -> (Simulation<2, QuinticSpline>, f64, f64) {
    // The README's quick start.
    let (width, nu, force) = (1e-3, 1e-6, 2e-4);
    let dx = width / n as f64;
    let (length, mass) = (12.0 * dx, RHO0 * dx * dx);
    let fluid = lattice(v(0.0, 0.0), v(length, width), dx).into_iter().map(|x| ParticleInit::new(x, mass, RHO0, dx));
    let walls = lattice(v(0.0, -3.0 * dx), v(length, 0.0), dx)
        .into_iter()
        .chain(lattice(v(0.0, width), v(length, width + 3.0 * dx), dx))
        .map(|x| ParticleInit::new(x, mass, RHO0, dx).with_status(LifeStatus::Wall));
    let mut sim = SimulationBuilder::new(Particles::from_inits(fluid.chain(walls)).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(RHO0, 0.01, RHO0 * nu).unwrap())
        .boundary(Periodic::along(0, 0.0, length).unwrap())
        .params(SolverParams { body_force: v(force, 0.0), ..Default::default() })
        .build()
        .unwrap();
    sim.run_until(1.0).unwrap();
    (sim, width, force * width * width / (8.0 * nu))
}

#[test]
fn steady_poiseuille_flux_and_profile_from_the_probes() {
    let (sim, width, v0) = channel(20);
    // The section spans the gap; the wall particles are not fluid and carry no flux.
    let section = Section::new(v(0.0, 0.5 * width), v(1.0, 0.0), width).unwrap();
    let q = sim.flux(&section);
    // The probe against the particles' own flux, row by row (each row's mean velocity times
    // the spacing): equal to the weight's partition of unity (measured 5e-6).
    let n = 20;
    let dx = width / n as f64;
    let p = sim.particles();
    let mut rows = vec![(0.0, 0usize); n];
    for i in p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult) {
        let r = ((p.pos()[i][1] / dx).floor() as usize).min(n - 1);
        rows[r].0 += p.vel()[i][0];
        rows[r].1 += 1;
    }
    let by_rows: f64 = rows.iter().map(|&(s, c)| dx * s / c as f64).sum();
    assert!((q / by_rows - 1.0).abs() < 1e-4, "flux {q} against the rows' {by_rows}");
    // And the flow's flux against the exact one (measured +0.63 %: the rows run 0.3–0.4 % of v0
    // fast, and their midpoint sum adds dx²/(2L²) = 0.125 %).
    let exact = 2.0 / 3.0 * v0 * width;
    assert!((q / exact - 1.0).abs() < 0.01, "flux {q} against 2/3 v0 L = {exact}");
    // Measured 0.12–0.18 % of v0 below the parabola: the particles run 0.3–0.4 % fast and the
    // Shepard average of a parabola lies below it by about u'' σ²/2 (σ² the kernel's moment).
    let line = sim.probe_line(&v(0.3e-3, 0.1 * width), &v(0.3e-3, 0.9 * width), 9);
    for (x, u, p) in line {
        let y = x[1];
        let parabola = 4.0 * v0 * y * (width - y) / (width * width);
        let u = u.unwrap();
        assert!((u[0] - parabola).abs() < 0.01 * v0 && u[1].abs() < 1e-3 * v0, "at y = {y}: {u:?} against {parabola}");
        assert!(p.is_some());
    }
    // Outside the fluid's reach a probe says so.
    assert!(sim.probe_velocity(&v(0.3e-3, 2.0 * width)).is_none());
}

#[test]
fn a_bad_section_is_refused_by_name() {
    for (n, r, what) in [(v(0.0, 0.0), 1.0, "normal"), (v(1.0, 0.0), 0.0, "radius"), (v(f64::NAN, 0.0), 1.0, "normal")]
    {
        let e = Section::new(v(0.0, 0.0), n, r).unwrap_err().to_string();
        assert!(e.contains(what), "{e}");
    }
    assert!(Section::new(v(f64::INFINITY, 0.0), v(1.0, 0.0), 1.0).unwrap_err().to_string().contains("point"));
}

#[test]
fn a_region_and_time_average_of_steady_poiseuille_flow() {
    let (mut sim, width, v0) = channel(20);
    let mut whole = sphkit::RegionAverage::new();
    let mut middle = sphkit::RegionAverage::new();
    for k in 0..4 {
        sim.run_until(1.0 + 0.01 * k as f64).unwrap();
        whole.sample(&sim, |x| x[1] > 0.0 && x[1] < width).unwrap();
        // The middle fifth: the mean of the parabola over |y − L/2| < L/10 is v0 (1 − 1/75).
        middle.sample(&sim, |x| (x[1] - 0.5 * width).abs() < 0.1 * width).unwrap();
    }
    let (t0, t1) = whole.window().unwrap();
    assert!(whole.samples() == 4 && (t0 - 1.0).abs() < 1e-9 && (t1 - 1.03).abs() < 1e-9, "{:?}", whole.window());
    let u = whole.velocity().unwrap();
    assert!((u[0] / (2.0 / 3.0 * v0) - 1.0).abs() < 0.01 && u[1].abs() < 1e-3 * v0, "mean {u:?} against 2/3 v0");
    let um = middle.velocity().unwrap()[0];
    assert!((um / (v0 * (1.0 - 1.0 / 75.0)) - 1.0).abs() < 0.01, "middle {um} against {}", v0 * (1.0 - 1.0 / 75.0));
    assert!(whole.pressure().unwrap().is_finite());
    let e = whole.sample(&sim, |x| x[1] > 2.0 * width).unwrap_err();
    assert!(matches!(e, sphkit::SphError::Empty(_)), "{e}");
    assert_eq!(whole.samples(), 4);
}

/// A box of fluid on a lattice moving with the velocity field `u`, nothing stepped.
fn moving_box(l: (f64, f64), dx: f64, u: impl Fn(&Vector<2>) -> Vector<2>) -> Simulation<2, QuinticSpline> {
    let inits = lattice(v(0.0, 0.0), v(l.0, l.1), dx)
        .into_iter()
        .map(|x| ParticleInit::new(x, RHO0 * dx * dx, RHO0, dx).with_velocity(u(&x)));
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(RHO0, 10.0, 0.0).unwrap())
        .build()
        .unwrap()
}

#[test]
fn the_near_wall_average_finds_where_the_wall_flow_turns_forward() {
    // Backward flow along the wall y = 0 up to x = 1.3, forward beyond it, a corner eddy's
    // weak forward flow before x = 0.2 (passed over: it is upstream of the core), and a flow
    // above the band that must not count.
    let dx = 0.05;
    let u = |x: &Vector<2>| {
        let along =
            if x[0] < 0.2 { 0.05 * (x[0] - 0.1).abs() } else { -(std::f64::consts::PI * (x[0] - 0.2) / 1.1).sin() };
        v(if x[1] < dx { along } else { 7.0 }, 0.3)
    };
    let sim = moving_box((2.0, 0.5), dx, u);
    let mut wall = NearWallAverage::new(v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0), dx, dx, 2.0).unwrap();
    wall.sample(&sim);
    wall.sample(&sim);
    let prof = wall.profile();
    assert_eq!(prof.len(), 40);
    for (x, m) in &prof {
        assert!((m - u(&v(*x, 0.5 * dx))[0]).abs() < 1e-12, "at {x}: {m}");
    }
    // The sine's zero at 1.3 lies on a bin edge: the bins either side are its mirror images,
    // and so are their running means; the crossing is exact.
    let xr = wall.reattachment(3).unwrap();
    assert!((xr - 1.3).abs() < 1e-9, "{xr}");
    // Nothing backward: no reattachment.
    let forward = moving_box((2.0, 0.5), dx, |_| v(1.0, 0.0));
    let mut none = NearWallAverage::new(v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0), dx, dx, 2.0).unwrap();
    none.sample(&forward);
    assert_eq!(none.reattachment(3), None);
    assert!(NearWallAverage::new(v(0.0, 0.0), v(0.0, 0.0), v(0.0, 1.0), dx, dx, 2.0).is_err());
}

#[test]
fn the_grid_average_of_a_linear_field_is_its_value_at_the_cell_centres() {
    // A rigid rotation about (0.5, 0.5), then the same rotation reversed and doubled: the time
    // mean is the rotation at −1/2 of the first's rate.
    let dx = 0.025;
    let rot = |w: f64| move |x: &Vector<2>| v(-w * (x[1] - 0.5), w * (x[0] - 0.5));
    let (a, b) = (moving_box((1.0, 1.0), dx, rot(1.0)), moving_box((1.0, 1.0), dx, rot(-2.0)));
    let mut grid = GridAverage::new(v(0.0, 0.0), v(1.0, 1.0), 0.1).unwrap();
    grid.sample(&a);
    grid.sample(&b);
    assert_eq!(grid.shape(), [10, 10]);
    let cells = grid.cells();
    assert_eq!(cells.len(), 100);
    for (c, m) in &cells {
        assert!((m - rot(-0.5)(c)).norm() < 1e-12, "at {c:?}: {m:?}");
    }
    assert!(GridAverage::new(v(0.0, 0.0), v(1.0, 0.0), 0.1).is_err());
}
