//! popup-planner: paths (Cartesian + differential IK, RRT-Connect), collisions
//! (parry3d), time-optimal scaling under wrinkling cones, plan assembly.
//!
//! - [`path`] — Cartesian paths, DLS IK, knots, the thesis' trapezoid law.
//! - [`collision`] — the parry3d world of robot links and scene bodies.
//! - [`rrt`] — RRT-Connect in joint space with shortcutting and smoothing.
//! - [`spline`] — C² cubic splines with not-a-knot ends.
//! - [`timescale`] — the canonical constraint form, SOCP and reachability solvers,
//!   sampling and post-check.
//! - [`robot`] — the traits above implemented for a popup-model robot.
//! - [`assemble`] — limits → constraints → checked time scaling → plan samples.
//! - [`bench_cases`] — the problems `popup bench` and the criterion benches time.
//! - [`plan`] — a scene end to end: robot, collision world, route (IK or RRT), retiming,
//!   the plan file.

pub mod assemble;
pub mod bench_cases;
pub mod collision;
pub mod path;
pub mod plan;
pub mod robot;
pub mod rrt;
pub mod spline;
pub mod timescale;
