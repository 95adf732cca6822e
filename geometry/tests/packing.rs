//! Packing against the lattice it starts from, in a disc (2D, 20 across) and a periodic pipe
//! (3D, 10 across): the packed wall's first layer lies half a spacing outside the surface
//! (the packing holds each layer on its offset surface; the lattice's staircase is up to
//! 0.48 dx off), with no gap along it (every point of the surface within 0.85 dx of one), and the
//! summation density of the packed fluid, `Σ_j m_j W_ij` over fluid and wall, stays uniform to
//! about 1 %. (The lattice's is uniform exactly, fluid and wall together being the whole
//! lattice; what it gets wrong is where the wall is.)

use std::f64::consts::PI;

use sphkit::{Kernel, PeriodicBox, Vector};
use sphkit_geometry::{fill, wall_shell, Ball, Packed, Packing, Resolution, Sample, Shape, TaperedTube};
use sphkit_kernels::QuinticSpline;

/// Relative spread of the summation density over the fluid: (standard deviation, largest
/// deviation), each over the mean, and the mean over ρ0 = 1.
fn density<const D: usize>(fluid: &[Sample<D>], wall: &[Sample<D>], h: f64, b: &PeriodicBox<D>) -> (f64, f64, f64)
where
    QuinticSpline: Kernel<D>,
{
    let rho: Vec<f64> = fluid
        .iter()
        .map(|s| {
            fluid
                .iter()
                .chain(wall)
                .map(|t| t.volume * QuinticSpline.w(b.min_image(s.pos - t.pos).norm(), h))
                .sum::<f64>()
        })
        .collect();
    let n = rho.len() as f64;
    let mean = rho.iter().sum::<f64>() / n;
    let sd = (rho.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n).sqrt();
    let worst = rho.iter().map(|r| (r - mean).abs()).fold(0.0, f64::max);
    (sd / mean, worst / mean, mean)
}

/// The first wall layer (closer than one spacing to the surface): the largest distance of
/// its particles from `dx/2` outside the surface, and the widest gap along the surface (the
/// largest distance from a surface point to the nearest of them), both in spacings.
fn first_layer<const D: usize>(shape: &dyn Shape<D>, wall: &[Sample<D>], surface: &[Vector<D>], dx: f64) -> (f64, f64) {
    let layer: Vec<Vector<D>> = wall.iter().map(|s| s.pos).filter(|x| shape.signed_distance(x) < dx).collect();
    let off = layer.iter().map(|x| (shape.signed_distance(x) - 0.5 * dx).abs()).fold(0.0, f64::max);
    let gap =
        surface.iter().map(|p| layer.iter().map(|x| (x - p).norm()).fold(f64::INFINITY, f64::min)).fold(0.0, f64::max);
    (off / dx, gap / dx)
}

/// The packed set against the bounds of this test (and the lattice's figures, printed beside).
fn check(label: &str, density: (f64, f64, f64), layer: (f64, f64), lattice: (f64, f64)) {
    let ((sd, worst, mean), (off, gap)) = (density, layer);
    // Uniform to about 1 %: spread under 1 %, no particle 2 % off the mean, the mean within 2 %
    // of ρ0 (the volumes are shares of the region's volume, not dx^D).
    assert!(
        sd < 0.01 && worst < 0.02 && (mean - 1.0).abs() < 0.02,
        "{label}: density sd {sd}, worst {worst}, mean {mean}"
    );
    // The first wall layer within 0.15 dx of half a spacing outside the surface (the lattice's
    // staircase: up to half a spacing), and no point of the surface farther than 0.85 dx from
    // it (a flat layer at dx/2 with spacing dx: 0.71 dx).
    assert!(off < 0.15 && gap < 0.85, "{label}: first wall layer {off} dx off, gap {gap} dx");
    assert!(lattice.0 > 2.0 * off, "{label}: the lattice's layer is {} dx off, the packed {off}", lattice.0);
}

/// Measures the packed set and the lattice it started from, prints both, and checks the packed
/// one ([`check`]).
#[allow(clippy::too_many_arguments)] // the two sets, their shape and where to measure
fn compare<const D: usize>(
    label: &str,
    shape: &dyn Shape<D>,
    packed: &Packed<D>,
    lattice: (&[Sample<D>], &[Sample<D>]),
    surface: &[Vector<D>],
    dx: f64,
    b: &PeriodicBox<D>,
) where
    QuinticSpline: Kernel<D>,
{
    let (lf, lw) = lattice;
    let (l_sd, l_worst, l_mean) = density(lf, lw, dx, b);
    let (p_sd, p_worst, p_mean) = density(&packed.fluid, &packed.wall, dx, b);
    let (l_off, l_gap) = first_layer(shape, lw, surface, dx);
    let (p_off, p_gap) = first_layer(shape, &packed.wall, surface, dx);
    eprintln!("{label} lattice: density sd {l_sd:.4} worst {l_worst:.4} mean {l_mean:.4}; wall layer off {l_off:.3} dx, gap {l_gap:.3} dx");
    eprintln!("{label} packed:  density sd {p_sd:.4} worst {p_worst:.4} mean {p_mean:.4}; wall layer off {p_off:.3} dx, gap {p_gap:.3} dx; last shift {:.4} dx", packed.last_shift);
    check(label, (p_sd, p_worst, p_mean), (p_off, p_gap), (l_off, l_gap));
}

#[test]
fn a_packed_disc_fits_its_circle_and_has_a_uniform_density() {
    let (radius, dx) = (0.5, 0.05);
    let disc = Ball::new(Vector::<2>::zeros(), radius).unwrap();
    let res = Resolution::<2>::new(dx, dx, 1.0).unwrap();
    let none = PeriodicBox::none();
    let packed = Packing::default().pack(&disc, &res, &QuinticSpline).unwrap();
    let surface: Vec<Vector<2>> = (0..720)
        .map(|k| Vector::<2>::new((k as f64 * PI / 360.0).cos(), (k as f64 * PI / 360.0).sin()) * radius)
        .collect();
    let lattice = |f: Vec<Vector<2>>| f.into_iter().map(|pos| Sample { pos, volume: dx * dx }).collect::<Vec<_>>();
    let (lf, lw) = (
        lattice(fill(&disc, Vector::<2>::zeros(), dx).unwrap()),
        lattice(wall_shell(&disc, Vector::<2>::zeros(), dx, 3).unwrap()),
    );
    compare("disc", &disc, &packed, (&lf, &lw), &surface, dx, &none);
    assert_eq!(packed.fluid.len(), lf.len());
    assert!(packed.fluid.iter().all(|s| disc.signed_distance(&s.pos) <= -0.5 * dx + 1e-9));
    assert!(packed.wall.iter().all(|s| (0.5 * dx - 1e-9..2.5 * dx + 1e-9).contains(&disc.signed_distance(&s.pos))));
    // The shares of the volume: the disc's area, and the band's.
    let area: f64 = packed.fluid.iter().map(|s| s.volume).sum();
    assert!((area / (PI * radius * radius) - 1.0).abs() < 0.005, "{area}");
}

#[test]
fn a_packed_periodic_pipe_fits_its_cylinder_and_has_a_uniform_density() {
    let (radius, dx) = (0.5, 0.1);
    let length = 8.0 * dx;
    // A tube longer than the periodic box, so that its round ends lie outside it.
    let axis = Vector::<3>::new(1.0, 0.0, 0.0);
    let tube = TaperedTube::new(-axis, axis * (length + 1.0), radius, radius).unwrap();
    let periodic =
        PeriodicBox { min: Vector::<3>::zeros(), max: Vector::<3>::new(length, 9.0, 9.0), axes: [true, false, false] };
    let res = Resolution::<3>::new(dx, dx, 1.0).unwrap();
    let packed = Packing { periodic, ..Packing::default() }.pack(&tube, &res, &QuinticSpline).unwrap();
    let surface: Vec<Vector<3>> = (0..8)
        .flat_map(|i| (0..180).map(move |k| (i, k)))
        .map(|(i, k)| {
            let phi = k as f64 * PI / 90.0;
            Vector::<3>::new((i as f64 + 0.5) * dx, radius * phi.cos(), radius * phi.sin())
        })
        .collect();
    let in_box = |x: &Vector<3>| x[0] >= 0.0 && x[0] < length;
    let lattice = |f: Vec<Vector<3>>| {
        f.into_iter().filter(|x| in_box(x)).map(|pos| Sample { pos, volume: dx.powi(3) }).collect::<Vec<_>>()
    };
    let (lf, lw) = (
        lattice(fill(&tube, Vector::<3>::zeros(), dx).unwrap()),
        lattice(wall_shell(&tube, Vector::<3>::zeros(), dx, 3).unwrap()),
    );
    compare("pipe", &tube, &packed, (&lf, &lw), &surface, dx, &periodic);
    assert_eq!(packed.fluid.len(), lf.len());
    assert!(packed.fluid.iter().chain(&packed.wall).all(|s| in_box(&s.pos)));
}
