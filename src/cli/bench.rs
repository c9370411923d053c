//! `popup bench`: figures of the main computations on this machine (median
//! wall time of repeated runs). Run it in release: `cargo run --release -- bench`.
//! The criterion benches in `planner/benches` and `verifier/benches` measure the
//! same kernels with statistics.

use anyhow::{Context, Result};
use clap::Args;
use nalgebra::{DVector, Vector3};
use popup_model::beam::Formulation;
use popup_model::robot::{load_robot, Payload};
use popup_planner::assemble::{constraints, section_limits, RobotLimits};
use popup_planner::robot::RobotDynamics;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{
    time_scale, uniform_grid, Constraint, JointAcceleration, JointVelocity, PathDynamics, Solver,
    TimeScalingSettings,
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
    /// Scene for `--verify`.
    #[arg(long, default_value = "scenes/debris_capture.toml")]
    pub scene: std::path::PathBuf,
}

fn median_ms(repeat: usize, mut f: impl FnMut() -> f64) -> (f64, f64) {
    let mut times = Vec::with_capacity(repeat);
    let mut value = f64::NAN;
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        value = f();
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], value)
}

fn deg(v: &[f64]) -> DVector<f64> {
    DVector::from_iterator(v.len(), v.iter().map(|d| d.to_radians()))
}

/// The 7-DOF bench path: a not-a-knot spline through 5 fixed waypoints.
pub fn bench_path() -> Result<CubicSpline> {
    CubicSpline::not_a_knot_uniform(&[
        deg(&[0.0, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0]),
        deg(&[15.0, 40.0, -10.0, 50.0, 20.0, 20.0, 10.0]),
        deg(&[30.0, 35.0, 10.0, 70.0, -10.0, 35.0, 20.0]),
        deg(&[20.0, 50.0, 20.0, 40.0, 10.0, 25.0, -10.0]),
        deg(&[40.0, 45.0, 5.0, 55.0, 30.0, 30.0, 0.0]),
    ])
    .context("bench path")
}

pub fn run(args: &BenchArgs) -> Result<ExitCode> {
    let path = bench_path()?;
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
    outln!(
        "  {:>6}  {:>10}  {:>10}  {:>12}",
        "N",
        "ra [ms]",
        "socp [ms]",
        "duration [s]"
    );
    let kin: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![0.5; 7])),
        Box::new(JointAcceleration::new(vec![1.0; 7])),
    ];
    for n in [100, 500, 1000, 2000] {
        let grid = uniform_grid(0.0, 1.0, n);
        let solve = |solver: Solver| {
            let s = TimeScalingSettings {
                solver,
                ..Default::default()
            };
            time_scale(&path, None, &kin, &grid, &s)
                .map(|o| o.duration)
                .unwrap_or(f64::NAN)
        };
        let (ra, d) = median_ms(args.repeat, || solve(Solver::Ra));
        let (socp, _) = median_ms(args.repeat, || solve(Solver::Socp));
        outln!("  {n:>6}  {ra:>10.3}  {socp:>10.2}  {d:>12.4}");
    }

    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/popup_space7.urdf");
    let mut model = load_robot(&urdf).with_context(|| format!("cannot load {}", urdf.display()))?;
    model.attach_payload(
        "gripper_link",
        &Payload::point(1000.0, Vector3::new(0.0, 0.0, 0.25)),
    )?;
    let ee = model.require_frame("ee")?;
    let dynamics = RobotDynamics::new(&model, ee, Vector3::zeros());
    let limits =
        RobotLimits::of_model(&model).with_nominal_wrinkling(&model, Formulation::Wielgosz, 1.0);
    let sections = section_limits(&model, limits.wrinkling.as_ref())?;
    let full = constraints(&model, &limits, &sections);
    let mut no_cones = limits.clone();
    no_cones.wrinkling = None;
    let plain = constraints(&model, &no_cones, &[]);
    outln!();
    outln!("time scaling, space arm with 1000 kg, N = 1000: cost of the wrinkling cones");
    outln!(
        "  {:<34}  {:>10}  {:>10}  {:>12}",
        "constraints",
        "ra [ms]",
        "socp [ms]",
        "duration [s]"
    );
    let grid = uniform_grid(0.0, 1.0, 1000);
    let dyn_ref: &dyn PathDynamics = &dynamics;
    for (label, cons) in [
        ("joint v, a, torque", &plain),
        ("joint v, a, torque + wrinkling", &full),
    ] {
        let solve = |solver: Solver| {
            let s = TimeScalingSettings {
                solver,
                ..Default::default()
            };
            time_scale(&path, Some(dyn_ref), cons, &grid, &s)
                .map(|o| o.duration)
                .unwrap_or(f64::NAN)
        };
        let (ra, d) = median_ms(args.repeat, || solve(Solver::Ra));
        let (socp, _) = median_ms(args.repeat, || solve(Solver::Socp));
        outln!("  {label:<34}  {ra:>10.2}  {socp:>10.2}  {d:>12.3}");
    }
    if args.verify {
        super::bench_verify::verify_figures(&args.scene)?;
    }
    Ok(ExitCode::SUCCESS)
}
