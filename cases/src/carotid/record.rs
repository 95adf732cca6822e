//! What the carotid run records at each output and what it writes at the end: the flow rate
//! through the inlet and each outlet (from the lifecycle's mass counters), the pressure at the
//! bifurcation apex (paper Fig. 25), the blood pressure beside each wall probe and, with an
//! elastic wall, the free probe particles' displacement and von Mises stress; the CSV files and
//! figures of the beat, and the mid-plane velocity at systole (paper Fig. 20).

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};
use sphkit::output::Csv;
use sphkit::{LifeStatus, Result, Simulation, Tensor, Vector, WallShearAverage, WallSite};
use sphkit_boundaries::profiles::Womersley;
use sphkit_boundaries::LifecycleStats;
use sphkit_geometry::mesh::{scattered_average, IndexedSurface};
use sphkit_kernels::QuinticSpline;

use super::{Config, Geometry, BEAT, PROBE_GROUP, RHO};
use crate::figures;

/// One wall probe at one output: blood pressure beside it, and (elastic wall) the free probe
/// particle's displacement (mm) and von Mises stress (Pa).
pub type ProbeSample = (Option<f64>, Option<(f64, f64)>);

/// One output: flow rates in mm³/s over the interval that ends at `t`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Net flow in through the CCA inlet (births less backflow).
    pub q_in: f64,
    /// Flow out through each outlet.
    pub q_out: Vec<f64>,
    /// Pressure a spacing upstream of the apex, Pa (`None` while no blood is there).
    pub p_apex: Option<f64>,
    /// Blood particles in the vessel.
    pub fluid: usize,
    /// Per wall probe.
    pub probes: Vec<ProbeSample>,
}

/// The run's record, kept in its checkpoints so that a restarted run writes the whole beat.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Record {
    dx: f64,
    every: f64,
    t_fill: f64,
    /// Start of the last beat, the one reported.
    t_last: f64,
    beats: usize,
    /// Added to the fluid's pressures: [`super::P_GAUGE`] with Windkessel outlets, else 0.
    gauge: f64,
    apex_probe: Vector<3>,
    probe_points: Vec<Vector<3>>,
    probe_ids: Vec<Option<u64>>,
    last_in: f64,
    last_out: Vec<f64>,
    /// Every output so far.
    pub samples: Vec<Sample>,
    /// The most blood particles found more than a spacing outside the wall at any output.
    pub leaked: usize,
    /// Wall shear sites: the first wall layer's particles projected onto the wall.
    pub sites: Vec<WallSite<3>>,
    /// Wall shear statistics over the recorded beat.
    pub shear: WallShearAverage<3>,
}

/// A wall probe's name, TAWSS (Pa) and OSI averaged over the sites beside it.
pub type ProbeShear = (String, Option<f64>, Option<f64>);

/// Radius of the wall shear fit, in particle spacings.
const SHEAR_RADIUS: f64 = 3.0;

impl Record {
    /// An empty record for a run built by [`super::build_in`] from `geo` and `cfg`.
    pub fn new(sim: &Simulation<3, QuinticSpline>, geo: &Geometry, cfg: &Config) -> Self {
        // Blood pressure a spacing inside the lumen from each wall probe, along −∇(signed
        // distance), and a spacing upstream of the flow divider's apex.
        let probe_points = geo
            .wall_probes
            .iter()
            .map(|(name, x)| {
                let inward = if name == "apex" { geo.apex_inward } else { -geo.normal(x, 0.05 * cfg.dx) };
                x + inward * cfg.dx
            })
            .collect();
        // By id: the store is re-sorted by cell as the run goes, so slots change hands.
        let p = sim.particles();
        let probe_ids = (0..geo.wall_probes.len())
            .map(|k| {
                p.alive_indices()
                    .find(|&i| p.group()[i] == PROBE_GROUP + k as u32 && p.material()[i] == 1)
                    .map(|i| p.id()[i])
            })
            .collect();
        // The first wall layer, moved along the distance's gradient onto the wall.
        let sites: Vec<WallSite<3>> = p
            .alive_indices()
            .filter(|&i| p.status()[i] == LifeStatus::Wall)
            .filter_map(|i| {
                let x = p.pos()[i];
                let d = geo.signed_distance(&x);
                (0.0..cfg.dx).contains(&d).then(|| {
                    let n = geo.normal(&x, 0.05 * cfg.dx);
                    WallSite::new(x - n * d, -n).expect("a finite site")
                })
            })
            .collect();
        let shear = WallShearAverage::new(sites.len());
        Self {
            sites,
            shear,
            dx: cfg.dx,
            every: cfg.every,
            t_fill: cfg.t_fill,
            t_last: cfg.t_fill + (cfg.beats.max(1) - 1) as f64 * BEAT,
            beats: cfg.beats.max(1),
            gauge: if cfg.windkessel { super::P_GAUGE } else { 0.0 },
            apex_probe: geo.apex + geo.apex_inward * cfg.dx,
            probe_points,
            probe_ids,
            last_in: 0.0,
            last_out: vec![0.0; geo.outlet_names.len()],
            samples: Vec::new(),
            leaked: 0,
        }
    }

    /// Records the output at time `t`, which the simulation has just reached.
    pub fn sample(
        &mut self,
        t: f64,
        sim: &Simulation<3, QuinticSpline>,
        stats: &Arc<Mutex<LifecycleStats>>,
        geo: &Geometry,
    ) {
        let (m_in, m_out) = {
            let s = stats.lock().unwrap();
            (s.inlets[0].net_mass(), s.outlets.iter().map(|o| o.total_mass).collect::<Vec<_>>())
        };
        let to_q = |dm: f64| dm / RHO / self.every;
        let p = sim.particles();
        // Blood only: the wall material's particles (`--elastic-wall`) are adults too.
        let blood = |i: usize| p.material()[i] == 0;
        let fluid = p.alive_indices().filter(|&i| p.status()[i].is_fluid_like() && blood(i)).count();
        let outside = p
            .alive_indices()
            .filter(|&i| p.status()[i] == LifeStatus::Adult && blood(i) && geo.signed_distance(&p.pos()[i]) > self.dx)
            .count();
        self.leaked = self.leaked.max(outside);
        let probes = self
            .probe_points
            .iter()
            .zip(&self.probe_ids)
            .map(|(x, id)| {
                let solid = id
                    .and_then(|id| p.slot_of_id(id))
                    .map(|i| ((p.pos()[i] - p.init_pos()[i]).norm(), von_mises(&p.stress()[i])));
                (sim.probe_pressure(x).map(|p| p + self.gauge), solid)
            })
            .collect();
        self.samples.push(Sample {
            t,
            q_in: to_q(m_in - self.last_in),
            q_out: m_out.iter().zip(&self.last_out).map(|(a, b)| to_q(a - b)).collect(),
            p_apex: sim.probe_pressure(&self.apex_probe).map(|p| p + self.gauge),
            fluid,
            probes,
        });
        (self.last_in, self.last_out) = (m_in, m_out);
        if t > self.t_last + 1e-9 {
            let shears = sim.wall_shears(&self.sites, SHEAR_RADIUS * self.dx);
            self.shear.add(t, &shears).expect("one sample per site");
        }
    }

    /// The summary line's shear figures (the issue's): TAWSS at the bulb and at the apex, OSI at
    /// the bulb, from [`Record::shear_report`]'s probes, marked where the spacing does not
    /// resolve them.
    pub fn shear_summary(&self, near: &[ProbeShear]) -> String {
        let at = |name: &str| near.iter().find(|p| p.0 == name).map_or((None, None), |p| (p.1, p.2));
        let ((bulb_t, bulb_o), (apex_t, _)) = (at("bulb"), at("apex"));
        format!(
            "TAWSS bulb {} Pa, apex {} Pa, OSI bulb {}{}",
            fixed(bulb_t, 2),
            fixed(apex_t, 2),
            fixed(bulb_o, 3),
            if self.shear_resolved() { "" } else { " (not resolved at this dx)" }
        )
    }

    /// TAWSS and OSI averaged over the sites within two spacings of each wall probe: a line to
    /// print, and the values per probe.
    pub fn shear_report(&self, geo: &Geometry) -> (String, Vec<ProbeShear>) {
        let (tawss, osi) = (self.shear.tawss(), self.shear.osi());
        let near: Vec<ProbeShear> = geo
            .wall_probes
            .iter()
            .map(|(name, x)| {
                let ks: Vec<usize> = (0..self.sites.len())
                    .filter(|&k| (self.sites[k].point - x).norm() < 2.0 * self.dx && tawss[k].is_some())
                    .collect();
                let mean = |v: &[Option<f64>]| {
                    let vals: Vec<f64> = ks.iter().filter_map(|&k| v[k]).collect();
                    (!vals.is_empty()).then(|| vals.iter().sum::<f64>() / vals.len() as f64)
                };
                (name.clone(), mean(&tawss), mean(&osi))
            })
            .collect();
        let parts: Vec<String> =
            near.iter().map(|(n, t, o)| format!("{n} {} Pa / {}", fixed(*t, 2), fixed(*o, 3))).collect();
        let fit = SHEAR_RADIUS * self.dx;
        let caveat = if !self.shear_resolved() {
            format!("NOT RESOLVED: fit radius {fit:.2} mm against the CCA radius {} mm; use --full", super::R_CCA)
        } else {
            "a lattice wall reads low, docs/validation.md".to_string()
        };
        let line = format!(
            "  TAWSS / OSI over the beat beside the wall probes ({} sites; {caveat}): {}",
            self.sites.len(),
            parts.join("; ")
        );
        (line, near)
    }

    /// Whether the wall shear fit resolves the vessel: the fit needs the near-wall profile to
    /// span several of its radii, and with the radius more than half the CCA's the shear is the
    /// vessel's noise, not its flow.
    pub fn shear_resolved(&self) -> bool {
        SHEAR_RADIUS * self.dx <= 0.5 * super::R_CCA
    }

    /// The outputs of the recorded beat (after the filling time).
    pub fn beat(&self) -> Vec<&Sample> {
        self.samples.iter().filter(|s| s.t > self.t_last + 1e-9).collect()
    }

    /// What the recorded pressures are relative to, for figure titles.
    fn pressure_reference(&self) -> &'static str {
        if self.gauge == 0.0 {
            "relative to the outlets"
        } else {
            "absolute, Windkessel outlets"
        }
    }

    /// Volume through the inlet and each outlet in each beat after the filling, mm³.
    pub fn volumes_per_beat(&self) -> Vec<(f64, Vec<f64>)> {
        let n = self.last_out.len();
        (0..self.beats)
            .map(|b| {
                let (t0, t1) = (self.t_fill + b as f64 * BEAT, self.t_fill + (b + 1) as f64 * BEAT);
                let beat: Vec<&Sample> = self.samples.iter().filter(|s| s.t > t0 + 1e-9 && s.t < t1 + 1e-9).collect();
                let v_in = beat.iter().map(|s| s.q_in).sum::<f64>() * self.every;
                (v_in, (0..n).map(|k| beat.iter().map(|s| s.q_out[k]).sum::<f64>() * self.every).collect())
            })
            .collect()
    }

    /// Per outlet, the change of its volume from the beat before the last to the last, over
    /// the last (`None` with a single beat).
    pub fn cycle_change(&self) -> Option<Vec<f64>> {
        let v = self.volumes_per_beat();
        let [.., before, last] = v.as_slice() else { return None };
        Some(last.1.iter().zip(&before.1).map(|(a, b)| if *a > 0.0 { (a - b).abs() / a } else { f64::NAN }).collect())
    }

    /// Volume through the inlet and through each outlet over the recorded beat, mm³.
    pub fn beat_volumes(&self) -> (f64, Vec<f64>) {
        let beat = self.beat();
        let n = self.last_out.len();
        let v_in = beat.iter().map(|s| s.q_in).sum::<f64>() * self.every;
        (v_in, (0..n).map(|k| beat.iter().map(|s| s.q_out[k]).sum::<f64>() * self.every).collect())
    }

    /// Pressure at the apex over the recorded beat: (time in the beat, p).
    pub fn apex_pressure(&self) -> Vec<(f64, f64)> {
        self.beat().iter().filter_map(|s| s.p_apex.map(|p| (s.t - self.t_last, p))).collect()
    }

    /// Largest displacement and von Mises stress of each free wall probe over the beat, as a
    /// line to print.
    pub fn probe_report(&self, geo: &Geometry) -> String {
        let beat = self.beat();
        let moved: Vec<String> = (geo.wall_probes.iter().enumerate())
            .map(|(k, (name, _))| {
                let d = beat.iter().filter_map(|s| s.probes[k].1.map(|v| v.0)).fold(0.0, f64::max);
                let sv = beat.iter().filter_map(|s| s.probes[k].1.map(|v| v.1)).fold(0.0, f64::max);
                format!("{name} {:.2} µm, {:.0} Pa", 1e3 * d, sv)
            })
            .collect();
        format!("  free wall probes, largest displacement and von Mises stress: {}", moved.join("; "))
    }

    /// Writes `carotid.csv` (flows and apex pressure), `wall_probes.csv`, and the figures of the
    /// beat (apex pressure, outlet flows against the prescribed inflow, probe pressures) to
    /// `out`; returns the paths written. A figure with nothing to draw (no blood reached the
    /// place in the recorded time) is left out and any stale copy removed.
    pub fn write(&self, out: &Path, geo: &Geometry, womersley: &Womersley, elastic: bool) -> Result<Vec<PathBuf>> {
        let names = &geo.outlet_names;
        let mut written = Vec::new();
        let mut head = vec!["t_s".to_string(), "beat_time_s".into(), "q_cca_mm3_s".into()];
        head.extend(names.iter().map(|n| format!("q_{}_mm3_s", n.to_lowercase())));
        head.extend(["p_bifurcation_Pa".into(), "fluid_particles".into()]);
        let show = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let mut csv = Csv::create(out.join("carotid.csv"), &head.iter().map(String::as_str).collect::<Vec<_>>())?;
        for s in &self.samples {
            let mut row = vec![s.t.to_string(), (s.t - self.t_fill).to_string(), s.q_in.to_string()];
            row.extend(s.q_out.iter().map(|q| q.to_string()));
            row.extend([show(s.p_apex), s.fluid.to_string()]);
            csv.row(&row)?;
        }
        written.push(csv.finish()?);
        let mut head = vec!["t_s".to_string(), "beat_time_s".into()];
        for (name, _) in &geo.wall_probes {
            head.push(format!("p_blood_{name}_Pa"));
            if elastic {
                head.push(format!("displacement_{name}_mm"));
                head.push(format!("von_mises_{name}_Pa"));
            }
        }
        let mut csv = Csv::create(out.join("wall_probes.csv"), &head.iter().map(String::as_str).collect::<Vec<_>>())?;
        for s in &self.samples {
            let mut row = vec![s.t.to_string(), (s.t - self.t_fill).to_string()];
            for (pb, solid) in &s.probes {
                row.push(show(*pb));
                if elastic {
                    row.push(show(solid.map(|v| v.0)));
                    row.push(show(solid.map(|v| v.1)));
                }
            }
            csv.row(&row)?;
        }
        written.push(csv.finish()?);
        if !self.sites.is_empty() && self.shear.window().is_some() {
            written.extend(self.write_shear(out, geo)?);
        }

        let pressure = self.apex_pressure();
        let fig_p = out.join("bifurcation_pressure.png");
        if pressure.is_empty() {
            println!("  no blood at the apex during the recorded beat: no pressure figure");
            let _ = std::fs::remove_file(&fig_p);
        } else {
            figures::lines(
                &fig_p,
                &format!("pressure at the bifurcation apex ({})", self.pressure_reference()),
                "time in the beat [s]",
                "p [Pa]",
                &[("SPH", pressure, RGBColor(200, 40, 40))],
                &[],
            )?;
            written.push(fig_p);
        }
        let beat = self.beat();
        let series_of = |f: &dyn Fn(&Sample) -> f64| -> Vec<(f64, f64)> {
            beat.iter().map(|s| (s.t - self.t_last, f(s) * 1e-3)).collect()
        };
        let inflow: Vec<(f64, f64)> =
            (0..=80).map(|k| k as f64 * 0.01).map(|t| (t, womersley.flow_rate(t + self.t_last) * 1e-3)).collect();
        let fig_q = out.join("outlet_flow.png");
        figures::lines(
            &fig_q,
            "flow rate over the beat",
            "time in the beat [s]",
            "Q [mL/s]",
            &[("prescribed CCA inflow", inflow, RGBColor(0, 0, 0))],
            &std::iter::once(("CCA births", series_of(&|s| s.q_in), RGBColor(120, 120, 120)))
                .chain(
                    names
                        .iter()
                        .enumerate()
                        .map(|(k, n)| (n.as_str(), series_of(&|s| s.q_out[k]), COLOURS[k % COLOURS.len()])),
                )
                .collect::<Vec<_>>(),
        )?;
        written.push(fig_q);
        let probe_series: Vec<figures::Series> = geo
            .wall_probes
            .iter()
            .enumerate()
            .map(|(k, (name, _))| {
                let pts = beat.iter().filter_map(|s| s.probes[k].0.map(|p| (s.t - self.t_last, p))).collect();
                (name.as_str(), pts, COLOURS[k % COLOURS.len()])
            })
            .collect();
        let fig_probes = out.join("wall_probes.png");
        if probe_series.iter().all(|s| s.1.is_empty()) {
            println!("  no blood beside the wall probes during the recorded beat: no probe figure");
            let _ = std::fs::remove_file(&fig_probes);
        } else {
            figures::lines(
                &fig_probes,
                &format!("blood pressure beside the wall probes ({})", self.pressure_reference()),
                "time in the beat [s]",
                "p [Pa]",
                &probe_series,
                &[],
            )?;
            written.push(fig_probes);
        }
        Ok(written)
    }
}

impl Record {
    /// `wall_shear.vtu` (sites with TAWSS, OSI, RRT and the mean shear vector; NaN where no fit),
    /// `wall_shear_surface.vtp` (the vessel's wall surface, from the STL or triangulated from the
    /// idealised shape at one spacing, with the sites' TAWSS, OSI and RRT averaged onto its
    /// corners and faces) and the TAWSS and OSI maps seen from −y (`tawss.png`, `osi.png`).
    fn write_shear(&self, out: &Path, geo: &Geometry) -> Result<Vec<PathBuf>> {
        let nan = |v: Vec<Option<f64>>| -> Vec<f64> { v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect() };
        let (tawss, osi) = (self.shear.tawss(), self.shear.osi());
        let mean: Vec<Vector<3>> =
            self.shear.mean().into_iter().map(|m| m.unwrap_or(Vector::<3>::repeat(f64::NAN))).collect();
        let points: Vec<Vector<3>> = self.sites.iter().map(|s| s.point).collect();
        let vtu = out.join("wall_shear.vtu");
        sphkit::output::write_points_vtu(
            &vtu,
            &points,
            &[("tawss_Pa", nan(tawss.clone())), ("osi", nan(osi.clone())), ("rrt_per_Pa", nan(self.shear.rrt()))],
            &[("mean_wss_Pa", mean)],
        )?;
        let (surface_file, surface, faces) = self.write_shear_surface(out, geo, &points)?;
        let mut written = vec![vtu, surface_file];
        let (lo, hi) = points
            .iter()
            .fold((Vector::<3>::repeat(f64::INFINITY), Vector::<3>::repeat(f64::NEG_INFINITY)), |(lo, hi), x| {
                (lo.inf(x), hi.sup(x))
            });
        let (w0, w1) = self.shear.window().unwrap_or((0.0, 0.0));
        let corners = |f: &[u32; 3]| f.map(|v| surface.vertices[v as usize]);
        // Far side first, so that the near wall (small y) is drawn on top.
        let mut order: Vec<usize> = (0..surface.faces.len()).collect();
        let depth = |k: usize| corners(&surface.faces[k]).iter().map(|v| v[1]).sum::<f64>();
        order.sort_by(|&a, &b| depth(b).total_cmp(&depth(a)));
        for (file, label, values, at_faces) in
            [("tawss.png", "TAWSS (Pa)", &tawss, &faces[0]), ("osi.png", "OSI", &osi, &faces[1])]
        {
            // The colour scale ends at the 95th percentile of the sites: a few by the outlets'
            // killers, where the fit reaches dying particles, would otherwise wash out the rest.
            let mut sorted: Vec<f64> = values.iter().flatten().copied().collect();
            sorted.sort_by(f64::total_cmp);
            let top = sorted.get((0.95 * sorted.len() as f64) as usize).copied().unwrap_or(0.0).max(1e-12);
            let polys: Vec<(Vec<(f64, f64)>, RGBColor)> = order
                .iter()
                .map(|&k| {
                    let c = corners(&surface.faces[k]);
                    // Shaded by how squarely the face looks at the viewer, so the shape reads.
                    let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
                    let light = 0.55 + 0.45 * (n[1] / n.norm().max(1e-300)).abs();
                    let v = at_faces[k];
                    let base = if v.is_nan() { RGBColor(200, 200, 200) } else { figures::ramp(2.0 * v / top - 1.0) };
                    let dim = |x: u8| (x as f64 * light) as u8;
                    (c.iter().map(|v| (v[0], v[2])).collect(), RGBColor(dim(base.0), dim(base.1), dim(base.2)))
                })
                .collect();
            let path = out.join(file);
            figures::polygons(
                &path,
                &format!("{label} on the wall over t = {w0:.2}–{w1:.2} s, seen from −y (grey: no site)"),
                &figures::Frame::axes("x (mm)", "z (mm)").with_bar(label, 0.0, top),
                &polys,
                (lo[0] - 1.0, hi[0] + 1.0),
                (lo[2] - 1.0, hi[2] + 1.0),
                900,
            )?;
            written.push(path);
        }
        Ok(written)
    }
}

impl Record {
    /// The wall shear statistics on the vessel's wall surface: `wall_shear_surface.vtp`.
    /// Returns the file, the surface and the TAWSS and OSI on its faces.
    fn write_shear_surface(
        &self,
        out: &Path,
        geo: &Geometry,
        points: &[Vector<3>],
    ) -> Result<(PathBuf, IndexedSurface, [Vec<f64>; 2])> {
        let (surface, kind) = match &geo.mesh {
            Some(mesh) => (mesh.indexed(|k| geo.mesh_walls[k]), "the STL's wall patches"),
            None => {
                let mesh = geo.to_mesh(self.dx)?;
                let wall = mesh.patch_index("wall");
                (mesh.indexed(|k| Some(k) == wall), "the idealised wall, triangulated at one spacing")
            }
        };
        // Sites lie about a spacing apart on the wall: two spacings reach a few of them from
        // every corner and face.
        let reach = 2.0 * self.dx;
        let centroids = surface.centroids();
        let stats = [("tawss_Pa", self.shear.tawss()), ("osi", self.shear.osi()), ("rrt_per_Pa", self.shear.rrt())];
        let (mut at_vertices, mut at_faces) = (Vec::new(), Vec::new());
        for (name, values) in &stats {
            at_vertices.push((*name, scattered_average(&surface.vertices, points, values, reach)?));
            at_faces.push((*name, scattered_average(&centroids, points, values, reach)?));
        }
        let path = out.join("wall_shear_surface.vtp");
        surface.write_vtp(&path, &at_vertices, &at_faces)?;
        let blank = at_faces[0].1.iter().filter(|v| v.is_nan()).count();
        println!(
            "  wall shear on the surface: {} triangles of {kind}, {blank} without a site within {reach:.2} mm",
            surface.faces.len()
        );
        let faces = [at_faces[0].1.clone(), at_faces[1].1.clone()];
        Ok((path, surface, faces))
    }
}

/// Line colours of the outlets and probes, in order.
const COLOURS: [RGBColor; 5] = [
    RGBColor(200, 40, 40),
    RGBColor(40, 80, 220),
    RGBColor(40, 160, 60),
    RGBColor(160, 60, 160),
    RGBColor(200, 140, 20),
];

/// The inlet's state at the end of the run, as lines to print: the new-borns' density range
/// (copies inherit their original's, so a drift would grow over the generations), the births and
/// the backflow through the inlet.
pub fn inlet_report(sim: &Simulation<3, QuinticSpline>, stats: &Arc<Mutex<LifecycleStats>>) -> String {
    let inlet = stats.lock().unwrap().inlets[0];
    let p = sim.particles();
    let nb = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::NewBorn).map(|i| p.rho()[i] / RHO);
    let (lo, hi) = nb.fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r), hi.max(r)));
    format!(
        "  new-born density at the end: {lo:.3}–{hi:.3} ρ0\n  births {}, flowed back through the inlet (adults behind the new-borns' start row) {} ({:.3} mL)",
        inlet.total_count,
        inlet.backflow_count,
        inlet.backflow_mass / RHO * 1e-3
    )
}

/// How full of blood the lumen is at the end of the run, as a line to print: the volume the
/// blood's adults and new-borns claim, `Σ m/ρ`, against the volume of the lumen's lattice
/// sites ([`super::lumen_sites`]), the blood at rest on the lattice. Below 1 the vessel holds
/// voids (with the outlets at 0 Pa nothing pushes the blood into the space the filling left
/// empty); above 1 the particles are packed closer than their density says (the continuity
/// density has drifted from the particles' arrangement). `docs/validation.md`, "How full the
/// carotid is".
pub fn fill_report(sim: &Simulation<3, QuinticSpline>, lumen_sites: usize, dx: f64) -> String {
    let p = sim.particles();
    let blood = p
        .alive_indices()
        .filter(|&i| p.material()[i] == 0 && matches!(p.status()[i], LifeStatus::Adult | LifeStatus::NewBorn))
        .map(|i| p.mass()[i] / p.rho()[i])
        .sum::<f64>();
    let lumen = lumen_sites as f64 * dx.powi(3);
    format!(
        "  blood in the lumen at the end: {:.0} of {lumen:.0} mm³ ({:.3} of its {lumen_sites} lattice sites at rest)",
        blood,
        blood / lumen
    )
}

/// Von Mises stress of a solid particle from its deviatoric stress (the pressure drops out).
pub fn von_mises(s: &Tensor<3>) -> f64 {
    (1.5 * s.component_mul(s).sum()).sqrt()
}

/// Draws the speed of the particles within a spacing of the plane y = `y_mid` (the plane of the
/// idealised vessel's centrelines is y = 0) to `out/systole_velocity.png` (paper Fig. 20).
pub fn mid_plane(
    out: &Path,
    sim: &Simulation<3, QuinticSpline>,
    dx: f64,
    y_mid: f64,
    beat_time: f64,
) -> Result<PathBuf> {
    let p = sim.particles();
    let slab: Vec<usize> = p.alive_indices().filter(|&i| (p.pos()[i][1] - y_mid).abs() < dx).collect();
    let v_max = slab
        .iter()
        .filter(|&&i| p.status()[i].is_fluid_like())
        .map(|&i| p.vel()[i].norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let pts: Vec<(f64, f64, RGBColor)> = slab
        .iter()
        .map(|&i| {
            let x = p.pos()[i];
            let c = if p.status()[i].is_fluid_like() {
                figures::ramp(2.0 * p.vel()[i].norm() / v_max - 1.0)
            } else {
                figures::status_colour(p.status()[i])
            };
            (x[0], x[2], c)
        })
        .collect();
    let (xs, zs) = pts.iter().fold(((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY)), |a, q| {
        ((a.0 .0.min(q.0), a.0 .1.max(q.0)), (a.1 .0.min(q.1), a.1 .1.max(q.1)))
    });
    let path = out.join("systole_velocity.png");
    figures::scatter(
        &path,
        &format!("blood speed on the mid-plane at t = {beat_time:.2} s"),
        &figures::Frame::axes("x (mm)", "z (mm)").with_bar("|v| (mm/s)", 0.0, v_max),
        &pts,
        (xs.0 - 1.0, xs.1 + 1.0),
        (zs.0 - 1.0, zs.1 + 1.0),
        (900, 0),
        &[],
        3,
    )?;
    Ok(path)
}

/// `v` with `digits` decimals, or "n/a" where there is none.
fn fixed(v: Option<f64>, digits: usize) -> String {
    v.map_or("n/a".to_string(), |v| format!("{v:.digits$}"))
}
