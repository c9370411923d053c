//! A time-scaling problem prepared for the solvers: the grid, and the stages
//! in canonical form (shared by both solvers), plus the top-level entry point.
use std::sync::OnceLock;

use rayon::prelude::*;

use super::constraint::Constraint;
use super::dynamics::PathDynamics;
use super::emit::Emitter;
use super::error::TimeScalingError;
use super::form::PointRows;
use super::greatest::duration_lower_bound;
use super::outcome::TimeScalingOutcome;
use super::path::JointPath;
use super::prune::{prune, Pruned};
use super::ra::{solve_ra, solve_ra_sets, Reach};
use super::settings::{Discretisation, Solver, TimeScalingSettings, MAX_GRID_POINTS};
use super::socp::{solve_socp, solve_socp_stats, SocpStats, GAP};
use super::stage::SRC_NEXT;
use super::stages::Stages;

/// Uniform grid of `intervals` intervals on [s0, s1].
pub fn uniform_grid(s0: f64, s1: f64, intervals: usize) -> Vec<f64> {
    let n = intervals.max(1);
    (0..=n)
        .map(|i| s0 + (s1 - s0) * i as f64 / n as f64)
        .collect()
}

/// The stages of a problem, ready for either solver.
#[derive(Debug, Clone)]
pub struct PreparedProblem {
    pub(crate) grid: Vec<f64>,
    /// All rows of every stage (what reachability solves on).
    pub(crate) stages: Stages,
    pub(crate) names: Vec<String>,
    pub(crate) pseudo_jerk: Option<f64>,
    pub(crate) settings: TimeScalingSettings,
    pub(crate) warnings: Vec<String>,
    /// The stages without the rows that cannot bind within them, and the
    /// first stage infeasible on its own; computed on first use.
    pruned: OnceLock<Pruned>,
}

/// At least 3 and at most [`MAX_GRID_POINTS`] points, finite, strictly increasing.
pub(crate) fn check_grid(grid: &[f64]) -> Result<(), TimeScalingError> {
    if grid.len() < 3 {
        return Err(TimeScalingError::GridTooShort { points: grid.len() });
    }
    if grid.len() > MAX_GRID_POINTS {
        return Err(TimeScalingError::GridTooLong {
            points: grid.len(),
            max: MAX_GRID_POINTS,
        });
    }
    for i in 1..grid.len() {
        if grid[i].is_nan()
            || grid[i] <= grid[i - 1]
            || !grid[i].is_finite()
            || !grid[0].is_finite()
        {
            return Err(TimeScalingError::GridNotIncreasing {
                index: i,
                value: grid[i],
                previous: grid[i - 1],
            });
        }
    }
    Ok(())
}

impl PreparedProblem {
    /// Prepare a problem (validates settings and inputs).
    pub fn new(
        path: &dyn JointPath,
        dynamics: Option<&dyn PathDynamics>,
        constraints: &[Box<dyn Constraint>],
        grid: &[f64],
        settings: &TimeScalingSettings,
    ) -> Result<Self, TimeScalingError> {
        settings.validate()?;
        check_grid(grid)?;
        let emitter = Emitter::new(path, dynamics, constraints, grid[0])?;
        let n = grid.len() - 1;
        let stages = if emitter.needs_dynamics() && n + 1 > STAGES_PER_CHUNK {
            // Chunks of stages, each from its own copy of the emitter, on
            // rayon's threads; joined in order, each chunk's rows a part of
            // the whole, not copied (the same stages, bit for bit, as one
            // pass: every point is evaluated on its own).
            let chunks: Vec<std::ops::Range<usize>> = (0..=n)
                .step_by(STAGES_PER_CHUNK)
                .map(|k| k..(k + STAGES_PER_CHUNK).min(n + 1))
                .collect();
            let parts: Vec<Stages> = chunks
                .into_par_iter()
                .map(|range| stages_of(emitter.clone(), grid, range, settings))
                .collect();
            let mut parts = parts.into_iter();
            let mut stages = parts.next().unwrap_or_default();
            for part in parts {
                stages.append(part);
            }
            stages
        } else {
            stages_of(emitter, grid, 0..n + 1, settings)
        };
        let (names, pseudo_jerk) = names_and_jerk(constraints);
        Ok(Self::of_stages(grid, stages, names, pseudo_jerk, settings))
    }

    /// Prepare from rows already emitted at the grid points: one
    /// [`PointRows`] per point of `grid` (at least 3 points, strictly
    /// increasing, as for [`super::emit_rows`]). Bad input is an error, not a panic.
    pub fn from_rows(
        grid: &[f64],
        rows: &[PointRows],
        names: Vec<String>,
        pseudo_jerk: Option<f64>,
        settings: &TimeScalingSettings,
    ) -> Result<Self, TimeScalingError> {
        settings.validate()?;
        check_grid(grid)?;
        if rows.len() != grid.len() {
            return Err(TimeScalingError::RowCountMismatch {
                points: grid.len(),
                rows: rows.len(),
            });
        }
        let n = grid.len() - 1;
        let mut stages = Stages::default();
        for k in 0..=n {
            let next = (k < n).then(|| &rows[k + 1]);
            push_stage(&mut stages, grid, k, &rows[k], next, settings);
        }
        Ok(Self::of_stages(grid, stages, names, pseudo_jerk, settings))
    }

    fn of_stages(
        grid: &[f64],
        stages: Stages,
        names: Vec<String>,
        pseudo_jerk: Option<f64>,
        settings: &TimeScalingSettings,
    ) -> Self {
        Self {
            grid: grid.to_vec(),
            stages,
            names,
            pseudo_jerk,
            settings: settings.clone(),
            warnings: Vec::new(),
            pruned: OnceLock::new(),
        }
    }

    /// The stages after row dropping (as the settings ask) and the first
    /// stage infeasible on its own, computed on first use.
    pub(crate) fn pruned(&self) -> &Pruned {
        self.pruned
            .get_or_init(|| prune(&self.stages, &self.names, self.settings.drop_redundant_rows))
    }

    /// The grid.
    pub fn grid(&self) -> &[f64] {
        &self.grid
    }

    /// (linear half-planes, cones) over all stages after row dropping.
    pub fn row_counts(&self) -> (usize, usize) {
        self.pruned()
            .stages
            .iter()
            .fold((0, 0), |(l, c), s| (l + s.half.len(), c + s.cones.len()))
    }

    /// Name of the constraint with index `source`.
    pub(crate) fn name_of(&self, source: u32) -> String {
        name_in(&self.names, source)
    }

    /// Solve with the solver of the settings.
    pub fn solve(&self) -> TimeScalingOutcome {
        self.solve_with(self.settings.solver)
    }

    /// Solve with the convex program and report its size and timing.
    pub fn solve_socp_with_stats(&self) -> (TimeScalingOutcome, SocpStats) {
        if let Some(out) = self.own_infeasibility() {
            return (out, SocpStats::default());
        }
        solve_socp_stats(self)
    }

    /// Solve with the given solver.
    ///
    /// Reachability runs on all rows; only if it finds no scaling are the
    /// stages pruned, to report a stage infeasible on its own, or else
    /// reachability's result on the pruned rows (the same problem: this
    /// keeps the diagnostics of earlier versions, which always pruned).
    pub fn solve_with(&self, solver: Solver) -> TimeScalingOutcome {
        match solver {
            Solver::Ra => {
                let out = solve_ra(self, &self.stages);
                if out.is_optimal() {
                    return out;
                }
                self.own_infeasibility()
                    .unwrap_or_else(|| solve_ra(self, &self.pruned().stages))
            }
            Solver::Socp => self.own_infeasibility().unwrap_or_else(|| solve_socp(self)),
            Solver::Auto => self.solve_auto(),
        }
    }

    /// [`Solver::Auto`]: reachability on all rows; its answer where it is
    /// within [`GAP`] (1e-6 relative) of the lower bound T_lb on every
    /// feasible duration (`greatest::duration_lower_bound`, on the same
    /// stages and controllable sets) or where it finds no scaling (the same
    /// outcome as [`Solver::Ra`]: the convex program has the same stage
    /// constraints); else, and with pseudo-jerk, the convex program's
    /// (the same outcome as [`Solver::Socp`]), or reachability's where the
    /// convex program does not solve cleanly and pseudo-jerk is not set.
    fn solve_auto(&self) -> TimeScalingOutcome {
        let chosen = |out: TimeScalingOutcome, solver: Solver| TimeScalingOutcome {
            solver_used: Some(solver),
            ..out
        };
        if self.pseudo_jerk.is_some() {
            return chosen(self.solve_with(Solver::Socp), Solver::Socp);
        }
        let Reach { outcome: ra, kset } = solve_ra_sets(self, &self.stages);
        if !ra.is_optimal() {
            let out = self
                .own_infeasibility()
                .unwrap_or_else(|| solve_ra(self, &self.pruned().stages));
            return chosen(out, Solver::Ra);
        }
        let bound = duration_lower_bound(self, &self.stages, &kset);
        if ra.duration - bound <= GAP * ra.duration {
            return chosen(ra, Solver::Ra);
        }
        let socp = self.solve_with(Solver::Socp);
        if socp.is_optimal() && !socp.reduced_accuracy {
            return chosen(socp, Solver::Socp);
        }
        let mut warnings = ra.warnings.clone();
        warnings.extend(
            socp.warnings
                .iter()
                .filter(|w| !ra.warnings.contains(w))
                .cloned(),
        );
        warnings.push(format!(
            "auto: the convex program (run because reachability's duration {:.9} s is {:.2e} relative above the lower bound {:.9} s) did not solve cleanly ({}); reachability's profile is the answer",
            ra.duration,
            (ra.duration - bound) / ra.duration,
            bound,
            match &socp.status {
                super::outcome::Status::SolverFailure { clarabel_status } => clarabel_status.clone(),
                super::outcome::Status::Infeasible { .. } => "infeasible".into(),
                super::outcome::Status::Optimal => "reduced accuracy".into(),
            }
        ));
        chosen(TimeScalingOutcome { warnings, ..ra }, Solver::Ra)
    }

    /// The outcome of a problem with a stage infeasible on its own.
    fn own_infeasibility(&self) -> Option<TimeScalingOutcome> {
        let st = self.pruned().infeasible.as_ref()?;
        Some(TimeScalingOutcome::failed(
            st.clone(),
            self.grid.clone(),
            self.warnings.clone(),
        ))
    }
}

/// The constraints' names, and the tightest pseudo-jerk bound among them.
pub(crate) fn names_and_jerk(constraints: &[Box<dyn Constraint>]) -> (Vec<String>, Option<f64>) {
    let names = constraints.iter().map(|c| c.name().to_string()).collect();
    let pseudo_jerk = constraints
        .iter()
        .filter_map(|c| c.pseudo_jerk())
        .reduce(f64::min);
    (names, pseudo_jerk)
}

/// Append stage k of `grid` from the rows of its point and of the next
/// (None for the last point), as the discretisation asks.
fn push_stage(
    stages: &mut Stages,
    grid: &[f64],
    k: usize,
    own: &PointRows,
    next: Option<&PointRows>,
    settings: &TimeScalingSettings,
) {
    let delta = next.map_or(0.0, |_| grid[k + 1] - grid[k]);
    let next = match settings.discretisation {
        Discretisation::Interpolation => next,
        Discretisation::Collocation => None,
    };
    stages.push(grid[k], delta, own, next);
}

/// Stages per chunk of [`PreparedProblem::new`] where the constraints need
/// the dynamics (inverse dynamics at every point, ~2 µs on the space arm):
/// 1000 stages in 8 chunks (each evaluates one point more than its stages),
/// enough that the threads' shares stay even when one is busy elsewhere.
/// Without the dynamics a point costs ~0.2 µs and one pass on the calling
/// thread is faster than waking another.
const STAGES_PER_CHUNK: usize = 128;

/// Stages `range` of `grid` (stage k needs the rows of points k and k + 1:
/// two buffers, swapped).
fn stages_of(
    mut emitter: Emitter,
    grid: &[f64],
    range: std::ops::Range<usize>,
    settings: &TimeScalingSettings,
) -> Stages {
    let n = grid.len() - 1;
    let (mut own, mut next) = (PointRows::default(), PointRows::default());
    emitter.emit(grid[range.start], &mut own);
    let mut stages = Stages::with_capacity(range.len(), 4 * own.linear.len(), 2 * own.cones.len());
    for k in range {
        if k < n {
            emitter.emit(grid[k + 1], &mut next);
        }
        push_stage(
            &mut stages,
            grid,
            k,
            &own,
            (k < n).then_some(&next),
            settings,
        );
        std::mem::swap(&mut own, &mut next);
    }
    stages
}

/// Name of the constraint with index `source` in `names`.
pub(crate) fn name_in(names: &[String], source: u32) -> String {
    if source == SRC_NEXT {
        "reachability".into()
    } else {
        names
            .get(source as usize)
            .cloned()
            .unwrap_or_else(|| "boundary_condition".into())
    }
}

/// Time-optimal scaling of `path` on `grid` under `constraints`.
///
/// Bad input is an error; an infeasible problem or a solver failure is an
/// outcome with the corresponding [`Status`](super::Status).
pub fn time_scale(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    grid: &[f64],
    settings: &TimeScalingSettings,
) -> Result<TimeScalingOutcome, TimeScalingError> {
    Ok(PreparedProblem::new(path, dynamics, constraints, grid, settings)?.solve())
}
