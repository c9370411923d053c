//! The upload gate (issue 12): `popup export` exports a plan only with PASS
//! reports of exactly its bytes, for the nominal run and every defect set its
//! scene requires; `--unverified` exports anyway, stamped; every export
//! carries the plan's and the reports' hashes. Also the ROS 2 YAML formats.

mod common;

use common::{json, popup, popup_ok, retime_prototype, text, tmp};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Lab target A planned into `name`: its scene requires the nominal run and
/// `defects/misalign_j3_4deg.toml`.
fn lab_plan(name: &str) -> std::path::PathBuf {
    let d = tmp("cli-gate", name);
    popup_ok(&["plan", "scenes/lab_target_a.toml", "-o", s(&d)]);
    d
}

#[test]
fn export_waits_for_every_required_pass_then_stamps_the_hashes() {
    let d = lab_plan("lab");
    let plan = d.join("plan.json");
    let csv = d.join("up.csv");
    // Nothing verified: refused, naming both requirements and what to run.
    let out = popup(&["export", s(&plan), "-o", s(&csv)]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let t = text(&out);
    assert!(
        t.contains("not verified") && t.contains("lab_target_a.toml [verification]"),
        "{t}"
    );
    assert!(
        t.contains("nominal: no report") && t.contains("misalign_j3_4deg: no report"),
        "{t}"
    );
    assert!(
        t.contains(&format!("run `popup verify {}`", plan.display())),
        "{t}"
    );
    assert!(!csv.exists());
    // The nominal run alone is not enough for this scene.
    popup_ok(&["verify", s(&plan)]);
    let out = popup(&["export", s(&plan), "-o", s(&csv)]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let t = text(&out);
    assert!(
        !t.contains("nominal:") && t.contains("misalign_j3_4deg: no report"),
        "{t}"
    );
    // With the required defect set verified, the export goes through.
    popup_ok(&[
        "verify",
        s(&plan),
        "--defects",
        "scenes/defects/misalign_j3_4deg.toml",
    ]);
    let out = popup_ok(&["export", s(&plan), "-o", s(&csv)]);
    assert!(text(&out).contains("verified: nominal PASS, misalign_j3_4deg PASS"));
    let body = std::fs::read_to_string(&csv).unwrap();
    let report = json(&d.join("verify/report.json"));
    let plan_sha = report["plan_file_sha256"].as_str().unwrap();
    assert_eq!(plan_sha.len(), 64);
    assert!(report["settings_sha256"].as_str().unwrap().len() == 64);
    assert!(
        body.contains(&format!("# plan sha256 {plan_sha}")),
        "{body}"
    );
    assert!(
        body.contains("# verified: nominal PASS (") && body.contains("misalign_j3_4deg PASS (")
    );
    // Accelerations and efforts beside positions and velocities.
    let header = body.lines().find(|l| l.starts_with("t [s]")).unwrap();
    assert!(header.contains("joint3_acc [rad/s^2]") && header.ends_with("joint3_effort [N*m]"));
    let cols = header.split(',').count();
    assert_eq!(cols, 1 + 4 * 3);
    // The same plan edited by one byte is another plan: refused.
    let mut bytes = std::fs::read(&plan).unwrap();
    bytes.push(b'\n');
    std::fs::write(&plan, &bytes).unwrap();
    let out = popup(&["export", s(&plan), "-o", s(&d.join("edited.csv"))]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("verified other plan bytes"),
        "{}",
        text(&out)
    );
}

#[test]
fn a_failed_plan_is_refused_and_unverified_exports_are_stamped() {
    // The prototype's retimed plan without capture sags 48 mm: verify FAILs.
    let d = tmp("cli-gate", "fail");
    let plan = d.join("plan.json");
    let out = retime_prototype(&["-o", s(&plan)]);
    assert!(out.status.success(), "{}", text(&out));
    let out = popup(&["verify", s(&plan), "--no-capture"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let out = popup(&["export", s(&plan), "-o", s(&d.join("up.csv"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("nominal:") && text(&out).contains("says FAIL"),
        "{}",
        text(&out)
    );
    // A report named with --report must be a report.
    let out = popup(&[
        "export",
        s(&plan),
        "--report",
        s(&plan),
        "-o",
        s(&d.join("up.csv")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("not a report.json of popup verify"),
        "{}",
        text(&out)
    );
    // --unverified: exported, stamped, with a warning.
    let out = popup_ok(&[
        "export",
        s(&plan),
        "--unverified",
        "-o",
        s(&d.join("up.json")),
    ]);
    assert!(text(&out).contains("UNVERIFIED"));
    let j = json(&d.join("up.json"));
    assert_eq!(j["verification"]["status"], "UNVERIFIED");
    assert!(j["verification"]["missing"][0]
        .as_str()
        .unwrap()
        .contains("says FAIL"));
    assert_eq!(j["plan_sha256"].as_str().unwrap().len(), 64);
    assert_eq!(
        j["accelerations"].as_array().unwrap().len(),
        j["t"].as_array().unwrap().len()
    );
    assert_eq!(j["efforts"][0].as_array().unwrap().len(), 3);
}

#[test]
fn ros2_trajectory_yaml_has_the_message_fields_in_si_units() {
    let d = tmp("cli-gate", "ros2");
    let plan = d.join("plan.json");
    let out = retime_prototype(&["-o", s(&plan)]);
    assert!(out.status.success(), "{}", text(&out));
    let msg = d.join("traj.yaml");
    popup_ok(&[
        "export",
        s(&plan),
        "--unverified",
        "--rate",
        "10",
        "-o",
        s(&msg),
    ]);
    let y = std::fs::read_to_string(&msg).unwrap();
    assert!(y.contains("\nheader:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: \"\"\n"));
    assert!(y.contains("\njoint_names: [\"joint1\", \"joint2\", \"joint3\"]\npoints:\n"));
    let points = y.matches("\n- positions: [").count();
    let j = {
        let jpath = d.join("traj.json");
        popup_ok(&[
            "export",
            s(&plan),
            "--unverified",
            "--rate",
            "10",
            "-o",
            s(&jpath),
        ]);
        json(&jpath)
    };
    assert_eq!(points, j["t"].as_array().unwrap().len());
    for key in ["velocities", "accelerations", "effort"] {
        assert_eq!(y.matches(&format!("\n  {key}: [")).count(), points, "{key}");
    }
    // time_from_start of the second point: 0.1 s = 0 s + 100 000 000 ns.
    assert!(y.contains("  time_from_start:\n    sec: 0\n    nanosec: 100000000\n"));
    // The goal wrapper for `ros2 action send_goal`.
    let goal = d.join("goal.yaml");
    popup_ok(&[
        "export",
        s(&plan),
        "--unverified",
        "--format",
        "ros2-goal-yaml",
        "--rate",
        "10",
        "-o",
        s(&goal),
    ]);
    let g = std::fs::read_to_string(&goal).unwrap();
    assert!(g.contains("\ntrajectory:\n  header:\n") && g.contains("\n  - positions: ["));
    // A JointTrajectory is joint side and SI: --motor or degrees are refused.
    let out = popup(&[
        "export",
        s(&plan),
        "--unverified",
        "--motor",
        "-o",
        s(&d.join("m.yaml")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out).contains("SI units"), "{}", text(&out));
}
