//! `popup verify` end to end: a hand-built plan pointing to copies of the
//! prototype's URDF files in a temporary directory.

mod common;

use std::path::PathBuf;

use common::{json, root, run_in};
use nalgebra::Isometry3;
use popup_model::planfile::hash::hashed_file;
use popup_model::planfile::{
    EeSample, Integrity, LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins,
    PlanPayload, PlanSample, PLAN_SCHEMA_VERSION,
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
            sidecar: Some(hashed_file(&dir, &dir.join("robot.toml")).unwrap()),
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
        ee_frame: None,
        compensation: None,
        deployment: None,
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
    // A plan without a content hash (built by hand, or older) is accepted with a warning.
    assert!(
        err.contains("warning") && err.contains("no `content_sha256`"),
        "{err}"
    );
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
    // The plan's end is recorded; a hold follows it (no capture here).
    let plan_end = r["plan_end"].as_f64().unwrap();
    assert!(plan_end > 0.0 && plan_end < r["simulated_time"].as_f64().unwrap());
    assert_eq!(r["ee_error_checked"], true);
    let csv1 = std::fs::read(v.join("timeseries.csv")).unwrap();
    // Every column names its unit.
    let header = String::from_utf8_lossy(&csv1)
        .lines()
        .next()
        .unwrap()
        .to_string();
    assert!(header.starts_with("t [s],q_ref_"), "{header}");
    assert!(
        header.contains(" [rad],") && header.contains(" [N*m],"),
        "{header}"
    );
    assert!(header.contains("moment_ratio_link1 [-]") && header.ends_with("target_distance [m]"));
    assert!(header.split(',').all(|c| c.ends_with(']')), "{header}");
    // Plots name the plan and the defect set.
    let svg = std::fs::read_to_string(v.join("moment_ratio.svg")).unwrap();
    assert!(svg.contains("[nominal]: bending moment / wrinkling moment"));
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

/// The plan `setup` wrote (without a content hash).
fn plan_of(dir: &std::path::Path) -> PlanFile {
    serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap()
}

/// Issue 13, "safety first": a plan.json whose `conditions.pressures[0].pressure`
/// was edited to -1 Pa verified PASS (the wrinkling check was off). Now the plan
/// is validated on load: exit 2 naming the file and the key, nothing written;
/// with the content hash `popup plan` writes, any edit is refused.
#[test]
fn plan_edited_to_negative_pressure_is_refused_with_exit_2() {
    let dir = setup("negative-pressure");
    let plan = plan_of(&dir);
    // Unstamped (as setup wrote it), pressure -1 Pa.
    let text = std::fs::read_to_string(dir.join("plan.json")).unwrap();
    let edited = text.replacen("\"pressure\": 60000.0", "\"pressure\": -1.0", 1);
    assert_ne!(edited, text);
    std::fs::write(dir.join("plan.json"), &edited).unwrap();
    let (code, out, err) = run_in(
        &dir,
        &["verify", "plan.json", "--settings", "settings.toml"],
    );
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("plan.json")
            && err.contains("`conditions.pressures[0].pressure` = -1.0")
            && err.contains("expected a finite number >= 1 (Pa)"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!dir.join("verify").exists(), "a refused plan wrote outputs");

    // Stamped (as popup plan writes it): the same edit is refused too ...
    let stamped = plan.to_json();
    assert!(stamped.contains("\"content_sha256\": \""), "{stamped}");
    let edited = stamped.replacen("\"pressure\": 60000.0", "\"pressure\": -1.0", 1);
    std::fs::write(dir.join("plan.json"), &edited).unwrap();
    let (code, _, err) = run_in(&dir, &["verify", "plan.json"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("conditions.pressures[0].pressure"), "{err}");
    // ... and so is an edit to a value still in range (60 -> 90 kPa).
    let edited = stamped.replacen("\"pressure\": 60000.0", "\"pressure\": 90000.0", 1);
    std::fs::write(dir.join("plan.json"), &edited).unwrap();
    let (code, _, err) = run_in(&dir, &["verify", "plan.json"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("plan.json was edited after it was written"),
        "{err}"
    );
    assert!(!dir.join("verify").exists());
    // The stamped plan as written loads, and is known to be unedited.
    std::fs::write(dir.join("plan.json"), &stamped).unwrap();
    let (back, integrity) = PlanFile::load_checked(&dir.join("plan.json")).unwrap();
    assert_eq!(integrity, Integrity::Verified);
    assert_eq!(back, plan);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every physical value of a plan is checked on load: each bad value named by
/// its key and what was expected (library level: `PlanFile::from_json` of the
/// edited JSON, `PlanFile::validate` for values JSON cannot hold).
#[test]
fn plan_validation_names_the_key_of_each_bad_value() {
    let dir = setup("validation");
    let plan = plan_of(&dir);
    let file = dir.join("plan.json");
    type Edit = Box<dyn Fn(&mut PlanFile)>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "conditions.payload.mass",
            Box::new(|p| p.conditions.payload.as_mut().unwrap().mass = -2.0),
            "a finite number >= 0 (kg)",
        ),
        (
            "conditions.safety_factor",
            Box::new(|p| p.conditions.safety_factor = 0.5),
            "a finite number >= 1",
        ),
        (
            "conditions.gravity[2]",
            Box::new(|p| p.conditions.gravity[2] = f64::NAN),
            "a finite number (m/s²)",
        ),
        (
            "conditions.base_rpy[0]",
            Box::new(|p| p.conditions.base_rpy[0] = f64::INFINITY),
            "a finite number",
        ),
        (
            "conditions.formulation",
            Box::new(|p| p.conditions.formulation = "none".into()),
            "one of stein, wielgosz",
        ),
        (
            "rate",
            Box::new(|p| p.rate = 0.0),
            "a finite number > 0 (Hz)",
        ),
        (
            "duration",
            Box::new(|p| p.duration = -1.0),
            "a finite number >= 0 (s)",
        ),
        (
            "samples[2].t",
            Box::new(|p| p.samples[2].t = 0.1),
            "strictly increasing",
        ),
        (
            "samples[1].q[0]",
            Box::new(|p| p.samples[1].q[0] = 1e308),
            "magnitude <= 1e3",
        ),
        (
            "samples[0].qd",
            Box::new(|p| p.samples[0].qd.pop().map(|_| ()).unwrap()),
            "one value per joint of `joint_names` (3)",
        ),
        (
            "samples",
            Box::new(|p| p.samples.clear()),
            "at least one sample",
        ),
        (
            "name",
            Box::new(|p| p.name = "../elsewhere".into()),
            "without path separators",
        ),
    ];
    for (key, edit, expected) in cases {
        let mut p = plan.clone();
        edit(&mut p);
        // (JSON has no non-finite numbers: serde_json refuses `1e999`, and
        // writes NaN as `null`, which an f64 key refuses; check the struct.)
        let e = match serde_json::to_string_pretty(&p) {
            Ok(text)
                if p.conditions.gravity[2].is_finite() && p.conditions.base_rpy[0].is_finite() =>
            {
                PlanFile::from_json(&file, &text)
            }
            _ => p.validate(&file).map(|_| (p.clone(), Integrity::Unstamped)),
        }
        .map(|_| ())
        .expect_err(key)
        .to_string();
        assert!(
            e.starts_with(&file.display().to_string())
                && e.contains(&format!("`{key}`"))
                && e.contains(expected),
            "{key}: {e}"
        );
    }
    // The plan as setup wrote it is valid (and has no hash).
    let (_, integrity) = PlanFile::load_checked(&file).unwrap();
    assert_eq!(integrity, Integrity::Unstamped);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 13, "a FAIL that disappears": two defect files of the same file name
/// in one `popup verify` wrote to the same folder, the second report over the
/// first. Now the second set's folder gets `-2`.
#[test]
fn defect_files_of_the_same_name_get_distinct_folders() {
    let dir = setup("same-name");
    for (sub, scale) in [("a", "0.333"), ("b", "1.0")] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        std::fs::write(
            dir.join(sub).join("underpressure_third.toml"),
            format!("pressure_scale = {scale}\n"),
        )
        .unwrap();
    }
    let (code, out, err) = run_in(
        &dir,
        &[
            "verify",
            "plan.json",
            "--settings",
            "settings.toml",
            "--defects",
            "a/underpressure_third.toml",
            "--defects",
            "b/underpressure_third.toml",
        ],
    );
    assert_eq!(code, 1, "{out}{err}");
    let first = json(&dir.join("verify/underpressure_third/report.json"));
    let second = json(&dir.join("verify/underpressure_third-2/report.json"));
    assert_eq!(
        first["verdict"], "fail",
        "the failing set's report was lost"
    );
    assert_eq!(second["verdict"], "pass");
    assert!(err.contains("underpressure_third-2"), "{err}");
    assert!(out.contains("[underpressure_third-2]"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two plans of the same name verified into one `-o` folder would share it:
/// refused, naming both.
#[test]
fn plans_sharing_an_output_folder_are_refused() {
    let dir = setup("same-plan-name");
    std::fs::copy(dir.join("plan.json"), dir.join("copy.json")).unwrap();
    let (code, _, err) = run_in(&dir, &["verify", "plan.json", "copy.json", "-o", "out"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("plan.json") && err.contains("copy.json") && err.contains("same folder"),
        "{err}"
    );
    assert!(!dir.join("out").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
