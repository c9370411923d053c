//! One damped-least-squares update `Δq = J⁺_λ v + (I − J⁺J) q̇₀` with the
//! joint limits enforced by clamping (clamped joints are frozen and the
//! remaining joints re-solved for the rest of the task).

use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3};

use super::dls::damped_pseudo_inverse;
use super::settings::{IkSettings, TaskSpace};

/// Weighted task Jacobian (3×n or 6×n) and task vector: angular rows scaled
/// by `rotation_weight` (m/rad), dropped for [`TaskSpace::Position`].
pub(crate) fn weighted_task(
    jac: &Matrix6xX<f64>,
    dp: &Vector3<f64>,
    dphi: &Vector3<f64>,
    settings: &IkSettings,
) -> (DMatrix<f64>, DVector<f64>) {
    let n = jac.ncols();
    match settings.task {
        TaskSpace::Position => (
            DMatrix::from_fn(3, n, |r, c| jac[(r, c)]),
            DVector::from_column_slice(dp.as_slice()),
        ),
        TaskSpace::Pose => {
            let w = settings.rotation_weight;
            let j = DMatrix::from_fn(
                6,
                n,
                |r, c| if r < 3 { jac[(r, c)] } else { w * jac[(r, c)] },
            );
            let v = DVector::from_fn(6, |r, _| if r < 3 { dp[r] } else { w * dphi[r - 3] });
            (j, v)
        }
    }
}

/// Solve one update. `q̇₀` (may be all zeros) is projected into the null space.
/// Returns `None` if the SVD fails (non-finite Jacobian).
pub(crate) fn dls_step(
    j: &DMatrix<f64>,
    v: &DVector<f64>,
    q: &DVector<f64>,
    qdot0: Option<&DVector<f64>>,
    lower: &DVector<f64>,
    upper: &DVector<f64>,
    settings: &IkSettings,
) -> Option<DVector<f64>> {
    let n = q.len();
    // fixed[i] = Some(Δq_i) for joints clamped at a limit in this update
    let mut fixed: Vec<Option<f64>> = vec![None; n];
    let mut dq = DVector::zeros(n);
    for _ in 0..=n {
        let mut ja = j.clone();
        let mut vr = v.clone();
        for (i, f) in fixed.iter().enumerate() {
            if let Some(d) = f {
                vr -= j.column(i) * *d;
                ja.column_mut(i).fill(0.0);
            }
        }
        let inv = damped_pseudo_inverse(&ja, settings.max_damping, settings.singular_threshold)?;
        dq = &inv.pinv * &vr;
        if let Some(q0) = qdot0 {
            let mut q0 = q0.clone();
            for (i, f) in fixed.iter().enumerate() {
                if f.is_some() {
                    q0[i] = 0.0;
                }
            }
            dq += &inv.null * q0;
        }
        let mut violated = false;
        for i in 0..n {
            if let Some(d) = fixed[i] {
                dq[i] = d;
                continue;
            }
            let next = q[i] + dq[i];
            if next > upper[i] {
                fixed[i] = Some(upper[i] - q[i]);
                violated = true;
            } else if next < lower[i] {
                fixed[i] = Some(lower[i] - q[i]);
                violated = true;
            }
        }
        if !violated {
            break;
        }
    }
    // final safety clamp (the loop above ends in at most n+1 passes)
    for i in 0..n {
        dq[i] = (q[i] + dq[i]).clamp(lower[i], upper[i]) - q[i];
    }
    let largest = dq.amax();
    if largest > settings.max_joint_step {
        dq *= settings.max_joint_step / largest;
    }
    Some(dq)
}
