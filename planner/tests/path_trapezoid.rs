//! The thesis trapezoidal velocity law (Eqs. 4.11, 4.13, 4.15): closed forms
//! against the numerically integrated law.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use popup_planner::path::{
    path_thesis_duration, quaternion_law, thesis_law_duration, thesis_speed, trapezoid,
    AngularMeasure, CartesianPath, PathError, ThesisLaw,
};

/// Integrate ẋ = thesis_speed(t, d − x) (Eq. 4.11) with RK2 until at rest at d.
fn integrate_law(d: f64, v0: f64, a0: f64, dt: f64) -> (f64, f64) {
    integrate_measured(d, v0, a0, dt, |r| r)
}

/// Same, braking on `measure(remaining)` instead of the remaining distance.
fn integrate_measured(
    d: f64,
    v0: f64,
    a0: f64,
    dt: f64,
    measure: impl Fn(f64) -> f64,
) -> (f64, f64) {
    let (mut x, mut t, mut vmax) = (0.0f64, 0.0f64, 0.0f64);
    while d - x > 1e-12 * d.max(1.0) {
        let k1 = thesis_speed(t, measure(d - x), v0, a0);
        let k2 = thesis_speed(t + dt, measure(d - (x + dt * k1)), v0, a0);
        let step = 0.5 * dt * (k1 + k2);
        if step <= 0.0 && t > 0.0 {
            break;
        }
        vmax = vmax.max(k1);
        if step >= d - x {
            // last partial step, linear in time
            t += dt * (d - x) / step;
            break;
        }
        x += step;
        t += dt;
        assert!(t < 1e6, "law never arrives");
    }
    (t, vmax)
}

#[test]
fn trapezoidal_case_closed_form_prototype_values() {
    // Sec. 4.2: v0 = 0.1 m/s, a0 = 0.05 m/s²; 1 m ≥ v0²/a0 = 0.2 m
    let tr = trapezoid(1.0, 0.1, 0.05).unwrap();
    assert!(!tr.triangular);
    assert!((tr.duration - (1.0 / 0.1 + 0.1 / 0.05)).abs() < 1e-12); // 12 s
    assert!((tr.duration - 12.0).abs() < 1e-12);
    assert_eq!(tr.peak_speed, 0.1);
}

#[test]
fn triangular_case_too_short_to_reach_v0() {
    let tr = trapezoid(0.1, 0.1, 0.05).unwrap();
    assert!(tr.triangular);
    assert!((tr.duration - 2.0 * (0.1f64 / 0.05).sqrt()).abs() < 1e-12); // 2√2 s
    assert!((tr.peak_speed - (0.05f64 * 0.1).sqrt()).abs() < 1e-15);
    assert!(tr.peak_speed < 0.1);
}

#[test]
fn both_branches_agree_at_the_switch_distance() {
    let (v0, a0) = (0.01, 0.001);
    let d = v0 * v0 / a0; // 0.1 m
    let above = trapezoid(d * (1.0 + 1e-12), v0, a0).unwrap();
    let below = trapezoid(d * (1.0 - 1e-12), v0, a0).unwrap();
    assert!((above.duration - 2.0 * v0 / a0).abs() < 1e-9);
    assert!((below.duration - 2.0 * v0 / a0).abs() < 1e-9);
    assert!(!above.triangular && below.triangular);
    assert_eq!(trapezoid(0.0, v0, a0).unwrap().duration, 0.0);
}

#[test]
fn closed_form_matches_integrated_law() {
    for &(d, v0, a0) in &[
        (1.0, 0.1, 0.05),
        (0.1, 0.1, 0.05),
        (0.35, 0.01, 0.001),
        (0.02, 0.01, 0.001),
    ] {
        let tr = trapezoid(d, v0, a0).unwrap();
        let dt = tr.duration * 2e-5;
        let (t, vmax) = integrate_law(d, v0, a0, dt);
        assert!(
            (t - tr.duration).abs() < 1e-3 * tr.duration,
            "d = {d}: integrated {t} s vs closed form {} s",
            tr.duration
        );
        assert!(
            (vmax - tr.peak_speed).abs() < 1e-3 * tr.peak_speed,
            "peak {vmax} vs {}",
            tr.peak_speed
        );
    }
}

#[test]
fn thesis_space_law_linear_and_angular_run_in_parallel() {
    // Sec. 4.3.2 defaults: a0 = 0.001, v0 = 0.01, α0 = 0.001, ω0 = 0.01
    let law = ThesisLaw::default();
    assert_eq!(
        (law.v0, law.a0, law.omega0, law.alpha0),
        (0.01, 0.001, 0.01, 0.001)
    );
    // 1 m: 1/0.01 + 0.01/0.001 = 110 s; 0.5 rad: 50 + 10 = 60 s
    let r = thesis_law_duration(1.0, 0.5, &law).unwrap();
    assert!((r.linear.duration - 110.0).abs() < 1e-9);
    assert!((r.angular.duration - 60.0).abs() < 1e-9);
    assert_eq!(r.duration, 110.0);
    // rotation dominated, triangular: 0.05 rad < ω0²/α0 = 0.1 rad → 2√(0.05/0.001) s
    let r = thesis_law_duration(0.01, 0.05, &law).unwrap();
    assert!(r.angular.triangular);
    assert!((r.angular.duration - 2.0 * 50f64.sqrt()).abs() < 1e-9);
    assert!((r.linear.duration - 2.0 * 10f64.sqrt()).abs() < 1e-9);
    assert_eq!(r.duration, r.angular.duration);
}

#[test]
fn bad_law_arguments_are_named() {
    assert!(matches!(
        trapezoid(-1.0, 0.1, 0.1),
        Err(PathError::InvalidArgument {
            name: "distance",
            ..
        })
    ));
    assert!(matches!(
        trapezoid(1.0, 0.0, 0.1),
        Err(PathError::InvalidArgument { name: "v0", .. })
    ));
    let law = ThesisLaw {
        alpha0: f64::NAN,
        ..ThesisLaw::default()
    };
    assert!(matches!(
        thesis_law_duration(1.0, 0.1, &law),
        Err(PathError::InvalidSettings {
            field: "thesis_law.alpha0",
            ..
        })
    ));
}

#[test]
fn literal_quaternion_law_brakes_gentler() {
    let (w0, a0) = (0.01, 0.001);
    // small braking angle: sin(θ/2) ≈ θ/2, i.e. accelerate at α0, brake at α0/2:
    // T = φ/ω0 + ω0/(2α0) + ω0/α0 (accel, brake) − 3ω0/(2α0)·… = φ/ω0 + 1.5 ω0/α0
    let lit = quaternion_law(1.0, w0, a0).unwrap();
    assert!(
        (lit.duration - (1.0 / w0 + 1.5 * w0 / a0)).abs() < 0.05,
        "{}",
        lit.duration
    );
    let ideal = trapezoid(1.0, w0, a0).unwrap();
    assert!(lit.duration > ideal.duration + 4.9);
    // against the integrated law with ‖Δε‖ = sin(θ/2), also for large angles and
    // for a triangular (short) rotation
    for &(phi, w, a) in &[
        (1.0, 0.01, 0.001),
        (3.0, 0.5, 0.05),
        (0.05, 0.01, 0.001),
        (2.0, 2.0, 1.0),
    ] {
        let lit = quaternion_law(phi, w, a).unwrap();
        let dt = lit.duration * 2e-5;
        let (t, peak) = integrate_measured(phi, w, a, dt, |r: f64| (0.5 * r).sin());
        assert!(
            (t - lit.duration).abs() < 1e-3 * lit.duration,
            "φ = {phi}: integrated {t} vs {}",
            lit.duration
        );
        assert!((peak - lit.peak_speed).abs() < 1e-3 * lit.peak_speed.max(1e-9));
        assert!(lit.duration >= trapezoid(phi, w, a).unwrap().duration);
    }
    // selected through the law settings
    let law = ThesisLaw {
        angular_measure: AngularMeasure::QuaternionVector,
        ..ThesisLaw::default()
    };
    let r = thesis_law_duration(0.0, 1.0, &law).unwrap();
    assert_eq!(r.angular, quaternion_law(1.0, 0.01, 0.001).unwrap());
    assert!(matches!(
        quaternion_law(3.5, w0, a0),
        Err(PathError::InvalidArgument { name: "angle", .. })
    ));
}

#[test]
fn path_duration_is_a_sum_of_rest_to_rest_segments() {
    let law = ThesisLaw::default();
    let a = Isometry3::identity();
    let b = Isometry3::translation(1.0, 0.0, 0.0); // 110 s
    let c = Isometry3::from_parts(
        Translation3::new(1.0, 0.05, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::z() * 0.5),
    ); // linear: triangular 2√50 s; angular: 60 s
    let path = CartesianPath::through(&[a, b, c], 1.0).unwrap();
    let t = path_thesis_duration(&path, &law).unwrap();
    assert!((t - (110.0 + 60.0)).abs() < 1e-9, "{t}");
}
