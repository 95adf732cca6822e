//! The idealised carotid bifurcation (cases/src/carotid.rs): the geometry has the
//! dimensions of validation.md section 6, its generated wall encloses the lumen, the inlet
//! profile peaks where it should, and blood entering the empty vessel stays inside it; the same
//! vessel read back from an STL surface mesh gives the same particles.

use sphkit_cases::carotid;

use sphkit::{LifeStatus, Vector};

#[test]
fn geometry_has_the_measured_dimensions() {
    let g = carotid::Geometry::idealised();
    let (ica, eca) = (g.outlets[0], g.outlets[1]);
    let angle = ica.normal.dot(&eca.normal).acos().to_degrees();
    assert!((angle - 45.0).abs() < 1e-9, "bifurcation angle {angle}°");
    assert!((2.0 * ica.radius - 4.90).abs() < 1e-9 && (2.0 * eca.radius - 4.32).abs() < 1e-9);
    // The bulb: the widest ICA section is wider than the CCA.
    let bulb = g.segments[1].rb;
    assert!(2.0 * bulb > 2.0 * carotid::R_CCA && (2.0 * bulb - 7.57).abs() < 1e-9);
    // The apex of the flow divider lies between the branches, downstream of the bifurcation.
    assert!(g.apex[2] > carotid::L_CCA && g.apex[0].abs() < 1.0, "apex at {:?}", g.apex);
}

#[test]
fn inlet_peaks_at_327_mm_per_s_at_systole() {
    let cfg = carotid::Config::new();
    let (w, _) = carotid::inlet_profile(&cfg).unwrap();
    let t_sys = cfg.t_fill + carotid::SYSTOLE;
    let peak = (0..400).map(|k| w.velocity(0.0, k as f64 * carotid::BEAT / 400.0)).fold(f64::MIN, f64::max);
    assert!((peak - carotid::PEAK).abs() < 1e-6 * carotid::PEAK, "peak centreline velocity {peak}");
    assert!((w.alpha() - carotid::ALPHA).abs() < 1e-9);
    // The flow rate peaks at systole.
    let q = |t: f64| w.flow_rate(t);
    assert!(q(t_sys) > q(t_sys - 0.05) && q(t_sys) > q(t_sys + 0.05));
}

#[test]
fn wall_encloses_the_lumen_and_blood_stays_inside() {
    let cfg = carotid::Config::new();
    let (mut sim, stats, g) = carotid::build(&cfg).unwrap();
    let walls: Vec<Vector<3>> = {
        let p = sim.particles();
        p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Wall).map(|i| p.pos()[i]).collect()
    };
    // Points just outside the lumen, all around every segment (away from the open caps): each
    // must have a wall particle within a spacing.
    let mut gaps = 0;
    let mut probes = 0;
    for (k, s) in g.segments.iter().enumerate().skip(1) {
        let axis = (s.b - s.a).normalize();
        let e1 = axis.cross(&Vector::<3>::y()).normalize();
        let e2 = axis.cross(&e1);
        for a in 0..24 {
            for t in 1..10 {
                let t = t as f64 / 10.0;
                let phi = a as f64 * std::f64::consts::PI / 12.0;
                let r = s.ra + (s.rb - s.ra) * t + 0.5 * cfg.dx;
                let x = s.a + (s.b - s.a) * t + (e1 * phi.cos() + e2 * phi.sin()) * r;
                // Only where this point is outside every other tube too.
                if g.signed_distance(&x) <= 0.0 || (k == 3 || k == 4) && t > 0.9 {
                    continue;
                }
                probes += 1;
                if !walls.iter().any(|w| (w - x).norm() < cfg.dx) {
                    gaps += 1;
                }
            }
        }
    }
    assert!(probes > 500 && gaps == 0, "{gaps} gaps in the wall out of {probes} probes");
    sim.run_until(0.06).unwrap();
    let p = sim.particles();
    let fluid = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult).count();
    let leaked = outside_lumen(&sim, &g, cfg.dx);
    let born = stats.lock().unwrap().inlets[0].total_count;
    println!("after 0.06 s: {born} births, {fluid} adults, {leaked} outside the lumen");
    assert!(born > 100 && fluid > 100, "no blood entered: {born} births");
    assert_eq!(leaked, 0, "{leaked} particles left the lumen through the wall");
}

/// Adults more than `dx` outside the lumen: blood that got through the wall.
fn outside_lumen(sim: &sphkit::Simulation<3, sphkit_kernels::QuinticSpline>, g: &carotid::Geometry, dx: f64) -> usize {
    let p = sim.particles();
    p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Adult && g.signed_distance(&p.pos()[i]) > dx).count()
}

/// Particles per life status.
fn census(sim: &sphkit::Simulation<3, sphkit_kernels::QuinticSpline>) -> Vec<(LifeStatus, usize)> {
    [LifeStatus::Wall, LifeStatus::Mother, LifeStatus::NewBorn, LifeStatus::Killer]
        .into_iter()
        .map(|s| (s, sim.particles().count_status(s)))
        .collect()
}

#[test]
fn stl_round_trip_gives_the_same_vessel() {
    let ideal = carotid::Geometry::idealised();
    // Through a file, as a user's mesh would come.
    let dir = std::env::temp_dir().join(format!("sphkit-carotid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("carotid.stl");
    ideal.to_mesh(0.5).unwrap().write_stl(&path).unwrap();
    let mesh = sphkit_geometry::mesh::TriMesh::read_stl(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(mesh.patches(), ["wall", "inlet", "outlet_ICA", "outlet_ECA"]);
    let g = carotid::Geometry::from_mesh(mesh).unwrap();
    assert_eq!(g.outlet_names, ["ICA", "ECA"]);
    // Caps: centre, outward normal and radius of each opening.
    for (a, b) in std::iter::once((&g.inlet, &ideal.inlet)).chain(g.outlets.iter().zip(&ideal.outlets)) {
        assert!((a.centre - b.centre).norm() < 0.05, "cap centre {:?} vs {:?}", a.centre, b.centre);
        assert!(a.normal.dot(&b.normal) > 0.9998, "cap normal {:?} vs {:?}", a.normal, b.normal);
        assert!((a.radius - b.radius).abs() < 0.02 * b.radius, "cap radius {} vs {}", a.radius, b.radius);
    }
    assert!((g.apex - ideal.apex).norm() < 0.5, "apex {:?} vs {:?}", g.apex, ideal.apex);
    // The wall: signed distances agree near it, between the caps.
    let mut worst = 0.0f64;
    let mut samples = 0;
    for k in 0..4000 {
        let f = k as f64;
        let x = Vector::<3>::new(9.0 * (0.37 * f).sin(), 4.5 * (0.73 * f).cos(), 25.0 + 24.0 * (0.11 * f).sin());
        let d = ideal.signed_distance(&x);
        let past_cap =
            std::iter::once(&ideal.inlet).chain(&ideal.outlets).any(|o| (x - o.centre).dot(&o.normal) > -1.0);
        if d.abs() < 3.0 && !past_cap {
            worst = worst.max((g.signed_distance(&x) - d).abs());
            samples += 1;
        }
    }
    assert!(samples > 500 && worst < 0.1, "mesh and tubes differ by {worst} mm ({samples} samples)");
    // The particles built from either: the same census within a few per cent.
    let mut cfg = carotid::Config::new();
    let (sim_ideal, _, _) = carotid::build(&cfg).unwrap();
    cfg.origin = Some(carotid::lattice_origin(&cfg, &ideal));
    let (mut sim, stats, g) = carotid::build_in(&cfg, g).unwrap();
    let (a, b) = (census(&sim), census(&sim_ideal));
    println!("mesh {a:?}\nideal {b:?}");
    for ((s, n), (_, m)) in a.iter().zip(&b) {
        assert!((*n as f64 - *m as f64).abs() <= 0.03 * *m as f64 + 2.0, "{s:?}: {n} from the mesh, {m} idealised");
    }
    sim.run_until(0.02).unwrap();
    let leaked = outside_lumen(&sim, &g, cfg.dx);
    let born = stats.lock().unwrap().inlets[0].total_count;
    assert!(born > 20 && leaked == 0, "{born} births, {leaked} outside the lumen");
}

#[test]
fn mesh_with_unknown_or_missing_patches_is_refused() {
    let mesh = carotid::Geometry::idealised().to_mesh(1.0).unwrap();
    let rename = |from: &str, to: &str| {
        let patches = mesh
            .patches()
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let tris = (0..mesh.triangles().len())
                    .filter(|&t| mesh.patch_of(t) == k)
                    .map(|t| mesh.triangles()[t])
                    .collect();
                (if n == from { to.to_string() } else { n.clone() }, tris)
            })
            .collect();
        carotid::Geometry::from_mesh(sphkit_geometry::mesh::TriMesh::new(patches).unwrap())
    };
    assert!(matches!(rename("outlet_ECA", "ECA"), Err(sphkit::SphError::UnknownName { .. })));
    assert!(matches!(rename("inlet", "outlet_CCA"), Err(sphkit::SphError::IncompatibleBoundary { .. })));
    assert!(rename("outlet_ECA", "outlet_external").is_ok());
}

#[test]
fn elastic_wall_has_free_probes_and_the_wall_wave_speed_sets_the_step() {
    let mut cfg = carotid::Config::new();
    let (rigid, _, _) = carotid::build(&cfg).unwrap();
    cfg.elastic_wall = true;
    let (mut sim, _, g) = carotid::build(&cfg).unwrap();
    let p = sim.particles();
    let free: Vec<usize> = p.alive_indices().filter(|&i| p.material()[i] == 1 && !p.fixed()[i]).collect();
    let fixed = p.alive_indices().filter(|&i| p.material()[i] == 1 && p.fixed()[i]).count();
    assert_eq!(free.len(), g.wall_probes.len(), "one free particle per probe");
    assert!(fixed >= 3 * free.len(), "{fixed} fixed wall particles of the wall material hold the probes");
    for &i in &free {
        let k = (p.group()[i] - carotid::PROBE_GROUP) as usize;
        let d = (p.pos()[i] - g.wall_probes[k].1).norm();
        let depth = g.signed_distance(&p.pos()[i]);
        // Behind the first wall layer, which stays whole.
        assert!(
            d < 2.5 * cfg.dx && depth >= cfg.dx && depth < 2.0 * cfg.dx,
            "probe {k}: {d} mm off its point, {depth} mm deep"
        );
    }
    let first_layer = |s: &sphkit::Simulation<3, sphkit_kernels::QuinticSpline>| {
        let p = s.particles();
        p.alive_indices()
            .filter(|&i| p.status()[i] == LifeStatus::Wall && g.signed_distance(&p.pos()[i]) < cfg.dx)
            .count()
    };
    assert_eq!(first_layer(&sim), first_layer(&rigid), "the first wall layer, which the blood touches, stays whole");
    // The wall's P-wave speed, sqrt((K + 4G/3)/ρ) = 75 m/s, against the blood's 4.4 m/s.
    let (e, nu) = (carotid::WALL_E, carotid::WALL_NU);
    let m = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let c_p = (m / carotid::WALL_RHO).sqrt();
    let ratio = rigid.dt() / sim.dt();
    let expected = (c_p + 1.5 * carotid::PEAK) / (carotid::C0 + 1.5 * carotid::PEAK);
    println!("c_p {c_p:.0} mm/s; dt rigid / elastic = {ratio:.2} (signal speeds give {expected:.2})");
    assert!(ratio > 0.8 * expected && ratio < 1.25 * expected, "dt ratio {ratio} vs {expected}");
    // In a single wall layer the patch still reaches behind each probe: a probe held only
    // within its layer has no stiffness across the wall.
    let mut thin = cfg;
    thin.wall_layers = 1;
    let (one, _, _) = carotid::build(&thin).unwrap();
    let q = one.particles();
    for k in 0..g.wall_probes.len() {
        let probe = q.alive_indices().find(|&i| q.group()[i] == carotid::PROBE_GROUP + k as u32).unwrap();
        let behind = q
            .alive_indices()
            .filter(|&i| q.material()[i] == 1 && q.fixed()[i] && (q.pos()[i] - q.pos()[probe]).norm() < 1.5 * cfg.dx)
            .filter(|&i| g.signed_distance(&q.pos()[i]) > g.signed_distance(&q.pos()[probe]) + 0.5 * cfg.dx)
            .count();
        assert!(behind >= 1, "probe {k} has nothing behind it in a single wall layer");
    }
    // A short run: nothing blows up and the probes stay in the wall.
    sim.run_until(0.004).unwrap();
    let p = sim.particles();
    for &i in &free {
        assert!(
            (p.pos()[i] - p.init_pos()[i]).norm() < 0.01 * cfg.dx,
            "probe moved {:?}",
            p.pos()[i] - p.init_pos()[i]
        );
    }
}

#[test]
fn single_wall_layer_holds_the_blood() {
    let mut cfg = carotid::Config::new();
    let (thick, _, _) = carotid::build(&cfg).unwrap();
    cfg.wall_layers = 1;
    let (mut sim, stats, g) = carotid::build(&cfg).unwrap();
    let (n1, n3) = (sim.particles().count_status(LifeStatus::Wall), thick.particles().count_status(LifeStatus::Wall));
    assert!(n1 * 5 < n3 * 2, "one layer {n1} against three {n3} wall particles");
    sim.run_until(0.06).unwrap();
    let leaked = outside_lumen(&sim, &g, cfg.dx);
    let born = stats.lock().unwrap().inlets[0].total_count;
    println!("one layer ({n1} wall particles) after 0.06 s: {born} births, {leaked} outside the lumen");
    assert!(born > 100 && leaked == 0, "{born} births, {leaked} outside the lumen");
}

#[test]
fn single_wall_layer_leaves_no_gap() {
    // The repulsion acts within one spacing of a wall particle; where the single layer is
    // oblique to the lattice, the sites within a spacing of the wall left gaps between diagonal
    // neighbours that straight paths out of the lumen crossed 0.84 spacings from every site
    // (and the rigid single-layer run let blood through at systole). The lattice's shell keeps
    // every such path within 0.69 spacings of a site.
    let mut cfg = carotid::Config::new();
    cfg.wall_layers = 1;
    let (sim, _, g) = carotid::build(&cfg).unwrap();
    let dx = cfg.dx;
    let p = sim.particles();
    let walls: Vec<Vector<3>> =
        p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Wall).map(|i| p.pos()[i]).collect();
    let near_cap =
        |x: &Vector<3>| std::iter::once(&g.inlet).chain(&g.outlets).any(|o| (x - o.centre).dot(&o.normal) > -3.0 * dx);
    // A fixed xorshift sequence: the same paths every run.
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (lo, hi) = g.bounds(0.0);
    let (mut paths, mut widest) = (0, (0.0f64, Vector::<3>::zeros()));
    while paths < 4000 {
        let x0 = Vector::<3>::from_fn(|k, _| lo[k] + uniform() * (hi[k] - lo[k]));
        if !(-0.3 * dx..0.0).contains(&g.signed_distance(&x0)) || near_cap(&x0) {
            continue;
        }
        let n = g.normal(&x0, 0.05 * dx);
        let tilt = Vector::<3>::from_fn(|_, _| uniform() - 0.5);
        let dir = (n + tilt * 0.6).normalize();
        let dir = if dir.dot(&n) > 0.3 { dir } else { n };
        // Walk out until past the layer; a path that turns back into the lumen (the flow
        // divider, where the branches' lumens meet) does not count.
        let (mut y, mut closest) = (x0, f64::INFINITY);
        let mut out = false;
        for _ in 0..200 {
            y += dir * (0.02 * dx);
            closest = closest.min(walls.iter().map(|w| (w - y).norm()).fold(f64::INFINITY, f64::min));
            if g.signed_distance(&y) > 1.8 * dx {
                out = true;
                break;
            }
        }
        paths += 1;
        if out && closest > widest.0 {
            widest = (closest, x0);
        }
    }
    println!(
        "{} wall particles; the widest path out passes {:.3} dx from the nearest, from {:?}",
        walls.len(),
        widest.0 / dx,
        widest.1
    );
    assert!(
        widest.0 < 0.75 * dx,
        "a path out of the lumen passes {:.3} dx from every wall particle, from {:?}",
        widest.0 / dx,
        widest.1
    );
}
