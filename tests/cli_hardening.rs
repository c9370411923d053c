//! End-to-end regression tests of issue 13 ("Hardening"): sizes and values a
//! user controls are bounded at the boundary (exit 2 naming the flag or key,
//! never an abort, a panic or an unbounded run), solver trouble reaches the
//! user, and messages escape control characters from the input.

mod common;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use common::{edited_scene, json, run};

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli-hardening", name)
}

/// `popup retime` with `args`; exit code, stdout, stderr; asserts it took
/// < 15 s (each case takes well under 2 s on an idle machine).
fn retime(args: &[&str]) -> (i32, String, String) {
    let mut all = vec!["retime"];
    all.extend_from_slice(args);
    let t0 = Instant::now();
    let r = run(&all);
    assert!(
        t0.elapsed() < Duration::from_secs(15),
        "popup {all:?} took {:?}",
        t0.elapsed()
    );
    r
}

fn prototype(extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "scenes/paths/prototype_q0_to_a.csv",
        "--robot",
        "urdf/popup_prototype.urdf",
        "--grid",
        "100",
    ];
    args.extend_from_slice(extra);
    retime(&args)
}

#[test]
fn path_values_of_1e9_and_1e20_exit_2_at_the_path_reader_instead_of_aborting() {
    let d = tmp("huge-path");
    for v in ["1e9", "1e20"] {
        let csv = d.join(format!("path_{v}.csv"));
        std::fs::write(&csv, format!("q\n0\n{v}\n")).unwrap();
        let (code, _, err) = retime(&[csv.to_str().unwrap(), "--vmax", "1", "--amax", "1"]);
        assert_eq!(code, 2, "{v}: {err}");
        assert!(
            err.contains(&format!("waypoint 2 column 1 is {v}")) && err.contains("[-100, 100]"),
            "{v}: {err}"
        );
    }
    // A path within the reader's bound that is still too long for the sample
    // bound at its limits: the sample bound answers.
    let csv = d.join("path_100.csv");
    std::fs::write(&csv, "q\n0\n100\n").unwrap();
    let (code, _, err) = retime(&[csv.to_str().unwrap(), "--vmax", "1e-6", "--amax", "1e-6"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("samples, at most 10000000") && err.contains("1000 Hz"),
        "{err}"
    );
}

#[test]
fn retime_rate_1e300_is_rejected_naming_the_flag_and_the_bound() {
    let (code, _, err) = retime(&[
        "scenes/paths/space7_sweep.csv",
        "--vmax",
        "0.05",
        "--amax",
        "0.02",
        "--rate",
        "1e300",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--rate") && err.contains("(0, 1e6] Hz"),
        "{err}"
    );
}

#[test]
fn grid_beyond_the_bound_is_rejected_naming_the_flag() {
    let (code, _, err) = retime(&[
        "scenes/paths/space7_sweep.csv",
        "--vmax",
        "0.05",
        "--amax",
        "0.02",
        "--grid",
        "100000000",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--grid 100000000") && err.contains("20000"),
        "{err}"
    );
}

#[test]
fn vmax_1e_300_is_rejected_at_the_boundary_instead_of_an_18748_s_plan() {
    let (code, _, err) = retime(&[
        "scenes/paths/space7_sweep.csv",
        "--vmax",
        "1e-300",
        "--amax",
        "0.02",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--vmax") && err.contains("[1e-9, 1e6]"),
        "{err}"
    );
}

#[test]
fn payload_1e12_and_1e300_are_rejected_naming_the_flag_instead_of_hanging() {
    for m in ["1e12", "1e300"] {
        let (code, _, err) = prototype(&["--payload", m]);
        assert_eq!(code, 2, "{m}: {err}");
        assert!(
            err.contains("--payload") && err.contains("(0, 1e5] kg"),
            "{m}: {err}"
        );
        assert!(!err.contains("NumericalError"), "{m}: {err}");
    }
}

#[test]
fn pressure_0_names_the_flag_not_the_wrinkling_constraint() {
    let (code, _, err) = prototype(&["--pressure", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--pressure 0"), "{err}");
    assert!(!err.contains("constraint `wrinkling`"), "{err}");
}

#[test]
fn pressure_1e308_is_rejected_at_the_boundary_not_a_numerical_error() {
    let (code, _, err) = prototype(&["--pressure", "1e308"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--pressure") && err.contains("[1, 1e7] Pa"),
        "{err}"
    );
    assert!(!err.contains("convex solver failed"), "{err}");
}

#[test]
fn scene_ee_v0_1e_300_is_rejected_naming_the_key_instead_of_hanging() {
    let d = tmp("v0");
    let scene = edited_scene(&d, "debris_capture", "popup_space7", |t| {
        t.replace("v0 = 0.01 ", "v0 = 1e-300 ")
    });
    let t0 = Instant::now();
    let (code, _, err) = run(&[
        "plan",
        scene.to_str().unwrap(),
        "-o",
        d.join("out").to_str().unwrap(),
        "--no-flex-check",
    ]);
    assert!(t0.elapsed() < Duration::from_secs(15));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("key `limits.ee.v0` = 1e-300: expected a finite number in [1e-9, 1e6] (m/s)"),
        "{err}"
    );
}

/// The README's sweep on a 2000-interval grid. Regression: the convex solver
/// stopped with InsufficientProgress (then retime fell back to reachability);
/// with its variables and rows scaled it answers by itself: optimal, no
/// fallback, no warning.
fn sweep_solves_with_socp(extra: &[&str], name: &str) {
    let d = tmp(name);
    let plan = d.join("plan.json");
    let mut args = vec![
        "scenes/paths/space7_sweep.csv",
        "--robot",
        "urdf/popup_space7.urdf",
        "--grid",
        "2000",
        "--no-flex-check",
        "--solver",
        "socp",
        "-o",
        plan.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let mut all = vec!["retime"];
    all.extend_from_slice(&args);
    let (code, _, err) = run(&all);
    assert_eq!(code, 0, "{extra:?}: {err}");
    let p = json(&plan);
    assert_eq!(p["status"], "optimal", "{extra:?}");
    assert!(
        p["settings"]["solver_fallback"].is_null(),
        "{extra:?}: {err}"
    );
    assert_eq!(p["settings"]["time_scaling"]["solver"], "socp");
    assert!(!err.contains("warning"), "{extra:?}: {err}");
}

#[test]
fn sweep_payload_1000_grid_2000_is_solved_by_socp() {
    sweep_solves_with_socp(&["--payload", "1000"], "sweep-1000");
}

#[test]
fn sweep_payload_1000_pressure_30000_grid_2000_is_solved_by_socp() {
    sweep_solves_with_socp(&["--payload", "1000", "--pressure", "30000"], "sweep-p30k");
}

#[test]
fn sweep_payload_500_grid_2000_is_solved_by_socp() {
    sweep_solves_with_socp(&["--payload", "500"], "sweep-500");
}

/// Regression: at |q̇| ≤ 1e-5 rad/s the convex program ended AlmostSolved
/// with a trajectory that violated the velocity limit 14-fold between grid
/// points (~13 700 s instead of ~52 800 s), first written as `optimal`, later
/// as `post_check_failed` or replaced by reachability. Scaled, it solves: the
/// default solver and `--solver socp` give reachability's duration to 1e-6.
#[test]
fn vmax_1e_5_is_solved_by_socp_to_the_reachability_duration() {
    let d = tmp("almost");
    let out = d.join("traj.json");
    let base = [
        "scenes/paths/space7_sweep.csv",
        "--vmax",
        "1e-5",
        "--amax",
        "0.02",
        "--rate",
        "0.001",
        "--grid",
        "300",
    ];
    let mut args = base.to_vec();
    args.extend(["-o", out.to_str().unwrap()]);
    let (code, _, err) = retime(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    let t = json(&out);
    assert_eq!(t["status"], "optimal", "{t}");
    assert!(t["warnings"].as_array().unwrap().is_empty(), "{t}");
    let duration = |solver: &str| {
        let mut args = base.to_vec();
        args.extend(["--solver", solver, "--json"]);
        let (code, stdout, err) = retime(&args);
        assert_eq!(code, 0, "{solver}: {err}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["status"], "optimal", "{solver}: {v}");
        v["duration"].as_f64().unwrap()
    };
    let (socp, ra) = (duration("socp"), duration("ra"));
    // 0.5236 rad of joint 1 at 1e-5 rad/s: ~52 500 s, plus the ramps.
    assert!(socp > 52_000.0 && socp < 53_000.0, "{socp}");
    assert!(((socp - ra) / ra).abs() < 1e-6, "socp {socp} vs ra {ra}");
    // The default (auto) answers by reachability here: its duration is ra's.
    let default = t["duration"].as_f64().unwrap();
    assert!(
        ((default - socp) / socp).abs() < 1e-6,
        "default {default} vs socp {socp}"
    );
}

#[test]
fn control_characters_in_a_file_name_are_escaped_in_the_message() {
    let name = "missing\u{1b}[31mred\r.csv";
    let (code, _, err) = retime(&[name, "--vmax", "1", "--amax", "1"]);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains('\u{1b}') && !err.contains('\r'), "{err:?}");
    assert!(err.contains("missing\\u{1b}[31mred\\r.csv"), "{err:?}");
}
