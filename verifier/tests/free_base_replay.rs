//! The space arm on the free-floating chaser of `scenes/debris_capture.toml`
//! (zero gravity): a small feasible joint motion disturbs the base, the base PD with
//! the 50 ms thruster lag holds it, the clearance to the scene is monitored,
//! and the momentum bookkeeping (P − P₀ − ∫F_thrusters) stays small.

use crate::common;

use common::*;
use popup_model::scene::Scene;
use popup_verifier::defects::Defects;
use popup_verifier::replay::{run, Job};
use popup_verifier::settings::VerifySettings;

#[test]
fn free_base_replay_reports_base_drift_momentum_and_clearance() {
    let (_, model) = robot("popup_space7");
    let scene = Scene::load(repo().join("scenes/debris_capture.toml")).expect("scene");
    let q0: Vec<f64> = [0.0f64, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    // 5e-4 rad in 0.6 s: q̈ ≤ 7e-3 rad/s², feasible for the ~1.7e3 kg·m² shoulder (0.02 rad/s² limit)
    let mut plan = motion_plan(&model, &q0, 5e-4, 0.6, [0.0; 3], 50e3);
    plan.conditions.base_xyz = [0.0, 0.0, 1.0];
    let settings = VerifySettings {
        n_segments: 5,
        dt: 2e-3,
        settle_time: 0.2,
        preroll_time: 0.0,
        ..VerifySettings::default()
    };
    let out = run(Job {
        plan_path: "plan.json".into(),
        plan,
        model: model.clone(),
        urdf: Some(popup_model::robot::read_urdf(&repo().join("urdf/popup_space7.urdf")).unwrap()),
        scene: Some(scene),
        defects: Defects::default(),
        settings,
        changed_inputs: Vec::new(),
        forced: false,
        terminal: None,
        progress: None,
    })
    .expect("run");
    let r = &out.report;
    let m = &r.margins;
    println!(
        "verdict {} violations {:?}\n base drift {:?}\n attitude {:?}\n momentum {:?} / {:?}\n clearance {:?}\n ee {:?}",
        r.verdict, r.violations, m.max_base_drift, m.max_base_attitude_drift,
        m.linear_momentum_drift, m.angular_momentum_drift, m.min_clearance, m.max_ee_error
    );
    assert!(r.free_base);
    assert_eq!(r.verdict, "pass", "{:?}", r.violations);
    let drift = m.max_base_drift.as_ref().expect("drift").value;
    assert!(drift > 0.0 && drift < 0.1, "{drift}");
    let lin = m.linear_momentum_drift.as_ref().expect("momentum").value;
    let ang = m.angular_momentum_drift.as_ref().expect("momentum").value;
    assert!(lin.is_finite() && ang.is_finite());
    assert!(lin < 0.05, "linear momentum drift {lin}");
    let c = m.min_clearance.as_ref().expect("clearance");
    assert!(c.value > 0.0 && c.value < 10.0, "{c:?}");
}
