//! Inlets and outlets built from a segment and from a disc give the particles, and then the
//! births, of the ones the examples built by hand before this crate (the loops of
//! `the channel and pipe cases (`cases/src/channel.rs`, `cases/src/pipe.rs`) as they were before the geometry crate, kept here as the
//! reference): the same places, statuses, groups, smoothing lengths and masses, and in a run
//! from empty the same births and the same fluid.

use sphkit::nalgebra::Rotation2;
use sphkit::{LifeStatus, ParticleInit, Particles, SimulationBuilder, Vector};
use sphkit_boundaries::profiles::{self, VelocityFn};
use sphkit_boundaries::{Inlet, Lifecycle, Outlet};
use sphkit_geometry::{Channel, Opening, Resolution};
use sphkit_kernels::QuinticSpline;
use sphkit_materials::NewtonianFluid;

/// The open-boundary particles sorted by place, as (place, status, group, h, mass, velocity).
fn open_particles<const D: usize>(inits: &[ParticleInit<D>]) -> Vec<(Vector<D>, LifeStatus, u32, f64, f64, Vector<D>)> {
    let mut v: Vec<_> = inits
        .iter()
        .filter(|p| matches!(p.status, LifeStatus::NewBorn | LifeStatus::Mother | LifeStatus::Killer))
        .map(|p| (p.pos, p.status, p.group, p.h, p.mass, p.vel))
        .collect();
    v.sort_by(|a, b| {
        a.0.iter().zip(b.0.iter()).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne()).unwrap_or(std::cmp::Ordering::Equal)
    });
    v
}

fn same<const D: usize>(a: &[ParticleInit<D>], b: &[ParticleInit<D>]) {
    let (a, b) = (open_particles(a), open_particles(b));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x.0 - y.0).norm() < 1e-12, "{:?} against {:?}", x.0, y.0);
        assert_eq!((x.1, x.2), (y.1, y.2));
        assert!((x.3 - y.3).abs() < 1e-15 && (x.4 - y.4).abs() < 1e-15 && (x.5 - y.5).norm() < 1e-12);
    }
}

/// The 2D channel's inlet and outlet as the channel case built them: new-borns at
/// `s = dx/2`, three columns of mothers behind, killers at the outlet, in the channel's turned
/// frame.
fn hand_built_channel(n_across: usize, angle: f64, velocity: &VelocityFn<2>) -> Vec<ParticleInit<2>> {
    let dx = 1.0 / n_across as f64;
    let (h, rho0, m) = (dx, 1.0, dx * dx);
    let length = (4.0 / dx).round() * dx;
    let to_space = |s: f64, n: f64| Rotation2::new(angle) * Vector::<2>::new(s, n);
    let across: Vec<f64> = (0..n_across).map(|j| -0.5 + (j as f64 + 0.5) * dx).collect();
    let mut inits = Vec::new();
    for &n in &across {
        let x0 = to_space(0.5 * dx, n);
        inits.push(
            ParticleInit::new(x0, m, rho0, h)
                .with_status(LifeStatus::NewBorn)
                .with_velocity(velocity(&x0, 0.0))
                .with_group(0),
        );
    }
    let h_m = Lifecycle::<2>::mother_h_for_spacing(dx, dx, 3.0);
    for k in 0..3 {
        for &n in &across {
            let x = to_space(-(k as f64 + 0.5) * dx, n);
            inits.push(ParticleInit::new(x, m, rho0, h_m).with_status(LifeStatus::Mother).with_group(0));
        }
    }
    for &n in &across {
        let x = to_space(length, n);
        inits.push(ParticleInit::new(x, m, rho0, 0.3 * dx).with_status(LifeStatus::Killer).with_group(1));
    }
    inits
}

/// The 3D pipe's inlet and outlet as the pipe case built them: mothers and
/// new-borns cut from the global lattice, killers on the outlet's lattice sites and a ring
/// half a spacing inside the wall.
fn hand_built_pipe(n_radius: usize, length: f64, velocity: &VelocityFn<3>) -> Vec<ParticleInit<3>> {
    let r0 = 0.5;
    let dx = r0 / n_radius as f64;
    let (h, rho0, m) = (dx, 1.0, dx.powi(3));
    let layers = 3.0 * dx;
    let length = (length / dx).round() * dx;
    let radius = |x: &Vector<3>| (x[1] * x[1] + x[2] * x[2]).sqrt();
    let h_m = Lifecycle::<3>::mother_h_for_spacing(dx, dx, 3.0);
    let b = r0 + layers;
    let mut inits = Vec::new();
    for x in sphkit::geometry::lattice(Vector::<3>::new(-layers, -b, -b), Vector::<3>::new(length + layers, b, b), dx) {
        if radius(&x) >= r0 {
            continue;
        }
        if x[0] < 0.0 {
            inits.push(ParticleInit::new(x, m, rho0, h_m).with_status(LifeStatus::Mother).with_group(0));
        } else if x[0] < dx {
            inits.push(
                ParticleInit::new(x, m, rho0, h)
                    .with_status(LifeStatus::NewBorn)
                    .with_velocity(velocity(&x, 0.0))
                    .with_group(0),
            );
        }
    }
    for x in sphkit::geometry::lattice(Vector::<3>::new(length, -r0, -r0), Vector::<3>::new(length + dx, r0, r0), dx) {
        if radius(&x) < r0 {
            let x = Vector::<3>::new(length, x[1], x[2]);
            inits.push(ParticleInit::new(x, m, rho0, 0.3 * dx).with_status(LifeStatus::Killer).with_group(1));
        }
    }
    let ring = r0 - 0.5 * dx;
    let n_ring = (2.0 * std::f64::consts::PI * ring / (0.5 * dx)).ceil() as usize;
    for k in 0..n_ring {
        let a = 2.0 * std::f64::consts::PI * k as f64 / n_ring as f64;
        let x = Vector::<3>::new(length, ring * a.cos(), ring * a.sin());
        inits.push(ParticleInit::new(x, m, rho0, 0.3 * dx).with_status(LifeStatus::Killer).with_group(1));
    }
    inits
}

/// Length of the runs that count births.
const T: f64 = 1.0;

/// The births a lifecycle inlet makes in `T`: a new-born moves with its prescribed velocity and
/// copies itself back once it has moved a spacing (it then loses contact with every mother,
/// [`Lifecycle::mother_h_for_spacing`]), so the site at `x` gives `⌊|u(x)| T / dx⌋`. Short of
/// the inflow `∫u dA · T / dx^D` by half a copy per site on average.
fn copies<const D: usize>(sites: &[Vector<D>], velocity: &VelocityFn<D>, dx: f64) -> usize {
    sites.iter().map(|x| (velocity(x, 0.0).norm() * T / dx).floor() as usize).sum()
}

/// Births and fluid after a run from empty: (new-born copies made, fluid particles alive).
fn births<const D: usize>(inits: Vec<ParticleInit<D>>, velocity: VelocityFn<D>, t: f64) -> (usize, usize)
where
    QuinticSpline: sphkit::Kernel<D>,
{
    let lc = Lifecycle::new().inlet(0, Inlet::new("inlet", velocity, 1.0)).outlet(1, Outlet::new("outlet"));
    let stats = lc.stats();
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 10.0, 0.1).unwrap())
        .boundary(lc)
        .build()
        .unwrap();
    sim.run_until(t).unwrap();
    let p = sim.particles();
    let fluid = p.alive_indices().filter(|&i| p.status()[i].is_fluid_like()).count();
    let born = stats.lock().unwrap().inlets[0].total_count;
    (born, fluid)
}

#[test]
fn an_inlet_and_outlet_from_a_segment_are_the_hand_built_ones_of_the_rotated_channel() {
    let (n, angle) = (16, 30f64.to_radians());
    let dx = 1.0 / n as f64;
    let channel = Channel::new(Vector::<2>::zeros(), Vector::<2>::new(angle.cos(), angle.sin()), 4.0, 1.0).unwrap();
    let velocity = profiles::parabolic_channel(Vector::<2>::zeros(), channel.dir(), 0.5, 1.0).unwrap();
    let res = Resolution::new(dx, dx, 1.0).unwrap();
    let mut library = channel.inlet(dx).unwrap().inlet(&res, 0, &QuinticSpline, &velocity);
    library.extend(channel.outlet(dx).unwrap().outlet(&res, 1));
    let hand = hand_built_channel(n, angle, &velocity);
    same(&library, &hand);
    // With the same walls, the same births over the first second.
    let expected = copies(&channel.inlet(dx).unwrap().newborn_sites(), &velocity, dx);
    let walls: Vec<_> = channel.walls(dx, 3, 3.0 * dx).unwrap().iter().map(|s| res.wall(s.pos)).collect();
    let a = births(library.into_iter().chain(walls.clone()).collect(), velocity.clone(), T);
    let b = births(hand.into_iter().chain(walls).collect(), velocity, T);
    assert_eq!(a, b);
    assert_eq!(a.0, expected);
    assert_eq!(expected, 160);
}

#[test]
fn an_inlet_and_outlet_from_a_disc_are_the_hand_built_ones_of_the_pipe() {
    let (n_radius, length) = (4, 2.0);
    let dx = 0.5 / n_radius as f64;
    let axis = Vector::<3>::new(1.0, 0.0, 0.0);
    let velocity = profiles::parabolic_pipe(Vector::<3>::zeros(), axis, 0.5, 1.0).unwrap();
    let res = Resolution::new(dx, dx, 1.0).unwrap();
    let mut library =
        Opening::disc(Vector::<3>::zeros(), axis, 0.5, dx).unwrap().inlet(&res, 0, &QuinticSpline, &velocity);
    library.extend(Opening::disc(axis * length, axis, 0.5, dx).unwrap().outlet(&res, 1));
    let hand = hand_built_pipe(n_radius, length, &velocity);
    same(&library, &hand);
    assert_eq!(library.iter().filter(|p| p.status == LifeStatus::NewBorn).count(), 52);
    // A disc turned to any axis holds the same sites, turned.
    let tilted = Vector::<3>::new(1.0, 2.0, -2.0);
    let disc = Opening::disc(Vector::<3>::new(0.1, 0.2, 0.3), tilted, 0.5, dx).unwrap();
    assert_eq!(disc.section().len(), 52);
    assert!(disc.section().iter().all(|x| (x - Vector::<3>::new(0.1, 0.2, 0.3)).dot(&tilted).abs() < 1e-12));
    // The same births in a short run, with the pipe's walls from the lattice as before.
    let b = 0.5 + 3.0 * dx;
    let walls: Vec<_> =
        sphkit::geometry::lattice(Vector::<3>::new(-3.0 * dx, -b, -b), Vector::<3>::new(length + 3.0 * dx, b, b), dx)
            .into_iter()
            .filter(|x| (x[1] * x[1] + x[2] * x[2]).sqrt() >= 0.5)
            .map(|x| res.wall(x))
            .collect();
    let expected = copies(&Opening::disc(Vector::<3>::zeros(), axis, 0.5, dx).unwrap().newborn_sites(), &velocity, dx);
    let a = births(library.into_iter().chain(walls.clone()).collect(), velocity.clone(), T);
    let c = births(hand.into_iter().chain(walls).collect(), velocity, T);
    assert_eq!(a, c);
    assert_eq!(a.0, expected);
    assert_eq!(expected, 164);
    assert!(Opening::disc(Vector::<3>::zeros(), Vector::<3>::zeros(), 0.5, dx).is_err());
    assert!(Opening::segment(Vector::<2>::zeros(), Vector::<2>::new(1.0, 0.0), -1.0, dx).is_err());
}
