//! The convex program on badly scaled problems (issue 13): ṡ² spanning
//! decades along the path, tiny velocity limits, fine grids. Before the
//! variables and rows were scaled, Clarabel stopped at InsufficientProgress
//! or NumericalError on these, or answered a profile faster than the
//! constraints allow; reachability solved every one.
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::*;

/// Joint path whose speed |q'(s)| changes ~100× along s (slow start, fast
/// end), so the largest feasible ṡ² spans about four decades.
fn decades_path() -> CubicSpline {
    let pts: Vec<DVector<f64>> = [
        [0.0, 0.0, 0.0],
        [0.004, -0.002, 0.003],
        [0.01, -0.006, 0.008],
        [0.4, -0.3, 0.2],
        [1.5, -1.2, 0.9],
        [3.0, -2.0, 1.6],
    ]
    .iter()
    .map(|p| DVector::from_row_slice(p))
    .collect();
    CubicSpline::not_a_knot_uniform(&pts).unwrap()
}

/// A 7-DOF not-a-knot spline through 5 fixed waypoints (as the sweep path).
fn seven_dof_path() -> CubicSpline {
    let pts: Vec<DVector<f64>> = (0..5)
        .map(|i| DVector::from_fn(7, |j, _| (0.7 * (i * 7 + j) as f64).sin() * 1.2))
        .collect();
    CubicSpline::not_a_knot_uniform(&pts).unwrap()
}

fn limits(v: f64, a: f64) -> Vec<Box<dyn Constraint>> {
    vec![
        Box::new(JointVelocity::new(vec![v, 0.8 * v, 1.2 * v])),
        Box::new(JointAcceleration::new(vec![a, 0.7 * a, 1.1 * a])),
    ]
}

fn both(
    cons: &[Box<dyn Constraint>],
    n: usize,
    settings: &TimeScalingSettings,
) -> (TimeScalingOutcome, TimeScalingOutcome) {
    let p = PreparedProblem::new(
        &decades_path(),
        None,
        cons,
        &uniform_grid(0.0, 1.0, n),
        settings,
    )
    .unwrap();
    (p.solve_with(Solver::Ra), p.solve_with(Solver::Socp))
}

/// socp optimal, without warnings, within `rel` of ra and not slower than
/// ra's profile beyond 1e-6 relative (the convex optimum of the same
/// discrete problem is at most ra's duration). The relative difference.
fn assert_socp_answers(ra: &TimeScalingOutcome, socp: &TimeScalingOutcome, rel: f64) -> f64 {
    assert_eq!(ra.status, Status::Optimal, "ra {:?}", ra.status);
    assert_eq!(socp.status, Status::Optimal, "socp {:?}", socp.status);
    assert!(
        socp.warnings.is_empty(),
        "socp warnings {:?}",
        socp.warnings
    );
    assert!(!socp.reduced_accuracy);
    let d = (socp.duration - ra.duration) / ra.duration;
    assert!(
        d.abs() < rel,
        "socp {} s vs ra {} s: {d:e} relative",
        socp.duration,
        ra.duration
    );
    assert!(d < 1e-6, "socp slower than ra by {d:e}");
    eprintln!("socp {} s, ra {} s: {d:e}", socp.duration, ra.duration);
    d
}

#[test]
fn socp_insufficient_progress_when_sd2_spans_decades_on_a_fine_grid() {
    let cons = limits(0.02, 0.05);
    let (ra, socp) = both(&cons, 3000, &TimeScalingSettings::default());
    let b: Vec<f64> = ra.sd.iter().map(|v| v * v).collect();
    let inner = &b[1..b.len() - 1];
    let (lo, hi) = inner
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    assert!(
        hi / lo > 1e3,
        "the problem should span decades: {lo:e}..{hi:e}"
    );
    assert_socp_answers(&ra, &socp, 1e-5);
    // Pointwise the same profile (within 1e-3 of the top speed).
    let top = ra.sd.iter().cloned().fold(0.0, f64::max);
    for (k, (a, s)) in ra.sd.iter().zip(&socp.sd).enumerate() {
        assert!((a - s).abs() < 1e-3 * top, "k {k}: ra {a} socp {s}");
    }
}

#[test]
fn socp_wrong_at_vmax_5e_4_answers_as_ra_and_passes_the_post_check() {
    // b = ṡ² ~ 1e-8 here: Clarabel's absolute feasibility tolerance was a
    // sizeable fraction of it before scaling.
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![5e-4; 7])),
        Box::new(JointAcceleration::new(vec![0.02; 7])),
    ];
    let settings = TimeScalingSettings {
        solver: Solver::Socp,
        ..Default::default()
    };
    let path = seven_dof_path();
    let grid = uniform_grid(0.0, 1.0, 1000);
    // ~7000 s: sampled at 10 Hz, not 1 kHz, to keep the test short.
    let sampling = SamplingSettings {
        rate_hz: 10.0,
        ..Default::default()
    };
    let socp = time_scale_checked(&path, None, &cons, &grid, &settings, &sampling).unwrap();
    let ra_settings = TimeScalingSettings {
        solver: Solver::Ra,
        ..settings.clone()
    };
    let ra = time_scale_checked(&path, None, &cons, &grid, &ra_settings, &sampling).unwrap();
    assert_eq!(ra.status_name(), "optimal", "{:?}", ra.outcome.warnings);
    assert_eq!(socp.status_name(), "optimal", "{:?}", socp.outcome.warnings);
    assert_eq!(socp.refinements, ra.refinements);
    assert_socp_answers(&ra.outcome, &socp.outcome, 1e-5);
}

#[test]
fn socp_with_the_linear_objective_on_the_decades_path_agrees() {
    let cons = limits(0.02, 0.05);
    let settings = TimeScalingSettings {
        socp_objective: SocpObjective::MaxSpeed,
        ..Default::default()
    };
    let (ra, socp) = both(&cons, 2000, &settings);
    assert_socp_answers(&ra, &socp, 1e-5);
}

#[test]
fn socp_that_cannot_finish_falls_back_to_reachability_and_says_so() {
    let cons = limits(0.02, 0.05);
    let settings = TimeScalingSettings {
        max_iter: 1,
        ..Default::default()
    };
    let (ra, socp) = both(&cons, 200, &settings);
    assert_eq!(socp.status, Status::Optimal);
    assert_eq!(socp.duration, ra.duration);
    assert!(
        socp.warnings
            .iter()
            .any(|w| w.contains("MaxIterations") && w.contains("reachability")),
        "{:?}",
        socp.warnings
    );
}

#[test]
fn socp_that_cannot_finish_with_pseudo_jerk_stays_a_solver_failure() {
    // Reachability ignores pseudo-jerk, so it cannot answer for it.
    let mut cons = limits(0.02, 0.05);
    cons.push(Box::new(PseudoJerk { j: 1.0 }));
    let settings = TimeScalingSettings {
        max_iter: 1,
        ..Default::default()
    };
    let (ra, socp) = both(&cons, 200, &settings);
    assert!(ra.warnings.iter().any(|w| w.contains("pseudo-jerk")));
    assert!(
        matches!(&socp.status, Status::SolverFailure { clarabel_status } if clarabel_status == "MaxIterations"),
        "{:?}",
        socp.status
    );
}

#[test]
fn socp_insufficient_progress_with_a_cone_bound_far_above_its_load() {
    // One link's allowed bending moment 1e9 N·m against moments ~1e-3 N·m
    // (in orbit, slow): the cone's bound dwarfs its coefficients. Scaled by
    // the coefficients alone that row read ~1e12 and Clarabel stopped at
    // InsufficientProgress (as on the debris scenes' base-torque cones);
    // each row and cone is now divided by its largest entry, bound included.
    let arm = popup_planner::timescale::closed_form::TwoLinkArm {
        m1: 1.0,
        m2: 0.5,
        l1: 0.6,
        l2: 0.5,
        gravity: 0.0,
    };
    let pts: Vec<DVector<f64>> = [[0.0, 0.0], [0.4, -0.3], [0.9, 0.2], [1.2, 0.8]]
        .iter()
        .map(|p| DVector::from_row_slice(p))
        .collect();
    let path = CubicSpline::not_a_knot_uniform(&pts).unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![0.01, 0.01])),
        Box::new(JointAcceleration::new(vec![0.001, 0.001])),
        Box::new(Wrinkling::new(vec![1e9, 2e-4])),
    ];
    let p = PreparedProblem::new(
        &path,
        Some(&arm),
        &cons,
        &uniform_grid(0.0, 1.0, 300),
        &TimeScalingSettings::default(),
    )
    .unwrap();
    let (ra, socp) = (p.solve_with(Solver::Ra), p.solve_with(Solver::Socp));
    assert_socp_answers(&ra, &socp, 1e-5);
}
