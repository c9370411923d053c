//! Sampling at a fixed rate, post-check between grid points, refinement.
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::closed_form::{Pendulum, TwoLinkArm};
use popup_planner::timescale::*;

#[test]
fn trapezoid_samples_follow_the_closed_form_motion() {
    // q = s on [0, 1]; v = 1, a = 2.5: accelerate for 0.4 s, cruise 0.6 s, brake 0.4 s.
    let path = CubicSpline::not_a_knot_uniform(&[
        DVector::from_element(1, 0.0),
        DVector::from_element(1, 1.0),
    ])
    .unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![1.0])),
        Box::new(JointAcceleration::new(vec![2.5])),
    ];
    let out = time_scale(
        &path,
        None,
        &cons,
        &uniform_grid(0.0, 1.0, 100),
        &TimeScalingSettings::default(),
    )
    .unwrap();
    let traj = sample_trajectory(&path, None, &cons, &out, 1000.0).unwrap();
    assert_eq!(traj.samples.len(), 1401);
    let q_exact = |t: f64| {
        if t < 0.4 {
            1.25 * t * t
        } else if t < 1.0 {
            0.2 + (t - 0.4)
        } else {
            let r = 1.4 - t;
            1.0 - 1.25 * r * r
        }
    };
    for smp in &traj.samples {
        assert!(
            (smp.q[0] - q_exact(smp.t)).abs() < 1e-6,
            "t {}: {} vs {}",
            smp.t,
            smp.q[0],
            q_exact(smp.t)
        );
        assert!(smp.qd[0] <= 1.0 + 1e-9 && smp.qdd[0].abs() <= 2.5 + 1e-9);
    }
    assert!((traj.samples[1].t - 1e-3).abs() < 1e-15);
    let last = traj.samples.last().unwrap();
    assert!(
        (last.t - 1.4).abs() < 1e-9 && (last.q[0] - 1.0).abs() < 1e-9 && last.qd[0].abs() < 1e-6
    );
    let rep = check_trajectory(&path, None, &cons, &out, &SamplingSettings::default()).unwrap();
    assert!(rep.max_violation < 1e-9, "{rep:?}");
    assert!(rep.violating_intervals.is_empty());
}

#[test]
fn coarse_grid_violation_between_points_is_found_and_refined_away() {
    let arm = TwoLinkArm {
        m1: 1.5,
        m2: 1.0,
        l1: 0.6,
        l2: 0.5,
        gravity: 9.81,
    };
    let pts = [[0.0, 0.2], [1.2, -0.9], [0.4, 1.3], [1.5, 0.1]];
    let pts: Vec<DVector<f64>> = pts.iter().map(|p| DVector::from_row_slice(p)).collect();
    let path = CubicSpline::not_a_knot_uniform(&pts).unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![3.0, 3.0])),
        Box::new(JointTorque::rated(vec![25.0, 10.0])),
        Box::new(EeAcceleration {
            linear: Some(4.0),
            angular: None,
        }),
    ];
    let grid = uniform_grid(0.0, 1.0, 12);
    let sampling = SamplingSettings {
        tolerance: 1e-3,
        max_refinements: 6,
        ..Default::default()
    };
    let coarse = time_scale(
        &path,
        Some(&arm),
        &cons,
        &grid,
        &TimeScalingSettings::default(),
    )
    .unwrap();
    let rep0 = check_trajectory(&path, Some(&arm), &cons, &coarse, &sampling).unwrap();
    assert!(
        rep0.max_violation > 1e-3,
        "coarse grid should violate between points: {rep0:?}"
    );
    let checked = time_scale_checked(
        &path,
        Some(&arm),
        &cons,
        &grid,
        &TimeScalingSettings::default(),
        &sampling,
    )
    .unwrap();
    assert!(checked.refinements >= 1);
    let rep = checked.report.unwrap();
    assert!(rep.max_violation < rep0.max_violation);
    assert!(
        rep.max_violation <= 1e-3 || checked.refinements == 6,
        "{rep:?}"
    );
    assert!(checked.outcome.grid.len() > grid.len());
    let smp = &checked.trajectory.samples[10];
    assert!(smp.tau.is_some() && smp.ee_accel.is_some() && smp.bending.len() == 2);
}

#[test]
fn samples_report_bending_ratio_to_the_allowed_moment() {
    let pend = Pendulum {
        mass: 1.0,
        length: 0.5,
        gravity: 9.81,
    };
    let path = CubicSpline::not_a_knot_uniform(&[
        DVector::from_element(1, -0.5),
        DVector::from_element(1, 0.8),
    ])
    .unwrap();
    let allowed = 6.0;
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![4.0])),
        Box::new(Wrinkling::new(vec![allowed])),
    ];
    let out = time_scale(
        &path,
        Some(&pend),
        &cons,
        &uniform_grid(0.0, 1.0, 200),
        &TimeScalingSettings::default(),
    )
    .unwrap();
    assert!(out.is_optimal());
    let traj = sample_trajectory(&path, Some(&pend), &cons, &out, 1000.0).unwrap();
    let mut peak: f64 = 0.0;
    for smp in &traj.samples {
        let tau = smp.tau.as_ref().unwrap()[0];
        assert!((smp.bending[0] - tau.abs()).abs() < 1e-9);
        assert!((smp.ratio[0] - smp.bending[0] / allowed).abs() < 1e-12);
        peak = peak.max(smp.ratio[0]);
    }
    // time-optimal: the wrinkling limit is reached (within sampling and grid error)
    assert!(peak > 0.99 && peak < 1.0 + 2e-3, "peak ratio {peak}");
}

#[test]
fn sampling_settings_validate() {
    assert!(SamplingSettings::default().validate().is_ok());
    let bad = SamplingSettings {
        rate_hz: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(TimeScalingError::InvalidSettings {
            field: "rate_hz",
            ..
        })
    ));
}
