use kiddo::{ImmutableKdTree, SquaredEuclidean};

use super::{check_box, for_each_index, stores_pair, within_support, NeighbourList, NeighbourSearch};
use crate::boundary::PeriodicBox;
use crate::error::{Result, SphError};
use crate::particles::Particles;

/// Neighbour search on a k-d tree (kiddo's `ImmutableKdTree`, rebuilt every search because
/// incremental insertion fails on lattice inputs).
///
/// kiddo's own periodic mode wraps every axis at once, so periodic images are handled here: a
/// particle within the interaction radius of a periodic face is also queried shifted by one box
/// length, and the hits are filtered with the minimum-image pair rule.
#[derive(Debug, Clone, Default)]
pub struct KdTreeSearch {
    slots: Vec<usize>,
}

impl KdTreeSearch {
    /// A new k-d tree search.
    pub fn new() -> Self {
        Self::default()
    }
}

impl<const D: usize> NeighbourSearch<D> for KdTreeSearch {
    fn name(&self) -> &str {
        "kd-tree"
    }

    fn search(
        &mut self,
        particles: &Particles<D>,
        support: f64,
        periodic: &PeriodicBox<D>,
        out: &mut NeighbourList,
    ) -> Result<()> {
        let rc = support * particles.max_h();
        check_box(periodic, rc)?;
        self.slots.clear();
        self.slots.extend(particles.alive_indices());
        if self.slots.is_empty() {
            out.build(particles.len(), particles.generation(), |_, _| {});
            return Ok(());
        }
        let pos = particles.pos();
        let points: Vec<[f64; D]> = self.slots.iter().map(|&i| std::array::from_fn(|k| pos[i][k])).collect();
        let tree: ImmutableKdTree<f64, D> = ImmutableKdTree::new_from_slice(&points)
            .map_err(|e| SphError::param("kd-tree", points.len() as f64, format!("{e:?}")))?;
        let (h, alive, status) = (particles.h(), particles.alive(), particles.status());
        let slots = &self.slots;
        let r2 = rc * rc;
        out.build(particles.len(), particles.generation(), |i, list| {
            if !alive[i] {
                return;
            }
            // Shifts per axis: none, plus one box length towards the far face when near a face.
            let shifts: [([f64; 2], usize); D] = std::array::from_fn(|k| {
                if periodic.axes[k] {
                    let l = periodic.length(k);
                    if pos[i][k] - periodic.min[k] < rc {
                        ([0.0, l], 2)
                    } else if periodic.max[k] - pos[i][k] < rc {
                        ([0.0, -l], 2)
                    } else {
                        ([0.0, 0.0], 1)
                    }
                } else {
                    ([0.0, 0.0], 1)
                }
            });
            for_each_index::<D>(std::array::from_fn(|k| shifts[k].1), |idx| {
                let q: [f64; D] = std::array::from_fn(|k| pos[i][k] + shifts[k].0[idx[k]]);
                for hit in tree.query(&q).within::<SquaredEuclidean<f64>>(r2).unsorted().execute() {
                    let j = slots[hit.item as usize];
                    if j != i && stores_pair(status[i], status[j]) {
                        let d2 = periodic.min_image(pos[i] - pos[j]).norm_squared();
                        if within_support(d2, h[i], h[j], support) {
                            list.push(j as u32);
                        }
                    }
                }
            });
            list.sort_unstable();
            list.dedup();
        });
        Ok(())
    }
}
