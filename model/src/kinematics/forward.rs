//! Forward kinematics (position level).

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion};

use crate::robot::{Body, Data, FrameId, JointKind, Model, RobotError};
use crate::spatial::SpatialTransform;

/// `parent_T_child(q) = origin · motion(axis, θ)`: pose of the body frame in
/// its parent's frame (URDF convention), `θ` the joint position
/// ([`BodyJoint::position`](crate::robot::BodyJoint::position): `q[i]`, or
/// `m · q[i] + o` for a mimic joint).
pub fn joint_local_pose(body: &Body, q: &DVector<f64>) -> Isometry3<f64> {
    let j = &body.joint;
    match (j.kind, j.position(q.as_slice())) {
        (JointKind::Revolute | JointKind::Continuous, Some(theta)) => {
            j.origin * UnitQuaternion::from_axis_angle(&j.axis, theta)
        }
        (JointKind::Prismatic, Some(d)) => j.origin * Translation3::from(j.axis.into_inner() * d),
        _ => j.origin,
    }
}

/// A body's pose in its parent's frame ([`joint_local_pose`]; the identity
/// for the root).
fn body_local_pose(body: &Body, q: &DVector<f64>) -> Isometry3<f64> {
    match body.parent {
        Some(_) => joint_local_pose(body, q),
        None => Isometry3::identity(),
    }
}

pub(crate) fn check_len(what: &str, v: &DVector<f64>, n: usize) {
    assert_eq!(
        v.len(),
        n,
        "{what} has length {}, the model has nq = {n}",
        v.len()
    );
}

/// Compute the world pose of every body (`data.body_pose`) and section
/// (`data.section_pose`), and the parent-to-body Plücker transforms
/// (`data.x_parent`).
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &DVector<f64>) {
    check_len("q", q, model.nq());
    for (b, body) in model.bodies().iter().enumerate() {
        let local = body_local_pose(body, q);
        data.x_parent[b] = SpatialTransform::from_pose(&local);
        data.body_pose[b] = match body.parent {
            Some(p) => data.body_pose[p] * local,
            None => local,
        };
    }
    for (s, sec) in model.sections().iter().enumerate() {
        data.section_pose[s] = data.body_pose[sec.body] * sec.placement;
    }
}

/// The part of [`forward_kinematics`] that inverse dynamics reads: the
/// parent-to-body transforms `data.x_parent` and the root's pose
/// `data.body_pose[0]` (the identity), the same values; the other world
/// poses (bodies, sections) are left as they were.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub(crate) fn parent_transforms(model: &Model, data: &mut Data, q: &DVector<f64>) {
    check_len("q", q, model.nq());
    for (b, body) in model.bodies().iter().enumerate() {
        let local = body_local_pose(body, q);
        data.x_parent[b] = SpatialTransform::from_pose(&local);
        if body.parent.is_none() {
            data.body_pose[b] = local;
        }
    }
}

/// World pose of a frame (after [`forward_kinematics`]).
pub fn frame_pose_by_id(model: &Model, data: &Data, frame: FrameId) -> Isometry3<f64> {
    let f = model.frame(frame);
    data.body_pose[f.body] * f.placement
}

/// World pose of a named frame — a link, a section or a frame added with
/// [`Model::add_frame`] — after [`forward_kinematics`].
pub fn frame_pose(model: &Model, data: &Data, name: &str) -> Result<Isometry3<f64>, RobotError> {
    Ok(frame_pose_by_id(model, data, model.require_frame(name)?))
}
