//! Recursive Newton–Euler inverse dynamics (Featherstone 2008, Table 5.1)
//! with the transmitted wrench at every inflatable-link section.

use nalgebra::{DVector, Vector3, Vector6};

use crate::kinematics::motion::{motion_subspace, propagate, propagate_at_rest};
use crate::robot::{Data, FrameId, Model};
use crate::spatial::{angular, cross_force, linear, spatial, SpatialTransform};

use super::section::{Loads, SectionWrench};

/// Backward pass after [`propagate`]: body wrenches, joint torques, section
/// wrenches. `τ = Gᵀ τ_full`: every movable joint contributes
/// `m · Sᵀ f` to the coordinate that drives it (m = 1 unless mimic).
pub(crate) fn backward(model: &Model, data: &mut Data, external: &[ExternalWrench]) {
    backward_with(model, data, external, true);
}

/// [`backward`]; `moving` = false where every body is at rest (`data.v` =
/// 0, [`propagate_at_rest`]): the velocity products v ×* I v are zero
/// and not computed.
fn backward_with(model: &Model, data: &mut Data, external: &[ExternalWrench], moving: bool) {
    for (b, body) in model.bodies().iter().enumerate() {
        data.f[b] = if moving {
            let v = data.v[b];
            let h = body.inertia.apply(&v);
            body.inertia.apply(&data.a[b]) + cross_force(&v, &h)
        } else {
            body.inertia.apply(&data.a[b])
        };
    }
    for e in external {
        let fr = model.frame(e.frame);
        let pose = &data.body_pose[fr.body];
        let p = (pose * fr.placement).translation.vector;
        let f = linear(&e.wrench);
        let n = angular(&e.wrench) + (p - pose.translation.vector).cross(&f);
        let local = spatial(
            &pose.rotation.inverse_transform_vector(&n),
            &pose.rotation.inverse_transform_vector(&f),
        );
        data.f[fr.body] -= local;
    }
    data.loads.tau.fill(0.0);
    for b in (0..model.nbodies()).rev() {
        let body = &model.bodies()[b];
        if let (Some(s), Some(i)) = (motion_subspace(&body.joint), body.joint.q_index) {
            // A mimic joint's transmitted force adds m·Sᵀf to its master's τ.
            data.loads.tau[i] += body.joint.multiplier() * s.dot(&data.f[b]);
        }
        if let Some(p) = body.parent {
            let fp = data.x_parent[b].transpose_apply_force(&data.f[b]);
            data.f[p] += fp;
        }
    }
    if model.nbodies() > 0 {
        let to_base = SpatialTransform::from_pose(&data.body_pose[0].inverse());
        data.loads.root = to_base.apply_force(&data.f[0]);
    }
    for (k, sec) in model.sections().iter().enumerate() {
        let b = sec.body;
        let mut f = data.f[b];
        if sec.proximal.mass > 0.0 {
            // The wall between root and cut is proximal: remove its share.
            if moving {
                let v = data.v[b];
                let h = sec.proximal.apply(&v);
                f -= sec.proximal.apply(&data.a[b]) + cross_force(&v, &h);
            } else {
                f -= sec.proximal.apply(&data.a[b]);
            }
        }
        let x = SpatialTransform::from_pose(&sec.placement);
        data.loads.sections[k] = SectionWrench::from_vector(&x.apply_force(&f));
    }
}

/// Inverse dynamics `τ = M(q) q̈ + h(q, q̇)` for a fixed base under uniform
/// `gravity` (base-frame vector, m/s²; zero in orbit), and the wrench
/// transmitted through every section (see [`SectionWrench`] for the sign).
///
/// Gravity enters as the fictitious base acceleration `a₀ = −g`, so
/// `data.f` and the section wrenches are the true transmitted wrenches.
/// Distal of a section: see [`Section`](crate::robot::Section) (the whole
/// link body at the root section; minus the proximal tube wall otherwise).
///
/// # Panics
/// If a vector's length is not `model.nq()`.
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    gravity: &Vector3<f64>,
) -> &'d Loads {
    let a0: Vector6<f64> = spatial(&Vector3::zeros(), &(-gravity));
    propagate(model, data, q, qd, qdd, &a0);
    backward(model, data, &[]);
    &data.loads
}

/// [`rnea`] at the q of the last forward kinematics (`data.x_parent`,
/// `data.body_pose`) with q̇ = 0 (`τ = M(q) q̈ + g(q)`): the velocity
/// terms of both passes are left out (the same loads up to the sign of
/// zeros).
pub(crate) fn rnea_at_last_q_at_rest<'d>(
    model: &Model,
    data: &'d mut Data,
    qdd: &DVector<f64>,
    gravity: &Vector3<f64>,
) -> &'d Loads {
    let a0: Vector6<f64> = spatial(&Vector3::zeros(), &(-gravity));
    propagate_at_rest(model, data, qdd, &a0);
    backward_with(model, data, &[], false);
    &data.loads
}

/// A wrench the environment applies on the robot at a frame: `[moment;
/// force]` in base axes, the moment about the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench {
    /// Where it acts.
    pub frame: FrameId,
    /// `[moment; force]`, base axes, moment about the frame origin.
    pub wrench: Vector6<f64>,
}

/// [`rnea`] with external wrenches acting on the robot (contact, capture):
/// `τ = M q̈ + h − Σ Jᵀ w_ext`.
pub fn rnea_with_external<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    gravity: &Vector3<f64>,
    external: &[ExternalWrench],
) -> &'d Loads {
    let a0: Vector6<f64> = spatial(&Vector3::zeros(), &(-gravity));
    propagate(model, data, q, qd, qdd, &a0);
    backward(model, data, external);
    &data.loads
}
