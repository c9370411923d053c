//! `[planner]`: planner settings.

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// Largest `planner.grid`: 20 000 points (the lab scene plans in ~9 s with it;
/// 1e5 took more than 20 s, 1e6 ran out of a 3 GiB address space).
pub const MAX_SCENE_GRID: usize = 20_000;
/// Largest `planner.max_iterations` of the RRT: 1e6.
pub const MAX_RRT_ITERATIONS: usize = 1_000_000;

/// Time-scaling solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverName {
    /// Convex second-order-cone program (Verscheure et al. 2009), Clarabel.
    Socp,
    /// Reachability analysis (TOPP-RA, Pham & Pham 2018).
    Ra,
    /// Reachability analysis, and the convex program only where its
    /// duration is more than 1e-6 relative above the lower bound on every
    /// feasible duration, or with pseudo-jerk (popup-planner's
    /// `Solver::Auto`); the default.
    #[default]
    Auto,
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
        if !(2..=MAX_SCENE_GRID).contains(&self.grid) {
            c.fail(
                "planner.grid",
                self.grid,
                format!("an integer in [2, {MAX_SCENE_GRID}]"),
            );
        }
        c.positive_within("planner.rate", self.rate, 0.0, 1e6, "Hz");
        c.within("planner.clearance", self.clearance, 0.0, 10.0, "m");
        if !(1..=MAX_RRT_ITERATIONS).contains(&self.max_iterations) {
            c.fail(
                "planner.max_iterations",
                self.max_iterations,
                format!("an integer in [1, {MAX_RRT_ITERATIONS}]"),
            );
        }
        c.positive_within("planner.rrt_step", self.rrt_step, 1e-4, 10.0, "rad");
    }
}
