//! When the phases of a deployment or withdrawal may start and end (`[deployment]`).

use serde::{Deserialize, Serialize};

use super::error::{require, DeploymentError};

/// Sequence rules (`[deployment]`). Fractions are of the regulated pressure p_R
/// (`pneumatic.regulator.pressure`), gauge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SequenceSettings {
    /// `deployment.motion_start_fraction`: the joint motor starts unrolling link k once
    /// p_k ≥ this × p_R (Fig. 2.3b: unrolled "and inflated"; 0 = with the valve opening),
    /// -. Default 0.5. Range [0, `close_fraction`].
    pub motion_start_fraction: f64,
    /// `deployment.close_fraction`: Vk_in closes once p_k ≥ this × p_R, -. Default 0.99.
    /// Range (0, 1) (the ISO 6358 fill reaches p_R only as flow → 0).
    pub close_fraction: f64,
    /// `deployment.roll_start_fraction`: the motor starts rolling link k once
    /// p_k ≤ this × p_R (1 = with the valve opening), -. Default 0.1. Range
    /// [`vent_fraction`, 1].
    pub roll_start_fraction: f64,
    /// `deployment.vent_fraction`: Vk_out may close once p_k ≤ this × p_R (it closes at the
    /// later of that and the end of the roll, which squeezes the rest out), -. Default
    /// 0.01. Range (0, 1).
    pub vent_fraction: f64,
    /// `deployment.motion_duration`: duration of one unroll or roll by the joint motor, s.
    /// Default 10 s (a placeholder until the planner times the motion). Range [0, 1e5].
    pub motion_duration: f64,
    /// `deployment.max_phase_duration`: longest a link's phase may take, s. Default 3600.
    /// Range (0, 1e7].
    pub max_phase_duration: f64,
    /// `deployment.sample_interval`: spacing of the p(t) samples, s (events are always
    /// sampled). Default 1 s. Range [0, 1e4].
    pub sample_interval: f64,
}

impl Default for SequenceSettings {
    fn default() -> Self {
        Self {
            motion_start_fraction: 0.5,
            close_fraction: 0.99,
            roll_start_fraction: 0.1,
            vent_fraction: 0.01,
            motion_duration: 10.0,
            max_phase_duration: 3600.0,
            sample_interval: 1.0,
        }
    }
}

impl SequenceSettings {
    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), DeploymentError> {
        let c = self.close_fraction;
        require(
            "deployment.close_fraction",
            c,
            c > 0.0 && c < 1.0,
            "a fraction in (0, 1)",
        )?;
        let m = self.motion_start_fraction;
        require(
            "deployment.motion_start_fraction",
            m,
            (0.0..=c).contains(&m),
            "a fraction in [0, deployment.close_fraction]",
        )?;
        let v = self.vent_fraction;
        require(
            "deployment.vent_fraction",
            v,
            v > 0.0 && v < 1.0,
            "a fraction in (0, 1)",
        )?;
        let r = self.roll_start_fraction;
        require(
            "deployment.roll_start_fraction",
            r,
            (v..=1.0).contains(&r),
            "a fraction in [deployment.vent_fraction, 1]",
        )?;
        let d = self.motion_duration;
        require(
            "deployment.motion_duration",
            d,
            (0.0..=1e5).contains(&d),
            "a duration in [0, 1e5] s",
        )?;
        let x = self.max_phase_duration;
        require(
            "deployment.max_phase_duration",
            x,
            x > 0.0 && x <= 1e7,
            "a duration in (0, 1e7] s",
        )?;
        let i = self.sample_interval;
        require(
            "deployment.sample_interval",
            i,
            (0.0..=1e4).contains(&i),
            "an interval in [0, 1e4] s",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_strict_keys() {
        SequenceSettings::default().validate().unwrap();
        let bad = SequenceSettings {
            motion_start_fraction: 0.995,
            ..SequenceSettings::default()
        };
        let err = bad.validate().unwrap_err().to_string();
        assert!(
            err.contains("deployment.motion_start_fraction") && err.contains("close_fraction"),
            "{err}"
        );
        assert!(SequenceSettings {
            close_fraction: 1.0,
            ..SequenceSettings::default()
        }
        .validate()
        .is_err());
        assert!(SequenceSettings {
            roll_start_fraction: 0.005,
            ..SequenceSettings::default()
        }
        .validate()
        .is_err());
        let s: SequenceSettings = toml::from_str("motion_duration = 4.0\n").unwrap();
        assert_eq!(s.motion_duration, 4.0);
        assert_eq!(s.close_fraction, 0.99);
        assert!(toml::from_str::<SequenceSettings>("motion_time = 4.0\n").is_err());
    }
}
