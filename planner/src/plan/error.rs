//! Errors of scene planning: bad input, an unreachable goal, no collision-free path, a
//! final pose from which the EE camera does not see the handle.
//! An infeasible time scaling is not an error but an outcome ([`super::ScenePlan`]).

use thiserror::Error;

use super::camera_check::CameraMiss;
use crate::assemble::AssembleError;
use crate::collision::{CollisionError, MotionError, ShapeError};
use crate::path::PathError;
use crate::rrt::RrtError;

/// Why a scene could not be planned.
#[derive(Debug, Error)]
pub enum PlanError {
    #[error("robot: {0}")]
    Robot(#[from] popup_model::robot::RobotError),
    #[error("scene {file}: {message}")]
    Scene { file: String, message: String },
    #[error("collision geometry: {0}")]
    Shape(#[from] ShapeError),
    #[error("collision check: {0}")]
    Collision(#[from] CollisionError),
    #[error("collision check: {0}")]
    Motion(#[from] MotionError),
    #[error("{what}: {source}")]
    Path {
        what: String,
        #[source]
        source: PathError,
    },
    #[error("start configuration q0 is in collision: {a} vs {b} at {distance:.4} m (clearance {clearance} m)")]
    StartInCollision {
        a: String,
        b: String,
        distance: f64,
        clearance: f64,
    },
    #[error("goal configuration (IK solution) is in collision: {a} vs {b} at {distance:.4} m (clearance {clearance} m); q = {q:?} rad")]
    GoalInCollision {
        a: String,
        b: String,
        distance: f64,
        clearance: f64,
        q: Vec<f64>,
    },
    #[error("no collision-free path to the goal: {0}")]
    NoPath(#[from] RrtError),
    #[error("the joint spline through the path knots still collides after {rounds} densifications ({a} vs {b} at {distance:.4} m, s = {s:.4})")]
    SplineCollides {
        rounds: usize,
        a: String,
        b: String,
        distance: f64,
        s: f64,
    },
    #[error("scene {file}: key `task.goal.camera`: {miss}")]
    CameraView {
        file: String,
        /// What the camera saw and what would help (boxed: the error stays small).
        miss: Box<CameraMiss>,
    },
    #[error(transparent)]
    Assemble(#[from] AssembleError),
    #[error("{what}: {message}")]
    Unsupported { what: String, message: String },
}

impl PlanError {
    pub(crate) fn path(what: impl Into<String>) -> impl FnOnce(PathError) -> PlanError {
        let what = what.into();
        move |source| PlanError::Path { what, source }
    }
}
