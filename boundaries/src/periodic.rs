use sphkit::{Boundary, LifeStatus, Particles, PeriodicBox, Result, SphError, Vector};

/// Periodic boundary along chosen axes of the box `[min, max)`.
///
/// The engine wraps positions and uses minimum-image separations on the declared axes; this
/// strategy declares them and checks the set-up: the box must be at least two interaction radii
/// long on each periodic axis, every particle must start inside it, and the cross-sections at the
/// two ends of each periodic axis must match (every particle within one interaction radius of
/// one face has a counterpart of the same kind, wall or not, within half a smoothing length of
/// its transverse position near the other), since a periodic boundary connects inlet to outlet.
#[derive(Debug, Clone, PartialEq)]
pub struct Periodic<const D: usize> {
    bx: PeriodicBox<D>,
}

impl<const D: usize> Periodic<D> {
    /// Periodic along the axes flagged in `axes`, with extent `[min[k], max[k])` on each.
    pub fn new(min: Vector<D>, max: Vector<D>, axes: [bool; D]) -> Result<Self> {
        if !axes.iter().any(|&a| a) {
            return Err(SphError::IncompatibleBoundary {
                boundary: "periodic".into(),
                reason: "no axis is periodic".into(),
            });
        }
        for k in 0..D {
            if axes[k] {
                let l = max[k] - min[k];
                if !(min[k].is_finite() && max[k].is_finite()) || l <= 0.0 {
                    return Err(SphError::param(
                        format!("periodic box length along axis {k}"),
                        l,
                        "must be finite and > 0",
                    ));
                }
            }
        }
        Ok(Self { bx: PeriodicBox { min, max, axes } })
    }

    /// Periodic along every axis.
    pub fn all(min: Vector<D>, max: Vector<D>) -> Result<Self> {
        Self::new(min, max, [true; D])
    }

    /// Periodic along one axis only.
    pub fn along(axis: usize, min: f64, max: f64) -> Result<Self> {
        if axis >= D {
            return Err(SphError::param("periodic axis", axis as f64, format!("must be < D = {D}")));
        }
        let mut lo = Vector::<D>::zeros();
        let mut hi = Vector::<D>::zeros();
        lo[axis] = min;
        hi[axis] = max;
        let mut axes = [false; D];
        axes[axis] = true;
        Self::new(lo, hi, axes)
    }

    /// The periodic box.
    pub fn periodic_box(&self) -> &PeriodicBox<D> {
        &self.bx
    }
}

impl<const D: usize> Periodic<D> {
    fn check_cross_sections(&self, particles: &Particles<D>, k: usize, rc: f64) -> Result<()> {
        if D == 1 {
            return Ok(());
        }
        let (pos, status) = (particles.pos(), particles.status());
        // Half a smoothing length: a lattice matches to rounding, a packed pipe (its particles
        // wherever the packing left them, one spacing apart) within it.
        let tol = 0.5 * particles.alive_indices().map(|i| particles.h()[i]).fold(f64::INFINITY, f64::min);
        // Transverse coordinates (on the non-wrapping axes only) and wall-ness of the particles
        // near one face, sorted by their first transverse coordinate.
        let section = |near_min: bool| -> Vec<(Vec<f64>, bool, usize)> {
            let mut v: Vec<(Vec<f64>, bool, usize)> = particles
                .alive_indices()
                .filter(|&i| !status[i].is_marker())
                .filter(|&i| if near_min { pos[i][k] < self.bx.min[k] + rc } else { pos[i][k] >= self.bx.max[k] - rc })
                .map(|i| {
                    let t = (0..D).filter(|&a| a != k).map(|a| pos[i][a]).collect();
                    (t, status[i] == LifeStatus::Wall, i)
                })
                .collect();
            v.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]));
            v
        };
        let (lo, hi) = (section(true), section(false));
        for (from, to, face) in [(&lo, &hi, "lower"), (&hi, &lo, "upper")] {
            for (t, wall, i) in from.iter() {
                let start = to.partition_point(|c| c.0[0] < t[0] - tol);
                let found = to[start..]
                    .iter()
                    .take_while(|c| c.0[0] <= t[0] + tol)
                    .any(|c| c.1 == *wall && c.0.iter().zip(t).all(|(a, b)| (a - b).abs() <= tol));
                if !found {
                    return Err(SphError::IncompatibleBoundary {
                        boundary: "periodic".into(),
                        reason: format!(
                            "the cross-sections at the two ends of periodic axis {k} differ: {} particle {i} at {:?} near the {face} face has no counterpart at the other end (inlet and outlet must have the same cross-section)",
                            if *wall { "wall" } else { "fluid" },
                            pos[*i].as_slice()
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}

impl<const D: usize> Boundary<D> for Periodic<D> {
    fn name(&self) -> &str {
        "periodic"
    }

    fn periodic(&self) -> Option<PeriodicBox<D>> {
        Some(self.bx)
    }

    fn validate(&self, particles: &Particles<D>, support: f64) -> Result<()> {
        let rc = support * particles.max_h();
        for k in 0..D {
            if self.bx.axes[k] && self.bx.length(k) < 2.0 * rc {
                return Err(SphError::IncompatibleBoundary {
                    boundary: "periodic".into(),
                    reason: format!(
                        "box length {} along axis {k} is below twice the interaction radius {rc}",
                        self.bx.length(k)
                    ),
                });
            }
        }
        for i in particles.alive_indices() {
            let x = particles.pos()[i];
            for k in 0..D {
                if self.bx.axes[k] && !(x[k] >= self.bx.min[k] && x[k] < self.bx.max[k]) {
                    return Err(SphError::OutsidePeriodicBox {
                        index: i,
                        position: x.as_slice().to_vec(),
                        axis: k,
                        min: self.bx.min[k],
                        max: self.bx.max[k],
                    });
                }
            }
        }
        for k in 0..D {
            if self.bx.axes[k] {
                self.check_cross_sections(particles, k, rc)?;
            }
        }
        Ok(())
    }
}
