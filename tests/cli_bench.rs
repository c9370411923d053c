//! End-to-end: `popup bench --toppra PYTHON`, the time scaling beside
//! TOPP-RA in the same run. The interpreters here are stand-ins (shell
//! scripts speaking the peer's protocol), so that the test needs neither
//! Python nor toppra: an interpreter that cannot run or has no toppra is an
//! error that names it before any figure is printed, and the peer's answers
//! are tabled beside `ra`'s own runs.
#![cfg(unix)]

mod common;

use std::os::unix::fs::PermissionsExt;
use std::path::PathBuf;

use common::run;

/// An executable shell script `name` in a fresh directory.
fn script(name: &str, body: &str) -> PathBuf {
    let path = common::tmp("cli-bench", name).join("python");
    std::fs::write(&path, format!("#!/bin/sh\n{body}")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

/// `popup bench --repeat 1 --toppra python`: exit code, stdout, stderr.
fn bench_beside(python: &str) -> (i32, String, String) {
    run(&["bench", "--repeat", "1", "--toppra", python])
}

#[test]
fn an_interpreter_that_cannot_run_is_named_before_any_figure() {
    let (code, out, err) = bench_beside("/nonexistent/python");
    assert_eq!(code, 2, "{out}\n{err}");
    assert!(err.contains("--toppra /nonexistent/python"), "{err}");
    assert!(err.contains("pip install toppra"), "{err}");
    assert!(!out.contains("time scaling"), "{out}");
}

#[test]
fn an_interpreter_without_toppra_is_named_with_what_it_lacks() {
    // What the peer writes where `import toppra` fails.
    let python = script(
        "no-toppra",
        "echo '{\"error\": \"cannot import toppra (ModuleNotFoundError: No module named toppra)\"}'\n",
    );
    let (code, out, err) = bench_beside(python.to_str().unwrap());
    assert_eq!(code, 2, "{out}\n{err}");
    assert!(err.contains(python.to_str().unwrap()), "{err}");
    assert!(err.contains("No module named toppra"), "{err}");
    assert!(err.contains("pip install toppra"), "{err}");
    assert!(!out.contains("time scaling"), "{out}");
}

#[test]
fn the_peer_answers_are_tabled_beside_ra_with_the_durations_compared() {
    // Every run answers 50 ms and 6.0542 s; `ra`'s duration at N = 1000
    // is 6.054247881887 s, 7.9e-6 above.
    let python = script(
        "fake-toppra",
        "echo '{\"toppra\": \"9.9\", \"numpy\": \"1\", \"scipy\": \"2\", \"python\": \"3\"}'\n\
         while read -r line; do echo '{\"ms\": 50.0, \"duration\": 6.0542}'; done\n",
    );
    let (code, out, err) = bench_beside(python.to_str().unwrap());
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains("TOPP-RA (toppra 9.9, numpy 1, scipy 2, Python 3"),
        "{out}"
    );
    let row = out
        .lines()
        .skip_while(|l| !l.contains("beside TOPP-RA"))
        .find(|l| l.trim_start().starts_with("1000 "))
        .unwrap_or_else(|| panic!("no N = 1000 row beside toppra:\n{out}"));
    let cells: Vec<&str> = row.split_whitespace().collect();
    // N, ra [ms], toppra [ms], toppra / ra, ra duration, toppra duration, rel. diff.
    assert_eq!(cells.len(), 7, "{row}");
    let ra: f64 = cells[1].parse().unwrap();
    assert_eq!(cells[2], "50.00", "{row}");
    let ratio: f64 = cells[3].parse().unwrap();
    assert!((ratio - 50.0 / ra).abs() <= 0.05 * ratio + 0.1, "{row}");
    assert_eq!(cells[4], "6.054247881887", "{row}");
    assert_eq!(cells[6], "7.9e-6", "{row}");
}
