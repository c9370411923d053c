//! Settings of the Cartesian path resolver (typed, with defaults and validation).

use serde::{Deserialize, Serialize};

use super::error::PathError;

/// Which components of the EE pose the differential IK tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskSpace {
    /// Position and orientation (6 task rows). For a 7-DOF arm this leaves one
    /// redundant degree of freedom for the null-space objective.
    #[default]
    Pose,
    /// Position only (3 task rows), e.g. the 3-DOF prototype of Sec. 4.2.
    Position,
}

/// Differential-IK settings (damped least squares, Eqs. 4.16–4.17).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IkSettings {
    /// Tracked task components.
    pub task: TaskSpace,
    /// Largest EE translation per march step along the path, m.
    pub max_step_length: f64,
    /// Largest EE rotation per march step along the path, rad.
    pub max_step_angle: f64,
    /// Weight of the angular task rows against the linear ones, m/rad
    /// (makes the singular values of the weighted Jacobian homogeneous in m).
    pub rotation_weight: f64,
    /// Feedback gain `K ∈ (0, 1]` on the pose error in `Δx + K·e`.
    pub error_gain: f64,
    /// Largest damping factor `λ_max` (m) of the selective DLS.
    pub max_damping: f64,
    /// Singular value `ε` (m) below which a direction is damped.
    pub singular_threshold: f64,
    /// A path point counts as tracked when the EE is within this distance, m.
    pub position_tolerance: f64,
    /// … and within this rotation angle, rad.
    pub orientation_tolerance: f64,
    /// Corrective DLS iterations allowed per path point.
    pub max_corrections: usize,
    /// DLS iterations allowed for a single pose goal.
    pub max_iterations: usize,
    /// Iterations without improving the best error before a target is declared unreachable.
    pub stall_iterations: usize,
    /// Largest joint move per iteration, rad (m for prismatic joints).
    pub max_joint_step: f64,
    /// Gain of the null-space objective "stay away from the joint limits",
    /// joint motion (rad) per metre of weighted EE motion per unit gradient; 0 disables.
    pub limit_gain: f64,
    /// Gain of the optional user gradient (e.g. clearance), same units; 0 disables.
    pub objective_gain: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            task: TaskSpace::Pose,
            max_step_length: 0.005,
            max_step_angle: 0.01,
            rotation_weight: 1.0,
            error_gain: 1.0,
            max_damping: 0.05,
            singular_threshold: 0.05,
            position_tolerance: 1e-5,
            orientation_tolerance: 1e-5,
            max_corrections: 50,
            max_iterations: 2000,
            stall_iterations: 40,
            max_joint_step: 0.1,
            limit_gain: 20.0,
            objective_gain: 1.0,
        }
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), PathError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PathError::InvalidSettings {
            field,
            value,
            expected: "a finite value > 0",
        })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), PathError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PathError::InvalidSettings {
            field,
            value,
            expected: "a finite value >= 0",
        })
    }
}

fn at_least_one(field: &'static str, value: usize) -> Result<(), PathError> {
    if value >= 1 {
        Ok(())
    } else {
        Err(PathError::InvalidSettings {
            field,
            value: value as f64,
            expected: "an integer >= 1",
        })
    }
}

impl IkSettings {
    /// Check every field's range.
    pub fn validate(&self) -> Result<(), PathError> {
        positive("ik.max_step_length", self.max_step_length)?;
        positive("ik.max_step_angle", self.max_step_angle)?;
        positive("ik.rotation_weight", self.rotation_weight)?;
        if !(self.error_gain.is_finite() && self.error_gain > 0.0 && self.error_gain <= 1.0) {
            return Err(PathError::InvalidSettings {
                field: "ik.error_gain",
                value: self.error_gain,
                expected: "a gain in (0, 1]",
            });
        }
        non_negative("ik.max_damping", self.max_damping)?;
        positive("ik.singular_threshold", self.singular_threshold)?;
        positive("ik.position_tolerance", self.position_tolerance)?;
        positive("ik.orientation_tolerance", self.orientation_tolerance)?;
        at_least_one("ik.max_corrections", self.max_corrections)?;
        at_least_one("ik.max_iterations", self.max_iterations)?;
        at_least_one("ik.stall_iterations", self.stall_iterations)?;
        positive("ik.max_joint_step", self.max_joint_step)?;
        non_negative("ik.limit_gain", self.limit_gain)?;
        non_negative("ik.objective_gain", self.objective_gain)?;
        Ok(())
    }
}

/// How the dense IK solution is thinned to spline knots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DecimationSettings {
    /// Largest allowed joint deviation of the not-a-knot cubic through the
    /// knots from the dense IK samples, rad (m for prismatic joints).
    pub tolerance: f64,
    /// Fewest knots kept (spread uniformly in `s`; waypoints always kept).
    pub min_knots: usize,
    /// Most knots allowed; exceeding it is an error.
    pub max_knots: usize,
}

impl Default for DecimationSettings {
    fn default() -> Self {
        DecimationSettings {
            tolerance: 1e-4,
            min_knots: 20,
            max_knots: 60,
        }
    }
}

impl DecimationSettings {
    /// Check every field's range.
    pub fn validate(&self) -> Result<(), PathError> {
        positive("decimation.tolerance", self.tolerance)?;
        if self.min_knots < 2 {
            return Err(PathError::InvalidSettings {
                field: "decimation.min_knots",
                value: self.min_knots as f64,
                expected: "an integer >= 2",
            });
        }
        if self.max_knots < self.min_knots {
            return Err(PathError::InvalidSettings {
                field: "decimation.max_knots",
                value: self.max_knots as f64,
                expected: "an integer >= decimation.min_knots",
            });
        }
        Ok(())
    }
}

/// All settings of [`super::plan_cartesian`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PathSettings {
    /// Differential IK.
    pub ik: IkSettings,
    /// Knot decimation.
    pub decimation: DecimationSettings,
}

impl PathSettings {
    /// Check every field's range.
    pub fn validate(&self) -> Result<(), PathError> {
        self.ik.validate()?;
        self.decimation.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        PathSettings::default().validate().unwrap();
    }

    #[test]
    fn bad_fields_are_named() {
        let s = IkSettings {
            max_step_length: 0.0,
            ..IkSettings::default()
        };
        match s.validate() {
            Err(PathError::InvalidSettings { field, .. }) => {
                assert_eq!(field, "ik.max_step_length")
            }
            other => panic!("unexpected {other:?}"),
        }
        let d = DecimationSettings {
            min_knots: 30,
            max_knots: 10,
            ..DecimationSettings::default()
        };
        assert!(matches!(
            d.validate(),
            Err(PathError::InvalidSettings {
                field: "decimation.max_knots",
                ..
            })
        ));
        let g = IkSettings {
            error_gain: 1.5,
            ..IkSettings::default()
        };
        assert!(g.validate().is_err());
    }

    #[test]
    fn settings_deserialize_with_defaults_and_reject_unknown_keys() {
        let s: PathSettings =
            serde_json::from_str(r#"{"ik": {"task": "position", "max_step_length": 0.002}}"#)
                .unwrap();
        assert_eq!(s.ik.task, TaskSpace::Position);
        assert_eq!(s.ik.max_step_length, 0.002);
        assert_eq!(s.ik.max_step_angle, IkSettings::default().max_step_angle);
        assert_eq!(s.decimation, DecimationSettings::default());
        assert!(serde_json::from_str::<PathSettings>(r#"{"ik": {"max_step": 0.1}}"#).is_err());
    }
}
