//! End-to-end: the terminal capture of `popup verify` (thesis Sec. 4.2–4.3.2).
//!
//! - The lab prototype (PRBM links, 2 kg, 60 kPa, gravity) with EE-camera
//!   visual servoing reaches targets A and B within the scene's 5 mm
//!   tolerance, where the open-loop (rigid-model) replay misses by the links'
//!   deflection (Figs. 4.7–4.12).
//! - The space arm with the 4° misalignment of `misalign_j3_4deg.toml` grasps
//!   the handle with servoing (exit 0) and misses without (exit 1)
//!   (Figs. 4.20–4.23), and the blend keeps the joint velocities continuous
//!   where the hard switch jumps.
//!
//! The space-arm runs start at the plan's handover pose (`--from handover`) and
//! use a coarser model than `popup verify`'s default to keep the suite fast:
//! 4 cells per link and dt = 10 ms (the capture moves at 10 mm/s).

mod common;

use common::{edited_scene, json, plan, plan_scene, popup, report, text, tmp};
use std::path::{Path, PathBuf};

fn verify(plan: &Path, out: &Path, extra: &[&str]) -> (Option<i32>, serde_json::Value, String) {
    let mut args = vec![
        "verify",
        plan.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = popup(&args);
    (o.status.code(), report(out), text(&o))
}

fn lab(scene: &str) {
    let work = tmp("capture", scene);
    let p = plan(scene, &work.join("plan"));
    let (code, r, out) = verify(&p, &work.join("vs"), &[]);
    assert_eq!(code, Some(0), "{out}");
    let c = &r["capture"];
    assert_eq!(c["mode"], "visual_servo");
    assert_eq!(c["grasped"], true, "{out}");
    let tol = c["tolerance_position"].as_f64().unwrap();
    assert!((tol - 0.005).abs() < 1e-12);
    assert!(c["position_error"].as_f64().unwrap() <= tol);
    // The grasp counts after the EE stayed inside for the hold (the gripper closing).
    let hold = c["tolerance_hold"].as_f64().unwrap();
    assert!((hold - 1.0).abs() < 1e-12);
    let (t_in, t_grasp) = (
        c["t_within"].as_f64().unwrap(),
        c["t_grasp"].as_f64().unwrap(),
    );
    assert!(t_grasp - t_in >= hold - 1e-6, "{t_in} -> {t_grasp}");

    let (code, r, out) = verify(&p, &work.join("open"), &["--no-visual-servo"]);
    assert_eq!(code, Some(1), "{out}");
    let c = &r["capture"];
    assert_eq!(c["mode"], "open_loop");
    assert_eq!(c["grasped"], false);
    let miss = c["position_error"].as_f64().unwrap();
    // It misses by the flexible-vs-rigid EE difference at its final joint
    // state (the rigid model sits on the target): about 34 / 42 mm with the
    // URDF's masses (the thesis' simulated 24.4 / 29.6 mm used lighter ones).
    let flex = r["margins"]["final_ee_flex_offset"]["value"]
        .as_f64()
        .unwrap();
    assert!(miss > 4.0 * tol, "{scene}: open loop misses by {miss} m");
    // At least the deflection; more by the drives' static error under
    // gravity (PD drives on the motor side, no integral: the joints sit
    // τ_g/K_p off their set points, ~14-18 mm more at the EE).
    assert!(
        miss > 0.9 * flex && miss < flex + 0.03,
        "{scene}: miss {miss} m vs deflection {flex} m"
    );
    let v = r["violations"].as_array().unwrap();
    assert!(v.iter().any(|v| v["kind"] == "grasp"), "{v:?}");
}

#[test]
fn lab_target_a_servoing_reaches_where_open_loop_misses_by_the_deflection() {
    lab("lab_target_a");
}

#[test]
fn lab_target_b_servoing_reaches_where_open_loop_misses_by_the_deflection() {
    lab("lab_target_b");
}

/// Regression: the capture law's gain near the target was capped only at the
/// sampled-data limit (rate/2 = 10/s), close to the lab arm's 2 Hz first
/// bending mode (13 rad/s); seen through the EE camera (non-collocated) the
/// loop drove the mode into a growing ±12 mm oscillation right after the EE
/// first came within 5 mm. With `capture.gain` = 1/s the EE stays within the
/// tolerance for a 10 s hold; with the old cap it cannot hold for 10 s.
#[test]
fn lab_capture_settles_instead_of_driving_the_bending_mode() {
    let work = tmp("capture", "settle");
    let scene = edited_scene(&work, "lab_target_a", "popup_prototype", |t| {
        format!("{t}\n[task.tolerance]\nhold = 10.0\n")
    });
    let p = plan_scene(&scene, &work.join("plan"));
    let (code, r, out) = verify(&p, &work.join("gain1"), &[]);
    assert_eq!(code, Some(0), "{out}");
    let c = &r["capture"];
    assert_eq!(c["grasped"], true, "{out}");
    let (t_in, t_grasp) = (
        c["t_within"].as_f64().unwrap(),
        c["t_grasp"].as_f64().unwrap(),
    );
    assert!(t_grasp - t_in >= 10.0 - 1e-6, "{t_in} -> {t_grasp}");
    assert!(c["position_error"].as_f64().unwrap() < 0.001, "{out}");

    let old = work.join("gain10.toml");
    std::fs::write(&old, "[capture]\ngain = 10.0\n").unwrap();
    let (code, r, out) = verify(
        &p,
        &work.join("gain10"),
        &["--settings", old.to_str().unwrap()],
    );
    assert_eq!(code, Some(1), "{out}");
    assert_eq!(r["capture"]["grasped"], false, "{out}");
}

/// The debris-capture plan; the space-arm runs replay it with `--from
/// handover`: the verifier starts at its last pose, at rest.
fn handover(work: &Path) -> PathBuf {
    plan("debris_capture", &work.join("plan"))
}

fn settings(work: &Path, name: &str, capture: &str) -> String {
    let p = work.join(format!("{name}.toml"));
    std::fs::write(
        &p,
        format!("n_segments = 4\ndt = 0.01\n[capture]\n{capture}\n"),
    )
    .unwrap();
    p.to_str().unwrap().to_string()
}

const MISALIGN: &str = "scenes/defects/misalign_j3_4deg.toml";

#[test]
fn misaligned_space_arm_grasps_with_servoing_and_misses_without() {
    let work = tmp("capture", "space");
    let h = handover(&work);
    let s = settings(&work, "fast", "");
    let (code, r, out) = verify(
        &h,
        &work.join("vs"),
        &[
            "--defects",
            MISALIGN,
            "--settings",
            &s,
            "--from",
            "handover",
        ],
    );
    assert_eq!(code, Some(0), "{out}");
    assert!(
        r["plan_name"].as_str().unwrap().ends_with("_handover"),
        "{out}"
    );
    assert!(r["simulated_time"].as_f64().unwrap() < 150.0, "{out}");
    let c = &r["capture"];
    assert_eq!(c["grasped"], true, "{out}");
    assert!(c["position_error"].as_f64().unwrap() <= 0.005);
    assert!(c["orientation_error"].as_f64().unwrap() <= 2f64.to_radians());
    // the EE camera sees the handle from the handover on (the planner checks it)
    let t_switch = c["t_switch"].as_f64().unwrap();
    let samples = json(&h)["samples"].as_array().unwrap().clone();
    let t_end = samples.last().unwrap()["t"].as_f64().unwrap();
    assert!(
        t_switch - t_end < 0.1,
        "switch at {t_switch} s, plan end {t_end} s"
    );

    let (code, r, out) = verify(
        &h,
        &work.join("open"),
        &[
            "--defects",
            MISALIGN,
            "--settings",
            &s,
            "--no-visual-servo",
            "--from",
            "handover",
        ],
    );
    assert_eq!(code, Some(1), "{out}");
    let c = &r["capture"];
    assert_eq!(c["grasped"], false);
    // 4 deg about the shoulder on a ~5 m lever: the open loop misses by decimetres.
    let miss = c["position_error"].as_f64().unwrap();
    assert!(miss > 0.2, "open loop misses by {miss} m");
    assert!(
        (c["orientation_error"].as_f64().unwrap() - 4f64.to_radians()).abs() < 0.2f64.to_radians(),
        "{out}"
    );
}

#[test]
fn blend_removes_the_joint_velocity_jump_of_the_camera_switch() {
    // With a 1 s camera latency the EE camera's first reading arrives while the
    // arm already moves under the base camera, as in Fig. 4.23; the
    // misalignment makes the two laws disagree there.
    let work = tmp("capture", "blend");
    let h = handover(&work);
    let hard = settings(&work, "hard", "latency = 1.0\nblend_time = 0.0");
    let soft = settings(&work, "soft", "latency = 1.0\nblend_time = 2.0");
    let (code, r_hard, out) = verify(
        &h,
        &work.join("hard"),
        &[
            "--defects",
            MISALIGN,
            "--settings",
            &hard,
            "--from",
            "handover",
        ],
    );
    assert_eq!(code, Some(0), "{out}");
    let (code, r_soft, out) = verify(
        &h,
        &work.join("soft"),
        &[
            "--defects",
            MISALIGN,
            "--settings",
            &soft,
            "--from",
            "handover",
        ],
    );
    assert_eq!(code, Some(0), "{out}");
    let (ch, cs) = (&r_hard["capture"], &r_soft["capture"]);
    let gap = ch["switch_velocity_gap"].as_f64().unwrap();
    let jump_hard = ch["max_joint_velocity_jump"].as_f64().unwrap();
    let jump_soft = cs["max_joint_velocity_jump"].as_f64().unwrap();
    // the hard switch jumps by the full gap between the two laws ...
    assert!(jump_hard >= 0.95 * gap, "hard {jump_hard} vs gap {gap}");
    // ... the blend spreads it over 2 s
    assert!(
        jump_soft < 0.4 * jump_hard,
        "soft {jump_soft} vs hard {jump_hard}"
    );
    assert!(
        gap > 1e-4,
        "the laws should disagree at the switch: {gap} rad/s"
    );
}

/// The "done when": the clean debris-capture plan passes `popup verify`
/// with the default model (n = 10 spherical virtual joints, the modal step),
/// plan and capture, and writes the capture picture.
#[test]
fn debris_capture_plan_and_capture_pass_with_the_default_model() {
    let work = tmp("capture", "debris_full");
    let p = plan("debris_capture", &work.join("plan"));
    let (code, r, out) = verify(&p, &work.join("v"), &[]);
    assert_eq!(code, Some(0), "{out}");
    assert_eq!(r["capture"]["grasped"], true, "{out}");
    assert_eq!(r["settings"]["n_segments"], 10);
    // The step resolves every mode that rings (below the cutoff) to 1 %.
    let m = &r["modal"];
    let f = m["resolved_hz"].as_f64().unwrap();
    let cutoff = m["cutoff_hz"].as_f64().unwrap();
    assert!(
        f > 1.0 && f <= cutoff,
        "highest resolved mode {f} Hz (cutoff {cutoff})"
    );
    assert!(m["resolved_frequency_error"].as_f64().unwrap().abs() <= 0.01 + 1e-12);
    let e = r["numerical"]["max_moment_ratio_error"].as_f64().unwrap();
    assert!(e < 0.01, "step-doubling estimate {e}");
    assert!(work.join("v/capture.svg").exists());
    let ratio = r["margins"]["max_moment_ratio"]["value"].as_f64().unwrap();
    assert!(ratio < 0.1, "{ratio}");
}

/// debris_transport (issue 17): a 4° misalignment leaves a static offset no
/// timing removes, the EE up to ~380 mm off the plan against the 294.6 mm EE
/// tolerance. The terminal servo of `[task.servo]` closes on the actual EE
/// and places the 1000 kg at the berth within 5 mm (exit 0; the path's EE
/// error is then a margin). The default model: the stability bound moves
/// with the cells.
#[test]
fn misaligned_transport_is_placed_by_the_servo() {
    let work = tmp("capture", "transport");
    let p = plan("debris_transport", &work.join("plan"));
    let (code, r, out) = verify(&p, &work.join("placed"), &["--defects", MISALIGN]);
    assert_eq!(code, Some(0), "{out}");
    assert_eq!(r["terminal_controller"], "visual_servo", "{out}");
    let c = &r["capture"];
    assert_eq!(c["grasped"], true, "{out}");
    assert!(c["position_error"].as_f64().unwrap() <= 0.005, "{out}");
    assert!(c["orientation_error"].as_f64().unwrap() <= 2f64.to_radians());
    let ee = r["margins"]["max_ee_error"]["value"].as_f64().unwrap();
    let tol = r["ee_tolerance"].as_f64().unwrap();
    assert!(
        ee > tol,
        "the offset is over the EE tolerance: {ee} vs {tol}"
    );
    assert_eq!(r["ee_error_checked"], false);
}

/// The other half of the transport's servo check (a test of its own, so that the
/// two replays run side by side): without the scene's cap, at capture.gain's
/// 1 /s (sized for the unloaded arms), the same servo, non-collocated on the
/// loaded arm's 0.083 Hz mode, drives an oscillation until the links wrinkle
/// (exit 1).
#[test]
fn misaligned_transport_wrinkles_without_its_servo_gain_cap() {
    let work = tmp("capture", "transport_uncapped");
    let fast = edited_scene(&work, "debris_transport", "popup_space7", |t| {
        t.replace("\ngain = 0.02 ", "\n# gain = 0.02 ")
    });
    let p = plan_scene(&fast, &work.join("fast_plan"));
    let (code, r, out) = verify(&p, &work.join("fast"), &["--defects", MISALIGN]);
    assert_eq!(code, Some(1), "{out}");
    assert_eq!(r["capture"]["grasped"], false, "{out}");
    let wrinkles = r["violations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v["kind"] == "wrinkling")
        .count();
    assert!(wrinkles > 0, "{out}");
}
