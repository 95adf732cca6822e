//! A periodic shear wave `u_x = A sin(2π y)` decays as `exp(−4π² ν t)` (no pressure gradient):
//! checks the viscous term and periodic images in 2D and 3D with the same generic code.
//!
//! The measured decay rate must be within 2 % of 4π²ν: the Morris operator's discretisation
//! error at these resolutions is about 1 %, while a wrong viscous factor would be off by 50 % or
//! more.

use std::f64::consts::PI;

use sphkit::geometry::lattice;
use sphkit::{ParticleInit, Particles, SimulationBuilder, SolverParams, Vector};
use sphkit_boundaries::Periodic;
use sphkit_kernels::QuinticSpline;
use sphkit_materials::{NewtonianFluid, ViscousForm};

fn decay_error<const D: usize>(n: usize, t_end: f64, form: ViscousForm) -> f64 {
    let dx = 1.0 / n as f64;
    let nu = 0.05;
    let pts = lattice(Vector::<D>::zeros(), Vector::<D>::repeat(1.0), dx);
    let inits = pts.into_iter().map(|x| {
        let mut v = Vector::<D>::zeros();
        v[0] = 0.01 * (2.0 * PI * x[1]).sin();
        ParticleInit::new(x, dx.powi(D as i32), 1.0, dx).with_velocity(v)
    });
    let mut sim = SimulationBuilder::new(Particles::from_inits(inits).unwrap(), QuinticSpline)
        .material(NewtonianFluid::new(1.0, 1.0, nu).unwrap().with_viscous_form(form))
        .boundary(Periodic::all(Vector::<D>::zeros(), Vector::<D>::repeat(1.0)).unwrap())
        .params(SolverParams::default())
        .build()
        .unwrap();
    sim.run_until(t_end).unwrap();
    let p = sim.particles();
    let (mut num, mut den) = (0.0, 0.0);
    for i in p.alive_indices() {
        let m = (2.0 * PI * p.pos()[i][1]).sin();
        num += p.vel()[i][0] * m;
        den += m * m;
    }
    let amp = num / den / 0.01;
    let exact = (-4.0 * PI * PI * nu * t_end).exp();
    let rate = -amp.ln() / t_end;
    let exact_rate = -exact.ln() / t_end;
    println!("D={D} {form:?}: amplitude {amp:.5}, exact {exact:.5}; decay rate {rate:.4} vs {exact_rate:.4}");
    (rate - exact_rate).abs() / exact_rate
}

#[test]
fn shear_wave_2d() {
    let e = decay_error::<2>(30, 1.0, ViscousForm::Morris);
    assert!(e < 0.02, "2D shear wave decay rate off by {:.3} %", 100.0 * e);
}

#[test]
fn shear_wave_3d() {
    let e = decay_error::<3>(16, 0.5, ViscousForm::Morris);
    assert!(e < 0.02, "3D shear wave decay rate off by {:.3} %", 100.0 * e);
}

/// The paper's Eqs. 10–11 (SPH velocity gradient, then the divergence of the stress): a wider
/// stencil, so a larger discretisation error is expected than with the Morris form.
#[test]
fn shear_wave_2d_stress_tensor_form() {
    let e = decay_error::<2>(30, 1.0, ViscousForm::StressTensor);
    assert!(e < 0.03, "2D shear wave (stress tensor form) decay rate off by {:.3} %", 100.0 * e);
}
