//! Pseudo-jerk |a_{k+1} − a_k| ≤ j·Δs between neighbouring stages, which
//! keeps the excitation of flexible links low (DESIGN.md, "Time scaling").
//!
//! It couples stages, so it has no rows at a single point. The convex program
//! enforces it exactly (Δs = mean length of the two intervals). Reachability
//! analysis ignores it (its result is then the unconstrained one, and the
//! outcome carries a warning).
use crate::timescale::constraint::Constraint;
use crate::timescale::form::PointRows;
use crate::timescale::path::PathPoint;

/// |a_{k+1} − a_k| ≤ j·Δs (j in 1/s² per unit s, > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoJerk {
    pub j: f64,
}

impl Constraint for PseudoJerk {
    fn name(&self) -> &str {
        "pseudo_jerk"
    }
    fn emit(&self, _: &PathPoint, _: u32, _: &mut PointRows) {}
    fn pseudo_jerk(&self) -> Option<f64> {
        Some(self.j)
    }
    fn check(&self, _: usize, _: Option<usize>) -> Result<(), String> {
        if self.j > 0.0 {
            Ok(())
        } else {
            Err(format!("pseudo_jerk: j = {}, expected > 0", self.j))
        }
    }
}
