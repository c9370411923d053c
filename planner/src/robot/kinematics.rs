//! [`Kinematics`] of a robot model's EE frame, for the differential IK.

use std::sync::Mutex;

use nalgebra::{DVector, Isometry3, Matrix6xX};
use popup_model::kinematics::{
    forward_kinematics, frame_jacobian, frame_pose_by_id, ReferenceFrame,
};
use popup_model::robot::{Data, FrameId, Model};

use crate::path::Kinematics;

/// A robot model seen through one frame (the EE), with its joint limits.
pub struct RobotKinematics<'m> {
    model: &'m Model,
    frame: FrameId,
    lower: DVector<f64>,
    upper: DVector<f64>,
    data: Mutex<Data>,
}

impl<'m> RobotKinematics<'m> {
    /// The kinematics of `frame` of `model`.
    pub fn new(model: &'m Model, frame: FrameId) -> Self {
        Self {
            model,
            frame,
            lower: model.lower_limits(),
            upper: model.upper_limits(),
            data: Mutex::new(Data::new(model)),
        }
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.model
    }

    fn with_data<T>(&self, f: impl FnOnce(&mut Data) -> T) -> T {
        // A poisoned lock only means another thread panicked mid-update; the
        // workspace is fully rewritten by every algorithm, so reuse it.
        let mut guard = self.data.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut guard)
    }
}

impl Kinematics for RobotKinematics<'_> {
    fn dof(&self) -> usize {
        self.model.nq()
    }

    fn ee_pose(&self, q: &DVector<f64>) -> Isometry3<f64> {
        self.with_data(|data| {
            forward_kinematics(self.model, data, q);
            frame_pose_by_id(self.model, data, self.frame)
        })
    }

    /// popup-model gives rows `[ω; v]`; the path module wants `[v; ω]`.
    fn ee_jacobian(&self, q: &DVector<f64>) -> Matrix6xX<f64> {
        let j = self.with_data(|data| {
            frame_jacobian(self.model, data, q, self.frame, ReferenceFrame::Base)
        });
        let mut out = Matrix6xX::zeros(j.ncols());
        out.rows_mut(0, 3).copy_from(&j.rows(3, 3));
        out.rows_mut(3, 3).copy_from(&j.rows(0, 3));
        out
    }

    fn lower(&self) -> &DVector<f64> {
        &self.lower
    }

    fn upper(&self) -> &DVector<f64> {
        &self.upper
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use popup_model::robot::load_robot;

    /// Row order: the linear rows must be the finite difference of the EE position.
    #[test]
    fn jacobian_rows_are_linear_then_angular() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/popup_space7.urdf");
        let model = load_robot(urdf).unwrap();
        let kin = RobotKinematics::new(&model, model.frame_id("ee").unwrap());
        let q = DVector::from_vec(vec![0.1, 0.5, -0.2, 1.0, 0.3, 0.4, -0.1]);
        let j = kin.ee_jacobian(&q);
        let h = 1e-6;
        for c in 0..7 {
            let mut qp = q.clone();
            qp[c] += h;
            let mut qm = q.clone();
            qm[c] -= h;
            let dp = (kin.ee_pose(&qp).translation.vector - kin.ee_pose(&qm).translation.vector)
                / (2.0 * h);
            assert!(
                (dp - j.fixed_view::<3, 1>(0, c)).norm() < 1e-6,
                "column {c}"
            );
        }
    }
}
