//! Time derivatives of sampled joint trajectories by finite differences.

use nalgebra::DVector;

/// dv/dt at every sample of `v` over the times `t` (strictly increasing):
/// central differences inside, one-sided at both ends. Fewer than two
/// samples, or a zero time step, give zeros.
pub fn central_differences(t: &[f64], v: &[DVector<f64>]) -> Vec<DVector<f64>> {
    let n = t.len().min(v.len());
    let dim = v.first().map_or(0, |x| x.len());
    (0..n)
        .map(|k| {
            if n < 2 {
                return DVector::zeros(dim);
            }
            let (a, b) = if k == 0 {
                (0, 1)
            } else if k + 1 == n {
                (n - 2, n - 1)
            } else {
                (k - 1, k + 1)
            };
            let h = t[b] - t[a];
            if h > 0.0 {
                (&v[b] - &v[a]) / h
            } else {
                DVector::zeros(dim)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn central_differences_are_exact_on_a_parabola_inside() {
        let t: Vec<f64> = (0..6).map(|i| 0.1 * i as f64).collect();
        let v: Vec<DVector<f64>> = t
            .iter()
            .map(|t| DVector::from_vec(vec![t * t, 3.0 * t]))
            .collect();
        let d = central_differences(&t, &v);
        for k in 1..5 {
            assert!((d[k][0] - 2.0 * t[k]).abs() < 1e-12);
            assert!((d[k][1] - 3.0).abs() < 1e-12);
        }
        // One-sided at the ends: the secant.
        assert!((d[0][0] - (t[1] * t[1] - 0.0) / t[1]).abs() < 1e-12);
        assert_eq!(central_differences(&[0.0], &v[..1])[0], DVector::zeros(2));
    }
}
