//! The scene's task as a path request in the robot base frame: a Cartesian path from
//! the EE pose at q0 (straight lines + slerp through the goal poses) or a joint path.

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion};
use popup_model::scene::{Goal, Scene};

use super::error::PlanError;
use crate::path::{CartesianPath, TaskSpace};

/// What the route must follow.
#[derive(Debug, Clone)]
pub enum Request {
    /// A Cartesian path (base frame) from the EE pose at q0, tracked in `task` space.
    Cartesian {
        path: CartesianPath,
        task: TaskSpace,
    },
    /// Joint waypoints, q0 first.
    Joint { waypoints: Vec<DVector<f64>> },
}

impl Request {
    /// A short name for reports: `cartesian line`, `cartesian waypoints`, `joint path`.
    pub fn kind(&self) -> &'static str {
        match self {
            Request::Cartesian { path, .. } if path.segment_count() == 1 => "cartesian line",
            Request::Cartesian { .. } => "cartesian waypoints",
            Request::Joint { .. } => "joint path",
        }
    }
}

fn pose(xyz: [f64; 3], rot: UnitQuaternion<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), rot)
}

/// The request of `scene`'s goal. `start` is the EE pose at q0 in the base frame.
pub fn request(
    scene: &Scene,
    start: &Isometry3<f64>,
    q0: &DVector<f64>,
) -> Result<Request, PlanError> {
    let base_inv = scene.base_isometry().inverse();
    let to_base = |frame, p: Isometry3<f64>| base_inv * scene.world_from(frame) * p;
    let line = |waypoints: Vec<Isometry3<f64>>, task| {
        CartesianPath::through(&waypoints, CartesianPath::DEFAULT_ROTATION_LENGTH)
            .map(|path| Request::Cartesian { path, task })
            .map_err(PlanError::path("task.goal: the Cartesian path"))
    };
    match &scene.task.goal {
        Goal::Position { xyz, frame } => {
            // Position only: keep the start orientation along the line (not tracked).
            let world = to_base(*frame, pose(*xyz, UnitQuaternion::identity()));
            let goal = Isometry3::from_parts(world.translation, start.rotation);
            line(vec![*start, goal], TaskSpace::Position)
        }
        Goal::Pose { pose: p, frame } => line(
            vec![*start, to_base(*frame, p.to_isometry())],
            TaskSpace::Pose,
        ),
        Goal::Grasp { handle, .. } => {
            let (_, pre) =
                scene
                    .task
                    .goal
                    .grasp_poses(&scene.bodies)
                    .ok_or_else(|| PlanError::Scene {
                        file: scene.source.display().to_string(),
                        message: format!("key `task.goal.handle` = {handle:?}: no such body"),
                    })?;
            line(vec![*start, base_inv * pre], TaskSpace::Pose)
        }
        Goal::CartesianWaypoints { waypoints, frame } => {
            let oriented = waypoints.iter().all(|w| w.rpy.is_some());
            let mut poses = vec![*start];
            for w in waypoints {
                let p = match w.rpy {
                    Some(rpy) => to_base(
                        *frame,
                        popup_model::scene::Pose { xyz: w.xyz, rpy }.to_isometry(),
                    ),
                    None => {
                        let p = to_base(*frame, pose(w.xyz, UnitQuaternion::identity()));
                        Isometry3::from_parts(p.translation, start.rotation)
                    }
                };
                poses.push(p);
            }
            let task = if oriented {
                TaskSpace::Pose
            } else {
                TaskSpace::Position
            };
            line(poses, task)
        }
        Goal::JointPath { waypoints } => {
            let mut out = vec![q0.clone()];
            for (i, w) in waypoints.iter().enumerate() {
                if w.len() != q0.len() {
                    return Err(PlanError::Scene {
                        file: scene.source.display().to_string(),
                        message: format!(
                            "key `task.goal.waypoints[{i}]` has {} values: expected {} (one per joint)",
                            w.len(),
                            q0.len()
                        ),
                    });
                }
                out.push(DVector::from_column_slice(w));
            }
            Ok(Request::Joint { waypoints: out })
        }
    }
}

/// The capture leg of a grasp goal, in the robot base frame: the straight EE path from
/// the pre-grasp pose (where the plan ends) to the grasp pose, which the terminal
/// visual servo drives after the plan (`popup verify`). `None` for other goals.
pub fn capture_leg(scene: &Scene) -> Result<Option<CartesianPath>, PlanError> {
    let Some((grasp, pre)) = scene.task.goal.grasp_poses(&scene.bodies) else {
        return Ok(None);
    };
    let base_inv = scene.base_isometry().inverse();
    CartesianPath::through(
        &[base_inv * pre, base_inv * grasp],
        CartesianPath::DEFAULT_ROTATION_LENGTH,
    )
    .map(Some)
    .map_err(PlanError::path("task.goal: the capture leg"))
}
