//! End-effector acceleration limits as cones:
//! ‖p̈‖ = ‖p′a + p″b‖ ≤ a0 and ‖ω̇‖ = ‖ω′a + ω″b‖ ≤ α0, where
//! ω̇ = d/dt(ω′(s)ṡ) = ω′s̈ + (dω′/ds)ṡ² (see [`crate::timescale::FrameDerivs`]).
use nalgebra::Vector3;

use crate::timescale::constraint::Constraint;
use crate::timescale::form::{ConeRow, PointRows};
use crate::timescale::path::{Needs, PathPoint};

/// Linear and/or angular end-effector acceleration limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EeAcceleration {
    /// a0 (m/s²), if limited.
    pub linear: Option<f64>,
    /// α0 (rad/s²), if limited.
    pub angular: Option<f64>,
}

fn cone(ga: Vector3<f64>, gb: Vector3<f64>, bound: f64, source: u32, item: u32) -> ConeRow {
    ConeRow {
        ga,
        gb,
        gc: Vector3::zeros(),
        dim: 3,
        bound,
        source,
        item,
    }
}

impl Constraint for EeAcceleration {
    fn name(&self) -> &str {
        "ee_acceleration"
    }
    fn needs(&self) -> Needs {
        Needs {
            loads: false,
            ee: true,
        }
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        let Some(ee) = &pt.ee else { return };
        if let Some(a0) = self.linear {
            rows.cones.push(cone(ee.p1, ee.p2, a0, source, 0));
        }
        if let Some(al0) = self.angular {
            rows.cones.push(cone(ee.w1, ee.w2, al0, source, 1));
        }
    }
    fn check(&self, _: usize, _: Option<usize>) -> Result<(), String> {
        for (what, v) in [("linear", self.linear), ("angular", self.angular)] {
            if let Some(v) = v {
                if v.is_nan() || v <= 0.0 {
                    return Err(format!(
                        "ee_acceleration: {what} limit is {v}, expected > 0"
                    ));
                }
            }
        }
        Ok(())
    }
}
