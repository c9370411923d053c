//! End-to-end: `popup export` of a retimed plan.

mod common;

use common::{popup, popup_ok, retime_prototype, root, text, tmp};

#[test]
fn export_resamples_the_plan_at_the_motor_side() {
    let d = tmp("cli-export", "motor");
    let plan = d.join("plan.json");
    let out = retime_prototype(&["--rate", "200", "-o", plan.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let csv = d.join("upload.csv");
    popup_ok(&[
        "export",
        plan.to_str().unwrap(),
        "--rate",
        "50",
        "--motor",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // 50 Hz steps, starting at rest at q0 ≈ [0, 60, -120] deg times the 80:1 gear.
    assert!((rows[1][0] - rows[0][0] - 0.02).abs() < 1e-9);
    // The first waypoint of the path file (q0 = [0, 60, -120] deg to 4 digits).
    let path = std::fs::read_to_string(root().join("scenes/paths/prototype_q0_to_a.csv")).unwrap();
    let q0: Vec<f64> = path
        .lines()
        .find(|l| l.starts_with(|c: char| c.is_ascii_digit() || c == '-'))
        .unwrap()
        .split(',')
        .map(|c| c.trim().parse().unwrap())
        .collect();
    for j in 0..3 {
        assert!(
            (rows[0][1 + j] - 80.0 * q0[j]).abs() < 1e-6,
            "joint {j}: {}",
            rows[0][1 + j]
        );
        assert!(rows[0][4 + j].abs() < 1e-9);
    }
    // The motor-side velocity is the derivative of the motor-side position.
    for w in rows.windows(3) {
        if ((w[2][0] - w[1][0]) - (w[1][0] - w[0][0])).abs() > 1e-9 {
            continue; // the final sample closes the plan off the 50 Hz grid
        }
        let fd = (w[2][1] - w[0][1]) / (w[2][0] - w[0][0]);
        assert!(
            (fd - w[1][4]).abs() < 0.02 * (1.0 + fd.abs()),
            "{fd} vs {}",
            w[1][4]
        );
    }
    let out = popup(&["export", d.join("missing.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}
