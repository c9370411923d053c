//! Time scaling against bang-bang closed forms, and outcomes for bad or
//! infeasible problems.
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::closed_form::Pendulum;
use popup_planner::timescale::*;

fn line(l: f64) -> CubicSpline {
    CubicSpline::not_a_knot_uniform(&[DVector::from_element(1, 0.0), DVector::from_element(1, l)])
        .unwrap()
}

fn solve(
    path: &CubicSpline,
    cons: &[Box<dyn Constraint>],
    n: usize,
    solver: Solver,
) -> TimeScalingOutcome {
    let settings = TimeScalingSettings {
        solver,
        ..Default::default()
    };
    time_scale(path, None, cons, &uniform_grid(0.0, 1.0, n), &settings).unwrap()
}

#[test]
fn straight_path_velocity_and_acceleration_limits_give_trapezoid_duration() {
    // L = 1, v = 1, a = 2.5: kinks at s = v²/(2aL) = 0.2 and 0.8 (grid points).
    let (l, v, a) = (1.0, 1.0, 2.5);
    let path = line(l);
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![v])),
        Box::new(JointAcceleration::new(vec![a])),
    ];
    let expected = l / v + v / a;
    for solver in [Solver::Ra, Solver::Socp] {
        let out = solve(&path, &cons, 100, solver);
        assert_eq!(out.status, Status::Optimal, "{solver:?}");
        assert!(
            (out.duration - expected).abs() < 1e-6 * expected,
            "{solver:?}: {} vs {expected}",
            out.duration
        );
        // cruise at ṡ = v/L in the middle
        assert!((out.sd[50] - v / l).abs() < 1e-6, "{solver:?}");
    }
}

#[test]
fn straight_path_only_acceleration_binding_gives_two_root_l_over_a() {
    let (l, a) = (2.0, 3.0);
    let path = line(l);
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![100.0])),
        Box::new(JointAcceleration::new(vec![a])),
    ];
    let expected = 2.0 * (l / a).sqrt();
    for solver in [Solver::Ra, Solver::Socp] {
        let out = solve(&path, &cons, 200, solver);
        assert!(
            (out.duration - expected).abs() < 1e-6 * expected,
            "{solver:?}: {} vs {expected}",
            out.duration
        );
        // peak speed √(aL) at the midpoint
        assert!(
            (out.sd[100] * l - (a * l).sqrt()).abs() < 1e-5,
            "{solver:?}"
        );
        // s̈ = ±a/L
        assert!((out.sdd[10] - a / l).abs() < 1e-5 && (out.sdd[190] + a / l).abs() < 1e-5);
    }
}

#[test]
fn moving_start_and_end_shorten_the_move_as_the_closed_form_says() {
    // Start and end at ṡ = 1 (q̇ = 1), |q̈| ≤ 2, |q̇| ≤ 2, L = 1:
    // accelerate over 0.75, decelerate over 0.75 would exceed L, so the
    // profile is triangular: peak b* with (b* − 1)/(2α)·2 = 1 → b* = 1 + α = 3;
    // T = 2(√b* − 1)/α.
    let path = line(1.0);
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![2.0])),
        Box::new(JointAcceleration::new(vec![2.0])),
    ];
    let alpha: f64 = 2.0;
    let bstar = 1.0 + alpha;
    let expected = 2.0 * (bstar.sqrt() - 1.0) / alpha;
    for solver in [Solver::Ra, Solver::Socp] {
        let settings = TimeScalingSettings {
            solver,
            sd_start: 1.0,
            sd_end: 1.0,
            ..Default::default()
        };
        let out = time_scale(&path, None, &cons, &uniform_grid(0.0, 1.0, 100), &settings).unwrap();
        assert!(
            (out.duration - expected).abs() < 1e-6 * expected,
            "{solver:?}: {} vs {expected}",
            out.duration
        );
    }
}

#[test]
fn holding_torque_above_rating_at_a_turning_point_is_infeasible_there_with_the_constraint_named() {
    // Path q: 0.5 -> 0 -> 0.5 (parabola, q'' = 4 > 0). At s = 0.5, q = 0 and q' = 0,
    // so τ = m L² q'' b + m g L = 4b + 9.81 > 5 N·m for every b >= 0.
    let pend = Pendulum {
        mass: 1.0,
        length: 1.0,
        gravity: 9.81,
    };
    let p = |v: f64| DVector::from_element(1, v);
    let path = CubicSpline::not_a_knot_uniform(&[p(0.5), p(0.0), p(0.5)]).unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![2.0])),
        Box::new(JointTorque::rated(vec![5.0])),
    ];
    for solver in [Solver::Ra, Solver::Socp] {
        for disc in [Discretisation::Interpolation, Discretisation::Collocation] {
            let settings = TimeScalingSettings {
                solver,
                discretisation: disc,
                ..Default::default()
            };
            let out = time_scale(
                &path,
                Some(&pend),
                &cons,
                &uniform_grid(0.0, 1.0, 100),
                &settings,
            )
            .unwrap();
            match &out.status {
                Status::Infeasible {
                    stage,
                    s,
                    constraint,
                    detail,
                } => {
                    // Next to the turning point the torque rows of neighbouring points
                    // (joined by interpolation) already conflict; at the point itself
                    // (stage 50 in collocation) they do on their own.
                    if disc == Discretisation::Collocation {
                        assert_eq!(*stage, 50, "{solver:?}");
                    } else {
                        assert!((45..=49).contains(stage), "{solver:?}: stage {stage}");
                    }
                    assert!((s - *stage as f64 / 100.0).abs() < 1e-12);
                    assert_eq!(constraint, "joint_torque_rated", "{solver:?}");
                    assert!(detail.contains("item 0"), "{detail}");
                }
                other => panic!("{solver:?}: expected infeasible, got {other:?}"),
            }
            assert!(out.duration.is_nan() && out.sd.is_empty());
        }
    }
}

#[test]
fn holding_torque_above_rating_everywhere_is_infeasible_for_both_solvers() {
    // Pendulum from q = 0 to 0.5: holding torque >= 8.6 N·m > 5 N·m rated, only
    // deceleration could lower it, which rest-to-rest motion cannot sustain.
    let pend = Pendulum {
        mass: 1.0,
        length: 1.0,
        gravity: 9.81,
    };
    let path = line(0.5);
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![2.0])),
        Box::new(JointTorque::rated(vec![5.0])),
    ];
    let mut stages = Vec::new();
    for solver in [Solver::Ra, Solver::Socp] {
        let settings = TimeScalingSettings {
            solver,
            ..Default::default()
        };
        let out = time_scale(
            &path,
            Some(&pend),
            &cons,
            &uniform_grid(0.0, 1.0, 50),
            &settings,
        )
        .unwrap();
        match &out.status {
            Status::Infeasible {
                stage, constraint, ..
            } => {
                assert!(
                    constraint == "joint_torque_rated" || constraint == "joint_velocity",
                    "{constraint}"
                );
                stages.push(*stage);
            }
            other => panic!("{solver:?}: expected infeasible, got {other:?}"),
        }
    }
    assert_eq!(stages[0], stages[1], "socp diagnoses through reachability");
}

#[test]
fn bad_input_is_an_error_not_an_outcome() {
    let path = line(1.0);
    let torque: Vec<Box<dyn Constraint>> = vec![Box::new(JointTorque::rated(vec![1.0]))];
    let s = TimeScalingSettings::default();
    assert!(matches!(
        time_scale(&path, None, &torque, &uniform_grid(0.0, 1.0, 10), &s),
        Err(TimeScalingError::MissingDynamics { .. })
    ));
    let vel: Vec<Box<dyn Constraint>> = vec![Box::new(JointVelocity::new(vec![1.0, 2.0]))];
    assert!(matches!(
        time_scale(&path, None, &vel, &uniform_grid(0.0, 1.0, 10), &s),
        Err(TimeScalingError::InvalidConstraint { index: 0, .. })
    ));
    assert!(matches!(
        time_scale(&path, None, &vel, &[0.0, 1.0], &s),
        Err(TimeScalingError::GridTooShort { points: 2 })
    ));
    assert!(matches!(
        time_scale(&path, None, &vel, &[0.0, 0.5, 0.5, 1.0], &s),
        Err(TimeScalingError::GridNotIncreasing { index: 2, .. })
    ));
    let bad = TimeScalingSettings {
        sd_start: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(TimeScalingError::InvalidSettings {
            field: "sd_start",
            ..
        })
    ));
}

#[test]
fn solver_enum_serialises_lower_case() {
    assert_eq!(serde_json::to_string(&Solver::Socp).unwrap(), "\"socp\"");
    assert_eq!(
        serde_json::from_str::<Solver>("\"ra\"").unwrap(),
        Solver::Ra
    );
    assert_eq!(
        serde_json::to_string(&ConeHandling::InscribedPolygon).unwrap(),
        "\"inscribed_polygon\""
    );
}
