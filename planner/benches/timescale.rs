//! Criterion benches of the time scaling on a 7-DOF path (not-a-knot spline
//! through 5 waypoints, joint velocity and acceleration limits), and on the
//! space arm of `popup bench` (1000 kg, joint limits and torques, with the
//! nominal wrinkling cones) at N = 1000.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use popup_planner::timescale::{uniform_grid, PreparedProblem, Solver, TimeScalingSettings};

#[path = "timescale_common.rs"]
mod common;

fn benches(c: &mut Criterion) {
    // As the `popup` binary: freed memory is kept for the next problem.
    popup_model::allocator::retain_freed_memory();
    let path = common::path7();
    let cons = popup_planner::bench_cases::bench_kinematic_limits();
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

fn space_arm(c: &mut Criterion) {
    popup_model::allocator::retain_freed_memory();
    // As the `popup` binary: criterion's thread is one of rayon's (an error
    // only if the pool exists already).
    let _ = rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global();
    let case = common::space_arm();
    let (path, dynamics, full) = (&case.path, &case.dynamics, &case.wrinkling);
    let settings = TimeScalingSettings::default();
    let grid = uniform_grid(0.0, 1.0, 1000);
    let mut g = c.benchmark_group("timescale_space_arm_wrinkling");
    g.sample_size(20);
    g.measurement_time(std::time::Duration::from_secs(2));
    g.warm_up_time(std::time::Duration::from_millis(500));
    let prepare =
        || PreparedProblem::new(path, Some(dynamics), full, &grid, &settings).expect("valid");
    g.bench_function("prepare", |b| b.iter(prepare));
    let prob = prepare();
    for (name, solver) in [
        ("ra", Solver::Ra),
        ("socp", Solver::Socp),
        ("auto", Solver::Auto),
    ] {
        g.bench_function(name, |b| b.iter(|| prob.solve_with(solver)));
    }
    // Freeing each problem in the loop lets the next reuse its memory
    // (kept alive in a batch, fresh pages cost ~2 ms more a run).
    g.bench_function("ra_prepare_and_solve", |b| {
        b.iter(|| prepare().solve_with(Solver::Ra))
    });
    g.finish();
}

criterion_group!(timescale, benches, space_arm);
criterion_main!(timescale);
