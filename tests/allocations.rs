//! A step allocates nothing once the run is warm: the neighbour table, the candidate lists and
//! every scratch array keep their capacity from step to step. Counted with a global allocator
//! that counts, over steps of a small dam break (fluid, walls, gravity, artificial viscosity,
//! δ-SPH, the default wall repulsion) without re-sorts of the store (each re-sort, every 25 steps
//! by default, still gathers the store into new arrays).
//!
//! The steps run inside a rayon pool, as the worker threads of a long run do: a parallel loop
//! started from a thread outside the pool is handed over through rayon's global job queue, which
//! allocates one block per 64 jobs (about one allocation every four steps here), and that cost
//! is rayon's, not the step's.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use sphkit::geometry::lattice;
use sphkit::{
    ArtificialViscosity, DensityDiffusion, LifeStatus, Material, ParticleInit, Particles, Simulation,
    SimulationBuilder, SolverParams, Vector,
};
use sphkit_kernels::WendlandC2;
use sphkit_materials::NewtonianFluid;

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
// SAFETY: forwards to the system allocator, only counting the calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn dam_break(sort_every: u64) -> Simulation<2, WendlandC2> {
    let dx = 0.02;
    let (rho0, g) = (1000.0, 9.81);
    let fluid = NewtonianFluid::new(rho0, 15.0 * (g * 0.5f64).sqrt(), 1e-3).unwrap();
    let mut inits = Vec::new();
    for x in lattice(Vector::<2>::zeros(), Vector::<2>::new(0.5, 0.5), dx) {
        let rho = Material::<2>::density(&fluid, rho0 * g * (0.5 - x[1]));
        inits.push(ParticleInit::new(x, rho0 * dx * dx, rho, 1.3 * dx));
    }
    let w = 3.0 * dx;
    for x in lattice(Vector::<2>::new(-w, -w), Vector::<2>::new(1.0 + w, 0.8), dx) {
        if !(x[0] > 0.0 && x[0] < 1.0 && x[1] > 0.0) {
            inits.push(ParticleInit::new(x, rho0 * dx * dx, rho0, 1.3 * dx).with_status(LifeStatus::Wall));
        }
    }
    let params = SolverParams { body_force: Vector::<2>::new(0.0, -g), sort_every, ..Default::default() };
    SimulationBuilder::new(Particles::from_inits(inits).unwrap(), WendlandC2)
        .material(fluid)
        .params(params)
        .term(ArtificialViscosity { alpha: 0.02, beta: 0.0 })
        .term(DensityDiffusion { delta: 0.1 })
        .build()
        .unwrap()
}

/// Allocations over `steps` steps after `warm` steps.
fn allocations(sim: &mut Simulation<2, WendlandC2>, warm: usize, steps: usize) -> u64 {
    for _ in 0..warm {
        sim.step().unwrap();
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..steps {
        sim.step().unwrap();
    }
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn a_warm_step_allocates_nothing() {
    // Without re-sorts of the store: the candidate lists are rebuilt from the cells whenever a
    // particle has moved half the skin, into the table's own capacity.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let n = pool.install(|| {
        let mut sim = dam_break(0);
        allocations(&mut sim, 40, 60)
    });
    println!("{n} allocations in 60 steps after 40");
    assert_eq!(n, 0, "{n} allocations in 60 warm steps");
}
