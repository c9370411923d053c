//! End-to-end tests of `popup tradeoff` (issue 17, pressure against duration)
//! on the lab prototype's target A: gas against the ideal-gas closed form,
//! duration against pressure, and the lowest feasible pressure checked on
//! both sides.

mod common;

use common::{json, run, tmp};

fn tradeoff(range: &str, out: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "tradeoff",
        "scenes/lab_target_a.toml",
        "--pressure",
        range,
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, stdout, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("lowest feasible pressure"), "{stdout}");
    json(&out.join("tradeoff.json"))
}

#[test]
fn lab_a_curve_gas_and_lowest_feasible_pressure() {
    let d = tmp("cli-tradeoff", "lab-a");
    let s = tradeoff("20000:80000:4", &d.join("a"), &[]);
    let pts = s["points"].as_array().unwrap();
    assert_eq!(pts.len(), 4);
    // Gas per inflation m = p·V/(R·T) (vacuum outside): proportional to p.
    let g0 = pts[0]["gas_per_inflation"].as_f64().unwrap();
    for p in pts {
        let (pr, g) = (
            p["pressure"].as_f64().unwrap(),
            p["gas_per_inflation"].as_f64().unwrap(),
        );
        assert!((g / g0 - pr / 20000.0).abs() < 1e-12, "{pr}: {g}");
        // The tank's usable gas (30 MPa − p)·V_tank/(R·T) covers n inflations, not n + 1.
        let n = p["inflations_per_tank"].as_f64().unwrap();
        let tank = (30e6 - pr) * 2e-3 / (287.05 * 293.15);
        assert!(
            n * g <= tank + 1e-12 && (n + 1.0) * g > tank,
            "{pr}: {n} x {g} vs {tank}"
        );
    }
    // Higher pressure, higher wrinkling moment: never slower; the flexible
    // model passes wherever the rigid plan exists.
    let feasible: Vec<&serde_json::Value> = pts.iter().filter(|p| p["feasible"] == true).collect();
    assert!(feasible.len() >= 2, "{s}");
    for w in feasible.windows(2) {
        let (a, b) = (
            w[0]["duration"].as_f64().unwrap(),
            w[1]["duration"].as_f64().unwrap(),
        );
        assert!(b <= a * (1.0 + 1e-9), "{a} then {b}");
        let (ra, rb) = (
            w[0]["rigid_max_ratio"].as_f64().unwrap(),
            w[1]["rigid_max_ratio"].as_f64().unwrap(),
        );
        assert!(rb <= ra + 1e-9, "ratio {ra} then {rb}");
    }
    for p in &feasible {
        assert_eq!(p["flexible_verdict"], "pass", "{p}");
    }
    // The lowest feasible pressure lies between the last infeasible and the
    // first feasible sample, bracketed to 1e-3 by a failing plan below it; a
    // plan exists there, and 1 % below it none does.
    let low = &s["lowest_feasible"];
    let p_min = low["pressure"].as_f64().expect("found");
    let lower = low["below"].as_f64().unwrap();
    let first_ok = pts.iter().position(|p| p["feasible"] == true).unwrap();
    assert!(first_ok > 0, "{s}");
    assert!(lower >= pts[first_ok - 1]["pressure"].as_f64().unwrap());
    assert!(p_min <= pts[first_ok]["pressure"].as_f64().unwrap());
    assert!(lower < p_min && p_min - lower <= 1e-3 * p_min, "{low}");
    assert!(low["check_duration"].as_f64().unwrap() > 0.0, "{low}");
    assert_eq!(s["lowest_flexible_pass"], pts[first_ok]["pressure"], "{s}");
    let s1 = tradeoff(
        &format!("{p_min}:{p_min}:1"),
        &d.join("c"),
        &["--no-flex-check"],
    );
    assert_eq!(s1["points"][0]["feasible"], true, "{s1}");
    let below = 0.99 * p_min;
    let s2 = tradeoff(
        &format!("{below}:{below}:1"),
        &d.join("b"),
        &["--no-flex-check"],
    );
    assert_eq!(s2["points"][0]["feasible"], false, "{s2}");
}

#[test]
fn same_inputs_same_bytes_and_bad_ranges_name_the_flag() {
    let d = tmp("cli-tradeoff", "det");
    tradeoff("50000:70000:2", &d.join("a"), &["--no-flex-check"]);
    tradeoff("50000:70000:2", &d.join("b"), &["--no-flex-check"]);
    let read = |x: &str| std::fs::read(d.join(x).join("tradeoff.json")).unwrap();
    assert_eq!(read("a"), read("b"));
    for bad in [
        "50000:70000",
        "0:70000:3",
        "70000:50000:3",
        "5e4:7e4:100000",
    ] {
        let (code, _, err) = run(&[
            "tradeoff",
            "scenes/lab_target_a.toml",
            "--pressure",
            bad,
            "-o",
            d.join("bad").to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("--pressure"), "{bad}: {err}");
        assert!(!d.join("bad").exists(), "{bad}");
    }
}
