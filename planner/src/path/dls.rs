//! Damped least-squares pseudo-inverse with selective, adaptive damping.

use nalgebra::linalg::SVD;
use nalgebra::DMatrix;

/// `J⁺_λ` and the matching null-space projector of a task Jacobian.
#[derive(Debug, Clone)]
pub struct DampedInverse {
    /// n×m damped pseudo-inverse `J⁺_λ = Σ σ_i/(σ_i² + λ_i²) v_i u_iᵀ`.
    pub pinv: DMatrix<f64>,
    /// n×n projector `N = I − J⁺_λ J` (the `(I − J⁺J)` of the secondary task).
    pub null: DMatrix<f64>,
    /// Smallest singular value among the first `min(m, n)` (a manipulability measure).
    pub min_singular: f64,
    /// Largest singular value.
    pub max_singular: f64,
}

/// Per-singular-value damping `λ_i² = λ_max² (1 − (σ_i/ε)²)` for `σ_i < ε`,
/// zero otherwise (Maciejewski–Klein adaptive damping, applied to each singular
/// direction separately, so only the directions that are nearly singular are
/// damped). Far from singularities this is the exact right pseudo-inverse
/// `Jᵀ(JJᵀ)⁻¹` of Eq. (4.17).
pub fn damping_squared(sigma: f64, lambda_max: f64, epsilon: f64) -> f64 {
    if sigma >= epsilon {
        0.0
    } else {
        let r = sigma / epsilon;
        lambda_max * lambda_max * (1.0 - r * r)
    }
}

/// Selectively damped pseudo-inverse of `j` (m×n), see [`damping_squared`].
///
/// Singular values below `1e-12·σ_max` are treated as exact zeros (no motion
/// along them). Returns `None` if the SVD does not converge (non-finite input).
pub fn damped_pseudo_inverse(
    j: &DMatrix<f64>,
    lambda_max: f64,
    epsilon: f64,
) -> Option<DampedInverse> {
    let (m, n) = j.shape();
    let svd = SVD::try_new(j.clone(), true, true, f64::EPSILON, 10_000)?;
    let (u, vt) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
    let sv = &svd.singular_values;
    let smax = sv.iter().copied().fold(0.0, f64::max);
    let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
    let mut pinv = DMatrix::zeros(n, m);
    let mut jpj = DMatrix::zeros(n, n);
    for (i, &s) in sv.iter().enumerate() {
        if s <= 1e-12 * smax || s == 0.0 {
            continue;
        }
        let l2 = damping_squared(s, lambda_max, epsilon);
        let f = s / (s * s + l2);
        let v = vt.row(i).transpose();
        let ui = u.column(i);
        pinv += &v * ui.transpose() * f;
        jpj += &v * v.transpose() * (f * s);
    }
    let null = DMatrix::identity(n, n) - jpj;
    Some(DampedInverse {
        pinv,
        null,
        min_singular: if smin.is_finite() { smin } else { 0.0 },
        max_singular: smax,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undamped_far_from_singularity_equals_right_pseudo_inverse() {
        // Eq. (4.17): J⁺ = Jᵀ (J Jᵀ)⁻¹ for a full-row-rank 2×3 matrix
        let j = DMatrix::from_row_slice(2, 3, &[1.0, 0.5, -0.2, 0.3, 2.0, 0.7]);
        let d = damped_pseudo_inverse(&j, 0.1, 1e-3).unwrap();
        let jjt = &j * j.transpose();
        let expected = j.transpose() * jjt.try_inverse().unwrap();
        assert!((&d.pinv - &expected).norm() < 1e-12);
        // null projector annihilates J's row space
        assert!((&j * &d.null).norm() < 1e-12);
        // and is idempotent
        assert!((&d.null * &d.null - &d.null).norm() < 1e-12);
    }

    #[test]
    fn singular_direction_is_damped_and_zero_direction_ignored() {
        // σ = 2 (undamped), σ = 1e-3 (damped), σ = 0 (ignored)
        let j = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 1e-3, 0.0]));
        let (lmax, eps) = (0.05, 0.01);
        let d = damped_pseudo_inverse(&j, lmax, eps).unwrap();
        assert!((d.pinv[(0, 0)] - 0.5).abs() < 1e-14);
        let l2 = lmax * lmax * (1.0 - 0.01);
        assert!((d.pinv[(1, 1)] - 1e-3 / (1e-6 + l2)).abs() < 1e-12);
        assert_eq!(d.pinv[(2, 2)], 0.0);
        assert!((d.null[(2, 2)] - 1.0).abs() < 1e-14);
        assert!(d.min_singular < 1e-15);
    }

    #[test]
    fn damping_is_continuous_at_threshold() {
        assert_eq!(damping_squared(0.02, 0.1, 0.02), 0.0);
        assert!(damping_squared(0.02 - 1e-9, 0.1, 0.02) < 1e-8);
        assert!((damping_squared(0.0, 0.1, 0.02) - 0.01).abs() < 1e-15);
    }
}
