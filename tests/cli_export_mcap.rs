//! ROS 2 exports read back by independent readers (issue 12): the MCAP file
//! with the Python `mcap` package, its CDR message decoded by
//! `mcap-ros2-support` from the schema in the file, and both YAML forms with
//! PyYAML; every value equals popup's JSON export of the same plan.
//!
//! The readers are installed (pinned, `tests/python/requirements.txt`) into a
//! virtual environment in cargo's target directory on the first run.

mod common;

use common::{json, popup_ok, retime_prototype, root, text, tmp};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python of a virtual environment with the readers, made if missing.
fn readers_python() -> PathBuf {
    let venv = Path::new(env!("CARGO_TARGET_TMPDIR")).join("py-export-readers");
    let python = venv.join("bin/python");
    let ready = |p: &Path| {
        Command::new(p)
            .args(["-c", "import mcap, mcap_ros2, yaml"])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if python.is_file() && ready(&python) {
        return python;
    }
    let made = Command::new("python3")
        .args(["-m", "venv"])
        .arg(&venv)
        .output()
        .expect("python3 runs (CPython 3 with venv is needed for this test)");
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let pip = Command::new(&python)
        .args(["-m", "pip", "install", "--quiet", "-r"])
        .arg(root().join("tests/python/requirements.txt"))
        .output()
        .expect("pip runs");
    assert!(
        pip.status.success(),
        "pip install of the readers failed: {}",
        String::from_utf8_lossy(&pip.stderr)
    );
    assert!(ready(&python));
    python
}

fn close(a: &serde_json::Value, b: &serde_json::Value, what: &str) {
    let (a, b) = (a.as_array().unwrap(), b.as_array().unwrap());
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (x, y) in a.iter().zip(b) {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!(
            (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
            "{what}: {x} vs {y}"
        );
    }
}

#[test]
fn mcap_and_yaml_exports_read_back_by_independent_readers_equal_the_json_export() {
    let d = tmp("cli-mcap", "readers");
    let plan = d.join("plan.json");
    let out = retime_prototype(&["-o", plan.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let p = plan.to_str().unwrap();
    let export = |name: &str, extra: &[&str]| {
        let f = d.join(name);
        let mut args = vec!["export", p, "--unverified", "--rate", "20", "-o"];
        args.push(f.to_str().unwrap());
        args.extend_from_slice(extra);
        popup_ok(&args);
        f
    };
    let mcap = export("traj.mcap", &["--topic", "/arm/trajectory"]);
    let yaml = export("traj.yaml", &[]);
    let goal = export("goal.yaml", &["--format", "ros2-goal-yaml"]);
    let reference = json(&export("traj.json", &[]));
    // Deterministic bytes.
    let again = d.join("again.mcap");
    popup_ok(&[
        "export",
        p,
        "--unverified",
        "--rate",
        "20",
        "--topic",
        "/arm/trajectory",
        "-o",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(&mcap).unwrap(),
        std::fs::read(&again).unwrap()
    );

    let python = readers_python();
    let read = Command::new(&python)
        .arg(root().join("tests/python/read_exports.py"))
        .args([&mcap, &yaml, &goal])
        .output()
        .unwrap();
    assert!(
        read.status.success(),
        "{}",
        String::from_utf8_lossy(&read.stderr)
    );
    let got: serde_json::Value = serde_json::from_slice(&read.stdout).unwrap();
    let m = &got["mcap"];
    assert_eq!(m["profile"], "ros2");
    assert_eq!(m["schema"], "trajectory_msgs/msg/JointTrajectory");
    assert_eq!(m["topic"], "/arm/trajectory");
    assert_eq!(m["encoding"], "cdr");
    assert_eq!(m["metadata"]["popup.plan_sha256"], reference["plan_sha256"]);
    assert!(m["metadata"]["popup.verification"]
        .as_str()
        .unwrap()
        .starts_with("UNVERIFIED"));
    let n = reference["t"].as_array().unwrap().len();
    for (form, v) in [("mcap", m), ("yaml", &got["yaml"]), ("goal", &got["goal"])] {
        assert_eq!(v["joint_names"], reference["joint_names"], "{form}");
        assert_eq!(v["frame_id"], "", "{form}");
        let points = v["points"].as_array().unwrap();
        assert_eq!(points.len(), n, "{form}");
        for (k, pt) in points.iter().enumerate() {
            for (key, json_key) in [
                ("positions", "positions"),
                ("velocities", "velocities"),
                ("accelerations", "accelerations"),
                ("effort", "efforts"),
            ] {
                close(
                    &pt[key],
                    &reference[json_key][k],
                    &format!("{form} {key}[{k}]"),
                );
            }
            let t = reference["t"][k].as_f64().unwrap();
            let sec = pt["t"][0].as_i64().unwrap() as f64;
            let ns = pt["t"][1].as_i64().unwrap() as f64;
            assert!((sec + ns * 1e-9 - t).abs() < 1e-9, "{form} t[{k}]");
            assert!(ns < 1e9);
        }
    }
}
