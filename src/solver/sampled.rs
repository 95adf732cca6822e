//! Long runs sampled at even intervals that write checkpoints as they go and can go on from
//! one: [`Simulation::run_sampled`].

use std::path::PathBuf;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SphError};
use crate::kernel::Kernel;
use crate::Simulation;

/// Where a sampled run writes its checkpoints and how often, and where it goes on from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Resume {
    /// File to write the run's state to (overwritten each time).
    pub path: Option<PathBuf>,
    /// Samples between checkpoints (at least 1 when `path` is set; the last sample always
    /// writes one).
    pub every: usize,
    /// Checkpoint to go on from.
    pub restart: Option<PathBuf>,
    /// What shapes the run beyond the simulation's own set-up (its sampling, its outputs): a
    /// restart from a checkpoint written with another key is refused.
    pub key: String,
}

/// A sampled run's own state in its checkpoints, as read back.
#[derive(Deserialize)]
struct Progress<S> {
    key: String,
    done: usize,
    state: S,
}

/// [`Progress`] as written: borrowed, encoded exactly as the owned form.
#[derive(Serialize)]
struct ProgressRef<'a, S> {
    key: &'a str,
    done: usize,
    state: &'a S,
}

impl<const D: usize, K: Kernel<D>> Simulation<D, K> {
    /// Runs to `samples · every` in `samples` intervals of `every`, calling `on_sample(sim, k,
    /// state)` after the `k`-th (from 1). With `resume.path`, every `resume.every` samples and
    /// after the last the simulation, `state` and the count of samples done are written there;
    /// with `resume.restart`, the run goes on from such a file (restored into this simulation,
    /// which must be built as the one that wrote it) and ends bitwise as if it had never
    /// stopped, `state` included.
    ///
    /// Refused with [`SphError::Checkpoint`] for a checkpoint written under another key or for
    /// more samples than asked, and with [`SphError::InvalidParameter`] for `every` not finite
    /// and > 0 or `resume.every = 0` with a path.
    pub fn run_sampled<S: Serialize + DeserializeOwned>(
        &mut self,
        every: f64,
        samples: usize,
        resume: &Resume,
        state: &mut S,
        mut on_sample: impl FnMut(&Self, usize, &mut S) -> Result<()>,
    ) -> Result<()> {
        crate::error::check_positive("sample interval", every)?;
        if resume.path.is_some() && resume.every == 0 {
            return Err(SphError::param("samples between checkpoints", 0.0, "must be at least 1"));
        }
        let mut done = 0;
        if let Some(path) = &resume.restart {
            let p: Progress<S> = self.restore_checkpoint(path)?;
            let refuse = |reason: String| SphError::Checkpoint { path: path.display().to_string(), reason };
            if p.key != resume.key {
                return Err(refuse(format!(
                    "written by a run with other settings:\n  checkpoint {}\n  here       {}",
                    p.key, resume.key
                )));
            }
            if p.done > samples {
                return Err(refuse(format!("{} samples done, more than the {samples} of this run", p.done)));
            }
            (done, *state) = (p.done, p.state);
        }
        for k in done + 1..=samples {
            self.run_until(k as f64 * every)?;
            on_sample(self, k, state)?;
            if let Some(path) = &resume.path {
                if k % resume.every == 0 || k == samples {
                    self.write_checkpoint(path, &ProgressRef { key: &resume.key, done: k, state: &*state })?;
                }
            }
        }
        Ok(())
    }
}
