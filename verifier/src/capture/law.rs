//! The control laws of the visual-servo capture (thesis Sec. 4.2–4.3.2):
//! trapezoidal desired velocities, the quaternion orientation error and the
//! right pseudo-inverse of the rigid-model Jacobian.

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

/// Eq. (4.11) / (4.13) / (4.15): desired velocity along the error `e`,
/// `min(a₀ t, v₀, √(2 a₀ ‖e‖)) · e/‖e‖` (zero for a zero error).
/// `t` is the time since the capture started (the acceleration ramp).
pub fn trapezoid_velocity(e: &Vector3<f64>, t: f64, v0: f64, a0: f64) -> Vector3<f64> {
    let d = e.norm();
    if d.is_nan() || d <= 0.0 || !d.is_finite() {
        return Vector3::zeros();
    }
    e * (popup_model::trapezoid::speed(t, d, v0, a0) / d)
}

/// Eq. (4.14): orientation error from quaternions Q = (η, ε),
/// `e_O = η_e ε_d − η_d ε_e − S(ε_d) ε_e`, the vector part of `Q_d Q_e⁻¹`
/// (sin(θ/2) times the axis, in the frame both are written in). The
/// shortest of the two quaternions of the relative rotation is taken, so
/// the error never points the long way round.
pub fn quaternion_error(q_e: &UnitQuaternion<f64>, q_d: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (eta_e, eps_e) = (q_e.w, q_e.imag());
    let (eta_d, eps_d) = (q_d.w, q_d.imag());
    let e = eps_d * eta_e - eps_e * eta_d - eps_d.cross(&eps_e);
    let eta_rel = eta_d * eta_e + eps_d.dot(&eps_e);
    if eta_rel < 0.0 {
        -e
    } else {
        e
    }
}

/// Eq. (4.17), damped: `J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹` (λ = 0: the right
/// pseudo-inverse of the thesis; a small λ keeps it bounded near
/// singularities, the damped least squares of [102]). `None` when
/// `J Jᵀ + λ² I` is singular.
pub fn right_pseudo_inverse(j: &DMatrix<f64>, lambda: f64) -> Option<DMatrix<f64>> {
    let m = j.nrows();
    let jjt = j * j.transpose() + DMatrix::identity(m, m) * (lambda * lambda);
    let inv = jjt.cholesky()?.inverse();
    Some(j.transpose() * inv)
}

/// Eq. (4.16): q̇_d = J⁺ v_d (zero if J⁺ does not exist).
pub fn joint_velocity(j: &DMatrix<f64>, v: &DVector<f64>, lambda: f64) -> DVector<f64> {
    match right_pseudo_inverse(j, lambda) {
        Some(p) => p * v,
        None => DVector::zeros(j.ncols()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_ramps_cruises_and_brakes() {
        let e = Vector3::new(3.0, 4.0, 0.0); // 5 m away
        let (v0, a0) = (0.01, 0.001);
        // ramp: a0 t
        assert!((trapezoid_velocity(&e, 2.0, v0, a0).norm() - 0.002).abs() < 1e-15);
        // cruise
        assert!((trapezoid_velocity(&e, 100.0, v0, a0).norm() - 0.01).abs() < 1e-15);
        // braking: sqrt(2 a0 d) with d = 0.02 m -> 0.0063 m/s
        let near = Vector3::new(0.0, 0.02, 0.0);
        let v = trapezoid_velocity(&near, 100.0, v0, a0);
        assert!((v.norm() - (2.0 * a0 * 0.02f64).sqrt()).abs() < 1e-15);
        assert!((v.normalize() - Vector3::y()).norm() < 1e-15);
        assert_eq!(
            trapezoid_velocity(&Vector3::zeros(), 1.0, v0, a0),
            Vector3::zeros()
        );
    }

    #[test]
    fn quaternion_error_is_sin_half_angle_about_the_axis() {
        let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
        let qe = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
        let theta = 0.4;
        let qd = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), theta) * qe;
        let e = quaternion_error(&qe, &qd);
        assert!((e - axis * (theta / 2.0).sin()).norm() < 1e-12);
        // the same rotation written with the other sign of q_d
        let qd_neg = UnitQuaternion::new_unchecked(-qd.into_inner());
        assert!((quaternion_error(&qe, &qd_neg) - e).norm() < 1e-12);
        assert!(quaternion_error(&qe, &qe).norm() < 1e-15);
    }

    #[test]
    fn right_pseudo_inverse_is_a_right_inverse_of_minimum_norm() {
        // 2 x 3: J J+ = I, and J+ v is orthogonal to the null space of J.
        let j = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 0.5, -1.0, 0.3, 2.0]);
        let p = right_pseudo_inverse(&j, 0.0).expect("full row rank");
        assert!((&j * &p - DMatrix::identity(2, 2)).norm() < 1e-12);
        let v = DVector::from_row_slice(&[0.2, -0.7]);
        let qd = joint_velocity(&j, &v, 0.0);
        let null = j.row(0).transpose().cross(&j.row(1).transpose());
        assert!(qd.dot(&DVector::from_column_slice(null.as_slice())).abs() < 1e-12);
        // rank deficient without damping: None; with damping: bounded
        let sing = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(right_pseudo_inverse(&sing, 0.0).is_none());
        assert!(right_pseudo_inverse(&sing, 1e-3).is_some());
    }
}
