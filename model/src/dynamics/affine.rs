//! Loads along a path, affine in `(a, b) = (s̈, ṡ²)` (DESIGN.md "Loads
//! along a path").

use nalgebra::{DVector, Vector3, Vector6};

use crate::robot::{Data, Model};

use crate::kinematics::forward::parent_transforms;

use super::pair::rnea_pair_at_last_q;
use super::rnea::rnea_at_last_q_at_rest;

/// Joint torques and section wrenches as `W_a·a + W_b·b + W_c` with
/// `a = s̈`, `b = ṡ²`.
///
/// Index 0: coefficient of `a`; 1: coefficient of `b`; 2: constant.
/// Section wrench vectors are `[moment(3); force(3)]` in the section frame
/// (moment = `[torsion, bending_y, bending_z]`), sections in
/// [`Model::sections`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct AffineLoads {
    /// `[τ_a, τ_b, τ_c]`.
    pub tau: [DVector<f64>; 3],
    /// Per section `[W_a, W_b, W_c]`.
    pub sections: Vec<[Vector6<f64>; 3]>,
    /// Root wrench `[W_a, W_b, W_c]` (see [`Loads::root`](super::section::Loads::root):
    /// on the robot, base axes, moment about the base origin).
    pub root: [Vector6<f64>; 3],
}

impl AffineLoads {
    /// Zero loads sized for `model`.
    pub fn zeros(model: &Model) -> Self {
        let nq = model.nq();
        Self {
            tau: [DVector::zeros(nq), DVector::zeros(nq), DVector::zeros(nq)],
            sections: vec![[Vector6::zeros(); 3]; model.sections().len()],
            root: [Vector6::zeros(); 3],
        }
    }

    /// Torques at `(a, b)`.
    pub fn tau_at(&self, a: f64, b: f64) -> DVector<f64> {
        &self.tau[0] * a + &self.tau[1] * b + &self.tau[2]
    }

    /// Wrench `[moment; force]` of section `k` at `(a, b)`.
    pub fn section_at(&self, k: usize, a: f64, b: f64) -> Vector6<f64> {
        let w = &self.sections[k];
        w[0] * a + w[1] * b + w[2]
    }
}

/// Along `q(s)`: `q̇ = q′√b`, `q̈ = q′a + q″b`; RNEA is linear in `q̈` and
/// quadratic in `q̇`, so `W_c = RNEA(q, 0, 0)`, `W_a = RNEA(q, 0, q′) − W_c`,
/// `W_b = RNEA(q, q′, q″) − W_c` (the three at one forward kinematics; the
/// first two at q̇ = 0, without the velocity terms).
///
/// `W_c` is the gravity load: with `gravity` zero (in orbit) every body is
/// at rest and unaccelerated in it, so `W_c = 0` and its pass is skipped
/// (two passes instead of three; `W_a`, `W_b` are then the other two passes
/// as they are, equal to the three-pass values up to the sign of zeros).
/// As [`affine_loads_into`], it leaves `data`'s world poses as they were.
pub fn affine_loads(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    dq_ds: &DVector<f64>,
    ddq_ds: &DVector<f64>,
    gravity: &Vector3<f64>,
) -> AffineLoads {
    let mut out = AffineLoads::zeros(model);
    affine_loads_into(
        model,
        data,
        (q, dq_ds, ddq_ds),
        gravity,
        (&mut out.tau, &mut out.sections, &mut out.root),
    );
    out
}

/// [`affine_loads`] into the parts of an [`AffineLoads`] (resized to the
/// model if they are not): no allocation once they are. The at-rest pass
/// (`W_a + W_c`) and the moving pass (`W_b + W_c`) run in one traversal
/// (`pair.rs`), after the gravity pass where gravity is not zero. Of the
/// kinematics only the joint transforms are computed: `data`'s world poses
/// of the bodies (but the root) and of the sections are not updated.
///
/// # Panics
/// If a vector's length is not `model.nq()`.
#[allow(clippy::type_complexity)]
pub fn affine_loads_into(
    model: &Model,
    data: &mut Data,
    (q, dq_ds, ddq_ds): (&DVector<f64>, &DVector<f64>, &DVector<f64>),
    gravity: &Vector3<f64>,
    (tau, sections, root): (
        &mut [DVector<f64>; 3],
        &mut Vec<[Vector6<f64>; 3]>,
        &mut [Vector6<f64>; 3],
    ),
) {
    let (nq, ns) = (model.nq(), model.sections().len());
    for t in tau.iter_mut() {
        if t.len() != nq {
            *t = DVector::zeros(nq);
        }
    }
    sections.resize(ns, [Vector6::zeros(); 3]);
    parent_transforms(model, data, q);
    let orbit = *gravity == Vector3::zeros();
    if orbit {
        tau[2].fill(0.0);
        root[2] = Vector6::zeros();
        for s in sections.iter_mut() {
            s[2] = Vector6::zeros();
        }
    } else {
        let zero = std::mem::take(&mut data.rest.zero);
        let c = rnea_at_last_q_at_rest(model, data, &zero, gravity);
        tau[2].copy_from(&c.tau);
        root[2] = c.root;
        for (s, w) in sections.iter_mut().zip(&c.sections) {
            s[2] = w.to_vector();
        }
        data.rest.zero = zero;
    }
    rnea_pair_at_last_q(model, data, dq_ds, ddq_ds, gravity);
    // W_a = (at rest) − W_c, W_b = (moving) − W_c; in orbit W_c is +0, and
    // subtracting +0 changes no value (not even a zero's sign).
    let (a, b) = (&data.rest.loads, &data.loads);
    let [ta, tb, tc] = tau;
    ta.copy_from(&a.tau);
    *ta -= &*tc;
    tb.copy_from(&b.tau);
    *tb -= &*tc;
    root[0] = a.root - root[2];
    root[1] = b.root - root[2];
    for ((s, wa), wb) in sections.iter_mut().zip(&a.sections).zip(&b.sections) {
        s[0] = wa.to_vector() - s[2];
        s[1] = wb.to_vector() - s[2];
    }
}
