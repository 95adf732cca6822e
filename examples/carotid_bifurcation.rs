//! Idealised carotid bifurcation (paper section 5.2; validation.md section 6), 3D.
//!
//! The vessel (CCA 6.82 mm, ICA with its bulb tapering to 4.9 mm, ECA 4.32 mm, 45° between the
//! branches) is generated in code and starts empty. Blood enters through the lifecycle inlet at
//! the CCA with a Womersley profile (α = 4.7) whose centreline velocity peaks at 327 mm/s at
//! systole, and leaves through killers at both outlets. The vessel fills for `--t-fill` seconds,
//! then three heartbeats of 0.8 s (`--beats`) are recorded every 0.02 s; the last is reported:
//! velocity magnitude on the mid-plane at systole (paper Fig. 20), pressure at the bifurcation apex over the beat (Fig. 25), flow rate
//! through each outlet, the ICA:ECA split, and the blood pressure beside five wall probes
//! (apex, CCA, bulb, ICA, ECA), and the wall shear's TAWSS, OSI and residence time over the
//! beat at sites on the wall (`wall_shear.vtu`) and on the wall's surface mesh
//! (`wall_shear_surface.vtp`; `tawss.png` and `osi.png` draw it). Walls are rigid, three layers of dummy particles, by default;
//! `--wall-layers 1` gives the paper's single fixed layer; `--elastic-wall` adds a free particle
//! of the wall material at each probe and reports its displacement and stress (the wall's P-wave
//! speed cuts the time step 16-fold). Pressures are relative to the outlets', which are at 0 Pa;
//! `--windkessel` gives the outlets three-element Windkessels with published carotid parameters
//! instead, and `--beats N` records N beats and prints the change of each outlet's volume from
//! one beat to the next (the last beat is the one reported). `--stl` takes the
//! vessel from a surface mesh; `--blood carreau-yasuda` (or `cross`, `casson`, `power-law`) makes
//! the blood shear-thinning, with a published blood fit. Exits non-zero if fluid leaks through
//! the wall or an outlet carries no flow. It also prints how full of blood the lumen is at the
//! end (the blood's volume against the lumen's lattice sites at rest): filled from empty with
//! its outlets at 0 Pa, the vessel keeps voids (about 0.91 at the default dx).
//!
//! `--checkpoint FILE` writes the run's state every `--checkpoint-every` outputs, and
//! `--restart FILE` goes on from such a file with the same arguments: the paper-size run
//! (`--full`, several hours on one core) can be taken in parts, with bitwise the result of one.
//!
//! ```text
//! cargo run --release --example carotid_bifurcation [-- --full --vtk --out out/carotid]
//! ```

use std::path::PathBuf;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use sphkit::output::VtkSeries;
use sphkit::{LifeStatus, SphError};
use sphkit_cases::carotid::{self, record, record::Record};
use sphkit_geometry::mesh::TriMesh;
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
    /// Three-element Windkessel outlets with published carotid parameters (the ADAN network's
    /// ICA and ECA terminals) instead of both at 0 Pa; the sound speed triples for their
    /// pulse pressure, and so does the run time. Pressures are then absolute (the fluid runs
    /// 7.5 kPa below them). Not yet faithful: at the default dx the outlets often hold no
    /// dying particle in diastole, and the RCRs' low pressure then does not reach the blood
    /// (the apex swings ±557 Pa against the RCRs' ±1.4–1.9 kPa; docs/validation.md).
    #[arg(long)]
    windkessel: bool,
    /// Reversible outlets: each outlet keeps a buffer zone of blood a kernel support deep past
    /// its killers, moving with the blood, through which blood may also flow back in (the
    /// paper's outlets only delete), with particle shifting for the blood beside them. At 0 Pa
    /// they pass what comes in; with --windkessel more of the RCRs' pressure reaches the apex
    /// (±457 Pa against ±306 with the paper's outlets), still short of the RCRs' ±1.4–1.9 kPa
    /// (docs/validation.md).
    #[arg(long)]
    reversible_outlets: bool,
    /// Heartbeats after the filling; the last is the one reported, and with two or more each
    /// outlet's change of volume from the beat before is printed (is the flow periodic yet?).
    #[arg(long, default_value_t = 3)]
    beats: usize,
    /// Recorded part of the last heartbeat (1: the whole beat; less for a quick look).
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
    record: Record,
    systole_fig: Option<PathBuf>,
    series: Option<VtkSeries>,
}

fn main() {
    let args = Args::parse();
    sphkit_cases::finish("carotid_bifurcation", run(&args));
}

fn config(args: &Args) -> sphkit::Result<carotid::Config> {
    let mut cfg = carotid::Config::new();
    cfg.dx = args.dx.unwrap_or(if args.full { 0.5 } else { cfg.dx });
    cfg.t_fill = args.t_fill.unwrap_or(cfg.t_fill);
    cfg.beats = args.beats;
    cfg.windkessel = args.windkessel;
    cfg.reversible_outlets = args.reversible_outlets;
    (cfg.wall_layers, cfg.elastic_wall, cfg.wall_damping) = (args.wall_layers, args.elastic_wall, args.wall_damping);
    cfg.blood = match args.blood.as_str() {
        "newtonian" => None,
        name => Some(ShearViscosity::blood_fit(name)?),
    };
    if args.checkpoint_every == 0 {
        return Err(SphError::param("checkpoint-every", 0.0, "must be at least 1 output"));
    }
    cfg.validate()?;
    Ok(cfg)
}

fn run(args: &Args) -> sphkit::Result<bool> {
    let cfg = config(args)?;
    if cfg.elastic_wall {
        println!("  --elastic-wall: the wall's P-wave speed makes the time step about 16 times smaller");
    }
    if let Some(path) = &args.write_stl {
        let mesh = carotid::Geometry::idealised().to_mesh(0.5)?;
        mesh.write_stl(path)?;
        let (n, patches) = (mesh.triangles().len(), mesh.patches().join(", "));
        println!(
            "carotid_bifurcation: wrote the idealised vessel, {n} triangles in patches {patches}, to {}",
            path.display()
        );
        return Ok(true);
    }
    let geometry = if args.stl.is_empty() {
        carotid::Geometry::idealised()
    } else {
        let g = carotid::Geometry::from_mesh(TriMesh::read_stl_files(&args.stl)?)?;
        let files: Vec<String> = args.stl.iter().map(|p| p.display().to_string()).collect();
        println!(
            "  vessel from {}: inlet radius {:.2} mm, outlets {}, apex probe at {:.2?}",
            files.join(", "),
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
    let t_end = cfg.t_fill + ((cfg.beats - 1) as f64 + args.beat) * carotid::BEAT;
    println!(
        "carotid_bifurcation: {} particles ({walls} wall), dx = {} mm{}, inlet α = {:.2}, mean CCA flow {:.2} mL/s, dt = {:.2e} s, {:.0} steps",
        sim.particles().len(),
        cfg.dx,
        if cfg.dx > 0.75 { " (coarse default; --full: 0.5 mm)" } else { "" },
        womersley.alpha(),
        q0 * 1e-3,
        sim.dt(),
        t_end / sim.dt()
    );
    std::fs::create_dir_all(&args.out).map_err(|e| SphError::Output(format!("{}: {e}", args.out.display())))?;
    // Everything that shapes the run (not where its checkpoints go): a restart with another is refused.
    let key = format!("{cfg:?} beat {} stl {:?} vtk {} out {}", args.beat, args.stl, args.vtk, args.out.display());
    let n_samples = (t_end / cfg.every).round() as usize;
    let bar = ProgressBar::new(n_samples as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} outputs [{elapsed_precise} / {eta}]").unwrap());
    let mut progress = Progress {
        key: key.clone(),
        done: 0,
        record: Record::new(&sim, &geo, &cfg),
        systole_fig: None,
        series: if args.vtk { Some(VtkSeries::new(&args.out, "carotid")?) } else { None },
    };
    if let Some(path) = &args.restart {
        progress = sim.restore_checkpoint(path)?;
        if progress.key != key {
            let reason =
                format!("written by a run with other arguments:\n  checkpoint {}\n  here       {key}", progress.key);
            return Err(SphError::Checkpoint { path: path.display().to_string(), reason });
        }
        let done = progress.done;
        println!("  restarted from {} at t = {:.2} s, output {done} of {n_samples}", path.display(), sim.time());
        bar.set_position(done as u64);
    }
    for k in progress.done + 1..=n_samples {
        let t = k as f64 * cfg.every;
        sim.run_until(t)?;
        progress.record.sample(t, &sim, &stats, &geo);
        progress.done = k;
        if let Some(s) = progress.series.as_mut() {
            s.write(sim.particles(), t)?;
        }
        // Paper Fig. 20: velocity magnitude on the mid-plane at systole.
        if progress.systole_fig.is_none() && t >= cfg.t_fill + carotid::SYSTOLE - 1e-9 {
            let y_mid = geo.inlet.centre[1];
            progress.systole_fig = Some(record::mid_plane(&args.out, &sim, cfg.dx, y_mid, t - cfg.t_fill)?);
        }
        if let Some(path) = args.checkpoint.as_ref().filter(|_| k % args.checkpoint_every == 0 || k == n_samples) {
            sim.write_checkpoint(path, &progress)?;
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

    let record = &progress.record;
    let written = record.write(&args.out, &geo, &womersley, args.elastic_wall)?;
    let (v_in, volumes) = record.beat_volumes();
    let v_out: f64 = volumes.iter().sum();
    let pressure = record.apex_pressure();
    let leaked = record.leaked;
    if args.elastic_wall {
        println!("{}", record.probe_report(&geo));
    }
    let per_outlet: Vec<String> = names.iter().zip(&volumes).map(|(n, v)| format!("{n} {:.2}", v * 1e-3)).collect();
    println!(
        "  over the beat: in {:.2} mL, out {:.2} mL ({}); fluid particles at the end {}; leaked through the wall: {leaked}",
        v_in * 1e-3,
        v_out * 1e-3,
        per_outlet.join(", "),
        record.samples.last().map_or(0, |s| s.fluid)
    );
    let per_beat = record.volumes_per_beat();
    if per_beat.len() > 1 {
        for (b, (v_in, v)) in per_beat.iter().enumerate() {
            let outs: Vec<String> = names.iter().zip(v).map(|(n, v)| format!("{n} {:.3}", v * 1e-3)).collect();
            println!("  beat {}: in {:.3} mL, out {}", b + 1, v_in * 1e-3, outs.join(", "));
        }
    }
    let change = record.cycle_change();
    let change_text = change.as_ref().map(|c| {
        let parts: Vec<String> = names.iter().zip(c).map(|(n, c)| format!("{n} {:.1} %", 100.0 * c)).collect();
        parts.join(", ")
    });
    if let Some(text) = &change_text {
        println!("  cycle-to-cycle change of the outlet volumes, last beat against the one before: {text}");
    }
    println!("{}", record::inlet_report(&sim, &stats));
    println!("{}", record::fill_report(&sim, carotid::lumen_sites(&cfg, &geo), cfg.dx));
    let (shear_line, near_probes) = record.shear_report(&geo);
    println!("{shear_line}");
    let shear_text = record.shear_summary(&near_probes);
    // The checks: no blood through the wall, flow out of every outlet, blood at the apex.
    let ok = leaked == 0 && volumes.iter().all(|&v| v > 0.0) && !pressure.is_empty();
    let split: Vec<String> =
        volumes.iter().map(|v| if v_out > 0.0 { format!("{:.0}", 100.0 * v / v_out) } else { "n/a".into() }).collect();
    let peak_p = pressure.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let peak = if pressure.is_empty() { "n/a".to_string() } else { format!("{peak_p:.0}") };
    let files: Vec<String> = progress.systole_fig.iter().chain(&written).map(|p| p.display().to_string()).collect();
    println!("  figures and CSV: {}", files.join(", "));
    println!(
        "carotid_bifurcation: particles {}, {} split {}, peak bifurcation pressure {peak} Pa, {shear_text}{}, {leaked} fluid particles left the vessel{}",
        sim.particles().n_alive(),
        names.join(":"),
        split.join(":"),
        change_text.map_or(String::new(), |t| format!(", cycle-to-cycle change {t}")),
        if ok { "" } else { ": FAILED" }
    );
    Ok(ok)
}
