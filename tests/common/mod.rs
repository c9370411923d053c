//! Helpers shared by the end-to-end CLI tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `popup` binary in `dir`.
pub fn popup_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_popup"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run popup")
}

/// Runs the `popup` binary in the repository root.
pub fn popup(args: &[&str]) -> Output {
    popup_in(root(), args)
}

/// Runs the `popup` binary in the repository root, expecting exit 0.
pub fn popup_ok(args: &[&str]) -> Output {
    let out = popup(args);
    assert!(out.status.success(), "popup {args:?}: {}", text(&out));
    out
}

/// Runs the `popup` binary in the repository root, expecting exit 0; its stdout as JSON.
pub fn popup_json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&popup_ok(args).stdout).expect("JSON on stdout")
}

/// Runs the `popup` binary in `dir`; its exit code (-1 if killed by a signal),
/// stdout and stderr.
pub fn run_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = popup_in(dir, args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the `popup` binary in the repository root; its exit code (-1 if killed by a
/// signal), stdout and stderr.
pub fn run(args: &[&str]) -> (i32, String, String) {
    run_in(root(), args)
}

/// A fresh temporary directory for one test.
pub fn tmp(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("popup-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The repository root.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(
        &std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    )
    .unwrap()
}

/// Both output streams, for assertion messages.
pub fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Runs `popup plan <scene> -o <out> --no-flex-check` in the repository root,
/// whatever its exit code. The tests that use it are about the plan itself
/// (or verify it themselves); `cli_flex_check` tests the flexible check.
pub fn popup_plan(scene: &Path, out: &Path) -> Output {
    popup(&[
        "plan",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--no-flex-check",
    ])
}

/// Plans the scene file `scene` into `dir`, expecting success; returns the plan path.
pub fn plan_scene(scene: &Path, dir: &Path) -> PathBuf {
    let out = popup_plan(scene, dir);
    assert!(
        out.status.success(),
        "plan {}: {}",
        scene.display(),
        text(&out)
    );
    dir.join("plan.json")
}

/// Plans a shipped scene into `dir`; returns the plan path.
pub fn plan(scene: &str, dir: &Path) -> PathBuf {
    plan_scene(Path::new(&format!("scenes/{scene}.toml")), dir)
}

/// The `report.json` of a `popup verify -o out` run: in the first sub-directory of
/// `out` that holds one (a run with defect sets writes one per set), else in `out`.
pub fn report(out: &Path) -> serde_json::Value {
    let dir = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.join("report.json").exists())
        .unwrap_or(out.to_path_buf());
    json(&dir.join("report.json"))
}

/// Runs `popup retime` on the prototype's path from q0 to target A with 2 kg on the
/// EE under gravity, on a 100-point grid; `extra` adds flags (`--rate`, `-o`, ...).
pub fn retime_prototype(extra: &[&str]) -> Output {
    let mut args = vec![
        "retime",
        "scenes/paths/prototype_q0_to_a.csv",
        "--robot",
        "urdf/popup_prototype.urdf",
        "--payload",
        "2",
        "--gravity",
        "0,0,-9.81",
        "--grid",
        "100",
        // These tests are about retime and export. (This plan fails the
        // flexible check: without a capture its EE sags 48 mm under the PD
        // drives, over the 47.5 mm default tolerance.)
        "--no-flex-check",
    ];
    args.extend_from_slice(extra);
    popup(&args)
}

/// A copy of the shipped `scenes/<scene>.toml` with `edit` applied, written to
/// `dir/scenes/<scene>_edited.toml`, with the robot's files `urdf/<robot>.urdf`
/// and `urdf/<robot>.toml` copied to `dir/urdf/` so that the scene's
/// `../urdf/<robot>.urdf` resolves. Panics if the edit changes nothing.
pub fn edited_scene(
    dir: &Path,
    scene: &str,
    robot: &str,
    edit: impl Fn(&str) -> String,
) -> PathBuf {
    std::fs::create_dir_all(dir.join("scenes/defects")).unwrap();
    std::fs::create_dir_all(dir.join("urdf")).unwrap();
    // The defect sets a scene's `[verification]` names resolve beside it.
    for f in std::fs::read_dir(root().join("scenes/defects")).unwrap() {
        let f = f.unwrap().path();
        if f.extension().is_some_and(|e| e == "toml") {
            std::fs::copy(&f, dir.join("scenes/defects").join(f.file_name().unwrap())).unwrap();
        }
    }
    for ext in ["urdf", "toml"] {
        let f = format!("{robot}.{ext}");
        std::fs::copy(root().join("urdf").join(&f), dir.join("urdf").join(&f)).unwrap();
    }
    let text = std::fs::read_to_string(root().join(format!("scenes/{scene}.toml"))).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text, "the edit changed nothing");
    let path = dir.join(format!("scenes/{scene}_edited.toml"));
    std::fs::write(&path, edited).unwrap();
    path
}
