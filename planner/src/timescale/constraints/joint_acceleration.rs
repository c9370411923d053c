//! Joint acceleration limit |q̈ᵢ| = |q′ᵢ a + q″ᵢ b| ≤ αᵢ.
use crate::timescale::constraint::Constraint;
use crate::timescale::form::{LinearRow, PointRows};
use crate::timescale::path::PathPoint;

/// |q̈ᵢ| ≤ αᵢ for every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAcceleration {
    /// αᵢ (rad/s² or m/s²), one per joint, > 0.
    pub limits: Vec<f64>,
}

impl JointAcceleration {
    pub fn new(limits: Vec<f64>) -> Self {
        Self { limits }
    }
}

impl Constraint for JointAcceleration {
    fn name(&self) -> &str {
        "joint_acceleration"
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        for (i, &lim) in self.limits.iter().enumerate() {
            if !lim.is_finite() {
                continue;
            }
            rows.linear.push(LinearRow {
                ca: pt.dq[i],
                cb: pt.ddq[i],
                c: 0.0,
                lo: -lim,
                hi: lim,
                source,
                item: i as u32,
            });
        }
    }
    fn check(&self, ndof: usize, _: Option<usize>) -> Result<(), String> {
        super::check_limits("joint_acceleration", &self.limits, ndof)
    }
}
