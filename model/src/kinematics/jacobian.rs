//! Geometric Jacobians of frames.

use nalgebra::{DVector, Matrix6xX, Vector3};

use crate::robot::{Data, FrameId, JointKind, Model};

use super::forward::forward_kinematics;

/// In which axes a frame Jacobian expresses `[ω; v]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ReferenceFrame {
    /// Base (world) axes: `ω` and the velocity of the frame origin in the base frame.
    #[default]
    Base,
    /// The frame's own axes: `ω` and the frame origin's velocity, both
    /// expressed in the frame.
    Local,
}

/// Geometric Jacobian `J(q)` (6 × nq) of a frame: `[ω; v] = J q̇`, rows
/// `[angular; linear]`, `v` the velocity of the frame origin. Runs
/// [`forward_kinematics`] at `q`.
///
/// Column of a revolute joint with world axis `a` through `p_j`:
/// `[a; a × (p − p_j)]`; of a prismatic joint: `[0; a]`. A mimic joint adds
/// `m ×` its column to its master's (`J = J_full G`, G the coupling matrix).
pub fn frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    frame: FrameId,
    reference: ReferenceFrame,
) -> Matrix6xX<f64> {
    forward_kinematics(model, data, q);
    let f = model.frame(frame);
    let pose = data.body_pose[f.body] * f.placement;
    let p = pose.translation.vector;
    let mut jac = Matrix6xX::zeros(model.nq());
    let mut b = Some(f.body);
    while let Some(i) = b {
        let body = &model.bodies()[i];
        if let Some(qi) = body.joint.q_index {
            let bp = &data.body_pose[i];
            let a = bp.rotation * body.joint.axis.into_inner();
            let (w, v) = match body.joint.kind {
                JointKind::Prismatic => (Vector3::zeros(), a),
                _ => (a, a.cross(&(p - bp.translation.vector))),
            };
            let (w, v) = match reference {
                ReferenceFrame::Base => (w, v),
                ReferenceFrame::Local => (
                    pose.rotation.inverse_transform_vector(&w),
                    pose.rotation.inverse_transform_vector(&v),
                ),
            };
            let m = body.joint.multiplier();
            let mut w_col = jac.fixed_view_mut::<3, 1>(0, qi);
            w_col += w * m;
            let mut v_col = jac.fixed_view_mut::<3, 1>(3, qi);
            v_col += v * m;
        }
        b = body.parent;
    }
    jac
}
