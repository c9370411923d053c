//! `popup bench`: figures of the main computations on this machine (median
//! wall time of repeated runs; the time scaling split into preparing the
//! problem and solving it). Run it in release: `cargo run --release -- bench`.
//! The criterion benches in `planner/benches` and `verifier/benches` measure the
//! same kernels with statistics.

use anyhow::Result;
use clap::Args;
use popup_planner::bench_cases::{self, SpaceArmCase};
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{
    uniform_grid, Constraint, PathDynamics, PreparedProblem, Solver, TimeScalingSettings,
};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// Print timing figures.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Repetitions per figure (the median is printed).
    #[arg(long, default_value_t = 7)]
    pub repeat: usize,
    /// Also plan the debris capture and time one `popup verify` of it (about a minute).
    #[arg(long)]
    pub verify: bool,
    /// Also run N samples of the scene's default campaign (`popup campaign`'s
    /// defaults, seed 1) and print samples per minute (N = 100: about a minute).
    #[arg(long, value_name = "N")]
    pub campaign: Option<usize>,
    /// Also time TOPP-RA (the `toppra` Python package) on the 7-DOF path,
    /// in blocks of runs taken in turn with `ra`'s, with this interpreter (one that has
    /// toppra: `python3 -m venv V && V/bin/pip install toppra==0.6.10`).
    #[arg(long, value_name = "PYTHON")]
    pub toppra: Option<std::path::PathBuf>,
    /// Scene for `--verify` and `--campaign`.
    #[arg(long, default_value = "scenes/debris_capture.toml")]
    pub scene: std::path::PathBuf,
}

/// The median of `v` (the upper one of an even count).
pub(super) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall times (ms) of one time scaling: preparing the problem (path
/// and dynamics at the grid points, the stages' rows), solving it, and both
/// together, with the duration (s; NaN unless optimal) and, for `auto`, the
/// solver that answered.
struct Timing {
    prepare: f64,
    solve: f64,
    total: f64,
    duration: f64,
    used: Option<Solver>,
}

/// Time scalings run before the `repeat` timed ones of [`time_scaling`]:
/// at least this many, and for at least [`WARMUP_TIME`].
const WARMUP: usize = 3;

/// After seconds on one thread, the parallel sections of the next dozen
/// runs ran at one thread's speed on this 2-vCPU VM (the other vCPU,
/// halted, woke late): the space arm's preparation read 1.26 ms instead of
/// 0.72 in the three warm-up runs and the nine timed ones right after the
/// 7-DOF tables, in three runs of three; with 100 ms of warm-up, 0.69–0.70.
const WARMUP_TIME: std::time::Duration = std::time::Duration::from_millis(100);

/// [`Timing`] of `repeat` time scalings of `path` on `grid` with `solver`
/// (after at least [`WARMUP`] that are not timed, for at least
/// [`WARMUP_TIME`]).
fn time_scaling(
    repeat: usize,
    path: &CubicSpline,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    grid: &[f64],
    solver: Solver,
) -> Timing {
    let settings = TimeScalingSettings {
        solver,
        ..Default::default()
    };
    let (mut prepare, mut solve, mut total) = (Vec::new(), Vec::new(), Vec::new());
    let (mut duration, mut used) = (f64::NAN, None);
    // Uncounted warm-up runs: the first runs after other work (or idle) are
    // slow on their own (caches, threads asleep), whatever the code.
    let start = Instant::now();
    let mut runs = 0;
    while runs < WARMUP || start.elapsed() < WARMUP_TIME {
        if let Ok(p) = PreparedProblem::new(path, dynamics, constraints, grid, &settings) {
            std::hint::black_box(p.solve());
        }
        runs += 1;
    }
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let problem = PreparedProblem::new(path, dynamics, constraints, grid, &settings);
        let t1 = Instant::now();
        let out = problem.map(|p| p.solve());
        let t2 = Instant::now();
        (duration, used) = out.map_or((f64::NAN, None), |o| (o.duration, o.solver_used));
        prepare.push((t1 - t0).as_secs_f64() * 1e3);
        solve.push((t2 - t1).as_secs_f64() * 1e3);
        total.push((t2 - t0).as_secs_f64() * 1e3);
    }
    Timing {
        prepare: median(prepare),
        solve: median(solve),
        total: median(total),
        duration,
        used,
    }
}

/// Header of the time-scaling tables after a first column `first` of width
/// `width`.
fn header(first: &str, width: usize) {
    outln!(
        "  {first:<width$}  {:>26}  {:>26}  {:>26}  {:>16}  {:>16}  {:>9}",
        "ra [ms] = prep + solve",
        "socp [ms] = prep + solve",
        "auto [ms] = prep + solve",
        "ra duration [s]",
        "socp duration [s]",
        "auto used"
    );
}

/// A row of the time-scaling tables (auto's duration is the one of the
/// solver it used).
fn row(first: &str, width: usize, ra: &Timing, socp: &Timing, auto: &Timing) {
    let cell = |t: &Timing| format!("{:.3} = {:.3} + {:.3}", t.total, t.prepare, t.solve);
    let used = match auto.used {
        Some(Solver::Socp) => "socp",
        Some(Solver::Ra) => "ra",
        _ => "-",
    };
    outln!(
        "  {first:<width$}  {:>26}  {:>26}  {:>26}  {:>16.12}  {:>16.12}  {used:>9}",
        cell(ra),
        cell(socp),
        cell(auto),
        ra.duration,
        socp.duration
    );
}

pub fn run(args: &BenchArgs) -> Result<ExitCode> {
    let path = bench_cases::bench_path()?;
    // Started first, so that an interpreter without toppra is an error
    // before any figure.
    let mut peer = args
        .toppra
        .as_deref()
        .map(super::bench_toppra::Peer::start)
        .transpose()?;
    outln!(
        "popup bench: median of {} runs (build: {})",
        args.repeat,
        if cfg!(debug_assertions) {
            "DEBUG — use --release"
        } else {
            "release"
        }
    );
    outln!();
    outln!("time scaling, 7-DOF path, joint velocity + acceleration limits");
    header("N", 6);
    let kin = bench_cases::bench_kinematic_limits();
    for n in [100, 500, 1000, 2000] {
        let grid = uniform_grid(0.0, 1.0, n);
        let ra = time_scaling(args.repeat, &path, None, &kin, &grid, Solver::Ra);
        let socp = time_scaling(args.repeat, &path, None, &kin, &grid, Solver::Socp);
        let auto = time_scaling(args.repeat, &path, None, &kin, &grid, Solver::Auto);
        row(&n.to_string(), 6, &ra, &socp, &auto);
    }
    if let Some(mut peer) = peer.take() {
        super::bench_toppra::toppra_figures(&mut peer, args.repeat)?;
        // Ended here: nothing of it runs beside the figures below.
    }

    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/popup_space7.urdf");
    let SpaceArmCase {
        dynamics,
        plain,
        wrinkling: full,
        ..
    } = bench_cases::space_arm(&urdf)?;
    outln!();
    outln!("time scaling, space arm with 1000 kg, N = 1000: cost of the wrinkling cones");
    header("constraints", 30);
    let grid = uniform_grid(0.0, 1.0, 1000);
    let dyn_ref: &dyn PathDynamics = &dynamics;
    for (label, cons) in [
        ("joint v, a, torque", &plain),
        ("joint v, a, torque + wrinkling", &full),
    ] {
        let ra = time_scaling(args.repeat, &path, Some(dyn_ref), cons, &grid, Solver::Ra);
        let socp = time_scaling(args.repeat, &path, Some(dyn_ref), cons, &grid, Solver::Socp);
        let auto = time_scaling(args.repeat, &path, Some(dyn_ref), cons, &grid, Solver::Auto);
        row(label, 30, &ra, &socp, &auto);
    }
    if args.verify {
        super::bench_verify::verify_figures(&args.scene)?;
    }
    if let Some(n) = args.campaign {
        super::bench_campaign::campaign_figures(&args.scene, n)?;
    }
    Ok(ExitCode::SUCCESS)
}
