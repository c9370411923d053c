//! Durations agree with TOPP-RA (Pham & Pham 2018, the `toppra` Python
//! package) on the same path and grid to 1e-3 relative.
//!
//! The reference numbers come from `tests/fixtures/toppra_reference.json`,
//! written by `tests/fixtures/make_toppra_reference.py` (toppra 0.6.10): a
//! not-a-knot cubic spline through fixed waypoints at uniform s on [0, 1],
//! symmetric joint velocity and acceleration limits (the acceleration rows
//! with TOPP-RA's "interpolation" discretisation), N uniform intervals, rest
//! to rest. Velocity limits bind in every case.
//!
//! Measured (toppra 0.6.10; ours − toppra, relative; ours is shorter in
//! every case):
//!
//! | case               |    N | Ra       | Socp     |
//! |--------------------|------|----------|----------|
//! | 2dof_3pts_parabola |  100 | −6.6e-8  | −6.5e-8  |
//! | 2dof_3pts_parabola | 1000 | −4.7e-7  | −4.7e-7  |
//! | 2dof_5pts          |  100 | −1.4e-7  | −5.1e-5  |
//! | 2dof_5pts          | 1000 | −1.0e-6  | −1.0e-6  |
//! | 7dof_5pts          |  100 | −1.1e-7  | −1.2e-4  |
//! | 7dof_5pts          | 1000 | −8.5e-7  | −8.5e-7  |
//! | 7dof_6pts          |  100 | −2.3e-7  | −2.3e-7  |
//! | 7dof_6pts          | 1000 | −8.7e-7  | −8.7e-7  |
//!
//! The convex optimum (Socp) is lower than the greedy profile on two coarse
//! grids, as a global optimum of the same discrete problem may be.
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::*;
use serde_json::Value;

const FIXTURE: &str = include_str!("fixtures/toppra_reference.json");

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn durations_agree_with_toppra() {
    let fixture: Value = serde_json::from_str(FIXTURE).unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert!(cases.len() >= 6, "fixture has {} cases", cases.len());
    let mut report = Vec::new();
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let ss = floats(&case["ss"]);
        let points: Vec<DVector<f64>> = case["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| DVector::from_vec(floats(w)))
            .collect();
        let vmax = floats(&case["vmax"]);
        let amax = floats(&case["amax"]);
        let n = case["intervals"].as_u64().unwrap() as usize;
        let reference = case["duration_from_sd"].as_f64().unwrap();
        let traj = case["duration_trajectory"].as_f64().unwrap();
        assert!((reference - traj).abs() < 1e-9 * reference, "{name}");

        let path = CubicSpline::not_a_knot(&ss, &points).unwrap();
        let cons: Vec<Box<dyn Constraint>> = vec![
            Box::new(JointVelocity::new(vmax)),
            Box::new(JointAcceleration::new(amax)),
        ];
        let grid = uniform_grid(0.0, 1.0, n);
        for solver in [Solver::Ra, Solver::Socp] {
            let settings = TimeScalingSettings {
                solver,
                discretisation: Discretisation::Interpolation,
                sd_start: 0.0,
                sd_end: 0.0,
                ..Default::default()
            };
            let out = time_scale(&path, None, &cons, &grid, &settings).unwrap();
            assert_eq!(out.status, Status::Optimal, "{name} N={n} {solver:?}");
            let rel = (out.duration - reference).abs() / reference;
            report.push(format!(
                "{name:20} N={n:5} {solver:?}: {:.12} vs toppra {reference:.12}, rel {rel:.2e}",
                out.duration
            ));
            assert!(
                rel < 1e-3,
                "{name} N={n} {solver:?}: {} vs toppra {reference}, rel {rel:e}",
                out.duration
            );
        }
    }
    println!("{}", report.join("\n"));
}
