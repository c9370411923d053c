//! RRT-Connect settings.

use serde::{Deserialize, Serialize};

/// Settings of [`super::plan`]. The budget is an iteration count only (no wall clock),
/// so the same inputs and seed give the same path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RrtSettings {
    /// -, maximum number of RRT-Connect iterations (one sample each), >= 1.
    pub max_iterations: usize,
    /// rad (Euclidean joint-space norm), longest tree edge, > 0.
    pub step: f64,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// -, random shortcut attempts after a path is found.
    pub shortcut_attempts: usize,
    /// -, corner-cutting smoothing passes after shortcutting.
    pub smoothing_passes: usize,
}

impl Default for RrtSettings {
    fn default() -> Self {
        RrtSettings {
            max_iterations: 20_000,
            step: 0.1,
            seed: 0,
            shortcut_attempts: 200,
            smoothing_passes: 3,
        }
    }
}

/// Why settings are rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RrtSettingsError {
    #[error("rrt settings: max_iterations = {0}: expected an integer >= 1")]
    MaxIterations(usize),
    #[error("rrt settings: step = {0}: expected a finite number > 0 (rad)")]
    Step(f64),
}

impl RrtSettings {
    /// The scene's `[planner]` budget, step and seed, with the default post-processing.
    pub fn from_scene(p: &popup_model::scene::PlannerSettings) -> Self {
        RrtSettings {
            max_iterations: p.max_iterations,
            step: p.rrt_step,
            seed: p.seed,
            ..RrtSettings::default()
        }
    }

    /// Check every value.
    pub fn validate(&self) -> Result<(), RrtSettingsError> {
        if self.max_iterations < 1 {
            return Err(RrtSettingsError::MaxIterations(self.max_iterations));
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(RrtSettingsError::Step(self.step));
        }
        Ok(())
    }
}
