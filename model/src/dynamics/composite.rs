//! The composite rigid body of the whole arm with its joints locked.

use nalgebra::DVector;

use crate::kinematics::forward_kinematics;
use crate::robot::{Data, Model};
use crate::spatial::SpatialInertia;

/// Spatial inertia of every body of `model` (payloads included) at configuration `q`,
/// rigidly joined, in the robot base frame: Σᵢ ᵇXᵢ* Iᵢ ⁱXᵦ (Featherstone, *Rigid Body
/// Dynamics Algorithms*, Sec. 2.13: the inertia of a rigid assembly is the sum of its
/// parts' inertias expressed in one frame). It is what a controller holding the base
/// moves when the joints hold, the composite-rigid-body inertia of the root in CRBA.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn composite_inertia(model: &Model, data: &mut Data, q: &DVector<f64>) -> SpatialInertia {
    forward_kinematics(model, data, q);
    model
        .bodies()
        .iter()
        .zip(&data.body_pose)
        .fold(SpatialInertia::zero(), |acc, (b, pose)| {
            acc.combined(&b.inertia.transformed(pose))
        })
}
