//! The path (and dynamics) at grid points, and the constraints' rows there.
use super::constraint::Constraint;
use super::dynamics::PathDynamics;
use super::error::TimeScalingError;
use super::form::PointRows;
use super::path::{JointPath, Needs, PathPoint};
use super::prepared::check_grid;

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
    Ok(Emitter::new(path, dynamics, constraints, s)?.needs)
}

/// Emits the constraints' rows at points of a path, reusing one
/// [`PathPoint`] for all of them (a clone has its own).
#[derive(Clone)]
pub(crate) struct Emitter<'a> {
    path: &'a dyn JointPath,
    dynamics: Option<&'a dyn PathDynamics>,
    constraints: &'a [Box<dyn Constraint>],
    needs: Needs,
    pt: PathPoint,
}

impl<'a> Emitter<'a> {
    /// Check the constraints against the path and the dynamics (at path
    /// parameter `s`, see [`validate_constraints`]).
    pub fn new(
        path: &'a dyn JointPath,
        dynamics: Option<&'a dyn PathDynamics>,
        constraints: &'a [Box<dyn Constraint>],
        s: f64,
    ) -> Result<Self, TimeScalingError> {
        let needs = needs_of(path, dynamics, constraints)?;
        let pt = PathPoint::evaluate(path, dynamics, needs, s);
        check_constraints(constraints, path.ndof(), &pt)?;
        Ok(Self {
            path,
            dynamics,
            constraints,
            needs,
            pt,
        })
    }

    /// Whether the constraints read the dynamics (loads or EE derivatives).
    pub fn needs_dynamics(&self) -> bool {
        self.dynamics.is_some() && (self.needs.loads || self.needs.ee)
    }

    /// Replace `rows` by the rows at path parameter `s`.
    pub fn emit(&mut self, s: f64, rows: &mut PointRows) {
        self.pt
            .evaluate_into(self.path, self.dynamics, self.needs, s);
        rows.clear();
        for (ci, c) in self.constraints.iter().enumerate() {
            c.emit(&self.pt, ci as u32, rows);
        }
    }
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
    let mut emitter = Emitter::new(path, dynamics, constraints, grid[0])?;
    let mut out: Vec<PointRows> = Vec::with_capacity(grid.len());
    for &s in grid {
        let mut rows = PointRows::default();
        emitter.emit(s, &mut rows);
        out.push(rows);
    }
    Ok(out)
}
