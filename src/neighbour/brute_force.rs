use rayon::prelude::*;

use super::{check_box, within_support, NeighbourList, NeighbourSearch};
use crate::boundary::PeriodicBox;
use crate::error::Result;
use crate::particles::Particles;

/// Direct O(N²) search: every pair is tested. The reference the other methods are tested against.
#[derive(Debug, Clone, Default)]
pub struct BruteForce;

impl<const D: usize> NeighbourSearch<D> for BruteForce {
    fn name(&self) -> &str {
        "brute-force"
    }

    fn search(
        &mut self,
        particles: &Particles<D>,
        support: f64,
        periodic: &PeriodicBox<D>,
        out: &mut NeighbourList,
    ) -> Result<()> {
        check_box(periodic, support * particles.max_h())?;
        let (pos, h, alive) = (particles.pos(), particles.h(), particles.alive());
        let lists = out.prepare(particles.len(), particles.generation());
        lists.par_iter_mut().enumerate().for_each(|(i, list)| {
            if !alive[i] {
                return;
            }
            for j in 0..pos.len() {
                if j != i && alive[j] {
                    let r2 = periodic.min_image(pos[i] - pos[j]).norm_squared();
                    if within_support(r2, h[i], h[j], support) {
                        list.push(j as u32);
                    }
                }
            }
        });
        Ok(())
    }
}
