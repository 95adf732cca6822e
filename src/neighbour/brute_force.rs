use super::{check_box, stores_pair, within_support, NeighbourList, NeighbourSearch};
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
        let (pos, h, alive, status) = (particles.pos(), particles.h(), particles.alive(), particles.status());
        out.build(particles.len(), particles.generation(), |i, list| {
            if !alive[i] {
                return;
            }
            for j in 0..pos.len() {
                if j != i && alive[j] && stores_pair(status[i], status[j]) {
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
