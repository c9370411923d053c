//! Loads along a path, affine in `(a, b) = (s̈, ṡ²)` (DESIGN.md "Loads
//! along a path").

use nalgebra::{DVector, Vector3, Vector6};

use crate::robot::{Data, Model};

use crate::kinematics::forward::forward_kinematics;

use super::rnea::{rnea_at_last_q, rnea_at_last_q_at_rest};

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
pub fn affine_loads(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    dq_ds: &DVector<f64>,
    ddq_ds: &DVector<f64>,
    gravity: &Vector3<f64>,
) -> AffineLoads {
    let zero = DVector::zeros(model.nq());
    forward_kinematics(model, data, q);
    if *gravity == Vector3::zeros() {
        let a = rnea_at_last_q_at_rest(model, data, dq_ds, gravity);
        let tau_a = a.tau.clone();
        let root_a = a.root;
        let mut sections: Vec<[Vector6<f64>; 3]> = a
            .sections
            .iter()
            .map(|w| [w.to_vector(), Vector6::zeros(), Vector6::zeros()])
            .collect();
        let b = rnea_at_last_q(model, data, dq_ds, ddq_ds, gravity);
        for (s, w) in sections.iter_mut().zip(&b.sections) {
            s[1] = w.to_vector();
        }
        return AffineLoads {
            tau: [tau_a, b.tau.clone(), zero],
            sections,
            root: [root_a, b.root, Vector6::zeros()],
        };
    }
    let c = rnea_at_last_q_at_rest(model, data, &zero, gravity);
    let tau_c = c.tau.clone();
    let root_c = c.root;
    let mut sections: Vec<[Vector6<f64>; 3]> = c
        .sections
        .iter()
        .map(|w| [Vector6::zeros(), Vector6::zeros(), w.to_vector()])
        .collect();
    let a = rnea_at_last_q_at_rest(model, data, dq_ds, gravity);
    let tau_a = &a.tau - &tau_c;
    let root_a = a.root - root_c;
    for (s, w) in sections.iter_mut().zip(&a.sections) {
        s[0] = w.to_vector() - s[2];
    }
    let b = rnea_at_last_q(model, data, dq_ds, ddq_ds, gravity);
    let tau_b = &b.tau - &tau_c;
    let root_b = b.root - root_c;
    for (s, w) in sections.iter_mut().zip(&b.sections) {
        s[1] = w.to_vector() - s[2];
    }
    AffineLoads {
        tau: [tau_a, tau_b, tau_c],
        sections,
        root: [root_a, root_b, root_c],
    }
}
