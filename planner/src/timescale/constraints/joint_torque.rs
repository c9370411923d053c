//! Joint torque limit |τᵢ| = |τ_a a + τ_b b + τ_c|ᵢ ≤ τ_maxᵢ (motor rated or
//! peak torque at the joint output).
use serde::{Deserialize, Serialize};

use crate::timescale::constraint::Constraint;
use crate::timescale::form::{LinearRow, PointRows};
use crate::timescale::path::{Needs, PathPoint};

/// Which motor torque the limits are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TorqueRating {
    /// Continuous (rated) torque; the default.
    #[default]
    Rated,
    /// Peak torque.
    Peak,
}

/// |τᵢ| ≤ limitᵢ for every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTorque {
    /// N·m (N for prismatic), one per joint, > 0.
    pub limits: Vec<f64>,
    pub rating: TorqueRating,
}

impl JointTorque {
    /// Rated-torque limits.
    pub fn rated(limits: Vec<f64>) -> Self {
        Self {
            limits,
            rating: TorqueRating::Rated,
        }
    }
    /// Peak-torque limits.
    pub fn peak(limits: Vec<f64>) -> Self {
        Self {
            limits,
            rating: TorqueRating::Peak,
        }
    }
}

impl Constraint for JointTorque {
    fn name(&self) -> &str {
        match self.rating {
            TorqueRating::Rated => "joint_torque_rated",
            TorqueRating::Peak => "joint_torque_peak",
        }
    }
    fn needs(&self) -> Needs {
        Needs {
            loads: true,
            ee: false,
        }
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        let Some(loads) = &pt.loads else { return };
        let [ta, tb, tc] = &loads.tau;
        for (i, &lim) in self.limits.iter().enumerate() {
            if !lim.is_finite() {
                continue;
            }
            rows.linear.push(LinearRow {
                ca: ta[i],
                cb: tb[i],
                c: tc[i],
                lo: -lim,
                hi: lim,
                source,
                item: i as u32,
            });
        }
    }
    fn check(&self, ndof: usize, _: Option<usize>) -> Result<(), String> {
        super::check_limits(self.name(), &self.limits, ndof)
    }
}
