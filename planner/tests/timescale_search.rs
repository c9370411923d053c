//! Minimum feasible parameter (pressure-like scale of the allowed moment).
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::closed_form::Pendulum;
use popup_planner::timescale::*;

fn problem(k: f64) -> impl Fn(f64) -> Result<TimeScalingOutcome, TimeScalingError> {
    move |p: f64| {
        let pend = Pendulum {
            mass: 1.0,
            length: 0.5,
            gravity: 9.81,
        };
        let path = CubicSpline::not_a_knot_uniform(&[
            DVector::from_element(1, 0.0),
            DVector::from_element(1, 0.6),
        ])
        .unwrap();
        let cons: Vec<Box<dyn Constraint>> = vec![
            Box::new(JointVelocity::new(vec![3.0])),
            Box::new(Wrinkling::new(vec![k * p])),
        ];
        time_scale(
            &path,
            Some(&pend),
            &cons,
            &uniform_grid(0.0, 1.0, 100),
            &TimeScalingSettings::default(),
        )
    }
}

#[test]
fn minimum_allowed_moment_scale_is_the_static_moment_at_the_start() {
    // Rest-to-rest from q = 0 upward: at the start b = 0 and s̈ ≥ 0, so the moment
    // m L² q′ s̈ + m g L cos 0 ≥ m g L; any larger allowed moment is feasible by
    // moving slowly. With M_allow = k·p: p* = m g L / k.
    let k = 1e-4; // N·m per Pa
    let p_star = 1.0 * 9.81 * 0.5 / k;
    let settings = SearchSettings {
        rel_tol: 1e-5,
        ..Default::default()
    };
    let res = minimum_feasible_parameter(1000.0, 200000.0, &settings, problem(k)).unwrap();
    let below = res.infeasible_below.unwrap();
    assert!(
        below < p_star * (1.0 + 1e-9) && res.minimum >= p_star * (1.0 - 1e-9),
        "{below} {} {p_star}",
        res.minimum
    );
    assert!((res.minimum - p_star) / p_star < 2e-5);
    assert!(res.outcome.is_optimal());
    match &res.infeasible_outcome.as_ref().unwrap().status {
        Status::Infeasible { constraint, .. } => assert_eq!(constraint, "wrinkling"),
        other => panic!("{other:?}"),
    }
    assert!(res.solves < 40);
}

#[test]
fn search_reports_infeasible_upper_and_feasible_lower_bounds() {
    let k = 1e-4;
    let s = SearchSettings::default();
    assert!(matches!(
        minimum_feasible_parameter(1000.0, 40000.0, &s, problem(k)),
        Err(SearchError::InfeasibleAtUpper { upper, .. }) if upper == 40000.0
    ));
    let res = minimum_feasible_parameter(60000.0, 90000.0, &s, problem(k)).unwrap();
    assert_eq!(res.minimum, 60000.0);
    assert!(res.infeasible_below.is_none());
    assert!(matches!(
        minimum_feasible_parameter(5.0, 1.0, &s, problem(k)),
        Err(SearchError::InvalidBracket { .. })
    ));
}
