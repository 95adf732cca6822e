//! The idealised carotid bifurcation (examples/cases/carotid.rs): the geometry has the
//! dimensions of validation.md section 6, its generated wall encloses the lumen, the inlet
//! profile peaks where it should, and blood entering the empty vessel stays inside it.

#[path = "../examples/cases/carotid.rs"]
mod carotid;

use sphkit::{LifeStatus, Vector};

#[test]
fn geometry_has_the_measured_dimensions() {
    let g = carotid::Geometry::idealised();
    let [ica, eca] = g.outlets;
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
    let leaked = p
        .alive_indices()
        .filter(|&i| p.status()[i] == LifeStatus::Adult && g.signed_distance(&p.pos()[i]) > cfg.dx)
        .count();
    let born = stats.lock().unwrap().inlets[0].total_count;
    println!("after 0.06 s: {born} births, {fluid} adults, {leaked} outside the lumen");
    assert!(born > 100 && fluid > 100, "no blood entered: {born} births");
    assert_eq!(leaked, 0, "{leaked} particles left the lumen through the wall");
}
