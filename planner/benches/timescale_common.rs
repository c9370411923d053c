//! Shared bench problems: a 7-DOF not-a-knot spline through 5 fixed waypoints
//! with joint velocity and acceleration limits; the space arm of `popup
//! bench` with its 1000 kg payload.
#![allow(dead_code)] // each bench uses its part

use nalgebra::DVector;
use popup_planner::bench_cases;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{Constraint, JointAcceleration, JointVelocity};

pub fn path7() -> CubicSpline {
    let w = [
        [0.0, -0.4, 0.2, -1.2, 0.0, 0.8, 0.0],
        [0.6, -0.1, 0.5, -0.9, 0.4, 1.1, -0.3],
        [1.1, 0.3, 0.1, -1.5, 0.9, 0.7, 0.5],
        [0.7, 0.6, -0.4, -1.0, 0.5, 0.2, 1.0],
        [0.2, 0.2, -0.1, -0.6, -0.2, 0.5, 0.4],
    ];
    let pts: Vec<DVector<f64>> = w.iter().map(|p| DVector::from_row_slice(p)).collect();
    CubicSpline::not_a_knot_uniform(&pts).expect("fixed waypoints")
}

pub fn limits7() -> Vec<Box<dyn Constraint>> {
    vec![
        Box::new(JointVelocity::new(vec![1.7, 1.7, 1.7, 1.7, 2.6, 2.6, 2.6])),
        Box::new(JointAcceleration::new(vec![
            5.0, 5.0, 5.0, 5.0, 8.0, 8.0, 8.0,
        ])),
    ]
}

/// The space arm of `popup bench` ([`bench_cases::space_arm`]:
/// urdf/popup_space7.urdf, 1000 kg at the gripper, in orbit) on its 7-DOF
/// bench path, with the joint velocity, acceleration and torque limits
/// without and with the nominal wrinkling cones (Wielgosz, safety factor 1).
pub fn space_arm() -> bench_cases::SpaceArmCase {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/popup_space7.urdf");
    bench_cases::space_arm(std::path::Path::new(urdf)).expect("the space arm's case")
}
