//! Shared bench problems, the same as `popup bench`'s: a 7-DOF not-a-knot
//! spline through 5 fixed waypoints with joint velocity and acceleration
//! limits; the space arm with its 1000 kg payload.
#![allow(dead_code)] // each bench uses its part

use popup_planner::bench_cases;
use popup_planner::spline::CubicSpline;

/// `popup bench`'s 7-DOF path ([`bench_cases::bench_path`]).
pub fn path7() -> CubicSpline {
    bench_cases::bench_path().expect("fixed waypoints")
}

/// The space arm of `popup bench` ([`bench_cases::space_arm`]:
/// urdf/popup_space7.urdf, 1000 kg at the gripper, in orbit) on its 7-DOF
/// bench path, with the joint velocity, acceleration and torque limits
/// without and with the nominal wrinkling cones (Wielgosz, safety factor 1).
pub fn space_arm() -> bench_cases::SpaceArmCase {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/popup_space7.urdf");
    bench_cases::space_arm(std::path::Path::new(urdf)).expect("the space arm's case")
}
