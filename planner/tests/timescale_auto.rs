//! `Solver::Auto`: reachability's outcome, bit for bit, where its duration
//! meets the lower bound on every feasible duration; the convex program's,
//! bit for bit, where the bound shows a gap or pseudo-jerk is set; the
//! solver that answered in `solver_used`.
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::*;

/// The criterion benches' 7-DOF path (`benches/timescale_common.rs`).
fn path7() -> CubicSpline {
    let w = [
        [0.0, -0.4, 0.2, -1.2, 0.0, 0.8, 0.0],
        [0.6, -0.1, 0.5, -0.9, 0.4, 1.1, -0.3],
        [1.1, 0.3, 0.1, -1.5, 0.9, 0.7, 0.5],
        [0.7, 0.6, -0.4, -1.0, 0.5, 0.2, 1.0],
        [0.2, 0.2, -0.1, -0.6, -0.2, 0.5, 0.4],
    ];
    let pts: Vec<DVector<f64>> = w.iter().map(|p| DVector::from_row_slice(p)).collect();
    CubicSpline::not_a_knot_uniform(&pts).unwrap()
}

fn limits7() -> Vec<Box<dyn Constraint>> {
    vec![
        Box::new(JointVelocity::new(vec![1.7, 1.7, 1.7, 1.7, 2.6, 2.6, 2.6])),
        Box::new(JointAcceleration::new(vec![
            5.0, 5.0, 5.0, 5.0, 8.0, 8.0, 8.0,
        ])),
    ]
}

fn problem(cons: &[Box<dyn Constraint>], n: usize) -> PreparedProblem {
    PreparedProblem::new(
        &path7(),
        None,
        cons,
        &uniform_grid(0.0, 1.0, n),
        &TimeScalingSettings::default(),
    )
    .unwrap()
}

fn without_choice(o: &TimeScalingOutcome) -> TimeScalingOutcome {
    TimeScalingOutcome {
        solver_used: None,
        ..o.clone()
    }
}

#[test]
fn auto_is_reachability_where_the_bound_is_met() {
    // The bound lies 5.3e-8 below reachability's duration at N = 1000.
    let p = problem(&limits7(), 1000);
    let (auto, ra) = (p.solve_with(Solver::Auto), p.solve_with(Solver::Ra));
    assert_eq!(auto.solver_used, Some(Solver::Ra));
    assert_eq!(ra.solver_used, None);
    assert_eq!(without_choice(&auto), ra);
}

#[test]
fn auto_is_the_convex_program_where_the_bound_shows_a_gap() {
    // At N = 100 the bound lies 2.9e-4 below reachability's duration and the
    // convex optimum is 9e-5 faster.
    let p = problem(&limits7(), 100);
    let (auto, socp) = (p.solve_with(Solver::Auto), p.solve_with(Solver::Socp));
    assert_eq!(auto.solver_used, Some(Solver::Socp));
    assert_eq!(socp.solver_used, None);
    assert_eq!(without_choice(&auto), socp);
    let ra = p.solve_with(Solver::Ra);
    assert!(
        auto.duration < ra.duration * (1.0 - 1e-5),
        "{} {}",
        auto.duration,
        ra.duration
    );
}

#[test]
fn auto_is_the_convex_program_with_pseudo_jerk() {
    let mut cons = limits7();
    cons.push(Box::new(PseudoJerk { j: 5.0 }));
    let p = problem(&cons, 200);
    let (auto, socp) = (p.solve_with(Solver::Auto), p.solve_with(Solver::Socp));
    assert_eq!(auto.solver_used, Some(Solver::Socp));
    assert_eq!(without_choice(&auto), socp);
    assert!(!auto
        .warnings
        .iter()
        .any(|w| w.contains("reachability ignores")));
}

#[test]
fn auto_reports_an_infeasible_problem_as_reachability_does() {
    // ṡ = 50 at the start, beyond the velocity limits.
    let settings = TimeScalingSettings {
        solver: Solver::Auto,
        sd_start: 50.0,
        ..Default::default()
    };
    let p = PreparedProblem::new(
        &path7(),
        None,
        &limits7(),
        &uniform_grid(0.0, 1.0, 200),
        &settings,
    )
    .unwrap();
    let auto = p.solve();
    assert!(
        matches!(auto.status, Status::Infeasible { .. }),
        "{:?}",
        auto.status
    );
    // (NaN durations: compare the rest.)
    let ra = p.solve_with(Solver::Ra);
    assert_eq!(auto.status, ra.status);
    assert_eq!(auto.warnings, ra.warnings);
    assert!(auto.duration.is_nan() && auto.sd.is_empty());
    assert_eq!(auto.solver_used, Some(Solver::Ra));
}

#[test]
fn auto_serialises_as_auto() {
    assert_eq!(serde_json::to_string(&Solver::Auto).unwrap(), "\"auto\"");
    assert_eq!(
        serde_json::from_str::<Solver>("\"auto\"").unwrap(),
        Solver::Auto
    );
}
