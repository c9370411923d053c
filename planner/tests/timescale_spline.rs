//! Not-a-knot cubic spline against closed forms.
use nalgebra::DVector;
use popup_planner::spline::{CubicSpline, SplineError};

fn cubic(s: f64) -> [f64; 2] {
    [
        1.0 - 2.0 * s + 0.5 * s * s + 3.0 * s * s * s,
        -0.7 + 4.0 * s * s * s,
    ]
}
fn cubic_d1(s: f64) -> [f64; 2] {
    [-2.0 + s + 9.0 * s * s, 12.0 * s * s]
}
fn cubic_d2(s: f64) -> [f64; 2] {
    [1.0 + 18.0 * s, 24.0 * s]
}

#[test]
fn cubic_polynomial_is_reproduced_exactly_on_nonuniform_knots() {
    let s = [0.0, 0.1, 0.35, 0.4, 0.8, 1.0];
    let pts: Vec<DVector<f64>> = s
        .iter()
        .map(|&x| DVector::from_row_slice(&cubic(x)))
        .collect();
    let sp = CubicSpline::not_a_knot(&s, &pts).unwrap();
    for i in 0..=200 {
        let x = -0.1 + 1.2 * i as f64 / 200.0; // includes extrapolation
        let (q, d1, d2) = sp.eval_all(x);
        for j in 0..2 {
            assert!((q[j] - cubic(x)[j]).abs() < 1e-11, "q at {x}");
            assert!((d1[j] - cubic_d1(x)[j]).abs() < 1e-10, "q' at {x}");
            assert!((d2[j] - cubic_d2(x)[j]).abs() < 1e-9, "q'' at {x}");
        }
    }
}

#[test]
fn four_points_reproduce_a_cubic() {
    let s = [0.0, 0.3, 0.5, 1.0];
    let pts: Vec<DVector<f64>> = s
        .iter()
        .map(|&x| DVector::from_row_slice(&cubic(x)))
        .collect();
    let sp = CubicSpline::not_a_knot(&s, &pts).unwrap();
    for x in [0.05, 0.4, 0.77, 0.99] {
        assert!((sp.eval_d2(x)[0] - cubic_d2(x)[0]).abs() < 1e-9);
    }
}

#[test]
fn three_points_give_the_parabola_and_two_the_line() {
    let f = |s: f64| 2.0 - s + 3.0 * s * s;
    let s = [0.0, 0.25, 1.0];
    let pts: Vec<DVector<f64>> = s.iter().map(|&x| DVector::from_element(1, f(x))).collect();
    let sp = CubicSpline::not_a_knot(&s, &pts).unwrap();
    for x in [0.1, 0.5, 0.9] {
        let (q, d1, d2) = sp.eval_all(x);
        assert!((q[0] - f(x)).abs() < 1e-12);
        assert!((d1[0] - (-1.0 + 6.0 * x)).abs() < 1e-12);
        assert!((d2[0] - 6.0).abs() < 1e-12);
    }
    let line = CubicSpline::not_a_knot_uniform(&[
        DVector::from_element(1, 1.0),
        DVector::from_element(1, 3.0),
    ])
    .unwrap();
    let (q, d1, d2) = line.eval_all(0.3);
    assert!((q[0] - 1.6).abs() < 1e-15 && (d1[0] - 2.0).abs() < 1e-15 && d2[0].abs() < 1e-15);
}

#[test]
fn spline_interpolates_and_is_c2_with_continuous_third_derivative_at_second_knot() {
    let vals = [0.0, 1.0, -0.5, 2.0, 0.3, 0.1, 1.7];
    let pts: Vec<DVector<f64>> = vals.iter().map(|&v| DVector::from_element(1, v)).collect();
    let sp = CubicSpline::not_a_knot_uniform(&pts).unwrap();
    let k = sp.knots().to_vec();
    for (i, &x) in k.iter().enumerate() {
        assert!((sp.eval(x)[0] - vals[i]).abs() < 1e-12);
    }
    let e = 1e-10;
    for &x in &k[1..k.len() - 1] {
        let (l, r) = (sp.eval_all(x - e), sp.eval_all(x + e));
        assert!((l.1[0] - r.1[0]).abs() < 1e-6, "q' jump at {x}");
        assert!((l.2[0] - r.2[0]).abs() < 1e-6, "q'' jump at {x}");
    }
    // not-a-knot: q''' equal on the first two intervals and the last two
    let d3 = |a: f64, b: f64| (sp.eval_d2(b)[0] - sp.eval_d2(a)[0]) / (b - a);
    assert!((d3(k[0], k[1]) - d3(k[1], k[2])).abs() < 1e-8);
    let n = k.len();
    assert!((d3(k[n - 3], k[n - 2]) - d3(k[n - 2], k[n - 1])).abs() < 1e-8);
}

#[test]
fn bad_input_is_an_error_naming_the_problem() {
    let p = |v: f64| DVector::from_element(1, v);
    assert_eq!(
        CubicSpline::not_a_knot_uniform(&[p(1.0)]),
        Err(SplineError::TooFewPoints { got: 1 })
    );
    assert!(matches!(
        CubicSpline::not_a_knot(&[0.0, 0.5, 0.5], &[p(0.0), p(1.0), p(2.0)]),
        Err(SplineError::KnotsNotIncreasing { index: 2, .. })
    ));
    assert!(matches!(
        CubicSpline::not_a_knot(&[0.0, 1.0], &[p(0.0), DVector::zeros(2)]),
        Err(SplineError::DimensionMismatch {
            index: 1,
            got: 2,
            expected: 1
        })
    ));
    assert!(matches!(
        CubicSpline::not_a_knot(&[0.0, 1.0], &[p(0.0), p(f64::NAN)]),
        Err(SplineError::NonFinite {
            index: 1,
            coordinate: 0
        })
    ));
}
