//! Smoothing of sampled joint trajectories: the quasi-static inertial loads
//! of a time-optimal plan, whose accelerations jump (bang-bang), as loads a
//! compensation can follow.

use nalgebra::DVector;

/// The triple moving average of `v` (three passes of a centred box of
/// `window` s over samples `dt` s apart, zero outside the samples: the arm
/// is at rest before and after). Its kernel is a quadratic B-spline of
/// support 3·`window` (σ = `window`/2, close to a Gaussian); a step in `v`
/// becomes a C² ramp, so a quantity proportional to `v` has a continuous
/// second derivative. `window` ≤ `dt` (or `dt` ≤ 0) returns `v` unchanged.
pub fn triple_box(v: &[DVector<f64>], dt: f64, window: f64) -> Vec<DVector<f64>> {
    let half = if dt > 0.0 && window.is_finite() {
        (0.5 * window / dt).round() as usize
    } else {
        0
    };
    if half == 0 || v.is_empty() {
        return v.to_vec();
    }
    let mut x = v.to_vec();
    for _ in 0..3 {
        x = centred_box(&x, half);
    }
    x
}

/// One pass: the mean over samples k − `half` ..= k + `half`, zero padded.
fn centred_box(v: &[DVector<f64>], half: usize) -> Vec<DVector<f64>> {
    let n = v.len();
    let dim = v[0].len();
    let width = 2.0 * half as f64 + 1.0;
    // Prefix sums: s[k] = v[0] + … + v[k − 1].
    let mut s = Vec::with_capacity(n + 1);
    s.push(DVector::zeros(dim));
    for x in v {
        let next = s.last().map_or_else(|| x.clone(), |p: &DVector<f64>| p + x);
        s.push(next);
    }
    (0..n)
        .map(|k| {
            let lo = k.saturating_sub(half);
            let hi = k.saturating_add(half).saturating_add(1).min(n);
            (&s[hi] - &s[lo]) / width
        })
        .collect()
}

/// The quintic smootherstep 6u⁵ − 15u⁴ + 10u³ of `u` clamped to [0, 1]:
/// 0 → 1 with zero first and second derivatives at both ends.
pub fn smootherstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(values: &[f64]) -> Vec<DVector<f64>> {
        values.iter().map(|&x| DVector::from_vec(vec![x])).collect()
    }

    #[test]
    fn triple_box_keeps_a_constant_inside_and_the_area_of_a_pulse() {
        // A constant far from the ends stays; the zero padding pulls the
        // ends down.
        let v = series(&[1.0; 200]);
        let s = triple_box(&v, 0.01, 0.1);
        assert!((s[100][0] - 1.0).abs() < 1e-12);
        assert!(s[0][0] < 0.6);
        // A pulse away from the ends keeps its area (each pass does).
        let mut p = vec![0.0; 200];
        p[100] = 1.0;
        let s = triple_box(&series(&p), 0.01, 0.1);
        let area: f64 = s.iter().map(|x| x[0]).sum();
        assert!((area - 1.0).abs() < 1e-12, "area {area}");
        // Width 11 samples, three passes: support 31 samples.
        let nonzero = s.iter().filter(|x| x[0] > 0.0).count();
        assert_eq!(nonzero, 31);
    }

    #[test]
    fn triple_box_makes_a_step_smooth_to_the_second_difference() {
        // Step from 0 to 1 at sample 100: the smoothed second difference is
        // bounded by 1 / width² (a quadratic B-spline's), not the step's 1.
        let v: Vec<f64> = (0..300).map(|k| if k >= 100 { 1.0 } else { 0.0 }).collect();
        let s = triple_box(&series(&v), 0.01, 0.2);
        let width = 21.0_f64;
        // (Away from the end, where the zero padding is a step down.)
        let worst = (1..200)
            .map(|k| (s[k + 1][0] - 2.0 * s[k][0] + s[k - 1][0]).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 1.0 / (width * width) + 1e-12, "{worst}");
        assert!(worst > 0.5 / (width * width), "{worst}");
    }

    #[test]
    fn a_window_below_the_step_changes_nothing() {
        let v = series(&[0.0, 1.0, 0.0]);
        assert_eq!(triple_box(&v, 0.01, 0.005), v);
        assert_eq!(triple_box(&v, 0.0, 1.0), v);
    }

    #[test]
    fn smootherstep_ends() {
        assert_eq!(smootherstep(-1.0), 0.0);
        assert_eq!(smootherstep(0.0), 0.0);
        assert_eq!(smootherstep(1.0), 1.0);
        assert_eq!(smootherstep(2.0), 1.0);
        assert!((smootherstep(0.5) - 0.5).abs() < 1e-15);
    }
}
