//! Load estimation from motor torques (thesis Sec. 4.1.1, Fig. 4.1): the
//! wrench the environment applies at a frame, from the measured joint
//! torques and the rigid model.
//!
//! With the model's torques τ_m = M(q) q̈ + h(q, q̇) (RNEA, gravity included,
//! no external load) and the measured τ, the external wrench w at the frame
//! satisfies Jᵀ w = τ_m − τ ([`super::rnea_with_external`]'s convention). With
//! fewer than six joints only the force is estimated (the moment taken as
//! zero: a payload or a push at the EE); the least-squares solution of
//! J_vᵀ f = τ_m − τ is f = (J_v J_vᵀ + λ² I)⁻¹ J_v (τ_m − τ).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};

use crate::kinematics::{frame_jacobian, ReferenceFrame};
use crate::robot::{Data, FrameId, Model};

use super::rnea;

/// Regularisation λ of the least squares (N·m scale; tiny: only keeps a
/// singular arm from dividing by zero).
const DAMPING: f64 = 1e-9;

/// The external wrench `[moment; force]` (base axes, moment about the frame
/// origin) at `frame` that explains the measured joint torques `tau` at
/// (q, q̇, q̈) under `gravity`; the moment is zero with fewer than six joints.
#[allow(clippy::too_many_arguments)]
pub fn external_wrench(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    tau: &DVector<f64>,
    gravity: &Vector3<f64>,
    frame: FrameId,
) -> Vector6<f64> {
    let tau_model = rnea(model, data, q, qd, qdd, gravity).tau.clone();
    let residual = tau_model - tau;
    let j = frame_jacobian(model, data, q, frame, ReferenceFrame::Base);
    let nq = model.nq();
    if nq >= 6 {
        let jm = DMatrix::from_iterator(6, nq, j.iter().copied());
        let a = &jm * jm.transpose() + DMatrix::identity(6, 6) * DAMPING;
        let w = a
            .lu()
            .solve(&(&jm * &residual))
            .unwrap_or_else(|| DVector::zeros(6));
        return Vector6::from_iterator(w.iter().copied());
    }
    let jv = DMatrix::from_iterator(3, nq, j.fixed_rows::<3>(3).iter().copied());
    let a: Matrix3<f64> = Matrix3::from_iterator((&jv * jv.transpose()).iter().copied())
        + Matrix3::identity() * DAMPING;
    let b = &jv * &residual;
    let f = a
        .lu()
        .solve(&Vector3::new(b[0], b[1], b[2]))
        .unwrap_or_else(Vector3::zeros);
    Vector6::new(0.0, 0.0, 0.0, f.x, f.y, f.z)
}
