//! Velocity and acceleration propagation (Featherstone 2008, Table 5.1,
//! forward pass of the RNEA).

use nalgebra::{DVector, Vector3, Vector6};

use crate::robot::{BodyJoint, Data, FrameId, JointKind, Model};
use crate::spatial::{angular, cross_motion, linear, spatial, SpatialTransform};

use super::forward::{check_len, forward_kinematics};

/// Motion subspace `S` of a joint in body coordinates (`None` for fixed):
/// `[axis; 0]` for revolute/continuous, `[0; axis]` for prismatic.
#[inline]
pub fn motion_subspace(joint: &BodyJoint) -> Option<Vector6<f64>> {
    let a = joint.axis.into_inner();
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => Some(spatial(&a, &Vector3::zeros())),
        JointKind::Prismatic => Some(spatial(&Vector3::zeros(), &a)),
        JointKind::Fixed => None,
    }
}

/// Forward pass: FK, then body velocities `data.v` and accelerations
/// `data.a` with the base accelerating at `a_base` (body 0 coordinates). A
/// mimic joint's motion subspace is scaled by its multiplier: `S m` per unit
/// of its master's coordinate.
pub(crate) fn propagate(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    a_base: &Vector6<f64>,
) {
    forward_kinematics(model, data, q);
    propagate_motion(model, data, qd, qdd, a_base);
}

/// [`propagate`] without the forward kinematics: `data.x_parent` must hold
/// the transforms at the wanted q already.
pub(crate) fn propagate_motion(
    model: &Model,
    data: &mut Data,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    a_base: &Vector6<f64>,
) {
    check_len("q̇", qd, model.nq());
    check_len("q̈", qdd, model.nq());
    for (b, body) in model.bodies().iter().enumerate() {
        let (mut v, mut a) = match body.parent {
            Some(p) => (
                data.x_parent[b].apply_motion(&data.v[p]),
                data.x_parent[b].apply_motion(&data.a[p]),
            ),
            None => (Vector6::zeros(), *a_base),
        };
        if let (Some(s), Some(i)) = (motion_subspace(&body.joint), body.joint.q_index) {
            // A mimic joint moves at m·q̇ᵢ, m·q̈ᵢ (m = 1 for an independent joint).
            let s = s * body.joint.multiplier();
            let vj = s * qd[i];
            v += vj;
            a += s * qdd[i] + cross_motion(&v, &vj);
        }
        data.v[b] = v;
        data.a[b] = a;
    }
}

/// [`propagate_motion`] at q̇ = 0: `data.v` = 0 and `data.a` = ⁱX_p a_p +
/// S q̈ᵢ (the velocity terms vanish and are not computed; the accelerations
/// equal [`propagate_motion`]'s with a zero q̇ up to the sign of zeros).
pub(crate) fn propagate_at_rest(
    model: &Model,
    data: &mut Data,
    qdd: &DVector<f64>,
    a_base: &Vector6<f64>,
) {
    check_len("q̈", qdd, model.nq());
    for (b, body) in model.bodies().iter().enumerate() {
        let mut a = match body.parent {
            Some(p) => data.x_parent[b].apply_motion(&data.a[p]),
            None => *a_base,
        };
        if let (Some(s), Some(i)) = (motion_subspace(&body.joint), body.joint.q_index) {
            a += s * body.joint.multiplier() * qdd[i];
        }
        data.v[b] = Vector6::zeros();
        data.a[b] = a;
    }
}

/// Body spatial velocities (`data.v`) and accelerations (`data.a`), body
/// coordinates, for a fixed base and no gravity; includes FK.
pub fn forward_motion(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) {
    propagate(model, data, q, qd, qdd, &Vector6::zeros());
}

fn frame_transform(model: &Model, frame: FrameId) -> (usize, SpatialTransform) {
    let f = model.frame(frame);
    (f.body, SpatialTransform::from_pose(&f.placement))
}

/// `[ω; v]` of a frame in world axes, `v` the velocity of the frame origin
/// (after [`forward_motion`]).
pub fn frame_velocity(model: &Model, data: &Data, frame: FrameId) -> Vector6<f64> {
    let (b, x) = frame_transform(model, frame);
    let vf = x.apply_motion(&data.v[b]);
    let r = (data.body_pose[b] * model.frame(frame).placement).rotation;
    spatial(&(r * angular(&vf)), &(r * linear(&vf)))
}

/// Classical angular acceleration `ω̇` and linear acceleration `p̈` of the
/// frame origin, world axes (after [`forward_motion`]):
/// `p̈ = a_lin + ω × v_lin` of the spatial acceleration in the frame
/// (Featherstone 2008, Eq. 2.47).
pub fn frame_classical_acceleration(
    model: &Model,
    data: &Data,
    frame: FrameId,
) -> (Vector3<f64>, Vector3<f64>) {
    let (b, x) = frame_transform(model, frame);
    let vf = x.apply_motion(&data.v[b]);
    let af = x.apply_motion(&data.a[b]);
    let r = (data.body_pose[b] * model.frame(frame).placement).rotation;
    let lin = linear(&af) + angular(&vf).cross(&linear(&vf));
    (r * angular(&af), r * lin)
}
