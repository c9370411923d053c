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
//!
//! The arm stands at q0 before the motion, deflected: its EE is off the
//! planned start by e₀. Commanding the compensated start would be a jump, so
//! the target is X*(t) = X_p(t) + (1 − σ(t)) e₀ (orientation likewise), with
//! σ the quintic smootherstep 6u⁵ − 15u⁴ + 10u³ of u = (t − t₀)/(T − t₀):
//! the first commanded sample is q0 and the goal is reached exactly.
//!
//! The motion's quasi-static inertial loads (of q̇ and q̈) are compensated
//! too, but smoothed: the time-optimal plan's q̈ jumps where a constraint
//! starts to bind, and compensating a jump would command one (a 0.1 rad/s²
//! spike above lab A's joint-acceleration limit after two numerical
//! derivatives). q̇ and q̈ pass a triple moving average of `window` s
//! ([`popup_model::kinematics::triple_box`], C² for a step) and are faded in
//! and out by a smootherstep over `window` at both ends of the motion, so
//! the correction starts from the static one at q0 and ends at the goal's.
//! The link does not follow loads faster than its first modes anyway; what
//! the smoothing leaves out the flexible check judges.

use nalgebra::{DMatrix, DVector, Vector3};
use popup_model::dynamics::rnea::ExternalWrench;
use popup_model::kinematics::deflected::{compliances, deflected_poses, LinkCompliance, LinkLoads};
use popup_model::kinematics::{
    central_differences, forward_kinematics, frame_jacobian, frame_pose_by_id, smootherstep,
    triple_box, ReferenceFrame,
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

/// The (q̇, q̈) whose quasi-static inertial loads are compensated at each
/// sample: the plan's, smoothed over `window` s and faded in and out over
/// `window` at the ends (zero at the first and last sample, and everywhere
/// with `window` = 0).
fn inertial_rates(file: &PlanFile, window: f64) -> (Vec<DVector<f64>>, Vec<DVector<f64>>) {
    let n = file.samples.len();
    let nq = file.samples.first().map_or(0, |s| s.q.len());
    if window <= 0.0 || n < 2 {
        return (vec![DVector::zeros(nq); n], vec![DVector::zeros(nq); n]);
    }
    let dt = if file.rate > 0.0 {
        1.0 / file.rate
    } else {
        0.0
    };
    let column = |f: fn(&popup_model::planfile::PlanSample) -> &Vec<f64>| -> Vec<DVector<f64>> {
        file.samples
            .iter()
            .map(|s| DVector::from_column_slice(f(s)))
            .collect()
    };
    let mut qd = triple_box(&column(|s| &s.qd), dt, window);
    let mut qdd = triple_box(&column(|s| &s.qdd), dt, window);
    let (t0, t1) = (file.samples[0].t, file.samples[n - 1].t);
    for (k, s) in file.samples.iter().enumerate() {
        let fade = smootherstep((s.t - t0).min(t1 - s.t) / window);
        qd[k] *= fade;
        qdd[k] *= fade;
    }
    (qd, qdd)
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
/// (payload attached), `ee` the EE frame, `gravity` in the base frame,
/// `window` (s) the inertial loads' smoothing (0: static loads only).
pub fn compensate(
    model: &Model,
    ee: FrameId,
    gravity: &Vector3<f64>,
    external: &[ExternalWrench],
    window: f64,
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
    // The start's deflection e₀ (position, rotation vector), blended out.
    let (t0, t_end) = (
        file.samples.first().map_or(0.0, |s| s.t),
        file.samples.last().map_or(0.0, |s| s.t),
    );
    let start_offset = file.samples.first().map(|s| {
        let q = DVector::from_column_slice(&s.q);
        let (qd, qdd) = (DVector::zeros(nq), DVector::zeros(nq));
        forward_kinematics(model, &mut data, &q);
        let planned = frame_pose_by_id(model, &data, ee);
        let loads = LinkLoads {
            qd: &qd,
            qdd: &qdd,
            gravity,
            external,
        };
        let (_, x, _) = deflected_poses(model, &mut data, &comp, &q, &loads, ee);
        (
            x.translation.vector - planned.translation.vector,
            (x.rotation * planned.rotation.inverse()).scaled_axis(),
        )
    });
    let (inertial_qd, inertial_qdd) = inertial_rates(file, window);
    for (k, s) in file.samples.iter().enumerate() {
        let qp = DVector::from_column_slice(&s.q);
        let loads = LinkLoads {
            qd: &inertial_qd[k],
            qdd: &inertial_qdd[k],
            gravity,
            external,
        };
        forward_kinematics(model, &mut data, &qp);
        let planned = frame_pose_by_id(model, &data, ee);
        let u = if t_end > t0 {
            ((s.t - t0) / (t_end - t0)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let keep = 1.0 - smootherstep(u);
        let target = match start_offset {
            Some((dp, dr)) => nalgebra::Isometry3::from_parts(
                (planned.translation.vector + dp * keep).into(),
                nalgebra::UnitQuaternion::from_scaled_axis(dr * keep) * planned.rotation,
            ),
            None => planned,
        };
        // The start: the previous sample's correction on this sample's plan.
        let mut qc = match (&warm, k) {
            (Some(prev_c), k) if k > 0 => {
                let prev_p = DVector::from_column_slice(&rigid_q[k - 1]);
                &qp + (prev_c - prev_p)
            }
            _ => qp.clone(),
        };
        let mut err_pos = f64::INFINITY;
        // The deflected EE at the final q_c: the loop's last evaluation (every
        // exit leaves the loop right after evaluating at the current q_c).
        let mut x_final = target;
        for it in 0..=MAX_ITERATIONS {
            let (_, x, _) = deflected_poses(model, &mut data, &comp, &qc, &loads, ee);
            x_final = x;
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
        let off = (planned.translation.vector - x0.translation.vector).norm();
        if off > worst_offset.value {
            worst_offset = Margin {
                value: off,
                t: s.t,
                at: model.frame(ee).name.clone(),
            };
        }
        predicted.push(x_final.translation.vector.into());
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
    let mut ddq = central_differences(&t, &dq);
    let mut dddq = central_differences(&t, &ddq);
    // Rest to rest: at the ends the inertial loads are faded out and the
    // correction depends on q alone, so where the plan is at rest its rate
    // is zero (not a one-sided difference) and its acceleration is its
    // neighbour's (a one-sided difference of the rate would be a spike).
    let last = ddq.len().saturating_sub(1);
    for (k, next) in [(0, 1.min(last)), (last, last.saturating_sub(1))] {
        if file
            .samples
            .get(k)
            .is_some_and(|s| s.qd.iter().all(|v| v.abs() < 1e-9))
        {
            ddq[k].fill(0.0);
            dddq[k] = dddq[next].clone();
        }
    }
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
        inertial_window: window,
        rigid_q,
        predicted_ee: predicted,
    });
    Ok(())
}
