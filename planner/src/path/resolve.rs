//! Resolution of a Cartesian path into joint space by damped-least-squares
//! differential IK (Eqs. 4.16–4.17, with damping and a null-space objective).

use nalgebra::DVector;

use super::cartesian::{displacement, CartesianPath};
use super::error::PathError;
use super::ik::{check_start, converge, secondary, update, Gradient};
use super::joint_path::JointPath;
use super::kinematics::Kinematics;
use super::pose_error::PoseError;
use super::settings::{IkSettings, TaskSpace};

/// March along `path` from `q_start` and return the dense joint solution, one
/// sample per march step (steps of at most `max_step_length` /
/// `max_step_angle`, every waypoint included).
///
/// Each step is
/// `q_{k+1} = q_k + J⁺_λ (Δx + K·e) + (I − J⁺_λ J) q̇₀`, with `Δx` the path
/// displacement from `s_k` to `s_{k+1}`, `e = [e_P; 2Δε]` the pose error at
/// `s_k` (Eqs. 4.12, 4.14), `J⁺_λ` the selectively damped pseudo-inverse of the
/// weighted Jacobian, and `q̇₀` the joint-limit gradient plus the optional user
/// `objective` gradient, scaled by the step length. Joints are clamped to their
/// limits inside every update. Then up to `max_corrections` corrective
/// iterations bring the EE within the tolerances of the path point `s_{k+1}`.
///
/// `q_start` must be within the joint limits and put the EE within one march
/// step of the path start; the first sample is `q_start` corrected onto it.
pub fn resolve_path<K: Kinematics + ?Sized>(
    kin: &K,
    path: &CartesianPath,
    q_start: &DVector<f64>,
    settings: &IkSettings,
    objective: Option<Gradient>,
) -> Result<JointPath, PathError> {
    settings.validate()?;
    let mut q = check_start(kin, q_start)?;

    let start = path.pose(0.0);
    let e0 = PoseError::between(&start, &kin.ee_pose(&q));
    let off_position = e0.distance() > settings.max_step_length;
    let off_rotation = settings.task == TaskSpace::Pose && e0.angle > settings.max_step_angle;
    if off_position || off_rotation {
        return Err(PathError::StartNotOnPath {
            position_error: e0.distance(),
            orientation_error: e0.angle,
            position_tolerance: settings.max_step_length,
            orientation_tolerance: settings.max_step_angle,
        });
    }
    if let Err(f) = converge(
        kin,
        &start,
        &mut q,
        settings.max_corrections,
        false,
        settings,
        None,
    )? {
        return Err(f.into_error(0.0, 0.0));
    }

    let grid = path.step_fractions(settings.max_step_length, settings.max_step_angle);
    let mut out = JointPath {
        s: Vec::with_capacity(grid.len()),
        q: Vec::with_capacity(grid.len()),
    };
    out.s.push(0.0);
    out.q.push(q.clone());
    let k = settings.error_gain;
    for w in grid.windows(2) {
        let (s0, s1) = (w[0], w[1]);
        let (x0, x1) = (path.pose(s0), path.pose(s1));
        let (dp, dphi) = displacement(&x0, &x1);
        let e = PoseError::between(&x0, &kin.ee_pose(&q));
        let v_p = dp + e.position * k;
        let v_o = dphi + e.rotation_feedback() * k;
        let len = match settings.task {
            TaskSpace::Position => dp.norm(),
            TaskSpace::Pose => dp.norm().hypot(settings.rotation_weight * dphi.norm()),
        };
        let q0 = secondary(kin, &q, len, settings, objective)?;
        q = update(kin, &q, &v_p, &v_o, q0.as_ref(), settings)?;
        if let Err(f) = converge(
            kin,
            &x1,
            &mut q,
            settings.max_corrections,
            false,
            settings,
            None,
        )? {
            return Err(f.into_error(s1, s0));
        }
        out.s.push(s1);
        out.q.push(q.clone());
    }
    Ok(out)
}

/// Largest EE deviation of joint samples from the Cartesian path, evaluated at
/// their own path parameters: `(max position error m, max rotation angle rad)`.
pub fn tracking_error<K: Kinematics + ?Sized>(
    kin: &K,
    path: &CartesianPath,
    joints: &JointPath,
) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for (s, q) in joints.s.iter().zip(&joints.q) {
        let e = PoseError::between(&path.pose(*s), &kin.ee_pose(q));
        worst.0 = worst.0.max(e.distance());
        worst.1 = worst.1.max(e.angle);
    }
    worst
}
