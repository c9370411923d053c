//! Joint-limit objective for the null space (Liégeois-type secondary task).

use nalgebra::DVector;

/// Normalised offset of joint `i` from the middle of its range,
/// `h_i = (q_i − q̄_i) / ((u_i − l_i)/2)`: 0 at the middle, ±1 at the limits.
/// Unbounded joints (an infinite limit) give 0.
fn offset(q: f64, lower: f64, upper: f64) -> Option<(f64, f64)> {
    if !(lower.is_finite() && upper.is_finite()) || upper <= lower {
        return None;
    }
    let half = 0.5 * (upper - lower);
    let mid = 0.5 * (upper + lower);
    Some(((q - mid) / half, half))
}

/// Gradient of `H(q) = −½ Σ h_i²` (to be *ascended*: it pushes every joint
/// toward the middle of its range, hardest near a limit).
pub fn joint_limit_gradient(
    q: &DVector<f64>,
    lower: &DVector<f64>,
    upper: &DVector<f64>,
) -> DVector<f64> {
    DVector::from_iterator(
        q.len(),
        (0..q.len()).map(|i| match offset(q[i], lower[i], upper[i]) {
            Some((h, half)) => -h / half,
            None => 0.0,
        }),
    )
}

/// Normalised distance from the nearest joint limit, `min_i (1 − |h_i|)`:
/// 1 with all joints mid-range, 0 when some joint is at a limit. Unbounded
/// joints are ignored (1 if all joints are unbounded).
pub fn limit_distance(q: &DVector<f64>, lower: &DVector<f64>, upper: &DVector<f64>) -> f64 {
    (0..q.len())
        .filter_map(|i| offset(q[i], lower[i], upper[i]).map(|(h, _)| 1.0 - h.abs()))
        .fold(1.0, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_points_to_mid_range_and_distance_is_normalised() {
        let l = DVector::from_vec(vec![-1.0, 0.0, f64::NEG_INFINITY]);
        let u = DVector::from_vec(vec![1.0, 2.0, f64::INFINITY]);
        let q = DVector::from_vec(vec![0.5, 0.5, 7.0]);
        let g = joint_limit_gradient(&q, &l, &u);
        assert!((g[0] + 0.5).abs() < 1e-15); // h = 0.5, half = 1
        assert!((g[1] - 0.5).abs() < 1e-15); // h = -0.5, half = 1
        assert_eq!(g[2], 0.0);
        assert!((limit_distance(&q, &l, &u) - 0.5).abs() < 1e-15);
        let at = DVector::from_vec(vec![1.0, 1.0, 0.0]);
        assert_eq!(limit_distance(&at, &l, &u), 0.0);
    }
}
