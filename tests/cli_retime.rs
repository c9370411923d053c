//! End-to-end: `popup retime`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{popup, popup_json, retime_prototype, text};

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli-retime", name)
}

/// Retimes the space arm's sweep with 1000 kg on a 200-point grid at 10 Hz into `plan`.
fn retime_space7(plan: &Path) -> Output {
    popup(&[
        "retime",
        "scenes/paths/space7_sweep.csv",
        "--robot",
        "urdf/popup_space7.urdf",
        "--payload",
        "1000",
        "--grid",
        "200",
        "--rate",
        "10",
        "-o",
        plan.to_str().unwrap(),
    ])
}

/// A straight 1-DOF move of L = 2 rad under |q̇| ≤ 0.5, |q̈| ≤ 0.25: the
/// bang-coast-bang duration L/v + v/a = 6 s.
#[test]
fn straight_line_matches_the_trapezoid_closed_form() {
    let d = tmp("line");
    let csv = d.join("line.csv");
    std::fs::write(&csv, "q\n0.0\n2.0\n").unwrap();
    for solver in ["socp", "ra"] {
        let v = popup_json(&[
            "retime",
            csv.to_str().unwrap(),
            "--vmax",
            "0.5",
            "--amax",
            "0.25",
            "--grid",
            "200",
            "--solver",
            solver,
            "--json",
        ]);
        assert_eq!(v["status"], "optimal");
        let t = v["duration"].as_f64().unwrap();
        assert!((t - 6.0).abs() < 6e-3, "{solver}: {t}");
        assert!(v["solve_time"].as_f64().unwrap() >= 0.0);
        assert_eq!(v["grid"], 200);
    }
}

/// With the space arm and 1000 kg, the plan file written binds the wrinkling
/// cone, keeps every sample within the allowed moment, and hashes its inputs.
#[test]
fn robot_plan_file_binds_wrinkling_and_records_inputs() {
    let d = tmp("robot");
    let plan = d.join("plan.json");
    let out = retime_space7(&plan);
    assert!(out.status.success(), "{}", text(&out));
    let p = popup_model::planfile::PlanFile::load(&plan).unwrap();
    assert!(
        p.binding
            .iter()
            .any(|b| b.constraint == "wrinkling link1_root"),
        "{:?}",
        p.binding
    );
    let worst = p
        .samples
        .iter()
        .flat_map(|s| s.sections.iter().map(|x| x.ratio))
        .fold(0.0, f64::max);
    assert!(worst > 0.98 && worst < 1.0 + 2e-3, "max ratio {worst}");
    assert_eq!(p.joint_names.len(), 7);
    assert!(popup_model::planfile::hash::check_inputs(&plan, &p).is_empty());
    // Same inputs, same bytes.
    let again = d.join("again.json");
    let out = retime_space7(&again);
    assert!(out.status.success());
    assert_eq!(
        std::fs::read(&plan).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

#[test]
fn csv_output_has_a_header_with_units() {
    let d = tmp("csv");
    let file = d.join("traj.csv");
    let out = retime_prototype(&["--rate", "100", "-o", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let text = std::fs::read_to_string(&file).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("t [s],joint1 [rad],joint2 [rad],joint3 [rad],joint1_vel [rad/s]"),
        "{header}"
    );
    assert!(header.contains("link2_root_ratio [-]"));
    let cols = header.split(',').count();
    assert!(text.lines().skip(1).all(|l| l.split(',').count() == cols));
}

/// The prototype at 10 kPa cannot hold 2 kg at the end of the path: exit 2, the
/// wrinkling constraint named, and the pressure that would do.
#[test]
fn underpressure_is_infeasible_with_pressure_advice_and_no_file() {
    let d = tmp("infeasible");
    let file = d.join("plan.json");
    let out = retime_prototype(&["--pressure", "10000", "-o", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("infeasible") && err.contains("wrinkling") && err.contains("feasible from"),
        "{err}"
    );
    assert!(!file.exists());
    assert_eq!(
        std::fs::read_dir(&d).unwrap().count(),
        0,
        "no temporary file left"
    );
}

#[test]
fn malformed_path_names_the_line() {
    let d = tmp("bad");
    let csv = d.join("bad.csv");
    std::fs::write(&csv, "0.0,1.0\n0.5,oops\n").unwrap();
    let out = popup(&[
        "retime",
        csv.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv") && err.contains("line 2"), "{err}");
    let out = popup(&[
        "retime",
        csv.to_str().unwrap(),
        "--vmax",
        "1,2,3",
        "--amax",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
