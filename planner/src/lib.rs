//! popup-planner: paths (Cartesian + differential IK, RRT-Connect), collisions
//! (parry3d), time-optimal scaling under wrinkling cones, plan assembly.
//!
//! - [`path`] — Cartesian paths, DLS IK, knots, the thesis' trapezoid law.
//! - [`collision`] — the parry3d world of robot links and scene bodies.
//! - [`rrt`] — RRT-Connect in joint space with shortcutting and smoothing.
//! - [`robot`] — the traits above implemented for a popup-model robot.

pub mod collision;
pub mod path;
pub mod robot;
pub mod rrt;
