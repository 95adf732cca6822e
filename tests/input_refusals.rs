//! Inputs that used to be accepted without a word and then gave a wrong run: each now gets a
//! typed error naming the problem (one test per kind of input). The inconsistent h, mass and
//! spacing are in `setup_consistency.rs`.

use sphkit::geometry::lattice;
use sphkit::{
    LifeStatus, ParticleInit, Particles, Result, Simulation, SimulationBuilder, SolverParams, SphError, Vector,
};
use sphkit_boundaries::profiles::{self, VelocityFn};
use sphkit_boundaries::{Inlet, Lifecycle, Outlet};
use sphkit_geometry::mesh::TriMesh;
use sphkit_kernels::{CubicSpline, WendlandC2};
use sphkit_materials::{JaumannElastic, NewtonianFluid, ViscousForm};

const DX: f64 = 0.1;

/// A 2D lifecycle channel along +x, 1 wide and 2 long, started empty: walls of three layers,
/// mothers behind x = 0, one row of new-borns, killers at the outlet; `lifecycle` may change
/// the boundary's inlets and outlets.
fn channel(
    velocity: VelocityFn<2>,
    lifecycle: impl FnOnce(Lifecycle<2>) -> Lifecycle<2>,
) -> Result<Simulation<2, WendlandC2>> {
    let h = 1.3 * DX;
    let m = DX * DX;
    let h_m = Lifecycle::<2>::mother_h_for_spacing(DX, DX, 2.0);
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::new(-0.3, -0.3), Vector::<2>::new(2.3, 1.3), DX) {
        if x[1] < 0.0 || x[1] > 1.0 {
            inits.push(ParticleInit::new(x, m, 1.0, h).with_status(LifeStatus::Wall));
        } else if x[0] < 0.0 {
            inits.push(ParticleInit::new(x, m, 1.0, h_m).with_status(LifeStatus::Mother).with_group(0));
        } else if x[0] < DX {
            inits.push(ParticleInit::new(x, m, 1.0, h).with_status(LifeStatus::NewBorn).with_group(0));
        }
    }
    for x in lattice(Vector::<2>::new(2.0, 0.0), Vector::<2>::new(2.0 + DX, 1.0), DX) {
        inits.push(
            ParticleInit::new(Vector::<2>::new(2.0, x[1]), m, 1.0, 0.3 * DX)
                .with_status(LifeStatus::Killer)
                .with_group(1),
        );
    }
    let lc = lifecycle(Lifecycle::new().inlet(0, Inlet::new("inlet", velocity, 1.0)).outlet(1, Outlet::new("outlet")));
    SimulationBuilder::new(Particles::from_inits(inits)?, WendlandC2)
        .material(NewtonianFluid::new(1.0, 10.0, 0.01)?)
        .boundary(lc)
        .build()
}

fn forward() -> VelocityFn<2> {
    profiles::uniform(Vector::<2>::new(1.0, 0.0))
}

fn boundary_error(r: Result<Simulation<2, WendlandC2>>) -> String {
    match r {
        Err(e @ SphError::IncompatibleBoundary { .. }) => e.to_string(),
        Err(e) => panic!("expected IncompatibleBoundary, got {e}"),
        Ok(_) => panic!("expected IncompatibleBoundary, the set-up was accepted"),
    }
}

#[test]
fn the_channel_itself_is_accepted_and_runs() {
    let mut sim = channel(forward(), |lc| lc).unwrap();
    sim.run_until(0.2).unwrap();
}

#[test]
fn two_inlets_under_one_group_are_refused() {
    let e = boundary_error(channel(forward(), |lc| lc.inlet(0, Inlet::new("second", forward(), 1.0))));
    assert!(e.contains("`inlet` and `second` are both registered under group 0"), "{e}");
    let e = boundary_error(channel(forward(), |lc| lc.outlet(0, Outlet::new("clash"))));
    assert!(e.contains("group 0"), "{e}");
}

#[test]
fn nan_peak_velocity_is_refused() {
    let e = profiles::parabolic_channel(Vector::<2>::new(0.0, 0.5), Vector::<2>::new(1.0, 0.0), 0.5, f64::NAN)
        .err()
        .unwrap();
    assert!(matches!(&e, SphError::InvalidParameter { name, .. } if name == "u_max"), "{e}");
    let e = profiles::parabolic_pipe(Vector::<3>::zeros(), Vector::<3>::new(1.0, 0.0, 0.0), 0.5, f64::INFINITY)
        .err()
        .unwrap();
    assert!(matches!(&e, SphError::InvalidParameter { name, .. } if name == "u_max"), "{e}");
    // A user's own profile that gives NaN is caught when the inlet is checked.
    let e = boundary_error(channel(profiles::custom(|_, _| Vector::<2>::new(f64::NAN, 0.0)), |lc| lc));
    assert!(e.contains("not finite"), "{e}");
}

#[test]
fn non_positive_birth_spacing_is_refused() {
    for a in [-DX, 0.0, f64::NAN] {
        let velocity = forward();
        let r = channel(velocity.clone(), |_| {
            Lifecycle::new()
                .inlet(0, Inlet::new("inlet", velocity, 1.0).with_spacing(a))
                .outlet(1, Outlet::new("outlet"))
        });
        match r {
            Err(SphError::InvalidParameter { name, .. }) => assert_eq!(name, "inlet `inlet` spacing"),
            other => panic!("spacing {a}: expected InvalidParameter, got {:?}", other.err()),
        }
    }
}

#[test]
fn profile_pointing_into_the_mothers_is_refused() {
    let e = boundary_error(channel(profiles::uniform(Vector::<2>::new(-1.0, 0.0)), |lc| lc));
    assert!(e.contains("towards its mothers"), "{e}");
    // Oblique but forward is fine, as is a profile that starts from rest.
    channel(profiles::uniform(Vector::<2>::new(1.0, 0.8)), |lc| lc).unwrap();
    channel(profiles::custom(|_, t| Vector::<2>::new(t, 0.0)), |lc| lc).unwrap();
}

#[test]
fn run_until_refuses_nan_and_infinity_and_stays_put_for_the_past() {
    let mut sim = channel(forward(), |lc| lc).unwrap();
    sim.run_until(0.05).unwrap();
    let (t, steps) = (sim.time(), sim.step_count());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match sim.run_until(bad) {
            Err(SphError::InvalidParameter { name, .. }) => assert_eq!(name, "t_end"),
            other => panic!("t_end {bad}: expected InvalidParameter, got {other:?}"),
        }
    }
    // The past, or now: already there, no step.
    for past in [-1.0, 0.0, 0.5 * t, t] {
        sim.run_until(past).unwrap();
        assert_eq!((sim.time(), sim.step_count()), (t, steps));
    }
}

#[test]
fn time_step_factors_that_cannot_be_stable_are_refused() {
    for (params, name) in [
        (SolverParams::<2> { cfl: 5.0, ..Default::default() }, "cfl"),
        (SolverParams { cfl: 1.01, ..Default::default() }, "cfl"),
        (SolverParams { viscous_cfl: 0.6, ..Default::default() }, "viscous_cfl"),
        (SolverParams { force_cfl: 2.0, ..Default::default() }, "force_cfl"),
    ] {
        match params.validate() {
            Err(SphError::InvalidParameter { name: n, reason, .. }) => {
                assert_eq!(n, name);
                assert!(reason.contains("stable"), "{reason}");
            }
            other => panic!("{name}: expected InvalidParameter, got {other:?}"),
        }
    }
    SolverParams::<2> { cfl: 1.0, viscous_cfl: 0.5, force_cfl: 1.0, ..Default::default() }.validate().unwrap();
}

fn block_with(material: impl sphkit::Material<2> + 'static, rho: f64) -> Result<Simulation<2, CubicSpline>> {
    let inits = lattice(Vector::<2>::zeros(), Vector::<2>::repeat(1.0), DX)
        .into_iter()
        .map(|x| ParticleInit::new(x, rho * DX * DX, rho, 1.3 * DX));
    SimulationBuilder::new(Particles::from_inits(inits)?, CubicSpline).material(material).build()
}

#[test]
fn materials_changed_through_their_fields_are_checked_at_build() {
    // A negative viscosity in the tensor form, which used to blow up at step 1378.
    let mut fluid = NewtonianFluid::new(1.0, 10.0, 0.01).unwrap().with_viscous_form(ViscousForm::StressTensor);
    fluid.mu = -0.01;
    match block_with(fluid, 1.0).err() {
        Some(SphError::InvalidParameter { name, .. }) => assert_eq!(name, "mu"),
        other => panic!("expected InvalidParameter mu, got {other:?}"),
    }
    // A solid whose derived moduli disagree with E and ν: its signal speed was NaN and the time
    // step ignored it.
    let mut steel = JaumannElastic::new(7830.0, 2.07e11, 0.3).unwrap();
    steel.poisson_ratio = 0.45;
    match block_with(steel, 7830.0).err() {
        Some(SphError::InvalidParameter { name, reason, .. }) => {
            assert_eq!(name, "shear_modulus");
            assert!(reason.contains("does not follow"), "{reason}");
        }
        other => panic!("expected InvalidParameter shear_modulus, got {other:?}"),
    }
    let mut steel = JaumannElastic::new(7830.0, 2.07e11, 0.3).unwrap();
    steel.bulk_modulus = -1.0;
    assert!(block_with(steel, 7830.0).is_err());
    let mut steel = JaumannElastic::new(7830.0, 2.07e11, 0.3).unwrap();
    steel.damping = -1.0;
    match block_with(steel, 7830.0).err() {
        Some(SphError::InvalidParameter { name, .. }) => assert_eq!(name, "damping"),
        other => panic!("expected InvalidParameter damping, got {other:?}"),
    }
}

/// A closed cube of 12 triangles, outward normals.
fn cube() -> Vec<[Vector<3>; 3]> {
    let v = |x: f64, y: f64, z: f64| Vector::<3>::new(x, y, z);
    let c = [
        v(0., 0., 0.),
        v(1., 0., 0.),
        v(1., 1., 0.),
        v(0., 1., 0.),
        v(0., 0., 1.),
        v(1., 0., 1.),
        v(1., 1., 1.),
        v(0., 1., 1.),
    ];
    let quads = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [2, 3, 7, 6], [1, 2, 6, 5], [0, 4, 7, 3]];
    quads.iter().flat_map(|q| [[c[q[0]], c[q[1]], c[q[2]]], [c[q[0]], c[q[2]], c[q[3]]]]).collect()
}

#[test]
fn surface_with_a_missing_face_is_refused_naming_an_open_edge() {
    let closed = TriMesh::new(vec![("cube".into(), cube())]).unwrap();
    assert!(closed.contains(&Vector::<3>::repeat(0.5)));
    let mut open = cube();
    open.remove(5);
    match TriMesh::new(vec![("cube".into(), open)]) {
        Err(SphError::Input { input, reason }) => {
            assert_eq!(input, "cube");
            assert!(reason.contains("not closed") && reason.contains("3 open edges"), "{reason}");
        }
        other => panic!("expected Input, got {other:?}"),
    }
    // Split over patches (a wall and its caps), the surface is still one closed surface.
    let tris = cube();
    let (caps, wall) = tris.split_at(4);
    TriMesh::new(vec![("caps".into(), caps.to_vec()), ("wall".into(), wall.to_vec())]).unwrap();
}

#[test]
fn case_options_of_the_other_mode_are_refused_naming_the_option() {
    use sphkit_cases::{carotid, step};
    fn param<T>(r: Result<T>) -> String {
        match r {
            Err(SphError::InvalidParameter { name, .. }) => name,
            Err(other) => panic!("expected a parameter error, got {other}"),
            Ok(_) => panic!("expected a parameter error, the set-up was accepted"),
        }
    }
    // The step: the inlet lead and the per-pair wall belong to the laminar mode, the elastic
    // wall to the paper's case.
    let mut paper = step::Config::paper();
    paper.inlet_lead = 2.0;
    assert_eq!(param(step::build(&paper)), "inlet_lead");
    let mut paper = step::Config::paper();
    paper.wall_viscosity = sphkit::WallViscosity::PerPair;
    assert_eq!(param(step::build(&paper)), "per_pair_wall");
    let mut laminar = step::Config::new(100.0);
    laminar.elastic = Some(step::ElasticWall::paper_steel());
    assert_eq!(param(step::build(&laminar)), "elastic_wall");
    // The carotid: no wall layer, and a damping without the elastic wall it would damp.
    let mut cfg = carotid::Config::new();
    cfg.wall_layers = 0;
    assert_eq!(param(carotid::build(&cfg)), "wall-layers");
    let mut cfg = carotid::Config::new();
    cfg.wall_damping = 0.1;
    assert_eq!(param(carotid::build(&cfg)), "wall-damping");
    let mut cfg = carotid::Config::new();
    cfg.beats = 0;
    assert_eq!(param(carotid::build(&cfg)), "beats");
}

#[test]
fn a_carotid_outlet_without_a_published_windkessel_is_refused_by_name() {
    use sphkit_cases::carotid;
    assert!(carotid::windkessel_for("ICA").is_ok() && carotid::windkessel_for("outlet_external").is_ok());
    let e = carotid::windkessel_for("outlet_vertebral").unwrap_err();
    assert!(matches!(&e, SphError::UnknownName { name, .. } if name == "outlet_vertebral"), "{e}");
    let e = sphkit_boundaries::Windkessel::published("aorta").unwrap_err();
    assert!(e.to_string().contains("adan56-external-carotid"), "{e}");
}

#[test]
fn an_unknown_blood_fit_is_refused_with_the_known_names() {
    let e = sphkit_materials::ShearViscosity::blood_fit("maxwell").unwrap_err();
    assert!(matches!(&e, SphError::UnknownName { name, .. } if name == "maxwell"), "{e}");
    assert!(e.to_string().contains("casson"), "{e}");
}

#[test]
fn a_term_added_to_a_running_simulation_is_checked_and_a_refused_one_changes_nothing() {
    let mut sim = channel(forward(), |l| l).unwrap();
    sim.run_until(0.05).unwrap();
    let before = sim.terms().clone();
    let err = sim.set_term(sphkit::ShepardFilter { every: 0 }).unwrap_err();
    assert!(err.to_string().contains("shepard_filter.every"), "{err}");
    assert_eq!(sim.terms(), &before, "a refused term changed the run's terms");
    sim.set_term(sphkit::OpenBoundaryPressure::beside_inlets()).unwrap();
    assert_eq!(sim.terms().get::<sphkit::OpenBoundaryPressure>(), Some(sphkit::OpenBoundaryPressure::beside_inlets()));
    sim.run_until(0.1).unwrap();
}
