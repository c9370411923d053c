//! Shared bench problems: a 7-DOF not-a-knot spline through 5 fixed waypoints
//! with joint velocity and acceleration limits; the space arm of `popup
//! bench` with its 1000 kg payload.
#![allow(dead_code)] // each bench uses its part

use nalgebra::{DVector, Vector3};
use popup_model::beam::Formulation;
use popup_model::robot::{load_robot, Payload};
use popup_planner::assemble::{constraints, section_limits, RobotLimits};
use popup_planner::robot::RobotDynamics;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{Constraint, JointAcceleration, JointVelocity, PathDynamics};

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

/// The space arm of `popup bench` (urdf/popup_space7.urdf, 1000 kg at the
/// gripper, in orbit) on its 7-DOF bench path: `f` gets the path, the
/// dynamics, and the joint velocity, acceleration and torque limits without
/// and with the nominal wrinkling cones (Wielgosz, safety factor 1).
pub fn with_space_arm<R>(
    f: impl FnOnce(&CubicSpline, &dyn PathDynamics, &[Box<dyn Constraint>], &[Box<dyn Constraint>]) -> R,
) -> R {
    let deg = |v: [f64; 7]| DVector::from_iterator(7, v.iter().map(|d| d.to_radians()));
    let path = CubicSpline::not_a_knot_uniform(&[
        deg([0.0, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0]),
        deg([15.0, 40.0, -10.0, 50.0, 20.0, 20.0, 10.0]),
        deg([30.0, 35.0, 10.0, 70.0, -10.0, 35.0, 20.0]),
        deg([20.0, 50.0, 20.0, 40.0, 10.0, 25.0, -10.0]),
        deg([40.0, 45.0, 5.0, 55.0, 30.0, 30.0, 0.0]),
    ])
    .expect("bench path");
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/popup_space7.urdf");
    let mut model = load_robot(std::path::Path::new(urdf)).expect("space arm");
    model
        .attach_payload(
            "gripper_link",
            &Payload::point(1000.0, Vector3::new(0.0, 0.0, 0.25)),
        )
        .expect("payload");
    let ee = model.require_frame("ee").expect("ee");
    let dynamics = RobotDynamics::new(&model, ee, Vector3::zeros());
    let limits =
        RobotLimits::of_model(&model).with_nominal_wrinkling(&model, Formulation::Wielgosz, 1.0);
    let sections = section_limits(&model, limits.wrinkling.as_ref()).expect("sections");
    let full = constraints(&model, &limits, &sections);
    let mut no_cones = limits.clone();
    no_cones.wrinkling = None;
    let plain = constraints(&model, &no_cones, &[]);
    f(&path, &dynamics, &plain, &full)
}
