//! Bad arguments to the public time-scaling functions are errors with named
//! fields, never panics or aborts (issue 13, "Hardening").
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::*;

/// A 1-DOF straight move q: 0 → `length` under |q̇| ≤ 1, |q̈| ≤ 1.
fn line(length: f64) -> (CubicSpline, Vec<Box<dyn Constraint>>) {
    let path = CubicSpline::not_a_knot_uniform(&[
        DVector::from_element(1, 0.0),
        DVector::from_element(1, length),
    ])
    .unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![1.0])),
        Box::new(JointAcceleration::new(vec![1.0])),
    ];
    (path, cons)
}

#[test]
fn from_rows_with_an_empty_or_one_point_grid_or_too_few_rows_is_an_error() {
    let s = TimeScalingSettings::default();
    for grid in [vec![], vec![0.0], vec![0.0, 1.0]] {
        let rows = vec![PointRows::default(); grid.len()];
        assert!(matches!(
            PreparedProblem::from_rows(&grid, &rows, Vec::new(), None, &s),
            Err(TimeScalingError::GridTooShort { points }) if points == grid.len()
        ));
    }
    let grid = uniform_grid(0.0, 1.0, 4);
    assert!(matches!(
        PreparedProblem::from_rows(&grid, &[PointRows::default()], Vec::new(), None, &s),
        Err(TimeScalingError::RowCountMismatch { points: 5, rows: 1 })
    ));
    let rows = vec![PointRows::default(); 5];
    assert!(PreparedProblem::from_rows(&grid, &rows, Vec::new(), None, &s).is_ok());
}

#[test]
fn check_and_sample_with_a_limit_vector_longer_than_the_joints_are_errors() {
    let (path, cons) = line(1.0);
    let out = time_scale(
        &path,
        None,
        &cons,
        &uniform_grid(0.0, 1.0, 20),
        &TimeScalingSettings::default(),
    )
    .unwrap();
    assert!(out.is_optimal());
    let long: Vec<Box<dyn Constraint>> = vec![Box::new(JointVelocity::new(vec![1.0, 2.0, 3.0]))];
    let err = check_trajectory(&path, None, &long, &out, &SamplingSettings::default());
    assert!(
        matches!(&err, Err(TimeScalingError::InvalidConstraint { index: 0, reason, .. }) if reason.contains("3 limits given for 1 joints")),
        "{err:?}"
    );
    let err = sample_trajectory(&path, None, &long, &out, 1000.0);
    assert!(
        matches!(err, Err(TimeScalingError::InvalidConstraint { .. })),
        "{err:?}"
    );
    // An outcome whose ṡ does not match its grid.
    let mut bad = out.clone();
    bad.sd.pop();
    assert!(matches!(
        sample_trajectory(&path, None, &cons, &bad, 1000.0),
        Err(TimeScalingError::OutcomeShape { .. })
    ));
}

#[test]
fn rate_above_the_bound_is_an_invalid_setting_not_an_abort() {
    let bad = SamplingSettings {
        rate_hz: 1e300,
        ..Default::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(TimeScalingError::InvalidSettings {
            field: "rate_hz",
            ..
        })
    ));
    let ok = SamplingSettings {
        rate_hz: MAX_RATE_HZ,
        ..Default::default()
    };
    assert!(ok.validate().is_ok());
    let s = TimeScalingSettings {
        sd_end: 1e200,
        ..Default::default()
    };
    assert!(matches!(
        s.validate(),
        Err(TimeScalingError::InvalidSettings {
            field: "sd_end",
            ..
        })
    ));
}

#[test]
fn path_of_1e9_rad_explodes_the_sample_count_and_is_an_error_before_allocating() {
    for length in [1e9, 1e20] {
        let (path, cons) = line(length);
        let r = time_scale_checked(
            &path,
            None,
            &cons,
            &uniform_grid(0.0, 1.0, 20),
            &TimeScalingSettings::default(),
            &SamplingSettings::default(),
        );
        assert!(
            matches!(r, Err(TimeScalingError::TooManySamples { max: MAX_SAMPLES, samples, .. }) if samples > MAX_SAMPLES as f64),
            "{length}: {r:?}"
        );
    }
}

#[test]
fn grid_longer_than_the_bound_is_an_error() {
    let (path, cons) = line(1.0);
    let grid = uniform_grid(0.0, 1.0, MAX_GRID_POINTS);
    assert!(matches!(
        time_scale(&path, None, &cons, &grid, &TimeScalingSettings::default()),
        Err(TimeScalingError::GridTooLong { .. })
    ));
}

#[test]
fn post_check_that_still_fails_after_the_last_refinement_is_reported() {
    // A 2-rad move on a 4-interval grid with no refinement allowed: the
    // velocity between grid points overshoots, and the result says so.
    let path = CubicSpline::not_a_knot_uniform(&[
        DVector::from_element(1, 0.0),
        DVector::from_element(1, 0.3),
        DVector::from_element(1, 2.0),
    ])
    .unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![1.0])),
        Box::new(JointAcceleration::new(vec![1.0])),
    ];
    let r = time_scale_checked(
        &path,
        None,
        &cons,
        &uniform_grid(0.0, 1.0, 3),
        &TimeScalingSettings::default(),
        &SamplingSettings {
            max_refinements: 0,
            tolerance: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.outcome.is_optimal());
    assert!(r.post_check_failed(), "{:?}", r.report);
    assert_eq!(r.status_name(), "post_check_failed");
    assert!(
        r.outcome
            .warnings
            .iter()
            .any(|w| w.starts_with("post-check failed")),
        "{:?}",
        r.outcome.warnings
    );
}
