//! The problems that `popup bench` and the criterion benches both time (so
//! that their figures are of one problem): a fixed 7-DOF path, and the space
//! arm with 1000 kg at its gripper, in orbit, on it.

use std::path::{Path, PathBuf};

use nalgebra::{DVector, Vector3};
use popup_model::beam::{BeamError, Formulation};
use popup_model::robot::{load_robot, Payload, RobotError};

use crate::assemble::{constraints, section_limits, RobotLimits};
use crate::robot::RobotDynamics;
use crate::spline::{CubicSpline, SplineError};
use crate::timescale::{Constraint, JointAcceleration, JointVelocity};

/// What stops a bench case from being built.
#[derive(Debug, thiserror::Error)]
pub enum BenchCaseError {
    #[error("the bench path: {source}")]
    Path {
        #[source]
        source: SplineError,
    },
    #[error("the space arm ({file}): {source}")]
    Robot {
        file: PathBuf,
        #[source]
        source: Box<RobotError>,
    },
    #[error("the space arm's wrinkling limits: {source}")]
    Sections {
        #[source]
        source: BeamError,
    },
}

/// The waypoints of [`bench_path`], in degrees, at s = 0, 1/4, …, 1.
pub const BENCH_WAYPOINTS_DEG: [[f64; 7]; 5] = [
    [0.0, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0],
    [15.0, 40.0, -10.0, 50.0, 20.0, 20.0, 10.0],
    [30.0, 35.0, 10.0, 70.0, -10.0, 35.0, 20.0],
    [20.0, 50.0, 20.0, 40.0, 10.0, 25.0, -10.0],
    [40.0, 45.0, 5.0, 55.0, 30.0, 30.0, 0.0],
];

/// The 7-DOF path's joint velocity limit (rad/s, every joint).
pub const BENCH_VELOCITY: f64 = 0.5;

/// The 7-DOF path's joint acceleration limit (rad/s², every joint).
pub const BENCH_ACCELERATION: f64 = 1.0;

/// [`BENCH_WAYPOINTS_DEG`] in radians.
pub fn bench_waypoints() -> Vec<DVector<f64>> {
    BENCH_WAYPOINTS_DEG
        .iter()
        .map(|w| DVector::from_iterator(7, w.iter().map(|d| d.to_radians())))
        .collect()
}

/// The 7-DOF bench path: a not-a-knot spline through [`bench_waypoints`]
/// (uniform in s on [0, 1]).
pub fn bench_path() -> Result<CubicSpline, BenchCaseError> {
    CubicSpline::not_a_knot_uniform(&bench_waypoints())
        .map_err(|source| BenchCaseError::Path { source })
}

/// The 7-DOF path's limits: [`BENCH_VELOCITY`] and [`BENCH_ACCELERATION`]
/// on every joint.
pub fn bench_kinematic_limits() -> Vec<Box<dyn Constraint>> {
    vec![
        Box::new(JointVelocity::new(vec![BENCH_VELOCITY; 7])),
        Box::new(JointAcceleration::new(vec![BENCH_ACCELERATION; 7])),
    ]
}

/// The space arm's bench case.
pub struct SpaceArmCase {
    /// [`bench_path`].
    pub path: CubicSpline,
    /// 1000 kg at 0.25 m on the gripper's z axis, no gravity.
    pub dynamics: RobotDynamics,
    /// Joint velocity, acceleration and torque limits of the model.
    pub plain: Vec<Box<dyn Constraint>>,
    /// The same and the nominal wrinkling cones (Wielgosz, safety factor 1).
    pub wrinkling: Vec<Box<dyn Constraint>>,
}

/// The space arm of `urdf` (`urdf/popup_space7.urdf` with its sidecar) on
/// [`bench_path`].
pub fn space_arm(urdf: &Path) -> Result<SpaceArmCase, BenchCaseError> {
    let robot = |source| BenchCaseError::Robot {
        file: urdf.to_path_buf(),
        source: Box::new(source),
    };
    let mut model = load_robot(urdf).map_err(robot)?;
    model
        .attach_payload(
            "gripper_link",
            &Payload::point(1000.0, Vector3::new(0.0, 0.0, 0.25)),
        )
        .map_err(robot)?;
    let ee = model.require_frame("ee").map_err(robot)?;
    let limits =
        RobotLimits::of_model(&model).with_nominal_wrinkling(&model, Formulation::Wielgosz, 1.0);
    let sections = section_limits(&model, limits.wrinkling.as_ref())
        .map_err(|source| BenchCaseError::Sections { source })?;
    let wrinkling = constraints(&model, &limits, &sections);
    let mut no_cones = limits.clone();
    no_cones.wrinkling = None;
    Ok(SpaceArmCase {
        path: bench_path()?,
        dynamics: RobotDynamics::new(&model, ee, Vector3::zeros()),
        plain: constraints(&model, &no_cones, &[]),
        wrinkling,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_space_arm_case_has_the_wrinkling_cones_in_one_set_only() {
        let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/popup_space7.urdf");
        let case = space_arm(&urdf).expect("the shipped space arm");
        let names =
            |c: &[Box<dyn Constraint>]| c.iter().map(|c| c.name().to_string()).collect::<Vec<_>>();
        let (plain, full) = (names(&case.plain), names(&case.wrinkling));
        assert!(!plain.contains(&"wrinkling".to_string()), "{plain:?}");
        assert_eq!(
            full.iter().filter(|n| *n == "wrinkling").count(),
            1,
            "{full:?}"
        );
        assert_eq!(full.len(), plain.len() + 1, "{plain:?} / {full:?}");
    }

    #[test]
    fn a_missing_urdf_is_an_error_that_names_it() {
        let Err(e) = space_arm(Path::new("/nonexistent/space7.urdf")) else {
            panic!("a missing URDF must not load");
        };
        assert!(e.to_string().contains("/nonexistent/space7.urdf"), "{e}");
    }
}
