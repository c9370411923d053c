//! Post-check of a time scaling between grid points, and grid refinement.
//!
//! Constraints hold at the grid points; between them the sampled trajectory
//! (constant s̈ per interval) is checked against every constraint's rows at
//! the sample (pseudo-jerk, which couples stages, is not re-checked). Where a
//! sample violates a row by more than the tolerance, the midpoint of its
//! interval is inserted and the problem is solved again.
use super::constraint::Constraint;
use super::dynamics::PathDynamics;
use super::error::TimeScalingError;
use super::form::PointRows;
use super::outcome::TimeScalingOutcome;
use super::path::{JointPath, Needs, PathPoint};
use super::prepared::time_scale;
use super::sample::{locate_samples, sample_trajectory, Trajectory};
use super::settings::{SamplingSettings, TimeScalingSettings};

/// Result of [`check_trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Largest relative violation over all samples (≤ 0 when all hold).
    pub max_violation: f64,
    /// Time, s and constraint name of the largest violation.
    pub worst: Option<(f64, f64, String)>,
    /// Grid intervals with a violation beyond the tolerance (sorted).
    pub violating_intervals: Vec<usize>,
    pub samples_checked: usize,
}

/// Check every constraint on the samples of `outcome` at `rate_hz`.
pub fn check_trajectory(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    outcome: &TimeScalingOutcome,
    sampling: &SamplingSettings,
) -> CheckReport {
    let needs = constraints
        .iter()
        .fold(Needs::default(), |n, c| n.or(c.needs()));
    let mut rows = PointRows::default();
    let mut report = CheckReport {
        max_violation: f64::NEG_INFINITY,
        worst: None,
        violating_intervals: Vec::new(),
        samples_checked: 0,
    };
    for l in locate_samples(outcome, sampling.rate_hz) {
        let pt = PathPoint::evaluate(path, dynamics, needs, l.s);
        rows.clear();
        for (ci, c) in constraints.iter().enumerate() {
            c.emit(&pt, ci as u32, &mut rows);
        }
        let (v, who) = rows.worst_violation(l.sdd, l.sd * l.sd);
        report.samples_checked += 1;
        if v > report.max_violation {
            report.max_violation = v;
            let name = who
                .and_then(|(s, _)| constraints.get(s as usize))
                .map_or_else(|| "none".to_string(), |c| c.name().to_string());
            report.worst = Some((l.t, l.s, name));
        }
        if v > sampling.tolerance && report.violating_intervals.last() != Some(&l.k) {
            report.violating_intervals.push(l.k);
        }
    }
    report.violating_intervals.dedup();
    report
}

/// Result of [`time_scale_checked`].
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedScaling {
    pub outcome: TimeScalingOutcome,
    /// Post-check of the final outcome (None unless optimal).
    pub report: Option<CheckReport>,
    /// Trajectory of the final outcome (empty unless optimal).
    pub trajectory: Trajectory,
    /// Number of grid refinements done.
    pub refinements: usize,
}

/// Solve, sample, post-check, and refine the grid where the check fails
/// (at most `sampling.max_refinements` times).
pub fn time_scale_checked(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    grid: &[f64],
    settings: &TimeScalingSettings,
    sampling: &SamplingSettings,
) -> Result<CheckedScaling, TimeScalingError> {
    sampling.validate()?;
    let mut grid = grid.to_vec();
    let mut refinements = 0;
    loop {
        let outcome = time_scale(path, dynamics, constraints, &grid, settings)?;
        if !outcome.is_optimal() {
            let trajectory =
                sample_trajectory(path, dynamics, constraints, &outcome, sampling.rate_hz);
            return Ok(CheckedScaling {
                outcome,
                report: None,
                trajectory,
                refinements,
            });
        }
        let report = check_trajectory(path, dynamics, constraints, &outcome, sampling);
        if report.violating_intervals.is_empty() || refinements >= sampling.max_refinements {
            let trajectory =
                sample_trajectory(path, dynamics, constraints, &outcome, sampling.rate_hz);
            return Ok(CheckedScaling {
                outcome,
                report: Some(report),
                trajectory,
                refinements,
            });
        }
        grid = refine(&grid, &report.violating_intervals);
        refinements += 1;
    }
}

/// Insert the midpoints of the given intervals.
pub(crate) fn refine(grid: &[f64], intervals: &[usize]) -> Vec<f64> {
    let mut out = Vec::with_capacity(grid.len() + intervals.len());
    let mut it = intervals.iter().peekable();
    for k in 0..grid.len() {
        out.push(grid[k]);
        while it.peek().is_some_and(|&&i| i < k) {
            it.next();
        }
        if it.peek() == Some(&&k) && k + 1 < grid.len() {
            out.push(0.5 * (grid[k] + grid[k + 1]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::refine;

    #[test]
    fn refine_inserts_midpoints_of_the_given_intervals_only() {
        let g = [0.0, 1.0, 2.0, 4.0];
        assert_eq!(refine(&g, &[0, 2]), vec![0.0, 0.5, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(refine(&g, &[]), g.to_vec());
    }
}
