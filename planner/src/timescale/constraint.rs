//! The constraint trait: given the path geometry at a point, emit rows in the
//! canonical form ([`super::form`]).
use super::form::PointRows;
use super::path::{Needs, PathPoint};

/// A constraint on the time scaling.
pub trait Constraint: Send + Sync {
    /// Name for diagnostics (e.g. "joint_velocity").
    fn name(&self) -> &str;
    /// What it reads beyond q, q′, q″.
    fn needs(&self) -> Needs {
        Needs::default()
    }
    /// Append rows for the point `pt` to `rows`, tagging them with `source`.
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows);
    /// Pseudo-jerk bound j in |a_{k+1} − a_k| ≤ j·Δs, for constraints that
    /// couple neighbouring stages (only [`super::constraints::PseudoJerk`]).
    fn pseudo_jerk(&self) -> Option<f64> {
        None
    }
    /// Allowed bending moment of each section, for constraints that limit
    /// section wrenches (reported as `ratio` in sampled trajectories).
    fn section_limits(&self) -> Option<&[f64]> {
        None
    }
    /// Check the constraint's own parameters for the given number of joints and
    /// sections; `Err(message)` names what is wrong.
    fn check(&self, _ndof: usize, _nsections: Option<usize>) -> Result<(), String> {
        Ok(())
    }
}
