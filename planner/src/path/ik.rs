//! Shared machinery of the differential IK: input checks, the secondary
//! (null-space) objective and the corrector that converges onto one pose.

use nalgebra::{DVector, Isometry3, Vector3};

use super::error::PathError;
use super::kinematics::Kinematics;
use super::limits::joint_limit_gradient;
use super::pose_error::PoseError;
use super::settings::{IkSettings, TaskSpace};
use super::step::{dls_step, weighted_task};

/// A user gradient for the null-space objective: returns `∇f(q)` of a function
/// `f` to be **increased** (e.g. clearance to obstacles), length `dof`.
pub type Gradient<'a> = &'a dyn Fn(&DVector<f64>) -> DVector<f64>;

/// Check the robot's limits and a start configuration.
pub(crate) fn check_start<K: Kinematics + ?Sized>(
    kin: &K,
    q: &DVector<f64>,
) -> Result<DVector<f64>, PathError> {
    let n = kin.dof();
    if n == 0 {
        return Err(PathError::DimensionMismatch {
            what: "robot dof",
            expected: 1,
            found: 0,
        });
    }
    for (what, v) in [
        ("q_start", q),
        ("lower joint limits", kin.lower()),
        ("upper joint limits", kin.upper()),
    ] {
        if v.len() != n {
            return Err(PathError::DimensionMismatch {
                what,
                expected: n,
                found: v.len(),
            });
        }
    }
    if q.iter().any(|x| !x.is_finite()) {
        return Err(PathError::NonFinite { what: "q_start" });
    }
    let (l, u) = (kin.lower(), kin.upper());
    for i in 0..n {
        if l[i].is_nan() || u[i].is_nan() || l[i] > u[i] {
            return Err(PathError::InvalidLimits {
                joint: i,
                lower: l[i],
                upper: u[i],
            });
        }
        // a little slack for round-off in the caller's start configuration
        let slack = 1e-9 * (1.0 + q[i].abs());
        if q[i] < l[i] - slack || q[i] > u[i] + slack {
            return Err(PathError::StartOutsideLimits {
                joint: i,
                value: q[i],
                lower: l[i],
                upper: u[i],
            });
        }
    }
    Ok(DVector::from_fn(n, |i, _| q[i].clamp(l[i], u[i])))
}

/// Combined scalar error `√(‖e_P‖² + (ρθ)²)` (position only for [`TaskSpace::Position`]).
pub(crate) fn error_metric(e: &PoseError, settings: &IkSettings) -> f64 {
    match settings.task {
        TaskSpace::Position => e.distance(),
        TaskSpace::Pose => e.distance().hypot(settings.rotation_weight * e.angle),
    }
}

/// Whether an error is within the tracking tolerances.
pub(crate) fn within_tolerance(e: &PoseError, settings: &IkSettings) -> bool {
    e.distance() <= settings.position_tolerance
        && (settings.task == TaskSpace::Position || e.angle <= settings.orientation_tolerance)
}

/// Secondary joint displacement `q̇₀` for a step of weighted length `length` (m).
pub(crate) fn secondary<K: Kinematics + ?Sized>(
    kin: &K,
    q: &DVector<f64>,
    length: f64,
    settings: &IkSettings,
    objective: Option<Gradient>,
) -> Result<Option<DVector<f64>>, PathError> {
    let mut q0 = DVector::zeros(q.len());
    let mut any = false;
    if settings.limit_gain > 0.0 {
        q0 += joint_limit_gradient(q, kin.lower(), kin.upper()) * settings.limit_gain;
        any = true;
    }
    if let (Some(g), true) = (objective, settings.objective_gain > 0.0) {
        let grad = g(q);
        if grad.len() != q.len() {
            return Err(PathError::DimensionMismatch {
                what: "objective gradient",
                expected: q.len(),
                found: grad.len(),
            });
        }
        if grad.iter().any(|x| !x.is_finite()) {
            return Err(PathError::NonFinite {
                what: "objective gradient",
            });
        }
        q0 += grad * settings.objective_gain;
        any = true;
    }
    Ok(any.then(|| q0 * length))
}

/// One full update towards a task displacement `(dp, dphi)` from `q`.
pub(crate) fn update<K: Kinematics + ?Sized>(
    kin: &K,
    q: &DVector<f64>,
    dp: &Vector3<f64>,
    dphi: &Vector3<f64>,
    qdot0: Option<&DVector<f64>>,
    settings: &IkSettings,
) -> Result<DVector<f64>, PathError> {
    let jac = kin.ee_jacobian(q);
    if jac.ncols() != q.len() {
        return Err(PathError::DimensionMismatch {
            what: "Jacobian columns",
            expected: q.len(),
            found: jac.ncols(),
        });
    }
    if jac.iter().any(|x| !x.is_finite()) {
        return Err(PathError::NonFinite { what: "Jacobian" });
    }
    let (j, v) = weighted_task(&jac, dp, dphi, settings);
    let dq = dls_step(&j, &v, q, qdot0, kin.lower(), kin.upper(), settings).ok_or(
        PathError::NonFinite {
            what: "Jacobian SVD",
        },
    )?;
    Ok(q + dq)
}

/// Closest approach of a failed convergence.
#[derive(Debug, Clone)]
pub(crate) struct Failure {
    pub q: DVector<f64>,
    pub position_error: f64,
    pub orientation_error: f64,
    pub iterations: usize,
    /// `true`: no progress for `stall_iterations` (unreachable); `false`: out of iterations.
    pub stalled: bool,
}

/// Clamp a vector to a largest norm.
fn clamp_norm(v: Vector3<f64>, max: f64) -> Vector3<f64> {
    let n = v.norm();
    if n > max {
        v * (max / n)
    } else {
        v
    }
}

/// DLS iterations on a fixed target pose until within tolerance.
///
/// Each iteration moves toward the target by `K·e`, with `e` clamped to one
/// march step (`max_step_length`, `max_step_angle`); the orientation feedback is
/// `2·Δε` of Eq. (4.14). With `use_secondary`, the null-space objective is
/// applied too (pose goals), scaled by the weighted length of the clamped step.
/// Returns the number of iterations used.
pub(crate) fn converge<K: Kinematics + ?Sized>(
    kin: &K,
    target: &Isometry3<f64>,
    q: &mut DVector<f64>,
    max_iterations: usize,
    use_secondary: bool,
    settings: &IkSettings,
    objective: Option<Gradient>,
) -> Result<Result<usize, Failure>, PathError> {
    let mut e = PoseError::between(target, &kin.ee_pose(q));
    let mut best = (error_metric(&e, settings), q.clone(), e);
    // best metric after each iteration, for the stall window
    let mut history: Vec<f64> = Vec::with_capacity(max_iterations.min(4096));
    for it in 0..max_iterations {
        if within_tolerance(&e, settings) {
            return Ok(Ok(it));
        }
        let k = settings.error_gain;
        let dp = clamp_norm(e.position, settings.max_step_length) * k;
        let dphi = clamp_norm(e.rotation_feedback(), settings.max_step_angle) * k;
        let q0 = if use_secondary {
            let len = match settings.task {
                TaskSpace::Position => dp.norm(),
                TaskSpace::Pose => dp.norm().hypot(settings.rotation_weight * dphi.norm()),
            };
            secondary(kin, q, len, settings, objective)?
        } else {
            None
        };
        *q = update(kin, q, &dp, &dphi, q0.as_ref(), settings)?;
        e = PoseError::between(target, &kin.ee_pose(q));
        let m = error_metric(&e, settings);
        if !m.is_finite() {
            return Err(PathError::NonFinite { what: "EE pose" });
        }
        if m < best.0 {
            best = (m, q.clone(), e);
        }
        history.push(best.0);
        // stalled: the best error improved by less than 0.1 % over the window
        let w = settings.stall_iterations;
        if history.len() > w && !within_tolerance(&e, settings) {
            let before = history[history.len() - 1 - w];
            if before - best.0 <= 1e-3 * before {
                return Ok(Err(Failure {
                    q: best.1,
                    position_error: best.2.distance(),
                    orientation_error: best.2.angle,
                    iterations: it + 1,
                    stalled: true,
                }));
            }
        }
    }
    if within_tolerance(&e, settings) {
        return Ok(Ok(max_iterations));
    }
    Ok(Err(Failure {
        q: best.1,
        position_error: best.2.distance(),
        orientation_error: best.2.angle,
        iterations: max_iterations,
        stalled: false,
    }))
}

impl Failure {
    /// Turn into the public error, at path fraction `fraction`.
    pub(crate) fn into_error(self, fraction: f64, reached_fraction: f64) -> PathError {
        if self.stalled {
            PathError::Unreachable {
                fraction,
                reached_fraction,
                position_error: self.position_error,
                orientation_error: self.orientation_error,
                q: self.q,
            }
        } else {
            PathError::NotConverged {
                fraction,
                reached_fraction,
                iterations: self.iterations,
                position_error: self.position_error,
                orientation_error: self.orientation_error,
                q: self.q,
            }
        }
    }
}
