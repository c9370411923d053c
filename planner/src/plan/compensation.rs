//! Elastostatic compensation of a plan (thesis Sec. 4.1.2, Eqs. 4.9–4.10,
//! Fig. 4.2): commanded joints q_c such that the *deflected* arm's EE is the
//! planned EE, sample by sample.
//!
//! At each sample the planned EE pose X* is the rigid forward kinematics of
//! the planned joints q_p. The deflected arm at q_c (link deflections under
//! gravity, payload and the quasi-static inertial loads of (q̇, q̈), from
//! [`popup_model::kinematics::deflected`]) puts its EE at X(q_c). A damped
//! least-squares Newton iteration on the rigid Jacobian,
//! q_c ← q_c + Jᵀ(J Jᵀ + λ² I)⁻¹ (X* ⊖ X(q_c)), drives the error to zero:
//! the position (and, with six or more joints, the orientation). The
//! velocities and accelerations get the correction's derivatives (central
//! differences of q_c − q_p).

use nalgebra::{DMatrix, DVector, Vector3};
use popup_model::dynamics::rnea::ExternalWrench;
use popup_model::kinematics::deflected::{compliances, deflected_poses, LinkCompliance, LinkLoads};
use popup_model::kinematics::{
    central_differences, forward_kinematics, frame_jacobian, frame_pose_by_id, ReferenceFrame,
};
use popup_model::planfile::{Compensation, Margin, PlanFile};
use popup_model::robot::{Data, FrameId, Model};

use super::PlanError;

/// DLS damping λ (rad-scale; small: the corrections are millimetres).
const DAMPING: f64 = 1e-4;
/// Newton iterations per sample at most.
const MAX_ITERATIONS: usize = 30;
/// m, the EE error at which a sample's iteration stops.
const POSITION_TOLERANCE: f64 = 1e-7;
/// rad, the orientation error at which it stops (six or more joints).
const ROTATION_TOLERANCE: f64 = 1e-7;

/// The pressures of `model`'s inflatable links from the plan's conditions.
fn pressures(model: &Model, file: &PlanFile) -> Result<Vec<f64>, PlanError> {
    model
        .inflatables()
        .iter()
        .map(|inf| {
            let name = &model.bodies()[inf.body].name;
            file.conditions
                .pressures
                .iter()
                .find(|p| &p.link == name)
                .map(|p| p.pressure)
                .ok_or_else(|| PlanError::Scene {
                    file: file.name.clone(),
                    message: format!("compensation: no pressure for inflatable link {name}"),
                })
        })
        .collect()
}

fn describe(model: &Model, c: &[LinkCompliance]) -> Vec<String> {
    model
        .inflatables()
        .iter()
        .zip(c)
        .map(|(inf, c)| {
            let name = &model.bodies()[inf.body].name;
            match c {
                LinkCompliance::Prbm { hinge, stiffness } => {
                    format!("{name}: prbm k={stiffness:.1} N*m/rad at l1={hinge} m")
                }
                LinkCompliance::Beam { length, ei } => {
                    format!("{name}: beam EI={ei:.1} N*m^2 over {length} m")
                }
            }
        })
        .collect()
}

/// Compensates `file`'s samples in place (their `q`, `qd`, `qdd` become the
/// commanded joints; `ee` stays the planned EE) and records the rigid plan
/// and the prediction in `file.compensation`. `model` is the planning model
/// (payload attached), `ee` the EE frame, `gravity` in the base frame.
pub fn compensate(
    model: &Model,
    ee: FrameId,
    gravity: &Vector3<f64>,
    external: &[ExternalWrench],
    file: &mut PlanFile,
) -> Result<(), PlanError> {
    let p = pressures(model, file)?;
    let comp = compliances(model, &p);
    let nq = model.nq();
    let mut data = Data::new(model);
    let six = nq >= 6;
    let rigid_q: Vec<Vec<f64>> = file.samples.iter().map(|s| s.q.clone()).collect();
    let mut commanded: Vec<DVector<f64>> = Vec::with_capacity(file.samples.len());
    let mut predicted = Vec::with_capacity(file.samples.len());
    let mut worst_offset = Margin {
        value: 0.0,
        t: 0.0,
        at: String::new(),
    };
    let mut max_residual: f64 = 0.0;
    let mut warm: Option<DVector<f64>> = None;
    for (k, s) in file.samples.iter().enumerate() {
        let qp = DVector::from_column_slice(&s.q);
        let qd = DVector::from_column_slice(&s.qd);
        let qdd = DVector::from_column_slice(&s.qdd);
        let loads = LinkLoads {
            qd: &qd,
            qdd: &qdd,
            gravity,
            external,
        };
        forward_kinematics(model, &mut data, &qp);
        let target = frame_pose_by_id(model, &data, ee);
        // The start: the previous sample's correction on this sample's plan.
        let mut qc = match (&warm, k) {
            (Some(prev_c), k) if k > 0 => {
                let prev_p = DVector::from_column_slice(&rigid_q[k - 1]);
                &qp + (prev_c - prev_p)
            }
            _ => qp.clone(),
        };
        let mut err_pos = f64::INFINITY;
        for it in 0..=MAX_ITERATIONS {
            let (_, x, _) = deflected_poses(model, &mut data, &comp, &qc, &loads, ee);
            let dp = target.translation.vector - x.translation.vector;
            let dr = (target.rotation * x.rotation.inverse()).scaled_axis();
            err_pos = dp.norm();
            if err_pos < POSITION_TOLERANCE && (!six || dr.norm() < ROTATION_TOLERANCE) {
                break;
            }
            if it == MAX_ITERATIONS {
                break;
            }
            let j = frame_jacobian(model, &mut data, &qc, ee, ReferenceFrame::Base);
            let (jm, e) = if six {
                let mut e = DVector::zeros(6);
                e.rows_mut(0, 3).copy_from(&dr);
                e.rows_mut(3, 3).copy_from(&dp);
                (DMatrix::from_iterator(6, nq, j.iter().copied()), e)
            } else {
                let lin = j.fixed_rows::<3>(3).into_owned();
                (
                    DMatrix::from_iterator(3, nq, lin.iter().copied()),
                    DVector::from_column_slice(dp.as_slice()),
                )
            };
            let m = jm.nrows();
            let a = &jm * jm.transpose() + DMatrix::identity(m, m) * (DAMPING * DAMPING);
            let Some(sol) = a.lu().solve(&e) else {
                break;
            };
            qc += jm.transpose() * sol;
        }
        max_residual = max_residual.max(err_pos);
        // The uncompensated offset: the rigid joints on the deflected arm.
        let (_, x0, _) = deflected_poses(model, &mut data, &comp, &qp, &loads, ee);
        let off = (target.translation.vector - x0.translation.vector).norm();
        if off > worst_offset.value {
            worst_offset = Margin {
                value: off,
                t: s.t,
                at: model.frame(ee).name.clone(),
            };
        }
        let (_, xc, _) = deflected_poses(model, &mut data, &comp, &qc, &loads, ee);
        predicted.push(xc.translation.vector.into());
        warm = Some(qc.clone());
        commanded.push(qc);
    }
    // Velocities and accelerations of the correction Δq = q_c − q_p.
    let t: Vec<f64> = file.samples.iter().map(|s| s.t).collect();
    let dq: Vec<DVector<f64>> = commanded
        .iter()
        .zip(&rigid_q)
        .map(|(c, r)| c - DVector::from_column_slice(r))
        .collect();
    let ddq = central_differences(&t, &dq);
    let dddq = central_differences(&t, &ddq);
    let mut max_corr = Margin {
        value: 0.0,
        t: 0.0,
        at: String::new(),
    };
    let names = model.joint_names();
    for (k, s) in file.samples.iter_mut().enumerate() {
        for j in 0..nq {
            let c = dq[k][j];
            if c.abs() > max_corr.value {
                max_corr = Margin {
                    value: c.abs(),
                    t: s.t,
                    at: names[j].to_string(),
                };
            }
            s.q[j] += c;
            s.qd[j] += ddq[k][j];
            s.qdd[j] += dddq[k][j];
        }
    }
    file.compensation = Some(Compensation {
        kind: "elastostatic".into(),
        links: describe(model, &comp),
        max_uncompensated_offset: worst_offset,
        max_correction: max_corr,
        max_residual,
        rigid_q,
        predicted_ee: predicted,
    });
    Ok(())
}
