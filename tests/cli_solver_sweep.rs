//! End-to-end: the README's sweep (`popup retime scenes/paths/space7_sweep.csv
//! --robot urdf/popup_space7.urdf --payload 1000`) with `--solver socp` on
//! the cases where the convex program used to stop at InsufficientProgress
//! or NumericalError (issue 13) while reachability solved: it answers by
//! itself (optimal, no warning, so no fallback) within 1 % of `--solver ra`.
//!
//! Without `-o`: the time scaling and its post-check only, not the flexible
//! check (≈30 s per case in release).

mod common;

use common::popup_json;

/// `popup retime` of the sweep with `extra` flags and `solver`: (status,
/// duration, warnings).
fn sweep(extra: &[&str], solver: &str) -> (String, f64, Vec<String>) {
    let mut args = vec![
        "retime",
        "scenes/paths/space7_sweep.csv",
        "--robot",
        "urdf/popup_space7.urdf",
        "--json",
        "--solver",
        solver,
    ];
    args.extend_from_slice(extra);
    if !extra.contains(&"--payload") {
        args.extend_from_slice(&["--payload", "1000"]);
    }
    let v = popup_json(&args);
    let warnings = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect();
    (
        v["status"].as_str().unwrap().to_string(),
        v["duration"].as_f64().unwrap(),
        warnings,
    )
}

fn assert_socp_answers_as_ra(extra: &[&str]) {
    let (st, ts, w) = sweep(extra, "socp");
    assert_eq!(st, "optimal", "{extra:?}: socp {st} {w:?}");
    assert!(w.is_empty(), "{extra:?}: socp warnings {w:?}");
    let (st, tr, _) = sweep(extra, "ra");
    assert_eq!(st, "optimal", "{extra:?}: ra {st}");
    let rel = (ts - tr) / tr;
    assert!(
        rel.abs() < 1e-2,
        "{extra:?}: socp {ts} s vs ra {tr} s ({rel:e})"
    );
    eprintln!("{extra:?}: socp {ts} s, ra {tr} s, {rel:e} relative");
}

#[test]
fn socp_insufficient_progress_on_the_sweep_at_grid_2000() {
    assert_socp_answers_as_ra(&["--grid", "2000"]);
}

#[test]
fn socp_numerical_error_on_the_sweep_at_grid_4000() {
    assert_socp_answers_as_ra(&["--grid", "4000"]);
}

#[test]
fn socp_insufficient_progress_on_the_sweep_at_50001_pa() {
    assert_socp_answers_as_ra(&["--pressure", "50001"]);
}

#[test]
fn socp_insufficient_progress_on_the_sweep_with_2000_kg() {
    assert_socp_answers_as_ra(&["--payload", "2000"]);
}
