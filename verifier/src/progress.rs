//! Progress of running replays, for a caller that shows it (the CLI's bar
//! or periodic line). A [`Job`](crate::replay::Job) given a
//! [`ProgressSlot`] reports its simulated time as it runs; step doubling's
//! runs (h and 2h, then h/2 …) report under the job's label with their step
//! scale, and the finest run, the slowest, is the job's progress.

use std::sync::{Arc, Mutex};

/// One replay as it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunProgress {
    /// The job's label (e.g. the defect set).
    pub label: String,
    /// The step scale of this run (1 = the chosen step, 2 = its double, 0.5 …).
    pub step_scale: f64,
    /// s simulated so far, of `total`.
    pub simulated: f64,
    pub total: f64,
}

/// Progress of every run, shared between the runs and the display.
#[derive(Debug, Default)]
pub struct Progress {
    runs: Mutex<Vec<RunProgress>>,
}

/// Where one job reports: the shared [`Progress`] and the job's label.
#[derive(Debug, Clone)]
pub struct ProgressSlot {
    pub sink: Arc<Progress>,
    pub label: String,
}

impl Progress {
    pub fn new() -> Arc<Progress> {
        Arc::new(Progress::default())
    }

    /// Registers a run; the index it returns is passed to [`Progress::update`].
    pub fn start(&self, label: &str, step_scale: f64, total: f64) -> usize {
        let mut runs = self.runs.lock().unwrap_or_else(|e| e.into_inner());
        runs.push(RunProgress {
            label: label.to_string(),
            step_scale,
            simulated: 0.0,
            total,
        });
        runs.len() - 1
    }

    /// Records `simulated` seconds for run `index`.
    pub fn update(&self, index: usize, simulated: f64) {
        let mut runs = self.runs.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(r) = runs.get_mut(index) {
            r.simulated = simulated;
        }
    }

    /// Every run so far.
    pub fn snapshot(&self) -> Vec<RunProgress> {
        self.runs.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Fraction done in [0, 1]: per label the finest run's simulated share
    /// (a refinement starts a finer run, so the figure can step back),
    /// averaged over the labels; with the finest step scale over all runs.
    /// `None` before any run started.
    pub fn fraction(&self) -> Option<(f64, f64)> {
        let runs = self.snapshot();
        let mut labels: Vec<&str> = runs.iter().map(|r| r.label.as_str()).collect();
        labels.sort_unstable();
        labels.dedup();
        if labels.is_empty() {
            return None;
        }
        let mut sum = 0.0;
        let mut finest = f64::INFINITY;
        for l in &labels {
            let run = runs
                .iter()
                .filter(|r| r.label == *l)
                .min_by(|a, b| a.step_scale.total_cmp(&b.step_scale))?;
            finest = finest.min(run.step_scale);
            sum += if run.total > 0.0 {
                (run.simulated / run.total).clamp(0.0, 1.0)
            } else {
                1.0
            };
        }
        Some((sum / labels.len() as f64, finest))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_finest_run_of_each_job_is_its_progress() {
        let p = Progress::new();
        assert_eq!(p.fraction(), None);
        let fine = p.start("nominal", 1.0, 10.0);
        let coarse = p.start("nominal", 2.0, 10.0);
        p.update(fine, 2.0);
        p.update(coarse, 8.0);
        assert_eq!(p.fraction(), Some((0.2, 1.0)));
        let other = p.start("defect", 1.0, 20.0);
        p.update(other, 20.0);
        assert_eq!(p.fraction(), Some((0.6, 1.0)));
        // A refinement restarts the job at half the step.
        let _finer = p.start("nominal", 0.5, 10.0);
        assert_eq!(p.fraction(), Some((0.5, 0.5)));
    }
}
