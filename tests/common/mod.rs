//! Helpers shared by the end-to-end CLI tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `popup` binary in the repository root.
pub fn popup(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_popup"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run popup")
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

/// Plans a shipped scene into `dir`; returns the plan path.
pub fn plan(scene: &str, dir: &Path) -> PathBuf {
    let out = popup(&[
        "plan",
        &format!("scenes/{scene}.toml"),
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "plan {scene}: {}", text(&out));
    dir.join("plan.json")
}
