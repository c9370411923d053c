//! The two inverse dynamics of [`super::affine_loads`] at one q in one
//! traversal: at rest with q̈ = q′ (`W_a + W_c`) and moving with q̇ = q′,
//! q̈ = q″ (`W_b + W_c`).
//!
//! Each body's transform, inertia and joint are read once for both; every
//! quantity is the same expression, in the same order, as in
//! [`super::rnea`]'s passes (`propagate_at_rest` + the backward pass at
//! rest, `propagate_motion` + the moving backward pass): the same loads bit
//! for bit. Without gravity (in orbit) the at-rest pass's accelerations and
//! wrenches are the moving pass's velocities and momenta, read there.

use nalgebra::{DVector, Vector3, Vector6};

use crate::kinematics::forward::check_len;
use crate::kinematics::motion::motion_subspace;
use crate::robot::{Data, Model};
use crate::spatial::{cross_force, cross_motion, spatial, SpatialTransform};

use super::section::{Loads, SectionWrench};

/// The at-rest pass's accelerations, wrenches and loads (the moving pass
/// fills [`Data::v`], [`Data::a`], [`Data::f`] and [`Data::loads`], as
/// [`super::rnea()`] does).
#[derive(Clone, Debug)]
pub(crate) struct RestPass {
    pub a: Vec<Vector6<f64>>,
    pub f: Vec<Vector6<f64>>,
    pub loads: Loads,
    /// q̈ = 0, for the gravity pass of [`super::affine`].
    pub zero: DVector<f64>,
}

impl RestPass {
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        Self {
            a: vec![Vector6::zeros(); nb],
            f: vec![Vector6::zeros(); nb],
            loads: Loads {
                tau: DVector::zeros(model.nq()),
                sections: vec![SectionWrench::default(); model.sections().len()],
                root: Vector6::zeros(),
            },
            zero: DVector::zeros(model.nq()),
        }
    }
}

/// At the q of the last forward kinematics: the loads at rest with
/// q̈ = `dq_ds` into `data.rest.loads`, and moving with q̇ = `dq_ds`,
/// q̈ = `ddq_ds` into `data.loads`, under uniform `gravity` (base frame).
///
/// # Panics
/// If a vector's length is not `model.nq()`.
pub(crate) fn rnea_pair_at_last_q(
    model: &Model,
    data: &mut Data,
    dq_ds: &DVector<f64>,
    ddq_ds: &DVector<f64>,
    gravity: &Vector3<f64>,
) {
    check_len("q̇", dq_ds, model.nq());
    check_len("q̈", ddq_ds, model.nq());
    let a0: Vector6<f64> = spatial(&Vector3::zeros(), &(-gravity));
    // Without gravity the at-rest pass's accelerations are the moving
    // pass's velocities (the same recurrence from zero: X·a_p + S·q′), and
    // its wrenches I·a the momenta I·v that the moving pass computes: read
    // there, not computed twice (the same values bit for bit).
    let weightless = gravity.iter().all(|g| *g == 0.0);
    let rest = &mut data.rest;
    for (b, body) in model.bodies().iter().enumerate() {
        let (mut v, mut a) = match body.parent {
            Some(p) => {
                let x = &data.x_parent[b];
                (x.apply_motion(&data.v[p]), x.apply_motion(&data.a[p]))
            }
            None => (Vector6::zeros(), a0),
        };
        let mut ar = match (weightless, body.parent) {
            (true, _) => Vector6::zeros(),
            (false, Some(p)) => data.x_parent[b].apply_motion(&rest.a[p]),
            (false, None) => a0,
        };
        if let (Some(s), Some(i)) = (motion_subspace(&body.joint), body.joint.q_index) {
            let s = s * body.joint.multiplier();
            let vj = s * dq_ds[i];
            v += vj;
            a += s * ddq_ds[i] + cross_motion(&v, &vj);
            if !weightless {
                ar += s * dq_ds[i];
            }
        }
        data.v[b] = v;
        data.a[b] = a;
        rest.a[b] = if weightless { v } else { ar };
    }
    for (b, body) in model.bodies().iter().enumerate() {
        let v = data.v[b];
        let h = body.inertia.apply(&v);
        data.f[b] = body.inertia.apply(&data.a[b]) + cross_force(&v, &h);
        rest.f[b] = if weightless {
            h
        } else {
            body.inertia.apply(&rest.a[b])
        };
    }
    data.loads.tau.fill(0.0);
    rest.loads.tau.fill(0.0);
    for b in (0..model.nbodies()).rev() {
        let body = &model.bodies()[b];
        if let (Some(s), Some(i)) = (motion_subspace(&body.joint), body.joint.q_index) {
            let m = body.joint.multiplier();
            data.loads.tau[i] += m * s.dot(&data.f[b]);
            rest.loads.tau[i] += m * s.dot(&rest.f[b]);
        }
        if let Some(p) = body.parent {
            let x = &data.x_parent[b];
            let (fp, fr) = (
                x.transpose_apply_force(&data.f[b]),
                x.transpose_apply_force(&rest.f[b]),
            );
            data.f[p] += fp;
            rest.f[p] += fr;
        }
    }
    if model.nbodies() > 0 {
        let to_base = SpatialTransform::from_pose(&data.body_pose[0].inverse());
        data.loads.root = to_base.apply_force(&data.f[0]);
        rest.loads.root = to_base.apply_force(&rest.f[0]);
    }
    for (k, sec) in model.sections().iter().enumerate() {
        let b = sec.body;
        let (mut f, mut fr) = (data.f[b], rest.f[b]);
        if sec.proximal.mass > 0.0 {
            // The wall between root and cut is proximal: remove its share.
            let v = data.v[b];
            let h = sec.proximal.apply(&v);
            f -= sec.proximal.apply(&data.a[b]) + cross_force(&v, &h);
            fr -= sec.proximal.apply(&rest.a[b]);
        }
        let x = SpatialTransform::from_pose(&sec.placement);
        data.loads.sections[k] = SectionWrench::from_vector(&x.apply_force(&f));
        rest.loads.sections[k] = SectionWrench::from_vector(&x.apply_force(&fr));
    }
}
