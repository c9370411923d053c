//! End-to-end: `popup size`.

mod common;

use common::{popup, popup_json};

/// Issue acceptance: the prototype's link 2 at 60 kPa (Sec. 3.2.1, Table 3.1).
#[test]
fn prototype_link2_wielgosz_moment_and_tip_force() {
    let v = popup_json(&[
        "size",
        "--radius",
        "0.055",
        "--thickness",
        "0.0005",
        "--length",
        "0.6",
        "--pressure",
        "60000",
        "--json",
    ]);
    let mc = v["wielgosz"]["collapse_moment"].as_f64().unwrap();
    assert!((mc - 24.6).abs() < 0.05, "M_c = {mc}");
    let mw = v["wielgosz"]["wrinkling_moment"].as_f64().unwrap();
    assert!((mw - mc / 2.0).abs() < 1e-12);
    let f = v["allowed_tip_force"].as_f64().unwrap();
    assert!((f - 20.5).abs() < 0.05, "allowed tip force {f}");
    for name in [
        "stein",
        "wielgosz",
        "brazier",
        "wood",
        "baruch",
        "wood_baruch",
        "zender",
        "nasa",
        "veldman",
    ] {
        assert!(v[name]["collapse_moment"].as_f64().unwrap() > 0.0, "{name}");
        assert!(
            v[name]["wrinkling_moment"].as_f64().unwrap() > 0.0,
            "{name}"
        );
    }
}

/// The pressure a tip load needs is the one at which the allowed force equals it.
#[test]
fn pressure_for_tip_load_round_trips() {
    let v = popup_json(&[
        "size",
        "--radius",
        "0.055",
        "--thickness",
        "0.0005",
        "--length",
        "0.6",
        "--pressure",
        "60000",
        "--tip-load",
        "15",
        "--json",
    ]);
    let p = v["tip_load"]["pressure_needed"].as_f64().unwrap();
    let back = popup_json(&[
        "size",
        "--radius",
        "0.055",
        "--thickness",
        "0.0005",
        "--length",
        "0.6",
        "--pressure",
        &p.to_string(),
        "--json",
    ]);
    let f = back["allowed_tip_force"].as_f64().unwrap();
    assert!(
        (f - 15.0).abs() < 1e-6,
        "allowed force at the suggested pressure: {f}"
    );
}

/// Space arm, Sec. 4.3.2: M_w ≈ 39 N·m at 50 kPa and a payload of the order of 4500 kg
/// at a0 = 1e-3 m/s² (lever: the stretched chain from the link-1 root to the EE).
#[test]
fn space_arm_payload_order_of_magnitude() {
    let v = popup_json(&[
        "size",
        "--robot",
        "urdf/popup_space7.urdf",
        "--link",
        "link1",
        "--accel",
        "0.001",
        "--json",
    ]);
    let mw = v["wielgosz"]["wrinkling_moment"].as_f64().unwrap();
    assert!((37.5..39.5).contains(&mw), "M_w = {mw}");
    let m = v["payload"]["max_mass"].as_f64().unwrap();
    assert!((3500.0..5500.0).contains(&m), "payload {m} kg");
}

/// Bad flags and bad files: one line on stderr, exit code 2, nothing on stdout.
#[test]
fn bad_input_is_one_line_and_exit_2() {
    for args in [
        vec![
            "size",
            "--radius",
            "-1",
            "--thickness",
            "0.0005",
            "--length",
            "0.6",
            "--pressure",
            "1",
        ],
        vec![
            "size",
            "--radius",
            "nan",
            "--thickness",
            "0.0005",
            "--length",
            "0.6",
            "--pressure",
            "1",
        ],
        vec!["size", "--robot", "urdf/missing.urdf", "--link", "link1"],
        vec![
            "size",
            "--robot",
            "urdf/popup_space7.urdf",
            "--link",
            "joint1",
        ],
    ] {
        let out = popup(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("popup: error: "), "{err}");
        assert!(out.stdout.is_empty());
    }
    let out = popup(&["size", "--no-such-flag"]);
    assert_eq!(out.status.code(), Some(2));
}

/// Issue 13: `size --pressure 1e308` printed NaN with exit 0. Every floating
/// input is checked finite and in range at the boundary, and a result that
/// overflows anyway is an error naming it, never a NaN on stdout.
#[test]
fn size_pressure_1e308_is_refused_not_nan() {
    let tube = [
        "size",
        "--radius",
        "0.055",
        "--thickness",
        "0.0005",
        "--length",
        "0.6",
    ];
    for (extra, named) in [
        (vec!["--pressure", "1e308"], "--pressure"),
        (vec!["--pressure", "inf"], "--pressure"),
        (
            vec!["--pressure", "60000", "--safety-factor", "1e400"],
            "--safety-factor",
        ),
        (
            vec!["--pressure", "60000", "--tip-load", "nan"],
            "--tip-load",
        ),
        (vec!["--pressure", "60000", "--accel", "-1"], "--accel"),
        (
            vec![
                "--pressure",
                "60000",
                "--tank-pressure",
                "2e7",
                "--tank-volume",
                "0",
            ],
            "--tank-volume",
        ),
        // Finite inputs whose results overflow: the result is named.
        (
            vec!["--pressure", "60000", "--e-x", "1e308"],
            "not a finite number",
        ),
    ] {
        let mut args = tube.to_vec();
        args.extend(extra.iter().copied());
        for json in [false, true] {
            let mut args = args.clone();
            if json {
                args.push("--json");
            }
            let out = popup(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            let stdout = String::from_utf8_lossy(&out.stdout);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {stdout}{err}");
            assert!(err.contains(named), "{args:?}: {err}");
            assert!(
                !stdout.contains("NaN") && !stdout.contains("null"),
                "{stdout}"
            );
            assert!(out.stdout.is_empty(), "{args:?}: {stdout}");
        }
    }
    // The largest pressure taken still gives finite numbers.
    let mut args = tube.to_vec();
    args.extend(["--pressure", "1e8", "--json"]);
    let v = popup_json(&args);
    assert!(v["allowed_moment"].as_f64().unwrap().is_finite());
}
