//! Elastostatic compensation (issue 12, thesis Sec. 4.1.2): lab targets A and
//! B with the URDF's masses end within 2 mm of the planned EE open loop
//! (`--no-capture`: 0.79 / 1.16 mm), against 34.1 / 41.9 mm uncompensated; with a ±20 % link
//! stiffness defect the residual is stated.
//!
//! The verifier's joint loops are PD by default: at rest they sag under
//! gravity (10.7 mrad at joint 2, ~14 mm at the EE), which is the drive's
//! error, not the links'. These runs give the loops integral action (T_i =
//! 0.5 s) and a 20 s hold, so the EE error at rest is what the link
//! deflection leaves: ~34 mm without compensation, < 2 mm with it.

mod common;

use common::{json, popup_ok, root, tmp};
use std::path::{Path, PathBuf};

/// The lab scene `name` written into `dir` with absolute paths and the given
/// `task.compensation`.
fn scene_copy(name: &str, dir: &Path, compensation: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join(format!("scenes/{name}.toml"))).unwrap();
    let urdf = root().join("urdf/popup_prototype.urdf");
    let defects = root().join("scenes/defects");
    let text = text
        .replace(
            "\"../urdf/popup_prototype.urdf\"",
            &format!("{:?}", urdf.display().to_string()),
        )
        .replace("\"defects/", &format!("\"{}/", defects.display()))
        .replace(
            "compensation = \"elastostatic\"",
            &format!("compensation = {compensation:?}"),
        );
    assert!(text.contains(&format!("compensation = {compensation:?}")));
    let p = dir.join(format!("{name}_{compensation}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// The EE error at rest at the goal, m, of `scene` planned and verified
/// open loop with integral action (and the defects file, if any).
fn error_at_rest(dir: &Path, scene: &Path, defects: Option<&Path>) -> (f64, serde_json::Value) {
    let out = dir.join(scene.file_stem().unwrap());
    popup_ok(&[
        "plan",
        scene.to_str().unwrap(),
        "--no-flex-check",
        "-o",
        out.to_str().unwrap(),
    ]);
    let settings = dir.join("integral.toml");
    std::fs::write(
        &settings,
        "settle_time = 20.0\n[control]\nintegral_time = 0.5\n",
    )
    .unwrap();
    let v = out.join(defects.map_or("v".into(), |d| {
        format!("v_{}", d.file_stem().unwrap().to_string_lossy())
    }));
    let plan = out.join("plan.json");
    let mut args = vec![
        "verify",
        plan.to_str().unwrap(),
        "--no-capture",
        "--settings",
        settings.to_str().unwrap(),
        "-o",
        v.to_str().unwrap(),
    ];
    if let Some(d) = defects {
        args.extend(["--defects", d.to_str().unwrap()]);
    }
    popup_ok(&args);
    // With defects, `-o DIR` holds one folder per set, named by its file stem.
    let report = match defects {
        Some(d) => v.join(d.file_stem().unwrap()).join("report.json"),
        None => v.join("report.json"),
    };
    let r = json(&report);
    let e = r["margins"]["final_ee_error"]["value"].as_f64().unwrap();
    (e, json(&plan))
}

#[test]
fn lab_targets_end_within_2_mm_with_compensation_and_34_41_mm_without() {
    let dir = tmp("cli-compensation", "lab");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, at_least) in [("lab_target_a", 0.030), ("lab_target_b", 0.038)] {
        let (rigid, _) = error_at_rest(&dir, &scene_copy(name, &dir, "none"), None);
        let (comp, plan) = error_at_rest(&dir, &scene_copy(name, &dir, "elastostatic"), None);
        println!(
            "{name}: EE error at rest {:.1} mm uncompensated, {:.2} mm compensated",
            rigid * 1e3,
            comp * 1e3
        );
        assert!(rigid > at_least, "{name}: uncompensated {rigid} m");
        assert!(comp <= 0.002, "{name}: compensated {comp} m");
        // The plan records the rigid joints and what the model predicted.
        let c = &plan["compensation"];
        assert_eq!(c["kind"], "elastostatic");
        let predicted = c["max_uncompensated_offset"]["value"].as_f64().unwrap();
        // The model's prediction of the uncompensated offset agrees with the
        // verifier's flexible arm to 2 mm (33.5 vs 34.1 mm at A).
        assert!(
            (predicted - rigid).abs() < 0.002,
            "{name}: predicted {predicted} vs {rigid}"
        );
        assert!(c["max_residual"].as_f64().unwrap() < 1e-6);
        let n = plan["samples"].as_array().unwrap().len();
        assert_eq!(c["rigid_q"].as_array().unwrap().len(), n);
        assert_eq!(c["predicted_ee"].as_array().unwrap().len(), n);
        assert!(c["links"][0].as_str().unwrap().contains("prbm k=1432.2"));
    }
}

#[test]
fn a_20_percent_stiffness_error_leaves_a_stated_residual() {
    let dir = tmp("cli-compensation", "stiffness");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = scene_copy("lab_target_a", &dir, "elastostatic");
    for (scale, bound) in [(0.8, 0.012), (1.2, 0.008)] {
        let d = dir.join(format!("stiffness_{scale}.toml"));
        std::fs::write(&d, format!("stiffness_scale = {scale}\n")).unwrap();
        let (e, _) = error_at_rest(&dir, &scene, Some(&d));
        println!(
            "lab A, link stiffness x{scale}: EE error at rest {:.1} mm",
            e * 1e3
        );
        // Measured: 9.3 mm at x0.8, 4.9 mm at x1.2 (the compensation assumes
        // the nominal table); a wrong stiffness leaves ~|1 - 1/s| of 34 mm.
        assert!(e < bound && e > 0.002, "x{scale}: {e} m");
    }
}
