//! Criterion benches of the time scaling on a 7-DOF path (not-a-knot spline
//! through 5 waypoints, joint velocity and acceleration limits).
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use popup_planner::timescale::{uniform_grid, PreparedProblem, Solver, TimeScalingSettings};

#[path = "timescale_common.rs"]
mod common;

fn benches(c: &mut Criterion) {
    let path = common::path7();
    let cons = common::limits7();
    let settings = TimeScalingSettings::default();
    let mut g = c.benchmark_group("timescale");
    g.sample_size(20);
    g.measurement_time(std::time::Duration::from_secs(2));
    g.warm_up_time(std::time::Duration::from_millis(500));
    for n in [100usize, 500, 1000, 2000] {
        let grid = uniform_grid(0.0, 1.0, n);
        g.bench_with_input(BenchmarkId::new("prepare", n), &n, |b, _| {
            b.iter(|| PreparedProblem::new(&path, None, &cons, &grid, &settings).expect("valid"))
        });
        let prob = PreparedProblem::new(&path, None, &cons, &grid, &settings).expect("valid");
        g.bench_with_input(BenchmarkId::new("ra", n), &n, |b, _| {
            b.iter(|| prob.solve_with(Solver::Ra))
        });
        g.bench_with_input(BenchmarkId::new("socp", n), &n, |b, _| {
            b.iter(|| prob.solve_with(Solver::Socp))
        });
        g.bench_with_input(BenchmarkId::new("auto", n), &n, |b, _| {
            b.iter(|| prob.solve_with(Solver::Auto))
        });
    }
    g.finish();
}

criterion_group!(timescale, benches);
criterion_main!(timescale);
