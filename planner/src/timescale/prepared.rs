//! A time-scaling problem prepared for the solvers: the grid, and the stages
//! in canonical form (shared by both solvers), plus the top-level entry point.
use super::constraint::Constraint;
use super::dynamics::PathDynamics;
use super::error::TimeScalingError;
use super::form::PointRows;
use super::outcome::{Status, TimeScalingOutcome};
use super::path::{JointPath, Needs, PathPoint};
use super::ra::solve_ra;
use super::settings::{Discretisation, Solver, TimeScalingSettings, MAX_GRID_POINTS};
use super::socp::{solve_socp, solve_socp_stats, SocpStats};
use super::stage::{build_stage, nonredundant, Stage, SRC_NEXT};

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
    pub(crate) stages: Vec<Stage>,
    pub(crate) names: Vec<String>,
    pub(crate) pseudo_jerk: Option<f64>,
    pub(crate) settings: TimeScalingSettings,
    pub(crate) warnings: Vec<String>,
    /// Set when a stage is infeasible on its own.
    pub(crate) infeasible: Option<Status>,
}

/// The needs of `constraints` after checking them against the path and the
/// dynamics (joint counts, missing dynamics); the constraints' own checks
/// need the section count and run in [`check_constraints`].
fn needs_of(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
) -> Result<Needs, TimeScalingError> {
    let ndof = path.ndof();
    if let Some(d) = dynamics {
        if d.ndof() != ndof {
            return Err(TimeScalingError::DofMismatch {
                path: ndof,
                dynamics: d.ndof(),
            });
        }
    }
    let mut needs = Needs::default();
    for c in constraints {
        let nd = c.needs();
        if (nd.loads || nd.ee) && dynamics.is_none() {
            return Err(TimeScalingError::MissingDynamics {
                constraint: c.name().to_string(),
            });
        }
        needs = needs.or(nd);
    }
    Ok(needs)
}

fn check_constraints(
    constraints: &[Box<dyn Constraint>],
    ndof: usize,
    pt: &PathPoint,
) -> Result<(), TimeScalingError> {
    let nsec = pt.loads.as_ref().map(|l| l.sections.len());
    for (ci, c) in constraints.iter().enumerate() {
        c.check(ndof, nsec)
            .map_err(|reason| TimeScalingError::InvalidConstraint {
                constraint: c.name().to_string(),
                index: ci,
                reason,
            })?;
    }
    Ok(())
}

/// Check `constraints` against `path` and `dynamics` (as [`emit_rows`] does,
/// at path parameter `s`): limit vectors of the wrong length, missing
/// dynamics, section counts. The needs of the constraints.
pub(crate) fn validate_constraints(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    s: f64,
) -> Result<Needs, TimeScalingError> {
    let needs = needs_of(path, dynamics, constraints)?;
    let pt = PathPoint::evaluate(path, dynamics, needs, s);
    check_constraints(constraints, path.ndof(), &pt)?;
    Ok(needs)
}

/// Validate the inputs, evaluate the path (and dynamics) at the grid points
/// and emit each constraint's rows there.
pub fn emit_rows(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    grid: &[f64],
) -> Result<Vec<PointRows>, TimeScalingError> {
    check_grid(grid)?;
    let ndof = path.ndof();
    let needs = needs_of(path, dynamics, constraints)?;
    let mut out = Vec::with_capacity(grid.len());
    for (i, &s) in grid.iter().enumerate() {
        let pt = PathPoint::evaluate(path, dynamics, needs, s);
        if i == 0 {
            check_constraints(constraints, ndof, &pt)?;
        }
        let mut rows = PointRows::default();
        for (ci, c) in constraints.iter().enumerate() {
            c.emit(&pt, ci as u32, &mut rows);
        }
        out.push(rows);
    }
    Ok(out)
}

/// At least 3 and at most [`MAX_GRID_POINTS`] points, finite, strictly increasing.
fn check_grid(grid: &[f64]) -> Result<(), TimeScalingError> {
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
        let rows = emit_rows(path, dynamics, constraints, grid)?;
        let names = constraints.iter().map(|c| c.name().to_string()).collect();
        let pseudo_jerk = constraints
            .iter()
            .filter_map(|c| c.pseudo_jerk())
            .reduce(f64::min);
        Self::from_rows(grid, &rows, names, pseudo_jerk, settings)
    }

    /// Prepare from rows already emitted at the grid points: one
    /// [`PointRows`] per point of `grid` (at least 3 points, strictly
    /// increasing, as for [`emit_rows`]). Bad input is an error, not a panic.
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
        let mut stages = Vec::with_capacity(n + 1);
        let mut infeasible = None;
        for k in 0..=n {
            let delta = if k < n { grid[k + 1] - grid[k] } else { 0.0 };
            let next = match settings.discretisation {
                Discretisation::Interpolation if k < n => Some(&rows[k + 1]),
                _ => None,
            };
            let mut st = build_stage(grid[k], delta, &rows[k], next);
            match nonredundant(&st.half, st.x_lo, st.x_hi) {
                Ok((keep, x_hi_binds)) => {
                    if settings.drop_redundant_rows {
                        st.x_hi_binds = x_hi_binds;
                        let mut i = 0;
                        st.half.retain(|_| {
                            i += 1;
                            keep[i - 1]
                        });
                    }
                }
                Err(row) => {
                    if infeasible.is_none() {
                        let (src, item, what) = if row == usize::MAX {
                            let s = st.x_lo_src.or(st.x_hi_src).unwrap_or((u32::MAX, 0));
                            (
                                s.0,
                                s.1,
                                format!("ṡ² bounds cross: [{}, {}]", st.x_lo, st.x_hi),
                            )
                        } else {
                            let h = st.half[row];
                            (
                                h.source,
                                h.item,
                                format!(
                                    "row {:.6e}·s̈ + {:.6e}·ṡ² ≤ {:.6e} (normalised) leaves no point with ṡ² ∈ [{}, {}] together with the rows before it",
                                    h.au, h.ax, h.r, st.x_lo, st.x_hi
                                ),
                            )
                        };
                        let name = name_in(&names, src);
                        infeasible = Some(Status::Infeasible {
                            stage: k,
                            s: grid[k],
                            constraint: name.clone(),
                            detail: format!("{name} (item {item}): {what}"),
                        });
                    }
                }
            }
            stages.push(st);
        }
        Ok(Self {
            grid: grid.to_vec(),
            stages,
            names,
            pseudo_jerk,
            settings: settings.clone(),
            warnings: Vec::new(),
            infeasible,
        })
    }

    /// The grid.
    pub fn grid(&self) -> &[f64] {
        &self.grid
    }

    /// (linear half-planes, cones) over all stages after row dropping.
    pub fn row_counts(&self) -> (usize, usize) {
        self.stages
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
        if let Some(st) = &self.infeasible {
            let out =
                TimeScalingOutcome::failed(st.clone(), self.grid.clone(), self.warnings.clone());
            return (out, SocpStats::default());
        }
        solve_socp_stats(self)
    }

    /// Solve with the given solver.
    pub fn solve_with(&self, solver: Solver) -> TimeScalingOutcome {
        if let Some(st) = &self.infeasible {
            return TimeScalingOutcome::failed(
                st.clone(),
                self.grid.clone(),
                self.warnings.clone(),
            );
        }
        match solver {
            Solver::Ra => solve_ra(self),
            Solver::Socp => solve_socp(self),
        }
    }
}

fn name_in(names: &[String], source: u32) -> String {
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
/// outcome with the corresponding [`Status`].
pub fn time_scale(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    grid: &[f64],
    settings: &TimeScalingSettings,
) -> Result<TimeScalingOutcome, TimeScalingError> {
    Ok(PreparedProblem::new(path, dynamics, constraints, grid, settings)?.solve())
}
