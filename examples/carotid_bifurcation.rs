//! Idealised carotid bifurcation (paper section 5.2; validation.md section 6), 3D.
//!
//! The vessel (CCA 6.82 mm, ICA with its bulb tapering to 4.9 mm, ECA 4.32 mm, 45° between the
//! branches) is generated in code and starts empty. Blood enters through the lifecycle inlet at
//! the CCA with a Womersley profile (α = 4.7) whose centreline velocity peaks at 327 mm/s at
//! systole, and leaves through killers at both outlets. The vessel fills for `--t-fill` seconds,
//! then one heartbeat of 0.8 s is recorded every 0.02 s: velocity magnitude on the mid-plane at
//! systole (paper Fig. 20), pressure at the bifurcation apex over the beat (Fig. 25), flow rate
//! through each outlet, the ICA:ECA split, and the blood pressure beside five wall probes
//! (apex, CCA, bulb, ICA, ECA). Walls are rigid, three layers of dummy particles, by default;
//! `--wall-layers 1` gives the paper's single fixed layer; `--elastic-wall` adds a free particle
//! of the wall material at each probe and reports its displacement and stress (the wall's P-wave
//! speed cuts the time step 16-fold). Pressures are relative to the outlets'. `--stl` takes the
//! vessel from a surface mesh; `--blood carreau-yasuda` (or `cross`, `casson`, `power-law`) makes
//! the blood shear-thinning, with a published blood fit. Exits non-zero if fluid leaks through
//! the wall or an outlet carries no flow.
//!
//! `--checkpoint FILE` writes the run's state every `--checkpoint-every` outputs, and
//! `--restart FILE` goes on from such a file with the same arguments: the paper-size run
//! (`--full`, several hours on one core) can be taken in parts, with bitwise the result of one.
//!
//! ```text
//! cargo run --release --example carotid_bifurcation [-- --full --vtk --out out/carotid]
//! ```

use sphkit_cases::carotid;

use sphkit_cases::figures;

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use sphkit::output::VtkSeries;
use sphkit::{LifeStatus, SphError, Vector};
use sphkit_materials::ShearViscosity;

#[derive(Parser, Debug)]
#[command(about = "Idealised carotid bifurcation with a pulsatile Womersley inlet")]
struct Args {
    /// Particle spacing in mm (default 1.25: coarse, to fit one beat in minutes).
    #[arg(long)]
    dx: Option<f64>,
    /// A finer vessel: dx = 0.5 mm (about 14 particles across the CCA).
    #[arg(long)]
    full: bool,
    /// Filling time before the recorded heartbeat, in s (default 0.6).
    #[arg(long)]
    t_fill: Option<f64>,
    /// Recorded part of the heartbeat (1: the whole beat; less for a quick look).
    #[arg(long, default_value_t = 1.0)]
    beat: f64,
    /// Output folder: CSV, figures, VTK frames with --vtk.
    #[arg(long, default_value = "out/carotid_bifurcation")]
    out: PathBuf,
    /// Write a VTK frame every 0.02 s.
    #[arg(long)]
    vtk: bool,
    /// Layers of wall particles: 3 (default) fill the kernel's support; 1 is the paper's single
    /// fixed layer (the lattice sites next to the lumen's), held by the repulsive wall force.
    #[arg(long, default_value_t = 3)]
    wall_layers: usize,
    /// The paper's free wall probes: a free particle of the wall material (E = 3.61e5 Pa,
    /// ν = 0.49) at each wall probe, one layer into the wall, held by fixed particles of that
    /// material. Its P-wave speed (75 m/s) makes the time step about 16 times smaller: with
    /// `--wall-layers 1`, the paper's set-up, fill and beat take about an hour on 2 cores.
    #[arg(long)]
    elastic_wall: bool,
    /// With --elastic-wall: a Kelvin–Voigt viscosity of the wall material, in Pa·s (default 0,
    /// the paper's purely elastic wall; its free probes then ring undamped).
    #[arg(long, default_value_t = 0.0)]
    wall_damping: f64,
    /// Take the vessel from STL instead: one ASCII file with `solid` blocks named `wall…`,
    /// `inlet…` and `outlet…` (e.g. `outlet_ICA`), or several files, one patch each, named by
    /// their file stems. Repeat the flag for several files.
    #[arg(long)]
    stl: Vec<PathBuf>,
    /// Write the idealised vessel as an ASCII STL file (a sample input for --stl) and exit.
    #[arg(long)]
    write_stl: Option<PathBuf>,
    /// Write a checkpoint (the run's state, to go on from with --restart) to this file.
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// Outputs (of 0.02 s) between checkpoints.
    #[arg(long, default_value_t = 5)]
    checkpoint_every: usize,
    /// Go on from a checkpoint written by a run with the same arguments.
    #[arg(long)]
    restart: Option<PathBuf>,
    /// Blood's viscosity: newtonian (3.675 mPa·s, the paper's), or a shear-thinning law with a
    /// published blood fit: carreau-yasuda (Cho & Kensey 1991), cross (Cho & Kensey 1991),
    /// casson (HemeLB's constants, regularised) or power-law (Johnston et al. 2004).
    #[arg(long, default_value = "newtonian")]
    blood: String,
}

/// What the example keeps beside the simulation, stored in its checkpoints.
#[derive(serde::Serialize, serde::Deserialize)]
struct Progress {
    /// The arguments that shape the run: a restart with others is refused.
    key: String,
    /// Outputs done.
    done: usize,
    samples: Vec<Sample>,
    last_in: f64,
    last_out: Vec<f64>,
    leaked: usize,
    systole_fig: Option<PathBuf>,
    series: Option<VtkSeries>,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("carotid_bifurcation", run(&args));
}

/// One wall probe at one output: blood pressure beside it, and (elastic wall) the free probe
/// particle's displacement (mm) and von Mises stress (Pa).
type ProbeSample = (Option<f64>, Option<(f64, f64)>);

/// One output sample.
#[derive(serde::Serialize, serde::Deserialize)]
struct Sample {
    t: f64,
    q_in: f64,
    q_out: Vec<f64>,
    p_apex: Option<f64>,
    fluid: usize,
    /// Per wall probe.
    probes: Vec<ProbeSample>,
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let mut cfg = carotid::Config::new();
    if args.full {
        cfg.dx = 0.5;
    }
    cfg.dx = args.dx.unwrap_or(cfg.dx);
    cfg.t_fill = args.t_fill.unwrap_or(cfg.t_fill);
    if args.wall_layers == 0 {
        return Err(SphError::param("wall-layers", 0.0, "the vessel needs at least one layer of wall particles"));
    }
    cfg.wall_layers = args.wall_layers;
    cfg.elastic_wall = args.elastic_wall;
    if args.wall_damping != 0.0 && !args.elastic_wall {
        return Err(SphError::param(
            "wall-damping",
            args.wall_damping,
            "needs --elastic-wall (a rigid wall has nothing to damp)",
        ));
    }
    cfg.wall_damping = args.wall_damping;
    cfg.blood = match args.blood.as_str() {
        "newtonian" => None,
        "carreau-yasuda" => Some(ShearViscosity::carreau_cho_kensey_1991()),
        "cross" => Some(ShearViscosity::cross_cho_kensey_1991()),
        "casson" => Some(ShearViscosity::casson_hemelb()),
        "power-law" => Some(ShearViscosity::power_law_johnston_2004()),
        other => {
            return Err(SphError::UnknownName {
                kind: "blood model".into(),
                name: other.into(),
                known: "newtonian, carreau-yasuda, cross, casson, power-law".into(),
            })
        }
    };
    if cfg.elastic_wall {
        println!("  --elastic-wall: the wall's P-wave speed makes the time step about 16 times smaller");
    }
    if let Some(path) = &args.write_stl {
        let mesh = carotid::Geometry::idealised().to_mesh(0.5)?;
        mesh.write_stl(path)?;
        println!(
            "carotid_bifurcation: wrote the idealised vessel, {} triangles in patches {}, to {}",
            mesh.triangles().len(),
            mesh.patches().join(", "),
            path.display()
        );
        return Ok(true);
    }
    let geometry = if args.stl.is_empty() {
        carotid::Geometry::idealised()
    } else {
        let mesh = sphkit_geometry::mesh::TriMesh::read_stl_files(&args.stl)?;
        let g = carotid::Geometry::from_mesh(mesh)?;
        println!(
            "  vessel from {}: inlet radius {:.2} mm, outlets {}, apex probe at {:.2?}",
            args.stl.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "),
            g.inlet.radius,
            g.outlet_names.join(", "),
            g.apex.as_slice()
        );
        g
    };
    let (mut sim, stats, geo) = carotid::build_in(&cfg, geometry)?;
    let radius = if geo.mesh.is_some() { geo.inlet.radius } else { carotid::R_CCA };
    let (womersley, q0) = carotid::inlet_profile_for(&cfg, radius)?;
    let names = &geo.outlet_names;
    let walls = {
        let p = sim.particles();
        p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Wall || p.material()[i] == 1).count()
    };
    println!(
        "carotid_bifurcation: {} particles ({walls} wall), dx = {} mm{}, inlet α = {:.2}, mean CCA flow {:.2} mL/s, dt = {:.2e} s, {:.0} steps",
        sim.particles().len(),
        cfg.dx,
        if cfg.dx > 0.75 { " (coarse default; --full: 0.5 mm)" } else { "" },
        womersley.alpha(),
        q0 * 1e-3,
        sim.dt(),
        (cfg.t_fill + args.beat * carotid::BEAT) / sim.dt()
    );
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    let mut series = if args.vtk { Some(VtkSeries::new(&args.out, "carotid")?) } else { None };
    if args.checkpoint_every == 0 {
        return Err(SphError::param("checkpoint-every", 0.0, "must be at least 1 output"));
    }
    let key = format!(
        "dx {} t_fill {} beat {} wall_layers {} elastic_wall {} wall_damping {} stl {:?} vtk {} out {} blood {}",
        cfg.dx,
        cfg.t_fill,
        args.beat,
        cfg.wall_layers,
        cfg.elastic_wall,
        cfg.wall_damping,
        args.stl,
        args.vtk,
        args.out.display(),
        args.blood
    );
    let t_end = cfg.t_fill + args.beat * carotid::BEAT;
    let n_samples = (t_end / cfg.every).round() as usize;
    let bar = ProgressBar::new(n_samples as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} outputs [{elapsed_precise} / {eta}]").unwrap());
    // Probe a spacing upstream of the flow divider's apex.
    let probe = geo.apex + geo.apex_inward * cfg.dx;
    // Blood pressure a spacing inside the lumen from each wall probe, along −∇(signed distance).
    let probe_points: Vec<Vector<3>> = geo
        .wall_probes
        .iter()
        .map(|(name, x)| {
            let inward = if name == "apex" { geo.apex_inward } else { -geo.normal(x, 0.05 * cfg.dx) };
            x + inward * cfg.dx
        })
        .collect();
    // By id: the store is re-sorted by cell as the run goes, so slots change hands.
    let probe_ids: Vec<Option<u64>> = {
        let p = sim.particles();
        (0..geo.wall_probes.len())
            .map(|k| {
                p.alive_indices()
                    .find(|&i| p.group()[i] == carotid::PROBE_GROUP + k as u32 && p.material()[i] == 1)
                    .map(|i| p.id()[i])
            })
            .collect()
    };
    let mut samples: Vec<Sample> = Vec::new();
    let (mut last_in, mut last_out) = (0.0, vec![0.0; names.len()]);
    let mut leaked = 0usize;
    let mut systole_fig = None;
    let mut done = 0;
    if let Some(path) = &args.restart {
        let p: Progress = sim.restore_checkpoint(path)?;
        if p.key != key {
            return Err(SphError::Checkpoint {
                path: path.display().to_string(),
                reason: format!("written by a run with other arguments:\n  checkpoint {}\n  here       {key}", p.key),
            });
        }
        (done, samples, last_in, last_out, leaked, systole_fig) =
            (p.done, p.samples, p.last_in, p.last_out, p.leaked, p.systole_fig);
        series = p.series;
        println!("  restarted from {} at t = {:.2} s, output {done} of {n_samples}", path.display(), sim.time());
        bar.set_position(done as u64);
    }
    for k in done + 1..=n_samples {
        let t = k as f64 * cfg.every;
        sim.run_until(t)?;
        let (m_in, m_out) = {
            let s = stats.lock().unwrap();
            (s.inlets[0].net_mass(), s.outlets.iter().map(|o| o.total_mass).collect::<Vec<_>>())
        };
        let to_q = |dm: f64| dm / carotid::RHO / cfg.every;
        let p = sim.particles();
        // Blood only: the wall material's particles (`--elastic-wall`) are adults too.
        let blood = |i: usize| p.material()[i] == 0;
        let fluid = p.alive_indices().filter(|&i| p.status()[i].is_fluid_like() && blood(i)).count();
        leaked = leaked.max(
            p.alive_indices()
                .filter(|&i| {
                    p.status()[i] == LifeStatus::Adult && blood(i) && geo.signed_distance(&p.pos()[i]) > cfg.dx
                })
                .count(),
        );
        samples.push(Sample {
            t,
            q_in: to_q(m_in - last_in),
            q_out: m_out.iter().zip(&last_out).map(|(a, b)| to_q(a - b)).collect(),
            p_apex: sim.probe_pressure(&probe),
            fluid,
            probes: probe_points
                .iter()
                .zip(&probe_ids)
                .map(|(x, id)| {
                    let solid = id
                        .and_then(|id| p.slot_of_id(id))
                        .map(|i| ((p.pos()[i] - p.init_pos()[i]).norm(), von_mises(&p.stress()[i])));
                    (sim.probe_pressure(x), solid)
                })
                .collect(),
        });
        (last_in, last_out) = (m_in, m_out);
        if let Some(s) = series.as_mut() {
            s.write(sim.particles(), t)?;
        }
        // Paper Fig. 20: velocity magnitude on the mid-plane at systole.
        if systole_fig.is_none() && t >= cfg.t_fill + carotid::SYSTOLE - 1e-9 {
            systole_fig = Some(mid_plane(args, &sim, cfg.dx, geo.inlet.centre[1], t - cfg.t_fill)?);
        }
        if let Some(path) = &args.checkpoint {
            if k % args.checkpoint_every == 0 || k == n_samples {
                let progress = Progress {
                    key: key.clone(),
                    done: k,
                    samples: std::mem::take(&mut samples),
                    last_in,
                    last_out: last_out.clone(),
                    leaked,
                    systole_fig: systole_fig.clone(),
                    series: series.clone(),
                };
                sim.write_checkpoint(path, &progress)?;
                samples = progress.samples;
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let tm = sim.timings();
    println!(
        "  {} steps{} in {:.1} s ({:.3e} particle-steps/s)",
        tm.steps,
        if args.restart.is_some() { " since the restart" } else { "" },
        tm.total.as_secs_f64(),
        tm.particle_steps as f64 / tm.total.as_secs_f64()
    );

    let csv_path = args.out.join("carotid.csv");
    let mut csv =
        std::fs::File::create(&csv_path).map_err(|e| SphError::Output(format!("{}: {e}", csv_path.display())))?;
    let heads: Vec<String> = names.iter().map(|n| format!("q_{}_mm3_s", n.to_lowercase())).collect();
    let _ = writeln!(csv, "t_s,beat_time_s,q_cca_mm3_s,{},p_bifurcation_Pa,fluid_particles", heads.join(","));
    for s in &samples {
        let p = s.p_apex.map_or(String::new(), |p| p.to_string());
        let q: Vec<String> = s.q_out.iter().map(|q| q.to_string()).collect();
        let _ = writeln!(csv, "{},{},{},{},{p},{}", s.t, s.t - cfg.t_fill, s.q_in, q.join(","), s.fluid);
    }
    // The recorded beat.
    let beat: Vec<&Sample> = samples.iter().filter(|s| s.t > cfg.t_fill + 1e-9).collect();
    let volumes: Vec<f64> = (0..names.len()).map(|k| beat.iter().map(|s| s.q_out[k]).sum::<f64>()).collect();
    let v_in: f64 = beat.iter().map(|s| s.q_in).sum();
    let v_out: f64 = volumes.iter().sum();
    let pressure: Vec<(f64, f64)> = beat.iter().filter_map(|s| s.p_apex.map(|p| (s.t - cfg.t_fill, p))).collect();
    let peak_p = pressure.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let fig_p = args.out.join("bifurcation_pressure.png");
    // A short run may end before the blood reaches the apex: say so rather than stop on an
    // empty chart (the check below then fails the run), and leave no stale figure behind.
    if pressure.is_empty() {
        println!("  no blood at the apex during the recorded beat: no pressure figure");
        let _ = std::fs::remove_file(&fig_p);
    } else {
        figures::lines(
            &fig_p,
            "pressure at the bifurcation apex (relative to the outlets)",
            "time in the beat [s]",
            "p [Pa]",
            &[("SPH", pressure.clone(), RGBColor(200, 40, 40))],
            &[],
        )?;
    }
    let series_of = |f: &dyn Fn(&Sample) -> f64| -> Vec<(f64, f64)> {
        beat.iter().map(|s| (s.t - cfg.t_fill, f(s) * 1e-3)).collect()
    };
    let inflow: Vec<(f64, f64)> =
        (0..=80).map(|k| k as f64 * 0.01).map(|t| (t, womersley.flow_rate(t + cfg.t_fill) * 1e-3)).collect();
    let fig_q = args.out.join("outlet_flow.png");
    let colours = [
        RGBColor(200, 40, 40),
        RGBColor(40, 80, 220),
        RGBColor(40, 160, 60),
        RGBColor(160, 60, 160),
        RGBColor(200, 140, 20),
    ];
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
                    .map(|(k, n)| (n.as_str(), series_of(&|s| s.q_out[k]), colours[k % colours.len()])),
            )
            .collect::<Vec<_>>(),
    )?;
    let probes_csv = args.out.join("wall_probes.csv");
    let mut pcsv =
        std::fs::File::create(&probes_csv).map_err(|e| SphError::Output(format!("{}: {e}", probes_csv.display())))?;
    let mut head = vec!["t_s".to_string(), "beat_time_s".to_string()];
    for (name, _) in &geo.wall_probes {
        head.push(format!("p_blood_{name}_Pa"));
        if args.elastic_wall {
            head.push(format!("displacement_{name}_mm"));
            head.push(format!("von_mises_{name}_Pa"));
        }
    }
    let _ = writeln!(pcsv, "{}", head.join(","));
    let show = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for s in &samples {
        let mut row = vec![s.t.to_string(), (s.t - cfg.t_fill).to_string()];
        for (pb, solid) in &s.probes {
            row.push(show(*pb));
            if args.elastic_wall {
                row.push(show(solid.map(|v| v.0)));
                row.push(show(solid.map(|v| v.1)));
            }
        }
        let _ = writeln!(pcsv, "{}", row.join(","));
    }
    let probe_series: Vec<figures::Series> = geo
        .wall_probes
        .iter()
        .enumerate()
        .map(|(k, (name, _))| {
            let pts = beat.iter().filter_map(|s| s.probes[k].0.map(|p| (s.t - cfg.t_fill, p))).collect();
            (name.as_str(), pts, colours[k % colours.len()])
        })
        .collect();
    let fig_probes = args.out.join("wall_probes.png");
    if probe_series.iter().all(|s| s.1.is_empty()) {
        println!("  no blood beside the wall probes during the recorded beat: no probe figure");
        let _ = std::fs::remove_file(&fig_probes);
    } else {
        figures::lines(
            &fig_probes,
            "blood pressure beside the wall probes (relative to the outlets)",
            "time in the beat [s]",
            "p [Pa]",
            &probe_series,
            &[],
        )?;
    }
    if args.elastic_wall {
        let moved: Vec<String> = geo
            .wall_probes
            .iter()
            .enumerate()
            .map(|(k, (name, _))| {
                let d = beat.iter().filter_map(|s| s.probes[k].1.map(|v| v.0)).fold(0.0, f64::max);
                let sv = beat.iter().filter_map(|s| s.probes[k].1.map(|v| v.1)).fold(0.0, f64::max);
                format!("{name} {:.2} µm, {:.0} Pa", 1e3 * d, sv)
            })
            .collect();
        println!("  free wall probes, largest displacement and von Mises stress: {}", moved.join("; "));
    }
    let per_outlet: Vec<String> =
        names.iter().zip(&volumes).map(|(n, v)| format!("{n} {:.2}", v * cfg.every * 1e-3)).collect();
    println!(
        "  over the beat: in {:.2} mL, out {:.2} mL ({}); fluid particles at the end {}; leaked through the wall: {leaked}",
        v_in * cfg.every * 1e-3,
        v_out * cfg.every * 1e-3,
        per_outlet.join(", "),
        samples.last().map_or(0, |s| s.fluid)
    );
    let inlet = stats.lock().unwrap().inlets[0];
    {
        // The inlet's density: copies inherit their original's, so a drift here would grow
        // over the generations.
        let p = sim.particles();
        let nb = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::NewBorn).map(|i| p.rho()[i] / carotid::RHO);
        let (lo, hi) = nb.fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r), hi.max(r)));
        println!("  new-born density at the end: {lo:.3}–{hi:.3} ρ0");
    }
    println!(
        "  births {}, flowed back through the inlet (adults behind the new-borns' start row) {} ({:.3} mL)",
        inlet.total_count,
        inlet.backflow_count,
        inlet.backflow_mass / carotid::RHO * 1e-3
    );
    let ok = leaked == 0 && volumes.iter().all(|&v| v > 0.0) && !pressure.is_empty();
    let split: Vec<String> =
        volumes.iter().map(|v| if v_out > 0.0 { format!("{:.0}", 100.0 * v / v_out) } else { "n/a".into() }).collect();
    let peak = if pressure.is_empty() { "n/a".to_string() } else { format!("{peak_p:.0}") };
    let figs: Vec<String> = systole_fig
        .iter()
        .chain([&fig_p, &fig_q, &fig_probes])
        .filter(|p| p.exists())
        .map(|p| p.display().to_string())
        .collect();
    println!("  figures {}; CSV {}, {}", figs.join(", "), csv_path.display(), probes_csv.display());
    println!(
        "carotid_bifurcation: particles {}, {} split {}, peak bifurcation pressure {peak} Pa, {leaked} fluid particles left the vessel{}",
        sim.particles().n_alive(),
        names.join(":"),
        split.join(":"),
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}

/// Von Mises stress of a solid particle from its deviatoric stress (the pressure drops out).
fn von_mises(s: &sphkit::Tensor<3>) -> f64 {
    (1.5 * s.component_mul(s).sum()).sqrt()
}

/// Velocity magnitude of the particles within a spacing of the plane y = `y_mid` (the plane of
/// the idealised vessel's centrelines is y = 0).
fn mid_plane(
    args: &Args,
    sim: &sphkit::Simulation<3, sphkit_kernels::QuinticSpline>,
    dx: f64,
    y_mid: f64,
    beat_time: f64,
) -> sphkit::Result<PathBuf> {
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
    let path = args.out.join("systole_velocity.png");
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
