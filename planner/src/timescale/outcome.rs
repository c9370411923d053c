//! Result of a time scaling: an outcome, never a crash.
use serde::{Deserialize, Serialize};

use super::settings::Solver;

/// How the time scaling ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Status {
    /// A (time-optimal) scaling was found.
    Optimal,
    /// No scaling satisfies the constraints; the first stage found infeasible,
    /// its path parameter, the constraint's name and the numbers.
    Infeasible {
        stage: usize,
        s: f64,
        constraint: String,
        detail: String,
    },
    /// The convex solver did not finish.
    SolverFailure { clarabel_status: String },
}

/// Time scaling on a grid. `sd[k]` = ṡ at `grid[k]`; `sdd[k]` = s̈ on the
/// interval [grid[k], grid[k+1]] (constant there), so `sdd.len() = grid.len() − 1`.
/// `sd` and `sdd` are empty unless the status is `Optimal`; `duration` is then
/// Σ 2Δs_k/(ṡ_k + ṡ_{k+1}), else NaN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeScalingOutcome {
    pub status: Status,
    pub grid: Vec<f64>,
    pub sd: Vec<f64>,
    pub sdd: Vec<f64>,
    pub duration: f64,
    /// Things the caller should know (e.g. a constraint the solver ignores,
    /// reduced solver accuracy, a post-check that failed).
    pub warnings: Vec<String>,
    /// The convex solver stopped at reduced accuracy (Clarabel
    /// `AlmostSolved`): the scaling is usable but not certified optimal.
    #[serde(default)]
    pub reduced_accuracy: bool,
    /// The solver whose answer this is, where [`Solver::Auto`] chose it
    /// (`ra` or `socp`); None for the other solvers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver_used: Option<Solver>,
}

impl TimeScalingOutcome {
    /// Whether the status is `Optimal`.
    pub fn is_optimal(&self) -> bool {
        matches!(self.status, Status::Optimal)
    }

    pub(crate) fn failed(status: Status, grid: Vec<f64>, warnings: Vec<String>) -> Self {
        Self {
            status,
            grid,
            sd: Vec::new(),
            sdd: Vec::new(),
            duration: f64::NAN,
            warnings,
            reduced_accuracy: false,
            solver_used: None,
        }
    }
}

/// Duration Σ 2Δs_k/(√b_k + √b_{k+1}) of a profile b on a grid (exact for
/// constant s̈ on each interval). +∞ if ṡ is zero at both ends of an interval.
pub fn duration_of(grid: &[f64], b: &[f64]) -> f64 {
    grid.windows(2)
        .zip(b.windows(2))
        .map(|(g, b)| 2.0 * (g[1] - g[0]) / (b[0].max(0.0).sqrt() + b[1].max(0.0).sqrt()))
        .sum()
}
