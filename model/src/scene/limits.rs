//! `[limits]`: joint, torque, end-effector and pseudo-jerk limits.

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::robot::one;
use crate::bounds::{MAX_RATE_LIMIT, MIN_RATE_LIMIT};

/// `[limits]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Joint limits (URDF/sidecar values, scaled and overridden here).
    #[serde(default)]
    pub joint: JointLimits,
    /// Motor torque limits (from the sidecar).
    #[serde(default)]
    pub torque: TorqueLimits,
    /// End-effector limits of Eqs. (4.11), (4.13), (4.15).
    #[serde(default)]
    pub ee: EeLimits,
    /// Pseudo-jerk bound j in |a_{k+1} - a_k| <= j * Δs, with a = s̈ and s the path
    /// parameter normalised to [0, 1]: units 1/s^2 per unit s. None = unbounded.
    #[serde(default)]
    pub pseudo_jerk: Option<f64>,
}

/// `[limits.joint]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    /// -, fraction (0, 1] of the URDF velocity limit used by the planner.
    #[serde(default = "one")]
    pub velocity_scale: f64,
    /// -, fraction (0, 1] of the sidecar `max_acceleration` (or of
    /// `acceleration`) used by the planner.
    #[serde(default = "one")]
    pub acceleration_scale: f64,
    /// rad/s² (m/s²), every joint's acceleration limit in place of the
    /// sidecar's `max_acceleration`: what a robot without a sidecar needs
    /// (a URDF has no acceleration limits). Overrides still apply.
    #[serde(default)]
    pub acceleration: Option<f64>,
    /// Per-joint overrides: `[[limits.joint.override]]`.
    #[serde(default, rename = "override")]
    pub overrides: Vec<JointOverride>,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits {
            velocity_scale: 1.0,
            acceleration_scale: 1.0,
            acceleration: None,
            overrides: Vec::new(),
        }
    }
}

/// One `[[limits.joint.override]]`: replaces the URDF/sidecar values of one joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointOverride {
    /// URDF joint name.
    pub name: String,
    /// rad (m for prismatic), lower position limit.
    #[serde(default)]
    pub lower: Option<f64>,
    /// rad (m), upper position limit.
    #[serde(default)]
    pub upper: Option<f64>,
    /// rad/s (m/s), velocity limit.
    #[serde(default)]
    pub velocity: Option<f64>,
    /// rad/s^2 (m/s^2), acceleration limit.
    #[serde(default)]
    pub acceleration: Option<f64>,
}

/// Which motor torque rating bounds the joint torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueRating {
    /// The sidecar `rated_torque` (continuous).
    #[default]
    Rated,
    /// The sidecar `peak_torque`.
    Peak,
}

/// `[limits.torque]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueLimits {
    /// Which sidecar torque bounds |τ|.
    #[serde(default)]
    pub rating: TorqueRating,
    /// -, fraction (0, 1] of that torque.
    #[serde(default = "one")]
    pub scale: f64,
}

impl Default for TorqueLimits {
    fn default() -> Self {
        TorqueLimits {
            rating: TorqueRating::Rated,
            scale: 1.0,
        }
    }
}

/// `[limits.ee]`: bounds on the end-effector motion (None = unbounded).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EeLimits {
    /// m/s, maximal linear speed v0.
    #[serde(default)]
    pub v0: Option<f64>,
    /// m/s^2, maximal linear acceleration a0.
    #[serde(default)]
    pub a0: Option<f64>,
    /// rad/s, maximal angular speed ω0.
    #[serde(default)]
    pub omega0: Option<f64>,
    /// rad/s^2, maximal angular acceleration α0.
    #[serde(default)]
    pub alpha0: Option<f64>,
}

impl Limits {
    pub(crate) fn validate(&self, c: &mut Checker) {
        let j = &self.joint;
        c.within_open_low(
            "limits.joint.velocity_scale",
            j.velocity_scale,
            0.0,
            1.0,
            "-",
        );
        c.within_open_low(
            "limits.joint.acceleration_scale",
            j.acceleration_scale,
            0.0,
            1.0,
            "-",
        );
        if let Some(v) = j.acceleration {
            c.positive_within(
                "limits.joint.acceleration",
                v,
                MIN_RATE_LIMIT,
                MAX_RATE_LIMIT,
                "rad/s^2",
            );
        }
        for (i, o) in j.overrides.iter().enumerate() {
            let k = format!("limits.joint.override[{i}]");
            c.name(&format!("{k}.name"), &o.name);
            if let Some(v) = o.lower {
                c.finite(&format!("{k}.lower"), v, "rad");
            }
            if let Some(v) = o.upper {
                c.finite(&format!("{k}.upper"), v, "rad");
            }
            if let (Some(lo), Some(hi)) = (o.lower, o.upper) {
                if lo.is_finite() && hi.is_finite() && lo >= hi {
                    c.fail(
                        &format!("{k}.upper"),
                        hi,
                        format!("a value > lower = {lo} (rad)"),
                    );
                }
            }
            if let Some(v) = o.velocity {
                c.positive_within(
                    &format!("{k}.velocity"),
                    v,
                    MIN_RATE_LIMIT,
                    MAX_RATE_LIMIT,
                    "rad/s",
                );
            }
            if let Some(v) = o.acceleration {
                c.positive_within(
                    &format!("{k}.acceleration"),
                    v,
                    MIN_RATE_LIMIT,
                    MAX_RATE_LIMIT,
                    "rad/s^2",
                );
            }
            if j.overrides[..i].iter().any(|p| p.name == o.name) {
                c.fail(
                    &format!("{k}.name"),
                    &o.name,
                    "each joint overridden at most once",
                );
            }
        }
        c.within_open_low("limits.torque.scale", self.torque.scale, 0.0, 1.0, "-");
        let e = &self.ee;
        for (key, v, unit) in [
            ("limits.ee.v0", e.v0, "m/s"),
            ("limits.ee.a0", e.a0, "m/s^2"),
            ("limits.ee.omega0", e.omega0, "rad/s"),
            ("limits.ee.alpha0", e.alpha0, "rad/s^2"),
        ] {
            if let Some(v) = v {
                c.positive_within(key, v, MIN_RATE_LIMIT, MAX_RATE_LIMIT, unit);
            }
        }
        if let Some(v) = self.pseudo_jerk {
            c.positive_within(
                "limits.pseudo_jerk",
                v,
                MIN_RATE_LIMIT,
                MAX_RATE_LIMIT,
                "1/s^2 per unit s",
            );
        }
    }
}
