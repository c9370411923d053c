//! Joint velocity limit |q̇ᵢ| = |q′ᵢ|√b ≤ vᵢ, i.e. b ≤ vᵢ²/q′ᵢ².
use crate::timescale::constraint::Constraint;
use crate::timescale::form::PointRows;
use crate::timescale::path::PathPoint;

/// |q̇ᵢ| ≤ vᵢ for every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointVelocity {
    /// vᵢ (rad/s or m/s), one per joint, > 0 (may be +∞).
    pub limits: Vec<f64>,
}

impl JointVelocity {
    pub fn new(limits: Vec<f64>) -> Self {
        Self { limits }
    }
}

impl Constraint for JointVelocity {
    fn name(&self) -> &str {
        "joint_velocity"
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        for (i, (&v, &d)) in self.limits.iter().zip(pt.dq.iter()).enumerate() {
            if d != 0.0 && v.is_finite() {
                rows.bound_b_above(v * v / (d * d), source, i as u32);
            }
        }
    }
    fn check(&self, ndof: usize, _: Option<usize>) -> Result<(), String> {
        super::check_limits("joint_velocity", &self.limits, ndof)
    }
}
