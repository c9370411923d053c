//! Cartesian paths resolved into joint space (Sec. 4.2–4.3 of the thesis).
//!
//! - [`kinematics`]: the [`Kinematics`] trait a robot model implements
//!   (FK, 6×n geometric Jacobian with rows `[v; ω]` in the base frame, limits).
//! - [`cartesian`]: straight line + slerp through waypoint poses, uniform in
//!   arc length/angle.
//! - [`pose_error`]: position error (Eq. 4.12) and quaternion orientation error (Eq. 4.14).
//! - [`dls`]: selectively damped right pseudo-inverse (Eq. 4.17 away from singularities).
//! - [`limits`]: joint-limit objective for the null space.
//! - [`resolve`]: marching DLS differential IK along a path.
//! - [`goal`]: IK to a single pose; the pre-grasp (standoff) pose.
//! - [`cubic`], [`decimate`](mod@decimate): thinning the dense solution to spline knots.
//! - [`plan`]: resolve + decimate in one call.
//! - [`trapezoid`](mod@trapezoid): the trapezoidal velocity law (Eqs. 4.11, 4.13, 4.15) and
//!   the "thesis law duration" baseline.
//!
//! Conventions: SI units, radians, all poses in the robot base frame; path
//! parameter `s ∈ [0, 1]`; the EE z-axis is the approach axis (pointing toward
//! the handle).

pub mod cartesian;
pub mod cubic;
pub mod decimate;
pub mod dls;
pub mod error;
pub mod goal;
mod ik;
pub mod joint_path;
pub mod kinematics;
pub mod limits;
pub mod plan;
pub mod pose_error;
pub mod resolve;
pub mod settings;
mod step;
pub mod trapezoid;

pub use cartesian::{displacement, CartesianPath};
pub use cubic::NotAKnotCubic;
pub use decimate::{decimate, max_deviation, Decimated};
pub use error::PathError;
pub use goal::{approach_line, approach_pose, solve_pose, PoseSolution};
pub use ik::Gradient;
pub use joint_path::JointPath;
pub use kinematics::Kinematics;
pub use limits::{joint_limit_gradient, limit_distance};
pub use plan::{plan_cartesian, CartesianPlan};
pub use pose_error::{quaternion_error, rotation_angle, PoseError};
pub use resolve::{resolve_path, tracking_error};
pub use settings::{DecimationSettings, IkSettings, PathSettings, TaskSpace};
pub use trapezoid::{
    path_thesis_duration, quaternion_law, thesis_law_duration, thesis_speed, trapezoid,
    AngularMeasure, ThesisLaw, ThesisLawDuration, Trapezoid,
};
