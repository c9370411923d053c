//! The convex program's fallback to reachability: where Clarabel fails
//! numerically, stops at reduced accuracy or its trajectory fails the
//! post-check, reachability (the same constraints, exact) answers, with a
//! warning.

use popup_planner::timescale::{CheckedScaling, Status};

/// Whether a convex-program result calls for reachability instead: the
/// solver failed (InsufficientProgress, NumericalError, …), stopped at
/// reduced accuracy, or its trajectory fails the post-check.
pub fn needs_fallback(c: &CheckedScaling) -> bool {
    matches!(
        c.status_name(),
        "solver_failure" | "almost_solved" | "post_check_failed"
    )
}

/// Whether the reachability result `ra` replaces the convex one `socp`.
pub fn take_fallback(socp: &CheckedScaling, ra: &CheckedScaling) -> bool {
    ra.status_name() == "optimal" || socp.status_name() == "solver_failure"
}

/// The warning of a fallback from the convex program to reachability.
pub fn fallback_warning(socp: &CheckedScaling) -> String {
    let why = match &socp.outcome.status {
        Status::SolverFailure { clarabel_status } => format!("failed ({clarabel_status})"),
        _ => format!("ended {}", socp.status_name()),
    };
    format!(
        "the convex solver (socp) {why}; reachability (--solver ra, the same constraints) was used"
    )
}
