//! The Python package (`python/`): `pip install ./python` into a fresh
//! virtual environment, then its pytest suite (`python/tests/`), which
//! compares `popup.plan`, `popup.retime` and `popup.verify` with this
//! build's CLI and checks closed forms. Needs `python3` with `venv` and
//! PyPI (maturin, numpy, pytest); without `python3` the test says so and
//! passes nothing off as checked (it fails unless POPUP_SKIP_PYTHON=1).
//!
//! The package is built with the profile this test was built with
//! (`MATURIN_PEP517_ARGS`), so it shares the dependency builds of the
//! `cargo test` that runs it: release for the README's `cargo test
//! --release`, dev for a plain `cargo test`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run(cmd: &mut Command, what: &str) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{what}: {}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The cargo profile this test binary was built with (`dev` or `release`).
fn cargo_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "dev"
    } else {
        "release"
    }
}

#[test]
fn pytest_suite_of_the_python_package() {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    if Command::new(&python).arg("--version").output().is_err() {
        assert!(
            std::env::var_os("POPUP_SKIP_PYTHON").is_some(),
            "no `{python}`: the Python package cannot be tested (set POPUP_SKIP_PYTHON=1 to skip)"
        );
        eprintln!("python_package: skipped (no {python}, POPUP_SKIP_PYTHON set)");
        return;
    }
    let venv = Path::new(env!("CARGO_TARGET_TMPDIR")).join("python-venv");
    if !venv.join("bin/python").is_file() {
        run(
            Command::new(&python).args(["-m", "venv"]).arg(&venv),
            "python3 -m venv",
        );
    }
    let py = venv.join("bin/python");
    run(
        Command::new(&py)
            .args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--disable-pip-version-check",
            ])
            .arg(format!("{}[test]", root().join("python").display()))
            .env(
                "MATURIN_PEP517_ARGS",
                format!("--profile {}", cargo_profile()),
            )
            .current_dir(root()),
        "pip install ./python[test]",
    );
    run(
        Command::new(&py)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root().join("python/tests"))
            .env("POPUP_BIN", env!("CARGO_BIN_EXE_popup"))
            .current_dir(root()),
        "pytest python/tests",
    );
}
