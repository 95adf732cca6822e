//! Body-fitted particles by packing: the lattice sites of a shape's inside and of its wall
//! layers relaxed towards a uniform distribution under a constant background pressure, each
//! held to its side of the surface by the signed distance (Zhu, Zhang & Hu 2021, "A CAD-compatible
//! body-fitted particle generator for arbitrarily complex geometry and its application to
//! wave-structure interaction", J. Hydrodyn. 33; the packing of TrixiParticles.jl).
//!
//! Under a uniform pressure `p0` a particle feels `−(2 p0/ρ) Σ_j V_j ∇W_ij`, which vanishes
//! where the kernel sum `Σ_j V_j W_ij` is uniform and pushes particles from crowded places to
//! sparse ones elsewhere: on the staircase a lattice leaves along a curved surface, the
//! particles of the cut corners are pushed along and across the surface until they fit it.
//! Each step moves the most pushed particle a set fraction of `h` (the normalised step of
//! SPHinXsys's relaxation, `dt = ¼ √(h/|a|max)`), shrinking linearly over the run so that the
//! particles settle. After each step the fluid is held at least `dx/2` inside the surface, and
//! each wall particle on the offset surface of its layer, `(k + ½) dx` outside (it relaxes along
//! the layer only): the fluid's outer layer and the wall's layers then lie as on a flat wall.
//!
//! The fluid keeps the lattice's number of particles, each standing for an equal share of the
//! inside's volume; wall layer `k` holds the whole number nearest to its volume over `dx^D`,
//! each standing for an equal share of it. Volumes are measured on a lattice four times finer.
//! Both matter at a curved wall: the lattice misses a pipe's volume by 3 % at 10 across, and
//! its count of the first wall layer is 7.5 % short there, which in a first version (the
//! lattice's wall sites relaxed freely in the band) let the flow slip along the wall, 4–5 %
//! fast against 3.6 % for the lattice itself (`tests/packed_pipe.rs`).

use sphkit::neighbour::{CellList, NeighbourList, NeighbourSearch};
use sphkit::{Kernel, ParticleInit, Particles, PeriodicBox, Result, SphError, Vector};

use crate::shapes::{fill, wall_shell, Shape};
use crate::{Resolution, Sample};

/// How to pack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Packing<const D: usize> {
    /// Relaxation steps.
    pub steps: usize,
    /// Layers of wall particles outside the surface.
    pub layers: usize,
    /// The largest displacement of the first step, as a fraction of `h` (shrinking linearly to
    /// a tenth of it over the run).
    pub step: f64,
    /// Axes along which the packed region wraps (a periodic pipe): only the sites within the
    /// box are kept there, and separations and positions are taken modulo the box.
    pub periodic: PeriodicBox<D>,
    /// The initial lattice has its sites at `origin + (i + ½) dx`.
    pub origin: Vector<D>,
}

impl<const D: usize> Default for Packing<D> {
    /// 1000 steps, 3 wall layers, a first step of 0.1 h, nothing periodic, the lattice aligned
    /// with the origin. In a disc 20 across and a pipe 10 across (`tests/packing.rs`, with the
    /// wall then relaxed freely in its band) 300 steps of 0.05 h left the summation density's
    /// spread at 0.61 % and 1.05 %, 1000 steps of 0.1 h at 0.14 % and 0.68 %, 2000 steps at
    /// 0.13 % and 0.64 %.
    fn default() -> Self {
        Self { steps: 1000, layers: 3, step: 0.1, periodic: PeriodicBox::none(), origin: Vector::zeros() }
    }
}

/// The packed particles.
#[derive(Debug, Clone, PartialEq)]
pub struct Packed<const D: usize> {
    /// Inside the surface, each at least `dx/2` from it.
    pub fluid: Vec<Sample<D>>,
    /// Outside, layer by layer, layer `k` at `(k + ½) dx` from the surface.
    pub wall: Vec<Sample<D>>,
    /// Largest displacement in the last step, in spacings.
    pub last_shift: f64,
}

fn in_box<const D: usize>(b: &PeriodicBox<D>, x: &Vector<D>) -> bool {
    (0..D).all(|k| !b.axes[k] || (x[k] >= b.min[k] && x[k] < b.max[k]))
}

/// Volumes of the inside and of each wall layer (`k dx ≤ d < (k + 1) dx`) of `shape` within the
/// box (on its periodic axes), counted on the lattice of spacing `dx/4`.
fn volumes<const D: usize>(
    shape: &dyn Shape<D>,
    b: &PeriodicBox<D>,
    origin: Vector<D>,
    dx: f64,
    layers: usize,
) -> Result<(f64, Vec<f64>)> {
    let fine = 0.25 * dx;
    let cell = fine.powi(D as i32);
    let inside = fill(shape, origin, fine)?.iter().filter(|x| in_box(b, x)).count();
    let mut per_layer = vec![0.0; layers];
    for x in wall_shell(shape, origin, fine, 4 * layers)?.iter().filter(|x| in_box(b, x)) {
        let k = ((shape.distance_within(x, (layers as f64 + 1.0) * dx) / dx).floor() as usize).min(layers - 1);
        per_layer[k] += cell;
    }
    Ok((inside as f64 * cell, per_layer))
}

/// Thins `sites` evenly, or adds points near the midpoints between evenly chosen sites and their nearest
/// neighbours, until there are `target` of them.
fn adjust_count<const D: usize>(sites: &mut Vec<Vector<D>>, target: usize, b: &PeriodicBox<D>) {
    if sites.len() > target {
        let n = sites.len();
        let keep: Vec<Vector<D>> = (0..target).map(|i| sites[i * n / target]).collect();
        *sites = keep;
    } else if !sites.is_empty() {
        let (n, extra) = (sites.len(), target - sites.len());
        for i in 0..extra {
            let a = sites[(i * n / extra.max(1)) % n];
            let nearest = sites
                .iter()
                .filter(|q| **q != a)
                .min_by(|p, q| b.min_image(*p - a).norm().total_cmp(&b.min_image(*q - a).norm()))
                .copied();
            sites.push(match nearest {
                // Not quite the midpoint, so that two sites that are each other's nearest give
                // two new places, not one.
                Some(q) => b.wrap(a + b.min_image(q - a) * (0.45 - 0.1 * (i / n) as f64)),
                None => a,
            });
        }
    }
}

impl<const D: usize> Packing<D> {
    /// Packs the inside of `shape` and its wall layers at the spacing and smoothing length of
    /// `res`, with `kernel`'s gradient. The cost is `steps` neighbour sums over all particles
    /// (a pipe 10 across and 12 spacings long, 960 fluid and 1500 wall particles: about 2 s
    /// on one core).
    ///
    /// Refused with [`SphError::Empty`] when no lattice site lies inside, and with
    /// [`SphError::InvalidParameter`] for no wall layers or a step that is not in (0, 0.5].
    pub fn pack<K: Kernel<D>>(&self, shape: &dyn Shape<D>, res: &Resolution<D>, kernel: &K) -> Result<Packed<D>> {
        if !(self.step > 0.0 && self.step <= 0.5) {
            return Err(SphError::param("packing step (fraction of h)", self.step, "must be in (0, 0.5]"));
        }
        let (dx, h, layers) = (res.dx, res.h, self.layers);
        if layers == 0 {
            return Err(SphError::param("wall layers", 0.0, "must be at least 1"));
        }
        let b = self.periodic;
        let fluid: Vec<Vector<D>> = fill(shape, self.origin, dx)?.into_iter().filter(|x| in_box(&b, x)).collect();
        if fluid.is_empty() {
            return Err(SphError::Empty("lattice sites inside the shape to pack".into()));
        }
        let (v_in, v_layers) = volumes(shape, &b, self.origin, dx, layers)?;
        let vf = v_in / fluid.len() as f64;
        let nf = fluid.len();
        let reach = (layers as f64 + 1.0) * dx;
        // The wall in layers: layer k holds the whole number of particles nearest to its volume
        // over dx^D, each standing for an equal share of it, and stays on the offset surface
        // (k + ½) dx outside. The lattice's sites of the layer are the start, thinned evenly
        // or filled in at midpoints between neighbours: at a curved surface the lattice's
        // count is not the layer's (in a pipe 10 across, its first layer 7.5 % short, which
        // let the flow slip along the wall).
        let mut wall: Vec<Vector<D>> = Vec::new();
        let mut layer_of: Vec<(f64, f64)> = Vec::new();
        let shell = wall_shell(shape, self.origin, dx, layers)?;
        for (k, &v_k) in v_layers.iter().enumerate() {
            let mut sites: Vec<Vector<D>> = shell
                .iter()
                .filter(|x| in_box(&b, x) && (shape.distance_within(x, reach) / dx).floor() as usize == k)
                .copied()
                .collect();
            let target = ((v_k / dx.powi(D as i32)).round() as usize).max(1);
            adjust_count(&mut sites, target, &b);
            let offset = (k as f64 + 0.5) * dx;
            layer_of.extend(std::iter::repeat_n((offset, v_k / sites.len() as f64), sites.len()));
            wall.extend(sites);
        }
        // The store holds volumes as masses (ρ = 1): all particles are adults, so that the
        // search pairs wall particles with each other too.
        let inits = fluid
            .iter()
            .map(|&x| ParticleInit::new(x, vf, 1.0, h))
            .chain(wall.iter().zip(&layer_of).map(|(&x, &(_, v))| ParticleInit::new(x, v, 1.0, h)));
        let mut store = Particles::from_inits(inits)?;
        let mut search = CellList::<D>::new();
        let mut list = NeighbourList::new();
        let n = store.len();
        let mut push = vec![Vector::<D>::zeros(); n];
        let inner = 0.5 * dx;
        let normal = |x: &Vector<D>| shape.normal_within(x, 1e-3 * dx, reach);
        let mut last_shift = 0.0;
        for step in 0..self.steps {
            search.search(&store, kernel.support(), &b, &mut list)?;
            let pos = store.pos();
            let vol = store.mass();
            for (i, g) in push.iter_mut().enumerate() {
                *g = list.of(i).fold(Vector::<D>::zeros(), |acc, j| {
                    let j = j as usize;
                    let d = b.min_image(pos[i] - pos[j]);
                    let r = d.norm();
                    if r > 0.0 {
                        acc + kernel.grad_w(&d, r, h) * vol[j]
                    } else {
                        acc
                    }
                });
            }
            let largest = push.iter().map(|g| g.norm()).fold(0.0, f64::max);
            if largest == 0.0 {
                break;
            }
            let size = self.step * h * (1.0 - 0.9 * step as f64 / self.steps.max(1) as f64);
            let mut shift: f64 = 0.0;
            let fields = store.fields();
            for (i, x) in fields.pos.iter_mut().enumerate() {
                let before = *x;
                let mut y = *x - push[i] * (size / largest);
                let d = shape.distance_within(&y, reach);
                if i < nf && d > -inner {
                    y -= normal(&y) * (d + inner);
                } else if i >= nf {
                    y += normal(&y) * (layer_of[i - nf].0 - d);
                }
                *x = b.wrap(y);
                shift = shift.max(b.min_image(*x - before).norm());
            }
            last_shift = shift / dx;
        }
        let pos = store.pos();
        let sample = |(i, &v): (usize, &f64)| Sample { pos: pos[i], volume: v };
        Ok(Packed {
            fluid: store.mass()[..nf].iter().enumerate().map(sample).collect(),
            wall: store.mass()[nf..]
                .iter()
                .enumerate()
                .map(|(k, v)| sample((k + nf, v)))
                .filter(|s| shape.distance_within(&s.pos, reach) < layers as f64 * dx)
                .collect(),
            last_shift,
        })
    }
}
