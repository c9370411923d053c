//! End-to-end: a planned shipped scene goes through `popup verify` — the clean
//! lab plan passes, the under-pressured replay fails with a wrinkling violation,
//! and an edited scene is refused unless `--force`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn popup(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_popup"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run popup")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("popup-cli-pv-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn report(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap()
}

#[test]
fn lab_plan_passes_fails_underpressured_and_refuses_an_edited_scene() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let work = tmp("lab");
    // A copy of the scene beside the repository's robots, so it can be edited.
    let scene = root
        .join("scenes")
        .join(format!("lab_target_a.pv-{}.toml", std::process::id()));
    std::fs::copy(root.join("scenes/lab_target_a.toml"), &scene).unwrap();
    let out_dir = work.join("plan");
    let out = popup(&[
        "plan",
        scene.to_str().unwrap(),
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "plan: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan = out_dir.join("plan.json");

    let v = work.join("nominal");
    let out = popup(&["verify", plan.to_str().unwrap(), "-o", v.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let r = report(&v);
    assert_eq!(r["verdict"], "pass");

    let u = work.join("under");
    let out = popup(&[
        "verify",
        plan.to_str().unwrap(),
        "--defects",
        "scenes/defects/underpressure_third.toml",
        "-o",
        u.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let found = std::fs::read_dir(&u)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.join("report.json").exists())
        .unwrap_or(u.clone());
    let r = report(&found);
    assert_eq!(r["verdict"], "fail");
    let violations = r["violations"].as_array().unwrap();
    assert!(
        violations
            .iter()
            .any(|x| x["kind"] == "wrinkling" && x["at"] == "link2"),
        "{violations:?}"
    );

    // Edit the scene: the plan's recorded hash no longer matches.
    let mut text = std::fs::read_to_string(&scene).unwrap();
    text.push_str("\n# edited after planning\n");
    std::fs::write(&scene, text).unwrap();
    let out = popup(&[
        "verify",
        plan.to_str().unwrap(),
        "-o",
        work.join("edited").to_str().unwrap(),
    ]);
    let _ = std::fs::remove_file(&scene);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("lab_target_a.pv-"));
}
