//! The workspace [`Data`] the algorithms fill in.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix6, Vector6};

use crate::dynamics::pair::RestPass;
use crate::dynamics::{Loads, SectionWrench};
use crate::spatial::SpatialTransform;

use super::model::Model;

/// Per-model scratch space and results (pinocchio-style Model/Data split).
/// Create once per model with [`Data::new`] and reuse.
#[derive(Clone, Debug)]
pub struct Data {
    /// World (base-frame) pose of every body frame, after forward kinematics.
    pub body_pose: Vec<Isometry3<f64>>,
    /// World pose of every section frame, after forward kinematics.
    pub section_pose: Vec<Isometry3<f64>>,
    /// `ⁱX_parent(q)`: Plücker transform from parent to body coordinates.
    pub x_parent: Vec<SpatialTransform>,
    /// Spatial velocity of each body, body coordinates.
    pub v: Vec<Vector6<f64>>,
    /// Spatial acceleration of each body, body coordinates (in RNEA it
    /// includes the fictitious base acceleration `−g`).
    pub a: Vec<Vector6<f64>>,
    /// Wrench transmitted from parent to body across its joint, body coordinates.
    pub f: Vec<Vector6<f64>>,
    /// Output of the last [`rnea`](crate::dynamics::rnea()).
    pub loads: Loads,
    /// Output of the last [`crba`](crate::dynamics::crba()) (joint-space mass matrix).
    pub mass_matrix: DMatrix<f64>,
    pub(crate) composite: Vec<Matrix6<f64>>,
    /// The at-rest pass of [`affine_loads`](crate::dynamics::affine_loads).
    pub(crate) rest: RestPass,
}

impl Data {
    /// Workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let nq = model.nq();
        Self {
            body_pose: vec![Isometry3::identity(); nb],
            section_pose: vec![Isometry3::identity(); model.sections().len()],
            x_parent: vec![SpatialTransform::identity(); nb],
            v: vec![Vector6::zeros(); nb],
            a: vec![Vector6::zeros(); nb],
            f: vec![Vector6::zeros(); nb],
            loads: Loads {
                tau: DVector::zeros(nq),
                sections: vec![SectionWrench::default(); model.sections().len()],
                root: Vector6::zeros(),
            },
            mass_matrix: DMatrix::zeros(nq, nq),
            composite: vec![Matrix6::zeros(); nb],
            rest: RestPass::new(model),
        }
    }
}
