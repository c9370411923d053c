//! Planning a scene end to end (what `popup plan` runs): the robot with its payload and
//! limits ([`setup`]), the collision world ([`world`]), the task as a path request
//! ([`goal`]), a collision-free joint route — Cartesian DLS or RRT-Connect — and its C²
//! spline ([`route`]), the end-of-plan camera check ([`camera_check`]), the checked time-optimal retiming (`assemble::retime`), the
//! thesis-law baseline and the clearance margin ([`scene_plan`]), and the plan file
//! ([`file`]).
//!
//! - [`error`] — [`PlanError`].
//! - [`setup`] — [`RobotSetup`]: model, payload, gravity in the base frame, limits.
//! - [`world`] — [`SceneWorld`]: links from the URDF collision geometry, scene bodies.
//! - [`goal`] — [`Request`]: the goal as a Cartesian or joint path in the base frame.
//! - [`route`] — [`Route`]: IK, collision check, RRT fallback, spline re-check.
//! - [`camera_check`] — [`check_camera`]: the EE camera sees the handle at q_end.
//! - [`compensation`] — [`compensate`]: elastostatic set points for the deflected arm.
//! - [`scene_plan`] — [`plan_scene`] and [`ScenePlan`].
//! - [`file`] — [`plan_file`]: the `plan.json` contents, [`trajectory_csv`].

pub mod camera_check;
pub mod compensation;
pub mod error;
pub mod file;
pub mod goal;
pub mod route;
pub mod scene_plan;
pub mod setup;
pub mod world;

pub use camera_check::{camera_sight, check_camera, CameraMiss, CameraSight};
pub use compensation::compensate;
pub use error::PlanError;
pub use file::{plan_file, trajectory_csv};
pub use goal::{request, Request};
pub use route::{route, BoundedKinematics, Route, RouteKind, RouteSettings};
pub use scene_plan::{plan_scene, plan_scene_with, PlanSettings, ScenePlan};
pub use setup::{formulation, RobotSetup};
pub use world::{link_poses, SceneWorld};
