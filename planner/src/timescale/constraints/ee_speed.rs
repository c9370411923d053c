//! End-effector speed limits: ‖ṗ‖ = ‖p′‖√b ≤ v0 and ‖ω‖ = ‖ω′‖√b ≤ ω0,
//! i.e. b‖p′‖² ≤ v0² and b‖ω′‖² ≤ ω0².
use crate::timescale::constraint::Constraint;
use crate::timescale::form::PointRows;
use crate::timescale::path::{Needs, PathPoint};

/// Linear and/or angular end-effector speed limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EeSpeed {
    /// v0 (m/s), if limited.
    pub linear: Option<f64>,
    /// ω0 (rad/s), if limited.
    pub angular: Option<f64>,
}

impl Constraint for EeSpeed {
    fn name(&self) -> &str {
        "ee_speed"
    }
    fn needs(&self) -> Needs {
        Needs {
            loads: false,
            ee: true,
        }
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        let Some(ee) = &pt.ee else { return };
        if let Some(v0) = self.linear {
            let n2 = ee.p1.norm_squared();
            if n2 > 0.0 {
                rows.bound_b_above(v0 * v0 / n2, source, 0);
            }
        }
        if let Some(w0) = self.angular {
            let n2 = ee.w1.norm_squared();
            if n2 > 0.0 {
                rows.bound_b_above(w0 * w0 / n2, source, 1);
            }
        }
    }
    fn check(&self, _: usize, _: Option<usize>) -> Result<(), String> {
        for (what, v) in [("linear", self.linear), ("angular", self.angular)] {
            if let Some(v) = v {
                if v.is_nan() || v <= 0.0 {
                    return Err(format!("ee_speed: {what} limit is {v}, expected > 0"));
                }
            }
        }
        Ok(())
    }
}
