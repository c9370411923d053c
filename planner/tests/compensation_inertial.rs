//! Elastostatic compensation of the motion's inertial loads (issue 12,
//! thesis Sec. 4.1.2) on lab target B. Under the plan's *true* quasi-static
//! loads (gravity, payload and the inertia of its q̇, q̈) the commanded
//! joints should put the deflected EE on the compensation's target. The
//! static-only compensation (window 0) misses it by the inertial deflection;
//! the default (q̇, q̈ smoothed over 1 s) takes most of it out, all but what
//! changes faster than the window. Measured: at the thesis limits (0.1 m/s,
//! 0.05 m/s²) 0.085 → 0.025 mm RMS; at 0.3 m/s, 0.5 m/s² 0.47 → 0.24 mm.
//! The smoothing keeps the commanded accelerations near the plan's where its
//! q̈ jumps.

use std::path::PathBuf;

use nalgebra::DVector;
use popup_model::kinematics::deflected::{compliances, deflected_poses, LinkLoads};
use popup_model::kinematics::{forward_kinematics, frame_pose_by_id, smootherstep};
use popup_model::robot::Data;
use popup_model::scene::Scene;
use popup_planner::plan::{compensate, plan_file, plan_scene};

/// RMS miss (static-only, inertial) in m over the motion's interior, and the
/// largest change of a commanded acceleration between the two, rad/s².
fn misses(v0: &str, a0: &str) -> (f64, f64, f64) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/lab_target_b.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("v0 = 0.1 ") && text.contains("a0 = 0.05 "));
    let text = text
        .replace("v0 = 0.1 ", &format!("v0 = {v0} "))
        .replace("a0 = 0.05 ", &format!("a0 = {a0} "));
    let scene = Scene::parse(&text, &path).unwrap();
    let plan = plan_scene(&scene).unwrap();
    let model = &plan.setup.model;
    let ee = plan.setup.ee;
    let gravity = &plan.setup.gravity;
    let rigid = plan_file(&plan, &scene, path.parent().unwrap(), "test").unwrap();
    let run = |window: f64| {
        let mut f = rigid.clone();
        compensate(model, ee, gravity, &[], window, &mut f).unwrap();
        f
    };
    let (stat, inert) = (run(0.0), run(1.0));
    let pressures: Vec<f64> = rigid
        .conditions
        .pressures
        .iter()
        .map(|p| p.pressure)
        .collect();
    let comp = compliances(model, &pressures);
    let mut data = Data::new(model);
    let zero = DVector::zeros(rigid.joint_names.len());
    let at_rest = LinkLoads {
        qd: &zero,
        qdd: &zero,
        gravity,
        external: &[],
    };
    // The start's static deflection e₀, which the compensation blends out
    // over the motion: its target is X_p + (1 − σ(u)) e₀.
    let q0 = DVector::from_column_slice(&rigid.samples[0].q);
    forward_kinematics(model, &mut data, &q0);
    let start = frame_pose_by_id(model, &data, ee).translation.vector;
    let (_, x0, _) = deflected_poses(model, &mut data, &comp, &q0, &at_rest, ee);
    let e0 = x0.translation.vector - start;
    let (t0, t1) = (rigid.samples[0].t, rigid.samples.last().unwrap().t);
    let mut miss = |q: &[f64], k: usize| {
        let s = &rigid.samples[k];
        let (qd, qdd) = (
            DVector::from_column_slice(&s.qd),
            DVector::from_column_slice(&s.qdd),
        );
        let loads = LinkLoads {
            qd: &qd,
            qdd: &qdd,
            gravity,
            external: &[],
        };
        forward_kinematics(model, &mut data, &DVector::from_column_slice(&s.q));
        let keep = 1.0 - smootherstep((s.t - t0) / (t1 - t0));
        let target = frame_pose_by_id(model, &data, ee).translation.vector + e0 * keep;
        let (_, x, _) = deflected_poses(
            model,
            &mut data,
            &comp,
            &DVector::from_column_slice(q),
            &loads,
            ee,
        );
        (x.translation.vector - target).norm()
    };
    // The interior: 1 s (the fade) from either end.
    let n = rigid.samples.len();
    let edge = (1.0 * rigid.rate).ceil() as usize;
    let (mut a, mut b) = (0.0, 0.0);
    for k in edge..n - edge {
        a += miss(&stat.samples[k].q, k).powi(2);
        b += miss(&inert.samples[k].q, k).powi(2);
    }
    let m = (n - 2 * edge) as f64;
    let worst = stat
        .samples
        .iter()
        .zip(&inert.samples)
        .flat_map(|(a, b)| a.qdd.iter().zip(&b.qdd).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    // Both start at q0 and end at the same set point (the inertial loads are
    // faded out at the ends).
    for f in [&stat, &inert] {
        let (x, y) = (&f.samples[0].q, &rigid.samples[0].q);
        assert!(x.iter().zip(y).all(|(x, y)| (x - y).abs() < 1e-9));
    }
    let (x, y) = (&stat.samples[n - 1].q, &inert.samples[n - 1].q);
    assert!(x.iter().zip(y).all(|(x, y)| (x - y).abs() < 1e-9));
    ((a / m).sqrt(), (b / m).sqrt(), worst)
}

#[test]
fn inertial_loads_are_compensated_at_the_thesis_limits() {
    let (stat, inert, worst) = misses("0.1", "0.05");
    eprintln!(
        "lab B at 0.1 m/s, 0.05 m/s^2: RMS miss static-only {:.4} mm, inertial {:.4} mm; commanded acceleration changed by {worst:.4} rad/s^2 at most",
        stat * 1e3,
        inert * 1e3
    );
    assert!(stat > 5e-6, "the inertial deflection exists: {stat} m");
    assert!(inert < 0.5 * stat, "{inert} m vs {stat} m static-only");
    // Joint 3's limit is 0.5 rad/s²: the inertial correction adds < 2 % of it.
    assert!(worst < 0.01, "{worst} rad/s^2");
}

#[test]
fn faster_than_the_window_the_inertial_compensation_is_partial() {
    // 0.6 s acceleration phases, shorter than the 1 s window: the smoothing
    // spreads them, and part of the deflection stays.
    let (stat, inert, worst) = misses("0.3", "0.5");
    eprintln!(
        "lab B at 0.3 m/s, 0.5 m/s^2: RMS miss static-only {:.4} mm, inertial {:.4} mm; commanded acceleration changed by {worst:.4} rad/s^2 at most",
        stat * 1e3,
        inert * 1e3
    );
    assert!(stat > 1e-4, "{stat} m");
    assert!(
        inert < 0.8 * stat && inert > 0.2 * stat,
        "{inert} m vs {stat} m"
    );
}
