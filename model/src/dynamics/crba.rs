//! Composite-rigid-body algorithm (Featherstone 2008, Table 6.2).

use nalgebra::{DMatrix, DVector};

use crate::kinematics::forward_kinematics;
use crate::kinematics::motion::motion_subspace;
use crate::robot::{Data, Model};

/// Joint-space mass matrix `M(q)` (nq × nq, symmetric), stored in
/// `data.mass_matrix`.
///
/// With mimic joints it is `Gᵀ M_full G` (G: coupling matrix, the mimic's
/// row holding its multiplier in its master's column): every movable joint's
/// `S` is scaled by its multiplier and the entries accumulate into the
/// coordinates that drive the joints (two joints on one coordinate add both
/// their cross terms to the same entry).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &DVector<f64>) -> &'d DMatrix<f64> {
    forward_kinematics(model, data, q);
    let nb = model.nbodies();
    for b in 0..nb {
        data.composite[b] = model.bodies()[b].inertia.matrix();
    }
    for b in (0..nb).rev() {
        if let Some(p) = model.bodies()[b].parent {
            let x = data.x_parent[b].matrix();
            let ic = x.transpose() * data.composite[b] * x;
            data.composite[p] += ic;
        }
    }
    data.mass_matrix.fill(0.0);
    for b in 0..nb {
        let body = &model.bodies()[b];
        let (Some(s), Some(i)) = (motion_subspace(&body.joint), body.joint.q_index) else {
            continue;
        };
        let s = s * body.joint.multiplier();
        let mut f = data.composite[b] * s;
        data.mass_matrix[(i, i)] += s.dot(&f);
        let mut j = b;
        while let Some(p) = model.bodies()[j].parent {
            f = data.x_parent[j].transpose_apply_force(&f);
            j = p;
            let pj = &model.bodies()[j].joint;
            if let (Some(sj), Some(k)) = (motion_subspace(pj), pj.q_index) {
                let m = f.dot(&(sj * pj.multiplier()));
                data.mass_matrix[(k, i)] += m;
                data.mass_matrix[(i, k)] += m;
            }
        }
    }
    &data.mass_matrix
}
