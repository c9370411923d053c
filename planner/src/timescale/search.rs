//! Minimum feasible value of a scalar parameter (e.g. the inflation pressure,
//! through the allowed wrinkling moment M_w(p)/safety) by bisection.
//!
//! The caller supplies a closure that solves the problem for a parameter value
//! (typically rebuilding the constraint set). Feasibility is assumed monotone:
//! infeasible below some p*, feasible above.
use thiserror::Error;

use super::error::TimeScalingError;
use super::outcome::{Status, TimeScalingOutcome};
use super::settings::SearchSettings;

/// Result of [`minimum_feasible_parameter`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSearch {
    /// Smallest value found feasible (within the tolerance of p*).
    pub minimum: f64,
    /// Largest value found infeasible (equal to `lower` bound given if the
    /// lower bound itself is feasible: then `minimum == lower`).
    pub infeasible_below: Option<f64>,
    /// Outcome at `minimum`.
    pub outcome: TimeScalingOutcome,
    /// Outcome at `infeasible_below` (tells which constraint is binding).
    pub infeasible_outcome: Option<TimeScalingOutcome>,
    /// Number of solves.
    pub solves: usize,
}

/// Why the search could not run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SearchError {
    #[error("parameter bracket [{lower}, {upper}] is not an interval of finite numbers")]
    InvalidBracket { lower: f64, upper: f64 },
    #[error("problem infeasible even at the upper parameter {upper}: {status:?}")]
    InfeasibleAtUpper { upper: f64, status: Status },
    #[error("solver failure at parameter {parameter}: {status:?}")]
    SolverFailure { parameter: f64, status: Status },
    #[error(transparent)]
    Input(#[from] TimeScalingError),
}

/// Bisection for the smallest p in [lower, upper] at which `solve_at(p)` is
/// optimal.
pub fn minimum_feasible_parameter<F>(
    lower: f64,
    upper: f64,
    settings: &SearchSettings,
    mut solve_at: F,
) -> Result<ParameterSearch, SearchError>
where
    F: FnMut(f64) -> Result<TimeScalingOutcome, TimeScalingError>,
{
    settings.validate()?;
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        return Err(SearchError::InvalidBracket { lower, upper });
    }
    let mut solves = 0;
    let mut run = |p: f64, solves: &mut usize| -> Result<TimeScalingOutcome, SearchError> {
        *solves += 1;
        let out = solve_at(p)?;
        if let Status::SolverFailure { .. } = out.status {
            return Err(SearchError::SolverFailure {
                parameter: p,
                status: out.status,
            });
        }
        Ok(out)
    };
    let top = run(upper, &mut solves)?;
    if !top.is_optimal() {
        return Err(SearchError::InfeasibleAtUpper {
            upper,
            status: top.status,
        });
    }
    let bottom = run(lower, &mut solves)?;
    if bottom.is_optimal() {
        return Ok(ParameterSearch {
            minimum: lower,
            infeasible_below: None,
            outcome: bottom,
            infeasible_outcome: None,
            solves,
        });
    }
    let (mut lo, mut hi) = (lower, upper);
    let (mut lo_out, mut hi_out) = (bottom, top);
    for _ in 0..settings.max_iter {
        if hi - lo <= settings.rel_tol * hi.abs() + settings.abs_tol {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let out = run(mid, &mut solves)?;
        if out.is_optimal() {
            hi = mid;
            hi_out = out;
        } else {
            lo = mid;
            lo_out = out;
        }
    }
    Ok(ParameterSearch {
        minimum: hi,
        infeasible_below: Some(lo),
        outcome: hi_out,
        infeasible_outcome: Some(lo_out),
        solves,
    })
}
