//! `popup robust` end to end on the lab prototype (fast): a spec it meets
//! on the first round gives the nominal plan as the robust one (exit 0);
//! static failures (low pressure or a heavy payload at rest) are not cured by
//! a slower round, and the search stops without a robust plan (exit 1); a
//! target the sample count cannot reach is refused naming the count it
//! needs (exit 2), as is a pressure that is not positive. The futility rule is unit-tested in `api/src/robust.rs`.

mod common;

use common::{json, run};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `popup robust scenes/lab_target_a.toml --samples N --seed S --target T`
/// and then `extra`.
fn robust_lab_a(samples: &str, seed: &str, target: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "robust",
        "scenes/lab_target_a.toml",
        "--samples",
        samples,
        "--seed",
        seed,
        "--target",
        target,
    ];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn a_spec_the_nominal_plan_meets_is_reached_in_round_one() {
    let d = common::tmp("cli-robust", "reached");
    let (code, out, err) = robust_lab_a(
        "4",
        "1",
        "0.5",
        &[
            "--settings",
            "scenes/campaigns/verify_fast.toml",
            "-o",
            s(&d),
        ],
    );
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("reached: round 1"), "{out}");
    let o = json(&d.join("robust.json"));
    assert_eq!(o["status"]["status"], "reached");
    let r = &o["rounds"][0];
    assert_eq!(r["dynamic_scale"], 1.0);
    assert_eq!(r["passed"], 4);
    // 4 of 4: the Wilson lower bound is 4/(4 + z²) = 0.5100.
    let lo = r["pass_rate_ci95"][0].as_f64().unwrap();
    assert!(
        (lo - 4.0 / (4.0 + 1.959964f64.powi(2))).abs() < 1e-4,
        "{lo}"
    );
    let plan = json(&d.join("round_1/plan.json"));
    assert_eq!(plan["duration"], r["duration"]);
    assert_eq!(json(&d.join("round_1/campaign.json"))["evaluated"], 4);
}

fn spec(d: &Path, text: &str) -> String {
    let p = d.join("spec.toml");
    std::fs::write(&p, format!("description = \"test\"\n{text}")).unwrap();
    p.to_string_lossy().into_owned()
}

/// `popup robust` of lab A from the handover: 4 samples of `spec`, seed 2,
/// target 0.5, screening settings, into `out_dir`.
fn robust_from_handover(spec: &str, out_dir: &Path) -> (i32, String, String) {
    robust_lab_a(
        "4",
        "2",
        "0.5",
        &[
            "--from",
            "handover",
            "--defects-spec",
            spec,
            "--settings",
            "scenes/campaigns/verify_fast.toml",
            "-o",
            s(out_dir),
        ],
    )
}

/// From the handover at 50–60 % of the pressure the links wrinkle under
/// gravity at rest, in every sample: the slower round has the same moment
/// ratio (a static load), and the search stops without a robust plan
/// (exit 1) once slowing further leaves no feasible plan or cuts no failure.
#[test]
fn a_static_low_pressure_is_not_cured_by_slowing_down() {
    let d = common::tmp("cli-robust", "static-pressure");
    let spec = spec(&d, "pressure_scale = { uniform = [0.5, 0.6] }\n");
    let out_dir = d.join("out");
    let (code, out, err) = robust_from_handover(&spec, &out_dir);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("NOT reached"), "{out}");
    let o = json(&out_dir.join("robust.json"));
    let status = o["status"]["status"].as_str().unwrap();
    assert!(status == "infeasible" || status == "futile", "{out}");
    let rounds = o["rounds"].as_array().unwrap();
    assert!(rounds.len() >= 2, "{out}");
    let ratio = |r: &serde_json::Value| r["max_moment_ratio"].as_f64().unwrap();
    assert!(ratio(&rounds[0]) > 1.0, "{out}");
    assert!(
        (ratio(&rounds[1]) - ratio(&rounds[0])).abs() < 1e-3 * ratio(&rounds[0]),
        "a static load: {out}"
    );
    assert!(rounds[1]["dynamic_scale"].as_f64().unwrap() < 1.0);
    assert_eq!(rounds[1]["passed"], 0);
}

/// Four to five times the payload wrinkles the links at rest: slowing down
/// (which also scales the allowed moment) leaves no feasible plan, and the
/// search stops with the planner's reason (exit 1), not an error.
#[test]
fn a_static_overload_stops_with_the_slower_rounds_infeasibility() {
    let d = common::tmp("cli-robust", "static");
    let spec = spec(&d, "[payload]\nmass_scale = { uniform = [4.0, 5.0] }\n");
    let out_dir = d.join("out");
    let (code, out, err) = robust_from_handover(&spec, &out_dir);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("NOT reached: slowing to dynamic scale"),
        "{out}"
    );
    assert!(out.contains("raise the pressure"), "{out}");
    let o = json(&out_dir.join("robust.json"));
    assert_eq!(o["status"]["status"], "infeasible");
    assert_eq!(o["rounds"].as_array().unwrap().len(), 1);
    assert_eq!(o["rounds"][0]["passed"], 0);
}

#[test]
fn a_target_the_samples_cannot_reach_names_the_count_needed() {
    let d = common::tmp("cli-robust", "few");
    let (code, out, err) = robust_lab_a("10", "1", "0.95", &["-o", s(&d.join("out"))]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("at least 73 samples"), "{err}");
    assert!(!d.join("out").exists(), "nothing written");
}

#[test]
fn a_pressure_that_is_not_positive_is_refused_before_any_plan() {
    let d = common::tmp("cli-robust", "pressure");
    for p in ["-5000", "nan", "0"] {
        let pressure = format!("--pressure={p}");
        let (code, out, err) = robust_lab_a("4", "1", "0.5", &[&pressure, "-o", s(&d.join("out"))]);
        assert_eq!(code, 2, "{p}: {out}{err}");
        assert!(
            err.contains(&format!("--pressure {}", p.parse::<f64>().unwrap()))
                && err.contains("expected a finite pressure > 0 Pa"),
            "{err}"
        );
        assert!(!d.join("out").exists(), "nothing written");
    }
}
