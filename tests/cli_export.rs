//! End-to-end: `popup export` of a retimed plan.

mod common;

use common::{popup, popup_ok, retime_prototype, root, text, tmp};

#[test]
fn export_resamples_the_plan_at_the_motor_side() {
    let d = tmp("cli-export", "motor");
    let plan = d.join("plan.json");
    let out = retime_prototype(&["--rate", "200", "-o", plan.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let csv = d.join("upload.csv");
    popup_ok(&[
        "export",
        "--unverified",
        plan.to_str().unwrap(),
        "--rate",
        "50",
        "--motor",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // 50 Hz steps, starting at rest at q0 ≈ [0, 60, -120] deg times the 80:1 gear.
    assert!((rows[1][0] - rows[0][0] - 0.02).abs() < 1e-9);
    // The first waypoint of the path file (q0 = [0, 60, -120] deg to 4 digits).
    let path = std::fs::read_to_string(root().join("scenes/paths/prototype_q0_to_a.csv")).unwrap();
    let q0: Vec<f64> = path
        .lines()
        .find(|l| l.starts_with(|c: char| c.is_ascii_digit() || c == '-'))
        .unwrap()
        .split(',')
        .map(|c| c.trim().parse().unwrap())
        .collect();
    for j in 0..3 {
        assert!(
            (rows[0][1 + j] - 80.0 * q0[j]).abs() < 1e-6,
            "joint {j}: {}",
            rows[0][1 + j]
        );
        assert!(rows[0][4 + j].abs() < 1e-9);
    }
    // The motor-side velocity is the derivative of the motor-side position.
    for w in rows.windows(3) {
        if ((w[2][0] - w[1][0]) - (w[1][0] - w[0][0])).abs() > 1e-9 {
            continue; // the final sample closes the plan off the 50 Hz grid
        }
        let fd = (w[2][1] - w[0][1]) / (w[2][0] - w[0][0]);
        assert!(
            (fd - w[1][4]).abs() < 0.02 * (1.0 + fd.abs()),
            "{fd} vs {}",
            w[1][4]
        );
    }
    let out = popup(&["export", d.join("missing.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}

/// A retimed plan in a fresh directory, with copies of the robot's files (so
/// that the sidecar can be edited without touching the repository's).
fn retimed_plan(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let d = tmp("cli-export", name);
    for ext in ["urdf", "toml"] {
        std::fs::copy(
            root().join(format!("urdf/popup_prototype.{ext}")),
            d.join(format!("popup_prototype.{ext}")),
        )
        .unwrap();
    }
    let plan = d.join("plan.json");
    let urdf = d.join("popup_prototype.urdf");
    let out = popup(&[
        "retime",
        "scenes/paths/prototype_q0_to_a.csv",
        "--robot",
        urdf.to_str().unwrap(),
        "--payload",
        "2",
        "--gravity",
        "0,0,-9.81",
        "--grid",
        "100",
        "--no-flex-check",
        "-o",
        plan.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    (d, plan)
}

/// Issue 13, export: non-increasing `t`, a negative duration and `q = 1e308`
/// were exported. The plan is validated on load: exit 2 naming the key, no file.
#[test]
fn export_refuses_non_increasing_t_negative_duration_and_huge_q() {
    let (d, plan) = retimed_plan("bad-values");
    let original: serde_json::Value = common::json(&plan);
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 3] = [
        ("samples[2].t", |v| {
            v["samples"][2]["t"] = v["samples"][1]["t"].clone()
        }),
        ("duration", |v| v["duration"] = (-1.0).into()),
        ("samples[3].q[1]", |v| {
            v["samples"][3]["q"][1] = 1e308.into()
        }),
    ];
    for (key, edit) in edits {
        let mut v = original.clone();
        edit(&mut v);
        // Without the content hash, so that the value check itself answers.
        v.as_object_mut().unwrap().remove("content_sha256");
        let bad = d.join("bad.json");
        std::fs::write(&bad, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        let csv = d.join("out.csv");
        let out = popup(&[
            "export",
            "--unverified",
            bad.to_str().unwrap(),
            "-o",
            csv.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{key}: {err}");
        assert!(
            err.contains("bad.json") && err.contains(&format!("`{key}`")),
            "{key}: {err}"
        );
        assert!(!csv.exists(), "{key}: exported anyway");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 13, export: `--motor` read the sidecar's gear ratio without checking
/// the sidecar against the hash the plan recorded. Now a changed sidecar is
/// refused, naming the sidecar and the plan.
#[test]
fn export_motor_refuses_a_sidecar_changed_since_planning() {
    let (d, plan) = retimed_plan("sidecar");
    let sidecar = d.join("popup_prototype.toml");
    let toml = std::fs::read_to_string(&sidecar).unwrap();
    std::fs::write(&sidecar, format!("{toml}\n# edited after planning\n")).unwrap();
    let csv = d.join("motor.csv");
    let out = popup(&[
        "export",
        "--unverified",
        plan.to_str().unwrap(),
        "--motor",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("popup_prototype.toml")
            && err.contains("plan.json")
            && err.contains("inputs.sidecar"),
        "{err}"
    );
    assert!(!csv.exists());
    // The joint side does not read the sidecar: still exported.
    let out = popup(&[
        "export",
        "--unverified",
        plan.to_str().unwrap(),
        "-o",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 13, export: `-o plan.txt` wrote JSON (or CSV) under any extension.
/// The format follows the extension of `-o`; an extension that is not the
/// chosen format's, or none of the formats', is an error naming the
/// expected extensions; the plan itself is never the output.
#[test]
fn export_output_extension_must_match_the_format() {
    let (d, plan) = retimed_plan("extension");
    let p = plan.to_str().unwrap();
    let txt = d.join("plan.txt");
    for extra in [vec![], vec!["--format", "json"]] {
        let mut args = vec!["export", "--unverified", p, "-o", txt.to_str().unwrap()];
        args.extend(extra.iter().copied());
        let out = popup(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(".txt") && err.contains(".csv") && err.contains(".json"),
            "{err}"
        );
        assert!(!txt.exists());
    }
    // --format csv with a .json output: refused.
    let json_out = d.join("t.json");
    let out = popup(&[
        "export",
        "--unverified",
        p,
        "--format",
        "csv",
        "-o",
        json_out.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(!json_out.exists());
    // No --format: the extension chooses (JSON here).
    popup_ok(&[
        "export",
        "--unverified",
        p,
        "-o",
        json_out.to_str().unwrap(),
    ]);
    let v = common::json(&json_out);
    assert!(v["positions"].as_array().is_some_and(|a| !a.is_empty()));
    // The plan as the output: refused, the plan intact.
    let before = std::fs::read(&plan).unwrap();
    let out = popup(&["export", "--unverified", p, "--format", "json", "-o", p]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert_eq!(std::fs::read(&plan).unwrap(), before);
    let _ = std::fs::remove_dir_all(&d);
}
