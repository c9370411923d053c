//! `popup verify` end to end: a hand-built plan pointing to copies of the
//! prototype's URDF files in a temporary directory.

mod common;

use std::path::PathBuf;

use common::{json, root, run_in};
use nalgebra::Isometry3;
use popup_model::planfile::hash::hashed_file;
use popup_model::planfile::{
    EeSample, LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins, PlanPayload,
    PlanSample, PLAN_SCHEMA_VERSION,
};
use popup_model::robot::load_robot;
use popup_verifier::robot::kin;

/// A temp dir with robot copies, a plan holding q = [0, 30, 30]° (link 1
/// raised, link 2 hanging) with 2 kg on the EE at 60 kPa, and short settings.
fn setup(tag: &str) -> PathBuf {
    let dir = common::tmp("cli-verify", tag);
    for ext in ["urdf", "toml"] {
        std::fs::copy(
            root().join(format!("urdf/popup_prototype.{ext}")),
            dir.join(format!("robot.{ext}")),
        )
        .unwrap();
    }
    let model = load_robot(dir.join("robot.urdf")).unwrap();
    let q: Vec<f64> = [0.0f64, 30.0, 30.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let f = model.frame(model.frame_id("ee").unwrap());
    let poses = kin::link_poses(
        &model,
        &kin::nominal_origins(&model),
        &q,
        &Isometry3::identity(),
    );
    let p = (poses[f.body] * f.placement).translation.vector;
    let samples = (0..=2)
        .map(|i| PlanSample {
            t: 0.1 * i as f64,
            q: q.clone(),
            qd: vec![0.0; 3],
            qdd: vec![0.0; 3],
            tau: vec![0.0; 3],
            sections: Vec::new(),
            ee: EeSample {
                position: [p.x, p.y, p.z],
                quaternion: [0.0, 0.0, 0.0, 1.0],
                speed: 0.0,
                angular_speed: 0.0,
                accel: 0.0,
                angular_accel: 0.0,
            },
        })
        .collect();
    let plan = PlanFile {
        schema_version: PLAN_SCHEMA_VERSION,
        generator: "test".into(),
        name: "hold".into(),
        inputs: PlanInputs {
            scene: None,
            urdf: hashed_file(&dir, &dir.join("robot.urdf")).unwrap(),
            sidecar: hashed_file(&dir, &dir.join("robot.toml")).unwrap(),
            path: None,
        },
        robot: "popup_prototype".into(),
        joint_names: vec!["joint1".into(), "joint2".into(), "joint3".into()],
        conditions: PlanConditions {
            gravity: [0.0, 0.0, -9.81],
            base_xyz: [0.0; 3],
            base_rpy: [0.0; 3],
            payload: Some(PlanPayload {
                link: "ee".into(),
                mass: 2.0,
                com: [0.0; 3],
                inertia: [0.0; 6],
            }),
            pressures: ["link1", "link2"]
                .iter()
                .map(|l| LinkPressure {
                    link: l.to_string(),
                    pressure: 60e3,
                })
                .collect(),
            formulation: "wielgosz".into(),
            safety_factor: 1.0,
        },
        sections: Vec::new(),
        limits: serde_json::Value::Null,
        settings: serde_json::Value::Null,
        status: "optimal".into(),
        duration: 0.2,
        thesis_law_duration: None,
        binding: Vec::new(),
        margins: PlanMargins {
            max_moment_ratio: None,
            min_clearance: None,
            camera: None,
            flexible: None,
            max_base_force_ratio: None,
            max_base_torque_ratio: None,
        },
        rate: 10.0,
        samples,
    };
    std::fs::write(
        dir.join("plan.json"),
        serde_json::to_string_pretty(&plan).unwrap(),
    )
    .unwrap();
    std::fs::write(
        dir.join("settings.toml"),
        "settle_time = 0.3\npreroll_time = 0.5\n",
    )
    .unwrap();
    dir
}

#[test]
fn verify_passes_writes_outputs_and_is_deterministic() {
    let dir = setup("pass");
    let (code, out, err) = run_in(
        &dir,
        &["verify", "plan.json", "--settings", "settings.toml"],
    );
    println!("{out}{err}");
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("verdict: PASS"), "{out}");
    let v = dir.join("verify");
    for f in [
        "report.json",
        "timeseries.csv",
        "moment_ratio.svg",
        "ee_error.svg",
        "deflection.svg",
    ] {
        assert!(v.join(f).is_file(), "{f} missing");
    }
    let r = json(&v.join("report.json"));
    assert_eq!(r["verdict"], "pass");
    assert_eq!(r["forced"], false);
    assert!(r["simulated_time"].as_f64().unwrap() > 0.49);
    let csv1 = std::fs::read(v.join("timeseries.csv")).unwrap();
    let (code, _, _) = run_in(
        &dir,
        &[
            "verify",
            "plan.json",
            "--settings",
            "settings.toml",
            "-o",
            "again",
        ],
    );
    assert_eq!(code, 0);
    assert_eq!(
        csv1,
        std::fs::read(dir.join("again/timeseries.csv")).unwrap(),
        "not deterministic"
    );
    // a defect set that fails: a third of the pressure wrinkles link 1 (exit 1)
    let def = root().join("scenes/defects/underpressure_third.toml");
    let (code, out, _) = run_in(
        &dir,
        &[
            "verify",
            "plan.json",
            "--settings",
            "settings.toml",
            "--defects",
            def.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 1, "{out}");
    let r = json(&dir.join("verify/underpressure_third/report.json"));
    assert_eq!(r["verdict"], "fail");
    assert_eq!(r["violations"][0]["kind"], "wrinkling");
    assert_eq!(r["violations"][0]["at"], "link1");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn edited_input_is_refused_with_exit_2_unless_forced() {
    let dir = setup("hash");
    let mut urdf = std::fs::read_to_string(dir.join("robot.urdf")).unwrap();
    urdf.push_str("\n<!-- edited after planning -->\n");
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    let (code, out, err) = run_in(
        &dir,
        &["verify", "plan.json", "--settings", "settings.toml"],
    );
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("changed") && err.contains("robot.urdf"),
        "{err}"
    );
    assert!(!dir.join("verify/report.json").exists());
    let (code, out, err) = run_in(
        &dir,
        &[
            "verify",
            "plan.json",
            "--settings",
            "settings.toml",
            "--force",
        ],
    );
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("FORCED"), "{out}");
    let r = json(&dir.join("verify/report.json"));
    assert_eq!(r["forced"], true);
    assert!(r["changed_inputs"][0]
        .as_str()
        .unwrap()
        .ends_with("robot.urdf"));
    // bad input: a defect file with an unknown key -> exit 2 naming the key
    std::fs::write(dir.join("bad.toml"), "pressure_scal = 0.5\n").unwrap();
    let (code, _, err) = run_in(
        &dir,
        &["verify", "plan.json", "--force", "--defects", "bad.toml"],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.toml") && err.contains("pressure_scal"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
