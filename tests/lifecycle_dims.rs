//! The lifecycle boundary runs in 1D, 2D and 3D with the same code, and the mothers' smoothing
//! length sets the birth spacing: over 100 births the spacing along the flow is within 5 % of dx,
//! and exactly dx with `Inlet::with_spacing`.

use sphkit_cases::pipe;

use sphkit::{LifeStatus, ParticleInit, Particles, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::{profiles, Inlet, Lifecycle, Outlet};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

/// A tube along axis 0 with uniform inflow `u`, pre-filled, open (no walls) across; in 2D and 3D
/// the transverse axes are periodic so that the tube is an infinite slab. `strays`: extra
/// adults at rest, each at `(x, s)`: `x` along the tube, `s` across it from the middle of the
/// middle transverse cell (away from the periodic faces, whose cross-sections must match;
/// ignored in 1D).
fn tube<const D: usize>(u: f64, n_len: usize, even: bool, strays: &[(f64, f64)]) -> Tube<D> {
    tube_to(u, n_len, even, strays, Outlet::new("out"))
}

type Tube<const D: usize> =
    (sphkit::Simulation<D, QuinticSpline>, std::sync::Arc<std::sync::Mutex<sphkit_boundaries::LifecycleStats>>, f64);

/// [`tube`] with the outlet given.
fn tube_to<const D: usize>(u: f64, n_len: usize, even: bool, strays: &[(f64, f64)], outlet: Outlet) -> Tube<D> {
    let dx = 0.1;
    // Nine cells across with strays, so that one off the middle cell stays clear of the faces.
    let width = if strays.is_empty() { 7 } else { 9 };
    let mut inits = Vec::new();
    let mut dir = Vector::<D>::zeros();
    dir[0] = 1.0;
    let h_m = Lifecycle::<D>::mother_h_for_spacing(dx, dx, 3.0);
    let cells: Vec<Vec<f64>> = if D == 1 {
        vec![vec![]]
    } else {
        let c: Vec<f64> = (0..width).map(|j| (j as f64 + 0.5) * dx).collect();
        if D == 2 {
            c.iter().map(|&y| vec![y]).collect()
        } else {
            c.iter().flat_map(|&y| c.iter().map(move |&z| vec![y, z])).collect()
        }
    };
    let at = |s: f64, t: &Vec<f64>| {
        let mut x = Vector::<D>::zeros();
        x[0] = s;
        for (k, v) in t.iter().enumerate() {
            x[k + 1] = *v;
        }
        x
    };
    for t in &cells {
        for k in 0..3 {
            inits.push(
                ParticleInit::new(at(-(k as f64 + 0.5) * dx, t), dx.powi(D as i32), 1.0, h_m)
                    .with_status(LifeStatus::Mother)
                    .with_velocity(dir * u)
                    .with_group(0),
            );
        }
        inits.push(
            ParticleInit::new(at(0.5 * dx, t), dx.powi(D as i32), 1.0, dx)
                .with_status(LifeStatus::NewBorn)
                .with_velocity(dir * u)
                .with_group(0),
        );
        for i in 1..n_len {
            inits.push(
                ParticleInit::new(at((i as f64 + 0.5) * dx, t), dx.powi(D as i32), 1.0, dx).with_velocity(dir * u),
            );
        }
        inits.push(
            ParticleInit::new(at(n_len as f64 * dx, t), dx.powi(D as i32), 1.0, 0.3 * dx)
                .with_status(LifeStatus::Killer)
                .with_group(1),
        );
    }
    let strays: Vec<ParticleInit<D>> = strays
        .iter()
        .map(|&(s, across)| {
            let mut x = at(s, &cells[cells.len() / 2]);
            if D > 1 {
                x[1] += across;
            }
            ParticleInit::new(x, dx.powi(D as i32), 1.0, dx)
        })
        .collect();
    let inlet = Inlet::new("in", profiles::uniform(dir * u), 1.0);
    let inlet = if even { inlet.with_spacing(dx) } else { inlet };
    let lc = Lifecycle::new().inlet(0, inlet).outlet(1, outlet);
    let stats = lc.stats();
    let mut b = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0 * u, 0.01).unwrap())
        .boundary(lc)
        .params(SolverParams::default());
    if D > 1 {
        let mut lo = Vector::<D>::repeat(0.0);
        let mut hi = Vector::<D>::repeat(width as f64 * dx);
        lo[0] = -1.0;
        hi[0] = 1.0;
        let mut axes = [true; D];
        axes[0] = false;
        b = b.boundary(sphkit_boundaries::Periodic::new(lo, hi, axes).unwrap());
    }
    // The strays squeeze in among the inlet's lattice, as adults drifting there in a run do:
    // added after the build, whose check of the initial summation density would refuse them.
    let mut sim = b.build().unwrap();
    for stray in strays {
        sim.particles_mut().spawn(stray).unwrap();
    }
    (sim, stats, dx)
}

fn spacing_and_balance<const D: usize>() {
    let u = 1.0;
    let (mut sim, stats, dx) = tube::<D>(u, 8, false, &[]);
    let mut birth_times = Vec::new();
    let mut deaths_at_100 = None;
    while birth_times.len() < 101 {
        sim.step().unwrap();
        let s = stats.lock().unwrap();
        if s.inlets[0].step_count > 0 {
            birth_times.push(sim.time());
        }
        if birth_times.len() == 1 && deaths_at_100.is_none() {
            deaths_at_100 = Some(s.outlets[0].total_mass);
        }
    }
    let worst = birth_times.windows(2).map(|w| (u * (w[1] - w[0]) - dx).abs() / dx).fold(0.0, f64::max);
    let mean = u * (birth_times[100] - birth_times[0]) / 100.0;
    let s = stats.lock().unwrap();
    let mass_in = s.inlets[0].total_mass;
    let mass_out = s.outlets[0].total_mass;
    println!(
        "D={D}: 100 births, mean spacing {:.4} dx, worst {:.2} % off; mass in {mass_in:.3} out {mass_out:.3}; {} fluid",
        mean / dx,
        100.0 * worst,
        sim.particles().alive_indices().filter(|&i| sim.particles().status()[i].is_fluid_like()).count()
    );
    assert!(worst < 0.05, "D={D}: birth spacing off by {:.2} % of dx", 100.0 * worst);
    // In plug flow every birth is matched by a death at the outlet, row for row.
    let per_row = if D == 1 { 1.0 } else { 7f64.powi(D as i32 - 1) };
    assert!(
        (mass_in - mass_out).abs() <= 2.0 * per_row * dx.powi(D as i32) + 1e-12,
        "D={D}: mass in {mass_in} vs out {mass_out}"
    );
}

/// Dying particles past the killers, in spacings, in the 1D tube at each step once it runs
/// steadily: (fewest dying particles, farthest one) over 400 steps, and the largest difference
/// of a dying particle's density from its material's density at the outlet's pressure.
fn buffer_depth(outlet: Outlet) -> (usize, f64, f64) {
    let (mut sim, _, dx) = tube_to::<1>(1.0, 8, true, &[], outlet);
    let killer = 8.0 * dx;
    let material = NewtonianFluid::new(1.0, 10.0, 0.01).unwrap();
    let (mut fewest, mut farthest, mut off) = (usize::MAX, 0.0f64, 0.0f64);
    for step in 0..800 {
        sim.step().unwrap();
        if step < 400 {
            continue;
        }
        let p = sim.particles();
        let dying: Vec<usize> = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Dying).collect();
        fewest = fewest.min(dying.len());
        for &i in &dying {
            farthest = farthest.max((p.pos()[i][0] - killer) / dx);
            off = off.max((p.rho()[i] - sphkit::Material::<1>::density(&material, 0.25)).abs());
        }
    }
    (fewest, farthest, off)
}

/// The paper deletes a dying particle once it leaves the killers' contact (0.9 spacings past
/// them here, h_k = 0.3 dx), so at most two rows carry the outlet's pressure; a full buffer keeps
/// them to the dying particle's own support (3 spacings), three rows at least, each at the
/// density of the outlet's pressure.
#[test]
fn a_full_buffer_keeps_the_dying_particles_a_kernel_support_past_the_killers() {
    let (fewest, farthest, _) = buffer_depth(Outlet::new("out").with_pressure(0.25));
    println!("paper: at least {fewest} dying, the farthest {farthest:.3} dx past the killers");
    assert!(farthest < 0.9 + 0.05 && fewest <= 2, "paper's rule: {fewest} dying, farthest {farthest} dx");
    let (fewest, farthest, off) = buffer_depth(Outlet::new("out").with_pressure(0.25).with_full_buffer());
    println!("full buffer: at least {fewest} dying, the farthest {farthest:.3} dx past; density off by {off:.2e}");
    assert!(fewest >= 3, "a full buffer held only {fewest} dying particles");
    assert!(farthest > 2.9 && farthest < 3.0 + 0.05, "the farthest dying particle was {farthest} dx past the killers");
    assert!(off < 1e-12, "a dying particle's density is {off} off its material's at the outlet's pressure");
}

/// Largest gap error `| |x_original − x_copy| − dx |` over `births` births in the 1D tube, and
/// the step's travel `u dt`.
fn copy_gaps(even: bool, births: usize) -> (f64, f64) {
    let u = 1.0;
    let (mut sim, stats, dx) = tube::<1>(u, 8, even, &[]);
    let mut worst: f64 = 0.0;
    let mut seen = 0;
    while seen < births {
        let next_id = sim.particles().next_id();
        sim.step().unwrap();
        if stats.lock().unwrap().inlets[0].step_count == 0 {
            continue;
        }
        seen += 1;
        let p = sim.particles();
        let copy = p.alive_indices().find(|&i| p.id()[i] >= next_id).expect("a copy was born");
        // The original: the adult that started from the same initial position, nearest the copy.
        let original = p
            .alive_indices()
            .filter(|&i| p.status()[i] == LifeStatus::Adult && p.init_pos()[i] == p.init_pos()[copy])
            .min_by(|&a, &b| p.pos()[a][0].total_cmp(&p.pos()[b][0]))
            .expect("the original");
        worst = worst.max(((p.pos()[original][0] - p.pos()[copy][0]) - dx).abs());
    }
    (worst, u * sim.dt())
}

#[test]
fn births_with_a_spacing_are_exactly_that_far_apart() {
    let (even, travel) = copy_gaps(true, 40);
    let (plain, _) = copy_gaps(false, 40);
    println!(
        "gap error over 40 births: {even:.2e} with the spacing, {plain:.2e} without (a step's travel {travel:.2e})"
    );
    // At the initial position the copy starts up to a step's travel too far behind (2.3 % of dx
    // here); with the spacing it starts exactly dx behind.
    assert!(plain > 0.2 * travel, "without the spacing the gaps should scatter: {plain:.2e}");
    assert!(even < 1e-9, "with the spacing the gap is dx to {even:.2e}");
}

#[test]
fn lifecycle_1d_birth_spacing_and_balance() {
    spacing_and_balance::<1>();
}

#[test]
fn lifecycle_2d_birth_spacing_and_balance() {
    spacing_and_balance::<2>();
}

#[test]
fn lifecycle_3d_birth_spacing_and_balance() {
    spacing_and_balance::<3>();
}

/// An adult that has drifted back across the inlet (at x = 0, halfway between the last mothers
/// and the new-borns, which start a spacing from them) has flowed out through it. Deleted at
/// the first step and counted as backflow: a stray a fifth of a spacing behind the inlet, and
/// one a spacing behind it, which in 2D sits in a gap of the mothers' lattice, 0.71 spacings
/// from the nearest. Left alone: one a tenth of a spacing in front of the inlet, nearer to the
/// mothers than the new-borns start but on the fluid's side. The mass of the fluid stays what
/// came in less what went out.
fn backflow<const D: usize>() {
    let (mut sim, stats, dx) = tube::<D>(1.0, 8, false, &[(-0.02, 0.0), (0.01, 0.0), (-0.1, 0.05)]);
    let m = dx.powi(D as i32);
    let fluid_mass = |sim: &sphkit::Simulation<D, QuinticSpline>| {
        let p = sim.particles();
        p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).map(|i| p.mass()[i]).sum::<f64>()
    };
    let m0 = fluid_mass(&sim);
    let stray = |sim: &sphkit::Simulation<D, QuinticSpline>, x: f64| {
        let p = sim.particles();
        p.alive_indices().any(|i| p.status()[i] == LifeStatus::Adult && (p.pos()[i][0] - x).abs() < 0.01 * dx)
    };
    sim.step().unwrap();
    let first = stats.lock().unwrap().inlets[0];
    assert_eq!(first.backflow_count, 2, "D={D}: two stray adults are behind the inlet");
    assert!((first.backflow_mass - 2.0 * m).abs() < 1e-15);
    assert!(!stray(&sim, -0.02) && !stray(&sim, -0.1) && stray(&sim, 0.01), "D={D}: the wrong strays flowed out");
    // 30 rows through: the tube's 8 spacings of fluid renewed more than three times.
    let row = 9usize.pow(D as u32 - 1);
    while stats.lock().unwrap().inlets[0].total_count < 30 * row {
        sim.step().unwrap();
    }
    let s = stats.lock().unwrap().inlets[0];
    let out = stats.lock().unwrap().outlets[0].net_mass();
    println!("D={D}: {} births, backflow {} ({:.2e}), out {out:.3}", s.total_count, s.backflow_count, s.backflow_mass);
    // The stray in front of the inlet may yet be pushed back across it; no fresh adult is.
    assert!(s.backflow_count <= 3, "D={D}: {} adults flowed back", s.backflow_count);
    let balance = m0 + s.net_mass() - out - fluid_mass(&sim);
    assert!(balance.abs() < 1e-9, "D={D}: fluid mass off by {balance:e}");
}

#[test]
fn adults_behind_the_inlet_flow_out_through_it() {
    backflow::<1>();
    backflow::<2>();
}

#[test]
fn lifecycle_3d_pipe_flows_through() {
    let (mut sim, stats) = pipe::build(4, 2.0, false).unwrap();
    let dx = pipe::R / 4.0;
    let mut counts = Vec::new();
    let mut through_wall = 0;
    let mut window = None;
    // A row of births or deaths is about 0.1 in mass, 13 % of what crosses in 2 time units:
    // the balance is judged over 8 (t = 4 to 12), where a row is 3 %.
    for k in 1..=48 {
        sim.run_until(0.25 * k as f64).unwrap();
        let p = sim.particles();
        through_wall += p
            .alive_indices()
            .filter(|&i| p.status()[i] == LifeStatus::Adult && pipe::radius(&p.pos()[i]) > pipe::R + 0.5 * dx)
            .count();
        counts.push(p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count());
        if k == 16 {
            window = Some(stats.lock().unwrap().clone());
        }
    }
    let (w0, w1) = (window.unwrap(), stats.lock().unwrap().clone());
    let mass_in = w1.inlets[0].net_mass() - w0.inlets[0].net_mass();
    let mass_out = w1.outlets[0].total_mass - w0.outlets[0].total_mass;
    let late = &counts[16..];
    let (mn, mx) = (late.iter().min().unwrap(), late.iter().max().unwrap());
    println!("3D pipe: mass in {mass_in:.4} out {mass_out:.4}, fluid count {mn}..{mx}, through wall {through_wall}");
    assert_eq!(through_wall, 0);
    assert!(mass_in > 0.0 && ((mass_in - mass_out) / mass_in).abs() < 0.05, "mass in {mass_in} vs out {mass_out}");
    // Births and deletions come a cross-section at a time (one row of new-borns, about 50 here,
    // 6 % of the fluid), so the count is stable when it stays within one row and does not drift.
    let row = sim.particles().count_status(LifeStatus::NewBorn);
    assert!(mx - mn <= row, "fluid count {mn}..{mx} varies by more than a row of {row}");
    let (a, b) = late.split_at(late.len() / 2);
    let drift =
        (b.iter().sum::<usize>() as f64 / b.len() as f64) / (a.iter().sum::<usize>() as f64 / a.len() as f64) - 1.0;
    assert!(drift.abs() < 0.02, "fluid count drifts by {:.1} %", 100.0 * drift);
}

/// Birth and death planes with the same generic code in 1D and 3D: births every dx of travel,
/// each new-born copied once, every birth matched by a deletion at the death plane.
fn planes_tube<const D: usize>() {
    use sphkit_boundaries::{BirthPlane, DeathPlane, Planes};
    let (dx, u) = (0.1, 1.0);
    let mut dir = Vector::<D>::zeros();
    dir[0] = 1.0;
    let width = 7;
    let cells: Vec<Vector<D>> = if D == 1 {
        vec![Vector::<D>::zeros()]
    } else {
        let c: Vec<f64> = (0..width).map(|j| (j as f64 + 0.5) * dx).collect();
        let mut out = Vec::new();
        for &y in &c {
            for &z in if D == 3 { c.as_slice() } else { &[0.0][..] } {
                let mut x = Vector::<D>::zeros();
                x[1] = y;
                if D == 3 {
                    x[2] = z;
                }
                out.push(x);
            }
        }
        out
    };
    let mut inits = Vec::new();
    for t in &cells {
        let at = |s: f64| {
            let mut x = *t;
            x[0] = s;
            x
        };
        inits.push(
            ParticleInit::new(at(-0.5 * dx), dx.powi(D as i32), 1.0, dx)
                .with_status(LifeStatus::NewBorn)
                .with_velocity(dir * u),
        );
        for i in 1..8 {
            inits.push(ParticleInit::new(at((i as f64 - 0.5) * dx), dx.powi(D as i32), 1.0, dx).with_velocity(dir * u));
        }
    }
    let planes = Planes::new()
        .birth(
            BirthPlane::new(Vector::<D>::repeat(0.0) + dir * (0.5 * dx), dir, 0, profiles::uniform(dir * u), 1.0)
                .unwrap(),
        )
        .death(DeathPlane::new(dir * (8.0 * dx), dir).unwrap());
    let stats = planes.stats();
    let mut b = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0 * u, 0.01).unwrap())
        .boundary(planes)
        .params(SolverParams::default());
    if D > 1 {
        let mut lo = Vector::<D>::repeat(0.0);
        let mut hi = Vector::<D>::repeat(width as f64 * dx);
        lo[0] = -1.0;
        hi[0] = 2.0;
        let mut axes = [true; D];
        axes[0] = false;
        b = b.boundary(sphkit_boundaries::Periodic::new(lo, hi, axes).unwrap());
    }
    let mut sim = b.build().unwrap();
    sim.run_until(2.0).unwrap();
    let s = stats.lock().unwrap();
    let rows = cells.len();
    let (births, deaths) = (s.births[0].total_count, s.deaths[0].total_count);
    println!("D={D} planes: {births} births, {deaths} deaths in 20 dx of travel, rows of {rows}");
    // 2 time units at u = 1 is 20 spacings: 20 rows born (± the one in progress), as many deleted.
    assert!((births as i64 - 20 * rows as i64).abs() <= rows as i64, "D={D}: {births} births");
    assert!((births as i64 - deaths as i64).abs() <= rows as i64, "D={D}: {births} births vs {deaths} deaths");
    assert_eq!(sim.particles().count_status(LifeStatus::NewBorn), rows, "D={D}: each new-born copied once");
}

#[test]
fn planes_1d_and_3d() {
    planes_tube::<1>();
    planes_tube::<3>();
}

/// Fluid pushed back through an inlet of birth and death planes: every adult that has flowed
/// upstream across the birth plane by more than half a spacing is deleted and counted as the
/// plane's backflow (1D tube, everything moving upstream at u, for 5 spacings of travel).
#[test]
fn planes_delete_fluid_pushed_back_across_a_birth_plane() {
    use sphkit_boundaries::{BirthPlane, DeathPlane, Planes};
    let (dx, u) = (0.1, 1.0);
    let dir = Vector::<1>::new(1.0);
    let mut inits = vec![ParticleInit::new(Vector::<1>::new(-0.5 * dx), dx, 1.0, dx)
        .with_status(LifeStatus::NewBorn)
        .with_velocity(-dir * u)];
    for i in 1..12 {
        inits.push(ParticleInit::new(Vector::<1>::new((i as f64 - 0.5) * dx), dx, 1.0, dx).with_velocity(-dir * u));
    }
    let planes = Planes::new()
        .birth(BirthPlane::new(dir * (0.5 * dx), dir, 0, profiles::uniform(-dir * u), 1.0).unwrap())
        .death(DeathPlane::new(dir * (12.0 * dx), dir).unwrap());
    let stats = planes.stats();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0 * u, 0.01).unwrap())
        .boundary(planes)
        .build()
        .unwrap();
    sim.run_until(5.0 * dx / u).unwrap();
    let s = stats.lock().unwrap();
    let (births, back) = (s.births[0], s.births[0].backflow_count);
    let adults = sim.particles().count_status(LifeStatus::Adult);
    println!(
        "planes, flow pushed back: {back} adults deleted behind the birth plane, {adults} left, {} births",
        births.total_count
    );
    // The adults that started at 0.5 … 4.5 spacings have gone half a spacing past the plane.
    assert_eq!(back, 5, "{births:?}");
    assert_eq!(adults, 11 - 5);
    assert!((births.backflow_mass - 5.0 * dx).abs() < 1e-12);
    assert_eq!(births.total_count, 0, "a new-born moving upstream is never copied");
}
