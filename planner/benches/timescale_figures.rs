//! Prints the time-scaling figures (not a criterion bench): per N, the time
//! to prepare the stages, to solve by reachability, and the convex program's
//! assembly / setup / solve split, with the durations of both solvers.
use std::time::Instant;

use popup_planner::timescale::{
    uniform_grid, PreparedProblem, SocpObjective, Solver, TimeScalingSettings,
};

#[path = "timescale_common.rs"]
mod common;

fn best_of<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let v = f();
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(v);
    }
    (best, last.expect("reps >= 1"))
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    // As the `popup` binary: freed memory kept, the main thread one of
    // rayon's (for comparison, `no-retain`: glibc's defaults; `outside`:
    // the main thread outside rayon's pool, waiting for it).
    if !std::env::args().any(|a| a == "no-retain") {
        popup_model::allocator::retain_freed_memory();
    }
    if !std::env::args().any(|a| a == "outside") {
        rayon::ThreadPoolBuilder::new()
            .use_current_thread()
            .build_global()
            .expect("the first pool");
    }
    let path = common::path7();
    let cons = popup_planner::bench_cases::bench_kinematic_limits();
    let settings = TimeScalingSettings::default();
    // `profile-socp [max_speed]`: only repeat the N = 1000 convex solve (for perf).
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "space") {
        space_arm(
            args.iter().any(|a| a == "profile"),
            args.iter().any(|a| a == "profile-ra"),
            args.iter().any(|a| a == "profile-auto"),
        );
        return;
    }
    if args.iter().any(|a| a == "profile-socp") {
        let objective = if args.iter().any(|a| a == "max_speed") {
            SocpObjective::MaxSpeed
        } else {
            SocpObjective::Duration
        };
        let s = TimeScalingSettings {
            socp_objective: objective,
            ..Default::default()
        };
        let prob = PreparedProblem::new(&path, None, &cons, &uniform_grid(0.0, 1.0, 1000), &s)
            .expect("valid");
        let (t, _) = best_of(20, || prob.solve_with(Solver::Socp));
        println!("socp {objective:?} N=1000 best of 20: {:.2} ms", t * 1e3);
        return;
    }
    println!(
        "N\tprepare_ms\tra_ms\tsocp_ms(asm+setup+solve)\titers\trows\tcones\tT_ra\tT_socp\trel\tobjective\tprograms"
    );
    for n in [100usize, 500, 1000, 2000] {
        let grid = uniform_grid(0.0, 1.0, n);
        let (tp, prob) = best_of(20, || {
            PreparedProblem::new(&path, None, &cons, &grid, &settings).expect("valid")
        });
        let (tr, ra) = best_of(50, || prob.solve_with(Solver::Ra));
        let (ts, (socp, st)) = best_of(5, || prob.solve_socp_with_stats());
        let rel = (ra.duration - socp.duration).abs() / ra.duration;
        let lin_settings = TimeScalingSettings {
            socp_objective: SocpObjective::MaxSpeed,
            ..Default::default()
        };
        let lin_prob =
            PreparedProblem::new(&path, None, &cons, &grid, &lin_settings).expect("valid");
        let (tl, (lin, lst)) = best_of(5, || lin_prob.solve_socp_with_stats());
        let rel_lin = (ra.duration - lin.duration).abs() / ra.duration;
        println!(
            "{n}\t{:.3}\t{:.3}\t{:.2} ({:.2}+{:.2}+{:.2})\t{}\t{}\t{}\t{:.9}\t{:.9}\t{:.2e}\t{:?}\t{}\tkkt {} L {}",
            tp * 1e3,
            tr * 1e3,
            ts * 1e3,
            st.assembly * 1e3,
            st.setup * 1e3,
            st.solve * 1e3,
            st.iterations,
            st.rows,
            st.cones,
            ra.duration,
            socp.duration,
            rel,
            st.objective,
            st.programs,
            st.kkt_nnz,
            st.factor_nnz
        );
        let keep_all = TimeScalingSettings {
            drop_redundant_rows: false,
            ..Default::default()
        };
        let (tpk, probk) = best_of(20, || {
            PreparedProblem::new(&path, None, &cons, &grid, &keep_all).expect("valid")
        });
        let (trk, rak) = best_of(50, || probk.solve_with(Solver::Ra));
        println!(
            "  all rows kept: prepare {:.3} ms, ra {:.3} ms ({} half-planes), T = {:.9}",
            tpk * 1e3,
            trk * 1e3,
            probk.row_counts().0,
            rak.duration
        );
        println!(
            "  socp max_speed objective: {:.2} ms ({} iters, {} rows, {} cones), T = {:.9}, rel to ra {:.2e}",
            tl * 1e3,
            lst.iterations,
            lst.rows,
            lst.cones,
            lin.duration,
            rel_lin
        );
    }
}

/// `space [profile|profile-ra|profile-ra-solve|profile-auto]`: the space arm of `popup bench` (1000 kg payload, joint
/// velocity, acceleration and torque limits, with and without the nominal
/// wrinkling cones) on its 7-DOF bench path at N = 1000: preparation,
/// reachability and the convex program's size and split (with `profile`,
/// only the convex program with cones, repeated, for perf; with
/// `profile-ra`, preparation and reachability with cones (with
/// `profile-ra-solve`, reachability alone on a prepared problem); with
/// `profile-auto`, the `auto` solver with cones on a prepared problem).
fn space_arm(profile: bool, profile_ra: bool, profile_auto: bool) {
    let case = common::space_arm();
    let (path, plain, full) = (&case.path, &case.plain, &case.wrinkling);
    let d: &dyn popup_planner::timescale::PathDynamics = &case.dynamics;
    let grid = uniform_grid(0.0, 1.0, 1000);
    let settings = TimeScalingSettings::default();
    if profile_ra {
        let (t, _) = best_of(200, || {
            let prob = PreparedProblem::new(path, Some(d), full, &grid, &settings).expect("valid");
            prob.solve_with(Solver::Ra)
        });
        println!(
            "ra space arm + wrinkling N=1000 (prep + solve) best of 200: {:.3} ms",
            t * 1e3
        );
        // The spread of back-to-back runs (prep on two threads).
        let mut ts: Vec<f64> = (0..400)
            .map(|_| {
                let t0 = Instant::now();
                let prob =
                    PreparedProblem::new(path, Some(d), full, &grid, &settings).expect("valid");
                std::hint::black_box(prob.solve_with(Solver::Ra));
                t0.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        let mean = ts.iter().sum::<f64>() / ts.len() as f64;
        ts.sort_by(f64::total_cmp);
        println!(
            "  400 more: median {:.3} ms, mean {mean:.3}, 10 % {:.3}, 90 % {:.3}, max {:.3}",
            ts[200], ts[40], ts[360], ts[399]
        );
        return;
    }
    if std::env::args().any(|a| a == "cold-ra") {
        // As one plan call sees it: each run after 10 ms idle (rayon's
        // workers asleep); the median of 41.
        let mut ts: Vec<(f64, f64)> = (0..41)
            .map(|_| {
                std::thread::sleep(std::time::Duration::from_millis(10));
                let t0 = Instant::now();
                let prob =
                    PreparedProblem::new(path, Some(d), full, &grid, &settings).expect("valid");
                let t1 = Instant::now();
                std::hint::black_box(prob.solve_with(Solver::Ra));
                (t0.elapsed().as_secs_f64(), (t1 - t0).as_secs_f64())
            })
            .collect();
        ts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut preps: Vec<f64> = ts.iter().map(|t| t.1).collect();
        preps.sort_by(f64::total_cmp);
        println!(
            "ra space arm + wrinkling N=1000 after 10 ms idle, median of 41: {:.3} ms (prep {:.3})",
            ts[20].0 * 1e3,
            preps[20] * 1e3
        );
        return;
    }
    if std::env::args().any(|a| a == "profile-ra-solve") {
        let prob = PreparedProblem::new(path, Some(d), full, &grid, &settings).expect("valid");
        let (t, _) = best_of(2000, || prob.solve_with(Solver::Ra));
        println!(
            "ra space arm + wrinkling N=1000 solve best of 2000: {:.3} ms",
            t * 1e3
        );
        return;
    }
    if profile_auto {
        let prob = PreparedProblem::new(path, Some(d), full, &grid, &settings).expect("valid");
        let (t, out) = best_of(200, || prob.solve_with(Solver::Auto));
        let (tr, _) = best_of(200, || prob.solve_with(Solver::Ra));
        println!(
            "space arm + wrinkling N=1000 best of 200: auto {:.3} ms ({:?}), ra {:.3} ms",
            t * 1e3,
            out.solver_used,
            tr * 1e3
        );
        return;
    }
    if profile {
        let prob = PreparedProblem::new(path, Some(d), full, &grid, &settings).expect("valid");
        let (t, _) = best_of(20, || prob.solve_with(Solver::Socp));
        println!(
            "socp space arm + wrinkling N=1000 best of 20: {:.2} ms",
            t * 1e3
        );
        return;
    }
    println!("label\tprepare_ms\tra_ms\tsocp_ms(asm+setup+solve)\titers\trows\tcones\tT_ra\tT_socp\tobjective\tprograms");
    for (label, cons) in [("plain", &plain), ("wrinkling", &full)] {
        let (tp, prob) = best_of(10, || {
            PreparedProblem::new(path, Some(d), cons, &grid, &settings).expect("valid")
        });
        let (tr, ra) = best_of(10, || prob.solve_with(Solver::Ra));
        let (ts, (socp, st)) = best_of(5, || prob.solve_socp_with_stats());
        println!(
            "{label}\t{:.3}\t{:.3}\t{:.2} ({:.2}+{:.2}+{:.2})\t{}\t{}\t{}\t{:.9}\t{:.9}\t{:?}\t{}",
            tp * 1e3,
            tr * 1e3,
            ts * 1e3,
            st.assembly * 1e3,
            st.setup * 1e3,
            st.solve * 1e3,
            st.iterations,
            st.rows,
            st.cones,
            ra.duration,
            socp.duration,
            st.objective,
            st.programs
        );
    }
}
