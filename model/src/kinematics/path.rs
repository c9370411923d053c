//! Path derivatives of a frame along a joint path `q(s)` (DESIGN.md
//! "Loads along a path").

use nalgebra::{DVector, Vector3};

use crate::robot::{Data, FrameId, Model};

use super::motion::{forward_motion, frame_classical_acceleration, frame_velocity};
use crate::spatial::{angular, linear};

/// Derivatives of a frame's position `p(s)` and orientation along a path,
/// in base axes: returns `(p′, p″, ω′, ω″)` with
/// `p′ = J_v q′`, `p″ = J_v q″ + (dJ_v/ds) q′`, `ω′ = J_ω q′`,
/// `ω″ = J_ω q″ + (dJ_ω/ds) q′`.
///
/// Computed as the frame's velocity and classical acceleration with
/// `q̇ = q′`, `q̈ = q″` and no gravity. Then along the path with `a = s̈`,
/// `b = ṡ²`: `ṗ = p′√b`, `p̈ = p′a + p″b` (and the same for ω).
pub fn frame_path_derivatives(
    model: &Model,
    data: &mut Data,
    frame: FrameId,
    q: &DVector<f64>,
    dq_ds: &DVector<f64>,
    ddq_ds: &DVector<f64>,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    forward_motion(model, data, q, dq_ds, ddq_ds);
    let v = frame_velocity(model, data, frame);
    let (w2, p2) = frame_classical_acceleration(model, data, frame);
    (linear(&v), p2, angular(&v), w2)
}
