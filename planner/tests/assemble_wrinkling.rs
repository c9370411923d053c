//! Retiming robot paths under wrinkling cones (issue "Time-optimal scaling with
//! wrinkling cones"): the cone binds and the samples respect it; both solvers
//! agree; an infeasible problem names the constraint and the pressure needed.

use nalgebra::{DVector, Vector3};
use popup_model::beam::Formulation;
use popup_model::robot::{load_robot, Model, Payload};
use popup_planner::assemble::{retime, RetimeInput, RobotLimits};
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{SamplingSettings, Solver, Status, TimeScalingSettings};

fn robot(name: &str) -> Model {
    load_robot(format!(
        "{}/../urdf/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn deg(v: &[f64]) -> DVector<f64> {
    DVector::from_iterator(v.len(), v.iter().map(|d| d.to_radians()))
}

/// The space arm carrying a 1000 kg debris (Sec. 4.3.2) at 50 kPa in orbit.
fn space_arm_transport(solver: Solver) -> (Model, popup_planner::assemble::Retimed) {
    let mut model = robot("popup_space7");
    model
        .attach_payload(
            "gripper_link",
            &Payload::point(1000.0, Vector3::new(0.0, 0.0, 0.25)),
        )
        .unwrap();
    let path = CubicSpline::not_a_knot_uniform(&[
        deg(&[0.0, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0]),
        deg(&[10.0, 35.0, 5.0, 55.0, 5.0, 30.0, 0.0]),
        deg(&[20.0, 40.0, 10.0, 50.0, 10.0, 25.0, 5.0]),
    ])
    .unwrap();
    let limits =
        RobotLimits::of_model(&model).with_nominal_wrinkling(&model, Formulation::Wielgosz, 1.0);
    let input = RetimeInput {
        model: &model,
        ee: model.frame_id("ee").unwrap(),
        gravity: Vector3::zeros(),
        limits,
        grid_intervals: 100,
        settings: TimeScalingSettings {
            solver,
            ..Default::default()
        },
        sampling: SamplingSettings {
            rate_hz: 20.0,
            ..Default::default()
        },
    };
    let r = retime(&input, &path).unwrap();
    (model.clone(), r)
}

#[test]
fn space_arm_wrinkling_cone_binds_and_samples_stay_within() {
    let (_, r) = space_arm_transport(Solver::Socp);
    assert_eq!(r.checked.outcome.status, Status::Optimal);
    assert!(
        r.binding
            .iter()
            .any(|b| b.constraint.starts_with("wrinkling")),
        "binding: {:?}",
        r.binding
    );
    let max = r.max_ratio.as_ref().unwrap();
    // Binds: the ratio reaches the limit somewhere ...
    assert!(max.value > 0.98, "max ratio {}", max.value);
    // ... and the sampled moments never pass it (beyond the post-check tolerance).
    assert!(
        max.value <= 1.0 + 2e-3,
        "max ratio {} at t = {} ({})",
        max.value,
        max.t,
        max.at
    );
    for s in &r.samples {
        for (sec, lim) in s.sections.iter().zip(&r.sections) {
            assert!((sec.ratio - sec.moment / lim.allowed_moment).abs() < 1e-9);
        }
    }
}

#[test]
fn space_arm_solvers_agree_with_wrinkling_cones() {
    let (_, socp) = space_arm_transport(Solver::Socp);
    let (_, ra) = space_arm_transport(Solver::Ra);
    let (ts, tr) = (socp.checked.outcome.duration, ra.checked.outcome.duration);
    assert!(ts.is_finite() && tr.is_finite());
    assert!(((ts - tr) / ts).abs() < 1e-3, "socp {ts} s vs ra {tr} s");
}

/// The prototype holding 2 kg in the lab at 10 kPa cannot even hold still:
/// infeasible at the first stage, the wrinkling constraint named, and the
/// pressure advice is the smallest that works (feasible there, not 5 % lower).
#[test]
fn lab_underpressure_is_diagnosed_with_the_pressure_needed() {
    let mut model = robot("popup_prototype");
    model
        .attach_payload("ee", &Payload::point(2.0, Vector3::zeros()))
        .unwrap();
    let path =
        CubicSpline::not_a_knot_uniform(&[deg(&[0.0, 60.0, -120.0]), deg(&[60.0, 30.0, -110.0])])
            .unwrap();
    let run = |pressure: f64| {
        let mut limits = RobotLimits::of_model(&model).with_nominal_wrinkling(
            &model,
            Formulation::Wielgosz,
            1.0,
        );
        limits.wrinkling.as_mut().unwrap().pressures = vec![pressure; 2];
        let input = RetimeInput {
            model: &model,
            ee: model.frame_id("ee").unwrap(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            limits,
            grid_intervals: 50,
            settings: TimeScalingSettings::default(),
            sampling: SamplingSettings {
                rate_hz: 50.0,
                ..Default::default()
            },
        };
        retime(&input, &path).unwrap()
    };
    let r = run(10_000.0);
    match &r.checked.outcome.status {
        Status::Infeasible { constraint, .. } => {
            assert!(constraint.contains("wrinkling"), "{constraint}")
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
    let advice = r.pressure_advice.expect("pressure advice");
    let p_needed = advice.pressures[0].1;
    assert!(p_needed > 10_000.0);
    assert!(run(p_needed * 1.001).checked.outcome.is_optimal());
    assert!(!run(p_needed * 0.95).checked.outcome.is_optimal());
}
