//! A robot with URDF `<mimic>` joints end to end (issue #14): `popup retime`
//! plans over the independent joints only (the CSV and the plan's
//! `joint_names` have no column for a mimic joint), and `popup verify`
//! replays the plan with the couplings servoed (verifier `coupling.rs`).
//! Robot: `verifier/tests/fixtures/mimic_arm3` (two revolute mimics and a
//! Panda-like gripper whose second finger mimics the first).

mod common;

use common::{json, root, run_in};

#[test]
fn retime_and_verify_a_robot_with_mimic_joints() {
    let dir = common::tmp("cli-mimic", "retime-verify");
    for ext in ["urdf", "toml"] {
        std::fs::copy(
            root().join(format!("verifier/tests/fixtures/mimic_arm3.{ext}")),
            dir.join(format!("mimic_arm3.{ext}")),
        )
        .unwrap();
    }
    std::fs::write(
        dir.join("path.csv"),
        "j1,j2,finger_l\n0.0,0.3,0.005\n0.2,0.5,0.02\n0.4,0.7,0.035\n",
    )
    .unwrap();
    let (code, _, err) = run_in(
        &dir,
        &[
            "retime",
            "path.csv",
            "--robot",
            "mimic_arm3.urdf",
            "--gravity",
            "0,0,-9.81",
            "-o",
            "plan.json",
        ],
    );
    assert_eq!(code, 0, "retime: {err}");
    let plan = json(&dir.join("plan.json"));
    assert_eq!(
        plan["joint_names"],
        serde_json::json!(["j1", "j2", "finger_l"])
    );
    // A mimic joint's column is an error: the path names the robot's joints.
    std::fs::write(
        dir.join("bad.csv"),
        "j1,j2,finger_l,finger_r\n0,0.3,0.005,-0.005\n0.4,0.7,0.035,-0.035\n",
    )
    .unwrap();
    let (code, _, err) = run_in(&dir, &["retime", "bad.csv", "--robot", "mimic_arm3.urdf"]);
    assert_eq!(code, 2, "a mimic joint's column: {err}");

    let (code, out, err) = run_in(&dir, &["verify", "plan.json"]);
    assert_eq!(code, 0, "verify: {out}\n{err}");
    let report = json(&dir.join("verify/report.json"));
    assert_eq!(report["violations"], serde_json::json!([]));
    let ee = report["margins"]["max_ee_error"]["value"].as_f64().unwrap();
    assert!(ee < 5e-3, "EE error {ee} m");
    let _ = std::fs::remove_dir_all(&dir);
}
