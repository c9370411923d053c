//! `popup estimate` (issue 12, thesis Sec. 4.1.1): from the verifier's motor
//! positions and torques alone, with a +30 % payload defect on lab target A,
//! the payload force within 5 % and the EE position within 2 mm of the
//! simulated one on the quasi-static rows; a wrinkling alarm (exit 1) from
//! the torques of an under-pressured run; a log without the columns named.

mod common;

use common::{json, popup, popup_ok, text, tmp};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Column `name` (before its ` [unit]`) of a CSV, as numbers.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| h.split(" [").next() == Some(name))
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn payload_force_and_ee_pose_from_motor_torques_and_an_alarm_when_wrinkling() {
    let d = tmp("cli-estimate", "lab");
    popup_ok(&[
        "plan",
        "scenes/lab_target_a.toml",
        "--no-flex-check",
        "-o",
        s(&d),
    ]);
    let plan = d.join("plan.json");
    let settings = d.join("settings.toml");
    // Integral action and a long hold: the arm comes to rest at the goal.
    std::fs::write(
        &settings,
        "settle_time = 10.0\n[control]\nintegral_time = 0.5\n",
    )
    .unwrap();
    let heavy = d.join("payload_plus30.toml");
    std::fs::write(&heavy, "[payload]\nmass_scale = 1.3\n").unwrap();
    let v = d.join("v");
    popup_ok(&[
        "verify",
        s(&plan),
        "--no-capture",
        "--settings",
        s(&settings),
        "--defects",
        s(&heavy),
        "-o",
        s(&v),
    ]);
    let log = v.join("payload_plus30/timeseries.csv");
    let out = popup_ok(&[
        "estimate",
        s(&log),
        "--robot",
        "urdf/popup_prototype.urdf",
        "-o",
        s(&d.join("est")),
    ]);
    assert!(
        text(&out).contains("external force at ee"),
        "{}",
        text(&out)
    );
    let summary = json(&d.join("est/estimate.json"));
    let f = summary["mean_quasi_static_force_norm"].as_f64().unwrap();
    let expected = 1.3 * 2.0 * 9.81;
    assert!(
        (f - expected).abs() < 0.05 * expected,
        "|f| = {f} N, payload weight {expected} N"
    );
    assert!(summary["wrinkling_alarm"].is_null());
    // The deflected EE the estimate predicts against the simulated EE.
    let est = std::fs::read_to_string(d.join("est/estimate.csv")).unwrap();
    let sim = std::fs::read_to_string(&log).unwrap();
    let quasi = column(&est, "quasi_static");
    let mut rows = 0;
    for axis in ["ee_x", "ee_y", "ee_z"] {
        let (a, b) = (column(&est, axis), column(&sim, axis));
        for k in (0..a.len()).filter(|&k| quasi[k] == 1.0) {
            assert!(
                (a[k] - b[k]).abs() < 0.002,
                "{axis} row {k}: {} vs {}",
                a[k],
                b[k]
            );
            rows += 1;
        }
    }
    assert!(rows > 3 * 100, "{rows} quasi-static values");

    // A third of the pressure wrinkles link 1 (scenes/defects/underpressure_third.toml):
    // the motor torques alone raise the alarm at that pressure.
    let v2 = d.join("v2");
    let out = popup(&[
        "verify",
        s(&plan),
        "--no-capture",
        "--defects",
        "scenes/defects/underpressure_third.toml",
        "-o",
        s(&v2),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let out = popup(&[
        "estimate",
        s(&v2.join("underpressure_third/timeseries.csv")),
        "--robot",
        "urdf/popup_prototype.urdf",
        "--pressure",
        "20000",
        "-o",
        s(&d.join("est2")),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("WRINKLING ALARM"), "{}", text(&out));

    // A log without the torques is refused, naming the column.
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "t,q_joint1,q_joint2,q_joint3\n0,0,0,0\n").unwrap();
    let out = popup(&["estimate", s(&bad), "--robot", "urdf/popup_prototype.urdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("no column `tau_joint1`"),
        "{}",
        text(&out)
    );
}
