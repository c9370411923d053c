//! `[planner]`: planner settings.

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// Time-scaling solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverName {
    /// Convex second-order-cone program (Verscheure et al. 2009), Clarabel.
    #[default]
    Socp,
    /// Reachability analysis (TOPP-RA, Pham & Pham 2018).
    Ra,
}

/// `[planner]`. Every field has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSettings {
    /// -, number of grid points of the time-scaling path discretisation, >= 2.
    #[serde(default = "default_grid")]
    pub grid: usize,
    /// Time-scaling solver.
    #[serde(default)]
    pub solver: SolverName,
    /// Hz, sample rate of the output trajectory, > 0.
    #[serde(default = "default_rate")]
    pub rate: f64,
    /// m, minimal distance kept between robot and bodies (and between robot links), >= 0.
    #[serde(default = "default_clearance")]
    pub clearance: f64,
    /// Seed of the sampling planner (same seed -> same plan).
    #[serde(default)]
    pub seed: u64,
    /// -, iteration budget of the sampling planner, >= 1.
    #[serde(default = "default_iterations")]
    pub max_iterations: usize,
    /// rad, RRT extension step in joint space (max-norm), > 0.
    #[serde(default = "default_step")]
    pub rrt_step: f64,
}

fn default_grid() -> usize {
    200
}
fn default_rate() -> f64 {
    100.0
}
fn default_clearance() -> f64 {
    0.02
}
fn default_iterations() -> usize {
    20_000
}
fn default_step() -> f64 {
    0.1
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            grid: default_grid(),
            solver: SolverName::default(),
            rate: default_rate(),
            clearance: default_clearance(),
            seed: 0,
            max_iterations: default_iterations(),
            rrt_step: default_step(),
        }
    }
}

impl PlannerSettings {
    /// Check every value; issues name keys under `planner.`.
    pub fn validate(&self, c: &mut Checker) {
        if self.grid < 2 {
            c.fail("planner.grid", self.grid, "an integer >= 2");
        } else if self.grid > 1_000_000 {
            c.fail("planner.grid", self.grid, "an integer <= 1000000");
        }
        c.positive_within("planner.rate", self.rate, 0.0, 1e6, "Hz");
        c.non_negative("planner.clearance", self.clearance, "m");
        if self.max_iterations < 1 {
            c.fail(
                "planner.max_iterations",
                self.max_iterations,
                "an integer >= 1",
            );
        }
        c.positive("planner.rrt_step", self.rrt_step, "rad");
    }
}
