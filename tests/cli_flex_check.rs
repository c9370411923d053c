//! Plans that hold on the flexible arm (issue 11): the README's retime sweep
//! with 1000 kg passes `popup verify` at its defaults with a quiet end (residual
//! EE oscillation within 5 mm), and the verifier's default figures are converged
//! — within 2 % of a fixed 2 ms-step reference on every link's largest moment
//! ratio (the default step is 11.2 ms; the 2 ms reference is within 2.3e-4
//! relative of a 0.5 ms one on this plan, the default within 1.6e-3: README
//! "Convergence").

mod common;

use common::{json, popup_ok, run, tmp};

#[test]
fn readme_sweep_with_1000_kg_verifies_and_its_default_figures_are_converged() {
    let dir = tmp("flexcheck", "sweep");
    let plan = dir.join("plan.json");
    let p = plan.to_str().unwrap();
    popup_ok(&[
        "retime",
        "scenes/paths/space7_sweep.csv",
        "--robot",
        "urdf/popup_space7.urdf",
        "--payload",
        "1000",
        "-o",
        p,
    ]);
    let file = json(&plan);
    let flex = &file["margins"]["flexible"];
    assert_eq!(flex["verdict"], "pass", "{flex}");
    // The defaults pass (exit 0) and carry their own error estimate; the
    // reference (a fixed 2 ms step, no self-check) runs beside them.
    let out = dir.join("v");
    let settings = dir.join("ref.toml");
    std::fs::write(
        &settings,
        // (no long hold: the figures compared are the motion's)
        "dt = 0.002\nmax_bending_frequency_error = 0.0\nresidual_periods = 0.0\n[convergence]\ncheck = false\n",
    )
    .unwrap();
    let ref_out = dir.join("ref");
    let ((code, stdout, stderr), (ref_code, ref_stdout, ref_stderr)) = std::thread::scope(|s| {
        let reference = s.spawn(|| {
            run(&[
                "verify",
                p,
                "-o",
                ref_out.to_str().unwrap(),
                "--settings",
                settings.to_str().unwrap(),
            ])
        });
        let default = run(&["verify", p, "-o", out.to_str().unwrap()]);
        (default, reference.join().expect("reference run"))
    });
    assert_eq!(code, 0, "{stdout}{stderr}");
    let r = json(&out.join("report.json"));
    let est = r["numerical"]["max_moment_ratio_error"].as_f64().unwrap();
    assert!(est < 0.01, "step-doubling estimate {est}");
    // A quiet end: the time-optimal motion leaves the EE ringing ~18 mm after it;
    // the retime shapes it (ZV at the ringing the verifier saw) until the residual is
    // within the 5 mm tolerance, and says so.
    let res = &r["residual"];
    let (amp, tol) = (
        res["amplitude"].as_f64().unwrap(),
        res["tolerance"].as_f64().unwrap(),
    );
    assert!(amp <= tol, "residual {amp} m above {tol} m");
    assert!(flex["shaper"].is_array(), "{flex}");
    assert!(
        (flex["residual"][0].as_f64().unwrap() - amp).abs() < 1e-12,
        "{flex} vs {res}"
    );
    assert_eq!(ref_code, 0, "{ref_stdout}{ref_stderr}");
    let rr = json(&ref_out.join("report.json"));
    assert!(rr["modal"]["step"].as_f64().unwrap() <= 0.002 + 1e-12);
    let links = r["links"].as_array().unwrap();
    let ref_links = rr["links"].as_array().unwrap();
    assert_eq!(links.len(), 2);
    for (a, b) in links.iter().zip(ref_links) {
        let ratio = |l: &serde_json::Value| {
            l["max_moment"].as_f64().unwrap() / l["wrinkling_moment"].as_f64().unwrap()
        };
        let (x, y) = (ratio(a), ratio(b));
        assert!(
            (x - y).abs() <= 0.02 * y,
            "{}: default {x:.4} vs 2 ms reference {y:.4}",
            a["link"]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_verifies_its_own_plan_and_records_the_flexible_verdict() {
    let dir = tmp("flexcheck", "lab");
    let (code, stdout, stderr) = run(&[
        "plan",
        "scenes/lab_target_a.toml",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("flexible:     popup verify (defaults) PASS"),
        "{stdout}"
    );
    let file = json(&dir.join("plan.json"));
    let f = &file["margins"]["flexible"];
    assert_eq!(f["verdict"], "pass");
    assert_eq!(f["dynamic_scale"], 1.0);
    let r = f["max_moment_ratio"].as_f64().unwrap();
    assert!(r > 0.5 && r < 1.0, "flexible ratio {r}");
    // `--no-flex-check` writes the same trajectory without the verdict.
    let dir2 = tmp("flexcheck", "lab-nocheck");
    popup_ok(&[
        "plan",
        "scenes/lab_target_a.toml",
        "-o",
        dir2.to_str().unwrap(),
        "--no-flex-check",
    ]);
    let file2 = json(&dir2.join("plan.json"));
    assert!(file2["margins"].get("flexible").is_none());
    assert_eq!(file["samples"], file2["samples"]);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir2);
}

/// Found by the mutation run (seed 7, case 2450): a sidecar without joint3's
/// `rotor_inertia` sizes that joint's loop on the small wrist inertia, the
/// joint does not hold its set point (2.7 rad tracking error) and the EE is
/// off by 1.3 m however slow the motion. The flexible check used to slow down
/// six rounds (8.8 s, past the fuzzer's timeout under load); it now stops at
/// the second round and says why.
#[test]
fn an_ee_error_that_slowing_does_not_shrink_stops_the_flexible_check() {
    let dir = tmp("flexcheck", "static_ee");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        "urdf/popup_prototype.urdf",
        dir.join("popup_prototype.urdf"),
    )
    .unwrap();
    let sidecar = std::fs::read_to_string("urdf/popup_prototype.toml").unwrap();
    // Drop the third joint's rotor inertia (the last `rotor_inertia` line).
    let at = sidecar.rfind("rotor_inertia = 3.0e-5\n").unwrap();
    let edited = format!("{}{}", &sidecar[..at], &sidecar[at + 23..]);
    std::fs::write(dir.join("popup_prototype.toml"), edited).unwrap();
    let out = dir.join("plan.json");
    let (code, stdout, stderr) = run(&[
        "retime",
        "scenes/paths/prototype_q0_to_a.csv",
        "--robot",
        dir.join("popup_prototype.urdf").to_str().unwrap(),
        "--grid",
        "200",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(
        stderr.contains("stopped after 2 rounds")
            && stderr.contains("slowing down cannot remove it"),
        "{stderr}"
    );
    assert!(stderr.contains("at joint3"), "{stderr}");
    assert!(!out.exists(), "a refused trajectory was written");
}
