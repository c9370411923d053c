//! Nonlinear effects `h(q, q̇)`: Coriolis, centrifugal and gravity torques.

use nalgebra::{DVector, Vector3};

use crate::robot::{Data, Model};

use super::rnea::rnea;

/// `h(q, q̇) = RNEA(q, q̇, 0)`, so that `τ = M(q) q̈ + h(q, q̇)`.
pub fn nonlinear_effects(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    gravity: &Vector3<f64>,
) -> DVector<f64> {
    let zero = DVector::zeros(model.nq());
    rnea(model, data, q, qd, &zero, gravity).tau.clone()
}
