//! Post-check of a time scaling between grid points, and grid refinement.
//!
//! Constraints hold at the grid points; between them the sampled trajectory
//! (constant s̈ per interval) is checked against every constraint's rows at
//! the sample (pseudo-jerk, which couples stages, is not re-checked). Where a
//! sample violates a row by more than the tolerance, the midpoint of its
//! interval is inserted and the problem is solved again.
use super::constraint::Constraint;
use super::dynamics::PathDynamics;
use super::emit::{emit_rows, validate_constraints, Emitter};
use super::error::TimeScalingError;
use super::form::PointRows;
use super::outcome::{Status, TimeScalingOutcome};
use super::path::{JointPath, Needs, PathPoint};
use super::prepared::{names_and_jerk, PreparedProblem};
use super::sample::{
    locate_samples, sample_at, sample_needs, sample_trajectory, Located, Trajectory,
};
use super::settings::{SamplingSettings, TimeScalingSettings, MAX_GRID_POINTS};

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

/// Check every constraint on the samples of `outcome` at `sampling.rate_hz`.
///
/// Errors (no panic) for invalid sampling settings, constraints that do not
/// fit the path (e.g. a limit vector longer than the joint count), an outcome
/// whose ṡ/s̈ do not match its grid, or too many samples.
pub fn check_trajectory(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    outcome: &TimeScalingOutcome,
    sampling: &SamplingSettings,
) -> Result<CheckReport, TimeScalingError> {
    sampling.validate()?;
    let needs: Needs = validate_constraints(
        path,
        dynamics,
        constraints,
        outcome.grid.first().copied().unwrap_or(0.0),
    )?;
    let mut check = Checker::new(constraints, sampling.tolerance);
    for l in locate_samples(outcome, sampling.rate_hz)? {
        check.sample(&PathPoint::evaluate(path, dynamics, needs, l.s), &l);
    }
    Ok(check.finish())
}

/// [`check_trajectory`] and [`sample_trajectory`] at `sampling.rate_hz` in
/// one pass over the samples: each path point (dynamics and EE) is
/// evaluated once for both.
fn check_and_sample(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    outcome: &TimeScalingOutcome,
    sampling: &SamplingSettings,
) -> Result<(CheckReport, Trajectory), TimeScalingError> {
    sampling.validate()?;
    let checked: Needs = validate_constraints(
        path,
        dynamics,
        constraints,
        outcome.grid.first().copied().unwrap_or(0.0),
    )?;
    let sampled = sample_needs(dynamics);
    let needs = Needs {
        loads: checked.loads || sampled.loads,
        ee: checked.ee || sampled.ee,
    };
    let limits = constraints.iter().find_map(|c| c.section_limits());
    let mut check = Checker::new(constraints, sampling.tolerance);
    let located = locate_samples(outcome, sampling.rate_hz)?;
    let mut samples = Vec::with_capacity(located.len());
    for l in located {
        let pt = PathPoint::evaluate(path, dynamics, needs, l.s);
        check.sample(&pt, &l);
        samples.push(sample_at(&pt, &l, limits));
    }
    Ok((
        check.finish(),
        Trajectory {
            rate_hz: sampling.rate_hz,
            duration: outcome.duration,
            samples,
        },
    ))
}

/// The post-check's running state: each sample's worst violation.
struct Checker<'c> {
    constraints: &'c [Box<dyn Constraint>],
    tolerance: f64,
    rows: PointRows,
    report: CheckReport,
}

impl<'c> Checker<'c> {
    fn new(constraints: &'c [Box<dyn Constraint>], tolerance: f64) -> Self {
        Self {
            constraints,
            tolerance,
            rows: PointRows::default(),
            report: CheckReport {
                max_violation: f64::NEG_INFINITY,
                worst: None,
                violating_intervals: Vec::new(),
                samples_checked: 0,
            },
        }
    }

    fn sample(&mut self, pt: &PathPoint, l: &Located) {
        self.rows.clear();
        for (ci, c) in self.constraints.iter().enumerate() {
            c.emit(pt, ci as u32, &mut self.rows);
        }
        let (v, who) = self.rows.worst_violation(l.sdd, l.sd * l.sd);
        let report = &mut self.report;
        report.samples_checked += 1;
        if v > report.max_violation {
            report.max_violation = v;
            let name = who
                .and_then(|(s, _)| self.constraints.get(s as usize))
                .map_or_else(|| "none".to_string(), |c| c.name().to_string());
            report.worst = Some((l.t, l.s, name));
        }
        if v > self.tolerance && report.violating_intervals.last() != Some(&l.k) {
            report.violating_intervals.push(l.k);
        }
    }

    fn finish(mut self) -> CheckReport {
        self.report.violating_intervals.dedup();
        self.report
    }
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

impl CheckedScaling {
    /// Whether the final outcome is optimal but its post-check still fails
    /// (a sample violates a constraint by more than the tolerance after the
    /// last refinement).
    pub fn post_check_failed(&self) -> bool {
        self.report
            .as_ref()
            .is_some_and(|r| !r.violating_intervals.is_empty())
    }

    /// The status of the result in one word, as plan files record it:
    /// `optimal`, `almost_solved` (the convex solver stopped at reduced
    /// accuracy), `post_check_failed`, `infeasible` or `solver_failure`.
    pub fn status_name(&self) -> &'static str {
        match self.outcome.status {
            Status::Infeasible { .. } => "infeasible",
            Status::SolverFailure { .. } => "solver_failure",
            Status::Optimal if self.post_check_failed() => "post_check_failed",
            Status::Optimal if self.outcome.reduced_accuracy => "almost_solved",
            Status::Optimal => "optimal",
        }
    }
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
    settings.validate()?;
    let mut grid = grid.to_vec();
    // The rows at the grid points, kept across refinements (which only add
    // points): the path and the dynamics are evaluated once per point.
    let mut rows = emit_rows(path, dynamics, constraints, &grid)?;
    let mut emitter = Emitter::new(path, dynamics, constraints, grid[0])?;
    let (names, pseudo_jerk) = names_and_jerk(constraints);
    let mut refinements = 0;
    loop {
        let mut outcome =
            PreparedProblem::from_rows(&grid, &rows, names.clone(), pseudo_jerk, settings)?.solve();
        if !outcome.is_optimal() {
            let trajectory =
                sample_trajectory(path, dynamics, constraints, &outcome, sampling.rate_hz)?;
            return Ok(CheckedScaling {
                outcome,
                report: None,
                trajectory,
                refinements,
            });
        }
        // The check's samples are the output's: one evaluation per sample.
        let (report, sampled) = check_and_sample(path, dynamics, constraints, &outcome, sampling)?;
        let refined = (!report.violating_intervals.is_empty()
            && refinements < sampling.max_refinements)
            .then(|| refine(&grid, &report.violating_intervals))
            .filter(|g| g.len() <= MAX_GRID_POINTS);
        let Some(refined) = refined else {
            if !report.violating_intervals.is_empty() {
                let (t, s, what) = report
                    .worst
                    .clone()
                    .unwrap_or((f64::NAN, f64::NAN, "?".into()));
                outcome.warnings.push(format!(
                    "post-check failed: the sampled trajectory violates `{what}` by {:.3e} (relative, tolerance {}) at t = {t:.3} s, s = {s:.4} in {} grid interval(s), after {refinements} grid refinement(s)",
                    report.max_violation,
                    sampling.tolerance,
                    report.violating_intervals.len()
                ));
            }
            return Ok(CheckedScaling {
                outcome,
                report: Some(report),
                trajectory: sampled,
                refinements,
            });
        };
        rows = rows_on(&grid, rows, &refined, &mut emitter);
        grid = refined;
        refinements += 1;
    }
}

/// The rows on `refined` (`grid` with points inserted): those of `grid`'s
/// points moved from `rows`, the new points' emitted.
fn rows_on(
    grid: &[f64],
    rows: Vec<PointRows>,
    refined: &[f64],
    emitter: &mut Emitter,
) -> Vec<PointRows> {
    let mut old = grid.iter().zip(rows).peekable();
    refined
        .iter()
        .map(|&s| match old.next_if(|(g, _)| **g == s) {
            Some((_, r)) => r,
            None => {
                let mut r = PointRows::default();
                emitter.emit(s, &mut r);
                r
            }
        })
        .collect()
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
