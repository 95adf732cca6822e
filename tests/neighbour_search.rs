//! The cell list and the k-d tree return exactly the brute-force neighbour sets, on random and
//! lattice particle sets, in 1D, 2D and 3D, with varied h, with and without periodic axes.

use sphkit::geometry::lattice;
use sphkit::{
    BruteForce, CellList, KdTreeSearch, LifeStatus, NeighbourList, NeighbourSearch, ParticleInit, Particles,
    PeriodicBox, Vector,
};

/// Small deterministic generator (xorshift), so the test needs no extra dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_set<const D: usize>(n: usize, box_len: f64, h_range: (f64, f64), seed: u64) -> Particles<D> {
    let mut rng = Rng(seed);
    let inits: Vec<_> = (0..n)
        .map(|_| {
            let x = Vector::<D>::from_fn(|_, _| box_len * rng.next());
            let h = h_range.0 + (h_range.1 - h_range.0) * rng.next();
            ParticleInit::new(x, 1.0, 1.0, h)
        })
        .collect();
    Particles::from_inits(inits).unwrap()
}

fn lattice_set<const D: usize>(box_len: f64, dx: f64, h: f64) -> Particles<D> {
    let pts = lattice(Vector::<D>::zeros(), Vector::<D>::repeat(box_len), dx);
    Particles::from_inits(pts.into_iter().map(|x| ParticleInit::new(x, 1.0, 1.0, h))).unwrap()
}

fn lists<const D: usize>(
    s: &mut dyn NeighbourSearch<D>,
    p: &Particles<D>,
    support: f64,
    pb: &PeriodicBox<D>,
) -> NeighbourList {
    let mut out = NeighbourList::new();
    s.search(p, support, pb, &mut out).unwrap();
    out
}

/// The neighbours of slot `i`, after checking that its row (candidates included) is sorted and
/// names live slots only, and not `i` itself.
fn neighbours_of<const D: usize>(nl: &NeighbourList, p: &Particles<D>, i: usize) -> Vec<u32> {
    let row = nl.row(i);
    assert!(row.windows(2).all(|w| w[0] < w[1]), "row {i} is not sorted: {row:?}");
    assert!(row.iter().all(|&j| j as usize != i && p.is_alive(j as usize)), "row {i} names itself or a dead slot");
    nl.of(i).collect()
}

fn check_all<const D: usize>(p: &Particles<D>, support: f64, pb: &PeriodicBox<D>, label: &str) {
    let reference = lists(&mut BruteForce, p, support, pb);
    assert!(reference.total_pairs() > 0, "{label}: no pairs at all");
    let mut cell = CellList::<D>::new();
    let mut kd = KdTreeSearch::new();
    let uniform_h = p.alive_indices().all(|i| p.h()[i] == p.max_h());
    for (name, got) in [("cell list", lists(&mut cell, p, support, pb)), ("kd tree", lists(&mut kd, p, support, pb))] {
        if uniform_h && name == "cell list" {
            // With one h, a fresh search's candidates are the particles within the radius
            // widened by the skin, and no others.
            let wide = lists(&mut BruteForce, p, support * (1.0 + CellList::<D>::DEFAULT_SKIN), pb);
            assert!(
                got.total_entries() <= wide.total_pairs(),
                "{label}: {name} holds {} entries, {} pairs lie within the skin",
                got.total_entries(),
                wide.total_pairs()
            );
        }
        for i in 0..p.len() {
            assert_eq!(
                neighbours_of(&got, p, i),
                reference.of(i).collect::<Vec<_>>(),
                "{label}: {name} differs from brute force for particle {i}"
            );
        }
    }
}

fn periodic_box<const D: usize>(len: f64, axes: [bool; D]) -> PeriodicBox<D> {
    PeriodicBox { min: Vector::zeros(), max: Vector::repeat(len), axes }
}

fn run_dim<const D: usize>() {
    let none = PeriodicBox::<D>::none();
    let all = periodic_box::<D>(1.0, [true; D]);
    let mut first = [false; D];
    first[0] = true;
    let first = periodic_box::<D>(1.0, first);
    let n = [0, 200, 600, 1500][D];
    for (seed, pb, label) in
        [(1, none, "random, open"), (2, all, "random, all periodic"), (3, first, "random, axis 0 periodic")]
    {
        let p = random_set::<D>(n, 1.0, (0.02, 0.12), seed);
        check_all(&p, 2.0, &pb, &format!("D={D} {label}"));
    }
    // Lattices: many pairs exactly at lattice distances, where a sloppy cut-off would differ.
    let dx = [0.0, 0.02, 0.05, 0.1][D];
    for (pb, label) in [(none, "lattice, open"), (all, "lattice, all periodic"), (first, "lattice, axis 0 periodic")] {
        let p = lattice_set::<D>(1.0, dx, 1.3 * dx);
        check_all(&p, 2.0, &pb, &format!("D={D} {label}"));
        check_all(&p, 3.0, &pb, &format!("D={D} {label}, support 3"));
    }
}

#[test]
fn matches_brute_force_1d() {
    run_dim::<1>();
}

#[test]
fn matches_brute_force_2d() {
    run_dim::<2>();
}

#[test]
fn matches_brute_force_3d() {
    run_dim::<3>();
}

#[test]
fn skips_deleted_particles_and_reused_slots() {
    let mut p = random_set::<2>(300, 1.0, (0.03, 0.06), 9);
    for i in (0..300).step_by(3) {
        p.delete(i).unwrap();
    }
    check_all(&p, 2.0, &PeriodicBox::none(), "after deletions");
    p.spawn(ParticleInit::new(Vector::<2>::new(0.5, 0.5), 1.0, 1.0, 0.05)).unwrap();
    check_all(&p, 2.0, &PeriodicBox::none(), "after a spawn into a reused slot");
}

#[test]
fn sparse_domain_uses_little_memory_and_stays_exact() {
    // Two clusters far apart: the dense grid would need ~10^12 cells.
    let mut inits = Vec::new();
    let mut rng = Rng(5);
    for c in [0.0, 1e4] {
        for _ in 0..200 {
            inits.push(ParticleInit::new(Vector::<3>::from_fn(|_, _| c + 0.3 * rng.next()), 1.0, 1.0, 0.05));
        }
    }
    let p = Particles::from_inits(inits).unwrap();
    check_all(&p, 2.0, &PeriodicBox::none(), "sparse");
}

#[test]
fn too_small_periodic_box_is_an_error() {
    let p = lattice_set::<2>(1.0, 0.1, 0.4);
    let pb = periodic_box::<2>(1.0, [true, true]);
    let mut out = NeighbourList::new();
    for s in [&mut CellList::<2>::new() as &mut dyn NeighbourSearch<2>, &mut KdTreeSearch::new(), &mut BruteForce] {
        let err = s.search(&p, 2.0, &pb, &mut out).unwrap_err();
        assert!(err.to_string().contains("twice the interaction radius"), "{err}");
    }
}

/// Moves every particle by a random step of up to `step` per axis plus a drift of `step` along
/// the first axis, forwards in the lower half of the box and backwards in the upper half (or the
/// left half in 1D), so that pairs across the middle close in at twice the speed of either
/// particle; wrapped into `pb`.
fn counterflow<const D: usize>(p: &mut Particles<D>, rng: &mut Rng, step: f64, pb: &PeriodicBox<D>) {
    for x in p.pos_mut() {
        let side = if x[D - 1] < 0.5 { 1.0 } else { -1.0 };
        let mut d = Vector::<D>::from_fn(|_, _| 0.5 * step * (2.0 * rng.next() - 1.0));
        d[0] += side * step;
        *x = pb.wrap(*x + d);
    }
}

/// The cell list's kept candidate lists (its skin) follow moving particles, spawns, deletions,
/// slot reuse and re-sorts of the store exactly: after every move its lists are brute force's,
/// while most searches only filter the candidates. Some particles turn into walls and back, whose
/// pairs with other walls are not kept.
fn kept_lists_follow_motion<const D: usize>(pb: PeriodicBox<D>, label: &str) {
    let n = [0, 150, 400, 800][D];
    let mut p = random_set::<D>(n, 1.0, (0.04, 0.08), 11 + D as u64);
    let mut rng = Rng(77 + D as u64);
    let mut cell = CellList::<D>::new();
    // The candidates live in the table behind the neighbours: searched into the same table,
    // as the solver does.
    let mut got = NeighbourList::new();
    let mut filtered_only = 0;
    let steps = 120;
    for step in 0..steps {
        counterflow(&mut p, &mut rng, 0.002, &pb);
        if step % 7 == 3 {
            // Deletions free slots that the spawns reuse, leave empty, or outgrow.
            let (deletions, spawns) = if step % 14 == 3 { (3, 1) } else { (1, 3) };
            for _ in 0..deletions {
                let alive: Vec<usize> = p.alive_indices().collect();
                p.delete(alive[(rng.next() * alive.len() as f64) as usize]).unwrap();
            }
            for _ in 0..spawns {
                let x = pb.wrap(Vector::<D>::from_fn(|_, _| rng.next()));
                p.spawn(ParticleInit::new(x, 1.0, 1.0, 0.04 + 0.04 * rng.next())).unwrap();
            }
        }
        if step % 5 == 1 {
            // A particle turns into a wall, or back: its pairs with walls go, or come back.
            let alive: Vec<usize> = p.alive_indices().collect();
            let i = alive[(rng.next() * alive.len() as f64) as usize];
            p.status_mut()[i] = if p.status()[i] == LifeStatus::Wall { LifeStatus::Adult } else { LifeStatus::Wall };
        }
        if step % 25 == 24 {
            let mut order: Vec<u32> = p.alive_indices().map(|i| i as u32).collect();
            order.reverse();
            p.reorder(&order).unwrap();
        }
        let builds = cell.candidate_builds();
        cell.search(&p, 2.0, &pb, &mut got).unwrap();
        if cell.candidate_builds() == builds {
            filtered_only += 1;
        }
        let reference = lists(&mut BruteForce, &p, 2.0, &pb);
        for i in 0..p.len() {
            assert_eq!(
                neighbours_of(&got, &p, i),
                reference.of(i).collect::<Vec<_>>(),
                "{label}: search {step}, particle {i}"
            );
        }
    }
    assert!(filtered_only >= steps / 2, "{label}: only {filtered_only} of {steps} searches kept the candidate lists");

    let walls = p.alive_indices().filter(|&i| p.status()[i] == LifeStatus::Wall).count();
    assert!(walls >= 3, "{label}: {walls} walls at the end");
}

/// Two fixed boundary particles (walls, mothers, killers) are never each other's neighbours in
/// any search; a wall and a fluid particle are.
#[test]
fn pairs_of_fixed_boundary_particles_are_not_stored() {
    let mut p = lattice_set::<2>(1.0, 0.1, 0.15);
    let n = p.len();
    for i in 0..n {
        p.status_mut()[i] = match i % 4 {
            0 => LifeStatus::Wall,
            1 => LifeStatus::Mother,
            2 => LifeStatus::Killer,
            _ => LifeStatus::Adult,
        };
    }
    for s in [&mut CellList::<2>::new() as &mut dyn NeighbourSearch<2>, &mut KdTreeSearch::new(), &mut BruteForce] {
        let nl = lists(s, &p, 2.0, &PeriodicBox::none());
        let (mut fixed_fixed, mut fixed_fluid) = (0, 0);
        for i in 0..n {
            for j in nl.of(i) {
                match (p.status()[i] == LifeStatus::Adult, p.status()[j as usize] == LifeStatus::Adult) {
                    (false, false) => fixed_fixed += 1,
                    (true, false) | (false, true) => fixed_fluid += 1,
                    _ => {}
                }
            }
        }
        assert_eq!(fixed_fixed, 0, "{}: pairs of two fixed boundary particles stored", s.name());
        assert!(fixed_fluid > 0, "{}: no pair of a fluid and a fixed boundary particle", s.name());
    }
}

#[test]
fn kept_candidate_lists_follow_moving_particles() {
    kept_lists_follow_motion::<1>(PeriodicBox::none(), "1D open");
    kept_lists_follow_motion::<2>(PeriodicBox::none(), "2D open");
    kept_lists_follow_motion::<2>(periodic_box::<2>(1.0, [true, false]), "2D, axis 0 periodic");
    kept_lists_follow_motion::<3>(periodic_box::<3>(1.0, [true; 3]), "3D all periodic");
}
