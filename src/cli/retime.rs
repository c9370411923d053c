//! `popup retime PATH.csv`: the time-optimal scaling of a joint path given as
//! waypoints, under joint limits and, with `--robot`, torque and wrinkling limits.

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use nalgebra::Vector3;
use popup_model::beam::Formulation;
use popup_model::bounds::{
    MAX_GRAVITY, MAX_PAYLOAD_KG, MAX_PRESSURE_PA, MAX_RATE_LIMIT, MAX_SAFETY_FACTOR, MIN_RATE_LIMIT,
};
use popup_model::planfile::{
    hash, LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins, PlanPayload,
    PLAN_SCHEMA_VERSION,
};
use popup_model::robot::{load_robot, Payload};
use popup_planner::assemble::{retime, RetimeInput, RobotLimits};
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{
    time_scale_checked, uniform_grid, CheckedScaling, Constraint, JointAcceleration, JointVelocity,
    SamplingSettings, Solver, Status, TimeScalingSettings, Trajectory, MAX_GRID_INTERVALS,
};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use super::size::FormulationArg;
use crate::fsutil::{escaped, write_output};

/// Retime a joint path (CSV waypoints) time-optimally.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RetimeArgs {
    /// Waypoints: one row per waypoint, one column per joint (rad or m), an optional
    /// first column `s` (path parameter, increasing); an optional header row names the
    /// columns (a first column named `s` is the path parameter).
    pub path: PathBuf,
    /// Joint velocity limits, rad/s: one value for all joints or one per joint
    /// [default with --robot: the URDF's].
    #[arg(long, value_delimiter = ',')]
    pub vmax: Vec<f64>,
    /// Joint acceleration limits, rad/s²: one value or one per joint
    /// [default with --robot: the sidecar's; required for a joint without one].
    #[arg(long, value_delimiter = ',')]
    pub amax: Vec<f64>,
    /// The EE frame of --robot (a URDF link or sidecar frame): where the payload sits
    /// [default: `ee`, else the tip of the robot's chain].
    #[arg(long, requires = "robot")]
    pub ee_frame: Option<String>,
    /// Robot (URDF; its sidecar .toml beside it): adds rated-torque and wrinkling limits.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Pressure of every inflatable link, Pa [default: the sidecar's nominal pressures].
    #[arg(long)]
    pub pressure: Option<f64>,
    /// Wrinkling formulation.
    #[arg(long, value_enum, default_value_t = FormulationArg::Wielgosz)]
    pub formulation: FormulationArg,
    /// Safety factor on the wrinkling moment (≥ 1).
    #[arg(long, default_value_t = 1.0)]
    pub safety_factor: f64,
    /// Payload mass at the EE frame (--ee-frame), kg (with --robot).
    #[arg(long)]
    pub payload: Option<f64>,
    /// Gravity in the robot base frame, m/s², as x,y,z (with --robot).
    #[arg(long, value_delimiter = ',', default_value = "0,0,0")]
    pub gravity: Vec<f64>,
    /// Number of uniform grid intervals on s ∈ [0, 1].
    #[arg(long, default_value_t = 1000)]
    pub grid: usize,
    /// Time-scaling solver: the convex program or reachability analysis
    /// [default: socp, falling back to ra (with a warning) where the convex
    /// program fails, stops at reduced accuracy or fails the post-check].
    #[arg(long, value_enum)]
    pub solver: Option<SolverArg>,
    /// Sample rate of the output trajectory, Hz.
    #[arg(long, default_value_t = 1000.0)]
    pub rate: f64,
    /// ṡ at s = 0 (1/s); rest by default.
    #[arg(long, default_value_t = 0.0)]
    pub start_speed: f64,
    /// ṡ at s = 1 (1/s); rest by default.
    #[arg(long, default_value_t = 0.0)]
    pub end_speed: f64,
    /// Write the sampled trajectory: `.json` (with --robot a plan file that
    /// `popup verify` reads) or `.csv` (one row per sample); `-` writes the
    /// JSON to standard output (the messages then go to standard error).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print status, duration, solve_time and grid as JSON.
    #[arg(long)]
    pub json: bool,
    /// With `-o FILE.json`: skip the flexible check (the plan is not verified
    /// and may fail `popup verify`; its file has no `margins.flexible`).
    #[arg(long)]
    pub no_flex_check: bool,
}

/// The solvers as a command-line value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverArg {
    Socp,
    Ra,
}

impl From<SolverArg> for Solver {
    fn from(s: SolverArg) -> Self {
        match s {
            SolverArg::Socp => Solver::Socp,
            SolverArg::Ra => Solver::Ra,
        }
    }
}

pub use popup_model::waypoints::{read_waypoints, Waypoints};

/// The spline through waypoints, with s mapped onto [0, 1].
pub fn spline(w: &Waypoints) -> Result<CubicSpline> {
    CubicSpline::through_waypoints(w).map_err(|e| anyhow!("joint path: {e}"))
}

fn per_joint(flag: &str, values: &[f64], n: usize, default: Option<Vec<f64>>) -> Result<Vec<f64>> {
    let v = match values.len() {
        0 => default.ok_or_else(|| {
            anyhow!("--{flag} is required without --robot (one value or {n} comma-separated)")
        })?,
        1 => vec![values[0]; n],
        k if k == n => values.to_vec(),
        k => bail!("--{flag} has {k} values, expected 1 or {n} (one per joint)"),
    };
    if let Some(bad) = v
        .iter()
        .find(|x| !(MIN_RATE_LIMIT..=MAX_RATE_LIMIT).contains(*x))
    {
        bail!(
            "--{flag} {bad}: expected values in [{MIN_RATE_LIMIT:e}, {MAX_RATE_LIMIT:e}] (a slower limit only makes plans of 1e9 s and more)"
        );
    }
    Ok(v)
}

fn settings(args: &RetimeArgs) -> Result<(TimeScalingSettings, SamplingSettings)> {
    let ts = TimeScalingSettings {
        solver: args.solver.unwrap_or(SolverArg::Socp).into(),
        sd_start: args.start_speed,
        sd_end: args.end_speed,
        ..Default::default()
    };
    for (flag, v) in [
        ("--start-speed", args.start_speed),
        ("--end-speed", args.end_speed),
    ] {
        if !(0.0..=popup_planner::timescale::MAX_END_SPEED).contains(&v) {
            bail!("{flag} {v}: expected a path speed in [0, 1e4] 1/s");
        }
    }
    ts.validate()
        .map_err(|e| anyhow!("--start-speed/--end-speed: {e}"))?;
    let sampling = SamplingSettings {
        rate_hz: args.rate,
        ..Default::default()
    };
    if !(args.rate > 0.0 && args.rate <= popup_planner::timescale::MAX_RATE_HZ) {
        bail!(
            "--rate {}: expected a sample rate in (0, 1e6] Hz",
            args.rate
        );
    }
    sampling.validate().map_err(|e| anyhow!("--rate: {e}"))?;
    if !(2..=MAX_GRID_INTERVALS).contains(&args.grid) {
        bail!(
            "--grid {}: expected a number of intervals in [2, {MAX_GRID_INTERVALS}]",
            args.grid
        );
    }
    Ok((ts, sampling))
}

fn status_text(status: &Status) -> String {
    match status {
        Status::Optimal => "optimal".into(),
        Status::Infeasible {
            stage,
            s,
            constraint,
            detail,
        } => {
            format!("infeasible at stage {stage} (s = {s:.4}): {constraint}: {detail}")
        }
        Status::SolverFailure { clarabel_status } => format!("solver failure: {clarabel_status}"),
    }
}

pub fn run(args: &RetimeArgs) -> Result<ExitCode> {
    let (ts, sampling) = settings(args)?;
    if let Some(o) = &args.output {
        if o == Path::new("-") {
            if args.json {
                bail!("-o - and --json both write to standard output: choose one");
            }
            crate::fsutil::stdio::reserve();
        }
        crate::fsutil::atomic::check_writable(o)?;
    }
    match &args.robot {
        Some(robot) => run_robot(args, robot, ts, sampling),
        None => run_joint_limits(args, ts, sampling),
    }
}

fn report(
    args: &RetimeArgs,
    checked: &CheckedScaling,
    warnings: &[String],
    solve_time: f64,
    grid: usize,
) -> Result<()> {
    let out = &checked.outcome;
    for w in warnings {
        errln!("warning: {}", escaped(w));
    }
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "status": checked.status_name(),
                "detail": status_text(&out.status),
                "duration": out.duration,
                "solve_time": solve_time,
                "grid": grid,
                "warnings": warnings,
            }))?
        );
    } else {
        let status = match checked.status_name() {
            "optimal" | "infeasible" | "solver_failure" => status_text(&out.status),
            other => other.replace('_', " "),
        };
        outln!("status    {status}");
        if out.is_optimal() {
            outln!("duration  {:.6} s", out.duration);
        }
        outln!(
            "grid      {grid} intervals; time scaling {:.2} ms",
            solve_time * 1e3
        );
    }
    Ok(())
}

/// The warnings of a time scaling, and a solver fallback's, for the user.
fn warnings_of(checked: &CheckedScaling, fallback: Option<&str>) -> Vec<String> {
    fallback
        .map(str::to_string)
        .into_iter()
        .chain(checked.outcome.warnings.iter().cloned())
        .collect()
}

/// Whether a convex-program result calls for reachability instead: the
/// solver failed (InsufficientProgress, NumericalError, …), stopped at
/// reduced accuracy, or its trajectory fails the post-check.
pub(crate) fn needs_fallback(c: &CheckedScaling) -> bool {
    matches!(
        c.status_name(),
        "solver_failure" | "almost_solved" | "post_check_failed"
    )
}

/// Whether the reachability result `ra` replaces the convex one `socp`.
pub(crate) fn take_fallback(socp: &CheckedScaling, ra: &CheckedScaling) -> bool {
    ra.status_name() == "optimal" || socp.status_name() == "solver_failure"
}

/// The warning of a fallback from the convex program to reachability.
pub(crate) fn fallback_warning(socp: &CheckedScaling) -> String {
    let why = match &socp.outcome.status {
        Status::SolverFailure { clarabel_status } => format!("failed ({clarabel_status})"),
        _ => format!("ended {}", socp.status_name()),
    };
    format!(
        "the convex solver (socp) {why}; reachability (--solver ra, the same constraints) was used"
    )
}

fn run_joint_limits(
    args: &RetimeArgs,
    ts: TimeScalingSettings,
    sampling: SamplingSettings,
) -> Result<ExitCode> {
    let w = read_waypoints(&args.path, None)?;
    let n = w.q[0].len();
    let vmax = per_joint("vmax", &args.vmax, n, None)?;
    let amax = per_joint("amax", &args.amax, n, None)?;
    let path = spline(&w)?;
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vmax)),
        Box::new(JointAcceleration::new(amax)),
    ];
    let grid = uniform_grid(0.0, 1.0, args.grid);
    let t0 = Instant::now();
    let solve = |ts: &TimeScalingSettings| {
        time_scale_checked(&path, None, &cons, &grid, ts, &sampling).with_context(|| {
            format!(
                "{}: time scaling",
                escaped(&args.path.display().to_string())
            )
        })
    };
    let mut checked = solve(&ts)?;
    let mut fallback = None;
    if args.solver.is_none() && needs_fallback(&checked) {
        let ra = solve(&TimeScalingSettings {
            solver: Solver::Ra,
            ..ts.clone()
        })?;
        if take_fallback(&checked, &ra) {
            fallback = Some(fallback_warning(&checked));
            checked = ra;
        }
    }
    let solve_time = t0.elapsed().as_secs_f64();
    let warnings = warnings_of(&checked, fallback.as_deref());
    report(
        args,
        &checked,
        &warnings,
        solve_time,
        checked.outcome.grid.len() - 1,
    )?;
    if !checked.outcome.is_optimal() {
        bail!(
            "{}: {}",
            args.path.display(),
            status_text(&checked.outcome.status)
        );
    }
    if let Some(o) = &args.output {
        let names = w
            .names
            .unwrap_or_else(|| (1..=n).map(|i| format!("joint{i}")).collect());
        write_trajectory(o, &names, &checked, &warnings, None)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn run_robot(
    args: &RetimeArgs,
    robot: &Path,
    ts: TimeScalingSettings,
    sampling: SamplingSettings,
) -> Result<ExitCode> {
    let mut model =
        load_robot(robot).with_context(|| format!("cannot load robot {}", robot.display()))?;
    let n = model.nq();
    let w = read_waypoints(&args.path, Some(n))?;
    let (w, note) = w.in_joint_order(&args.path, &model.joint_names())?;
    if let Some(n) = note {
        errln!("popup retime: note: {}", escaped(&n));
    }
    w.check_robot(&args.path, &model)?;
    let path = spline(&w)?;
    if !(1.0..=MAX_SAFETY_FACTOR).contains(&args.safety_factor) {
        bail!(
            "--safety-factor {}: expected a factor in [1, {MAX_SAFETY_FACTOR:e}]",
            args.safety_factor
        );
    }
    if args.gravity.len() != 3
        || args
            .gravity
            .iter()
            .any(|g| g.is_nan() || g.abs() > MAX_GRAVITY)
    {
        bail!(
            "--gravity {:?}: expected three numbers x,y,z in m/s², each within ±{MAX_GRAVITY:e}",
            args.gravity
        );
    }
    let ee = popup_model::robot::ee_frame_or_default(&model, args.ee_frame.as_deref())
        .with_context(|| {
            format!(
                "{}: an EE frame (--ee-frame) is needed for the payload, EE and wrinkling loads",
                robot.display()
            )
        })?;
    let ee_name = model.frame(ee).name.clone();
    let ee_link = model.bodies()[model.frame(ee).body].name.clone();
    let payload = match args.payload {
        Some(m) => {
            if !(m > 0.0 && m <= MAX_PAYLOAD_KG) {
                bail!(
                    "--payload {m}: expected a mass in (0, {MAX_PAYLOAD_KG:e}] kg (see popup_model::bounds)"
                );
            }
            let p = Payload::point(m, model.frame(ee).placement.translation.vector);
            model.attach_payload(&ee_link, &p)?;
            Some(PlanPayload {
                link: ee_link,
                mass: m,
                com: p.com.into(),
                inertia: [0.0; 6],
            })
        }
        None => None,
    };
    let mut limits = RobotLimits::of_model(&model).with_nominal_wrinkling(
        &model,
        args.formulation.into(),
        args.safety_factor,
    );
    limits.joint_velocity = per_joint("vmax", &args.vmax, n, Some(limits.joint_velocity))?;
    let missing = limits.missing_accelerations(&model);
    if args.amax.is_empty() && !missing.is_empty() {
        bail!(
            "{}: joint(s) {missing:?} have no acceleration limit (a URDF gives none, and no sidecar max_acceleration is given for them); expected --amax (rad/s², one value or one per joint)",
            robot.display()
        );
    }
    limits.joint_acceleration = per_joint("amax", &args.amax, n, Some(limits.joint_acceleration))?;
    if let Some(p) = args.pressure {
        // At 0 Pa a tube has no wrinkling moment: no load is allowed at all.
        if !(popup_model::bounds::MIN_PRESSURE_PA..=MAX_PRESSURE_PA).contains(&p) {
            bail!(
                "--pressure {p}: expected a gauge pressure in [1, {MAX_PRESSURE_PA:e}] Pa (at 0 Pa the links carry no bending moment)"
            );
        }
        if let Some(w) = limits.wrinkling.as_mut() {
            w.pressures.iter_mut().for_each(|x| *x = p);
        }
    }
    let gravity = Vector3::new(args.gravity[0], args.gravity[1], args.gravity[2]);
    // With `-o FILE.json` the plan is verified in the flexible model at
    // `popup verify`'s defaults and retimed with tighter dynamic limits until
    // it passes (crate::flex_check), as `popup plan` does.
    let plan_out = args
        .output
        .as_ref()
        .filter(|o| o.extension().and_then(|e| e.to_str()) != Some("csv"));
    // A robot without inflatable links has no bending to check.
    let check = plan_out.is_some() && !args.no_flex_check && !model.inflatables().is_empty();
    if plan_out.is_some() && !args.no_flex_check && !check {
        errln!(
            "popup retime: note: {} has no inflatable links: no flexible check (`popup verify` still replays the plan)",
            model.name()
        );
    }
    let mut sigma = 1.0;
    let mut shaper: Option<popup_planner::assemble::Shaper> = None;
    let mut rounds: Vec<String> = Vec::new();
    let mut verifies = 0usize;
    let mut previous: Option<popup_verifier::report::Report> = None;
    let mut fallback: Option<String>;
    let stage = crate::progress::Stage::default();
    let shown = stage.ticker("popup retime");
    let (r, solve_time, plan) = loop {
        stage.set(format!(
            "time scaling, round {} (dynamic scale {sigma:.3})",
            verifies + 1
        ));
        let input = RetimeInput {
            model: &model,
            ee,
            gravity,
            limits: limits.scaled(sigma),
            grid_intervals: args.grid,
            settings: ts.clone(),
            sampling: sampling.clone(),
        };
        let t0 = Instant::now();
        let in_path = || {
            format!(
                "{}: time scaling",
                escaped(&args.path.display().to_string())
            )
        };
        let mut r = retime(&input, &path).with_context(in_path)?;
        let mut used = ts.clone();
        fallback = None;
        if args.solver.is_none() && needs_fallback(&r.checked) {
            // As `popup plan`: where the convex program fails numerically,
            // reachability (the same constraints, exact) answers; say so.
            let ra = RetimeInput {
                model: input.model,
                ee: input.ee,
                gravity: input.gravity,
                limits: input.limits.clone(),
                grid_intervals: input.grid_intervals,
                settings: TimeScalingSettings {
                    solver: Solver::Ra,
                    ..input.settings.clone()
                },
                sampling: input.sampling.clone(),
            };
            let alt = retime(&ra, &path).with_context(in_path)?;
            if take_fallback(&r.checked, &alt.checked) {
                fallback = Some(fallback_warning(&r.checked));
                r = alt;
                used.solver = Solver::Ra;
                if check {
                    rounds.push(format!(
                        "scale {sigma:.3}: the convex solver did not solve cleanly, reachability (ra) used"
                    ));
                }
            }
        }
        let solve_time = t0.elapsed().as_secs_f64();
        if let (Some(sh), true) = (&shaper, r.checked.outcome.is_optimal()) {
            r.shaped(&input, sh, sampling.rate_hz);
        }
        if !r.checked.outcome.is_optimal() {
            let advice = match &r.pressure_advice {
                Some(a) => format!(
                    "; feasible from {} (×{:.3} the pressure, duration {:.3} s)",
                    a.pressures
                        .iter()
                        .map(|(l, p)| format!("{l} at {p:.0} Pa"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    a.scale,
                    a.duration
                ),
                None => r
                    .pressure_note
                    .as_ref()
                    .map_or(String::new(), |n| format!("; {n}")),
            };
            bail!(
                "{}: {}{advice}{}",
                args.path.display(),
                status_text(&r.checked.outcome.status),
                if rounds.is_empty() {
                    String::new()
                } else {
                    format!(
                        " (after flexible-check rounds that scaled the dynamic limits to {sigma:.3}: {})",
                        rounds.join("; ")
                    )
                }
            );
        }
        let Some(o) = plan_out else {
            break (r, solve_time, None);
        };
        let dir = o
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let hashed = |f: &Path| {
            hash::hashed_file(dir, f).with_context(|| format!("cannot hash {}", f.display()))
        };
        let mut plan = PlanFile {
            schema_version: PLAN_SCHEMA_VERSION,
            generator: format!("popup {}", env!("CARGO_PKG_VERSION")),
            name: args
                .path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            inputs: PlanInputs {
                scene: None,
                urdf: hashed(robot)?,
                sidecar: match popup_model::robot::load::has_sidecar(robot) {
                    Some(s) => Some(hashed(&s)?),
                    None => None,
                },
                path: Some(hashed(&args.path)?),
            },
            robot: model.name().to_string(),
            joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(),
            conditions: PlanConditions {
                gravity: [gravity.x, gravity.y, gravity.z],
                base_xyz: [0.0; 3],
                base_rpy: [0.0; 3],
                payload: payload.clone(),
                pressures: model
                    .inflatables()
                    .iter()
                    .zip(
                        limits
                            .wrinkling
                            .as_ref()
                            .map(|w| w.pressures.clone())
                            .unwrap_or_default(),
                    )
                    .map(|(i, p)| LinkPressure {
                        link: model.bodies()[i.body].name.clone(),
                        pressure: p,
                    })
                    .collect(),
                formulation: Formulation::from(args.formulation).name().to_string(),
                safety_factor: args.safety_factor,
            },
            sections: r.sections.clone(),
            limits: serde_json::to_value(&limits)?,
            settings: match &fallback {
                Some(why) => json!({
                    "grid": args.grid,
                    "time_scaling": used,
                    "sampling": sampling,
                    "solver_fallback": { "requested": ts.solver, "used": used.solver, "reason": why },
                    "shaper": shaper,
                }),
                None => {
                    json!({ "grid": args.grid, "time_scaling": used, "sampling": sampling, "shaper": shaper })
                }
            },
            status: r.checked.status_name().into(),
            duration: r.checked.outcome.duration,
            thesis_law_duration: None,
            binding: r.binding.clone(),
            margins: PlanMargins {
                max_moment_ratio: r.max_ratio.clone(),
                min_clearance: None,
                camera: None,
                flexible: None,
                max_base_force_ratio: None,
                max_base_torque_ratio: None,
            },
            rate: args.rate,
            ee_frame: Some(ee_name.clone()),
            compensation: None,
            samples: r.samples.clone(),
        };
        if !check {
            break (r, solve_time, Some(plan));
        }
        let slot = stage.replay(format!(
            "flexible check, round {}: popup verify's default replay",
            verifies + 1
        ));
        let report = crate::flex_check::verify_default(o, &plan, Some(slot))
            .with_context(|| format!("{}: verifying the plan", args.path.display()))?;
        verifies += 1;
        let mut m = crate::flex_check::margin(&report, sigma, verifies);
        m.shaper = crate::flex_check::shaper_record(shaper.as_ref());
        let pass = report.verdict == "pass";
        rounds.push(crate::flex_check::round_line(
            sigma,
            plan.duration,
            &m,
            &report,
        ));
        errln!(
            "flexible check round {verifies}: {} ({:.1} s wall)",
            rounds[rounds.len() - 1],
            report.wall_time
        );
        plan.margins.flexible = Some(m);
        if pass {
            match crate::flex_check::next_shaper(&report, shaper.as_ref(), sampling.rate_hz) {
                Some(next) if verifies < crate::flex_check::MAX_ROUNDS => {
                    shaper = Some(next);
                    continue;
                }
                _ => break (r, solve_time, Some(plan)),
            }
        }
        if let Some(why) = crate::flex_check::futile(previous.as_ref(), &report) {
            bail!(
                "{}: no trajectory that the flexible model accepts, stopped after {} rounds of retime and verify: {why}; rounds: {}",
                args.path.display(),
                verifies,
                rounds.join("; ")
            );
        }
        if verifies >= crate::flex_check::MAX_ROUNDS {
            bail!(
                "{}: no trajectory that the flexible model accepts after {} rounds of retime and verify: {}",
                args.path.display(),
                verifies,
                rounds.join("; ")
            );
        }
        sigma = crate::flex_check::next_scale(sigma, &report);
        previous = Some(report);
    };
    drop(shown);
    let warnings = warnings_of(&r.checked, fallback.as_deref());
    report(
        args,
        &r.checked,
        &warnings,
        solve_time,
        r.checked.outcome.grid.len() - 1,
    )?;
    if !args.json {
        for b in &r.binding {
            outln!(
                "binds     {} at {} grid points, t = {:.3}…{:.3} s",
                b.constraint,
                b.points,
                b.t_first,
                b.t_last
            );
        }
        if let Some(m) = &r.max_ratio {
            outln!(
                "moment    max ratio to M_w/SF {:.4} at {} (t = {:.3} s)",
                m.value,
                m.at,
                m.t
            );
        }
    }
    if !args.json {
        if let Some(f) = plan.as_ref().and_then(|p| p.margins.flexible.as_ref()) {
            outln!(
                "flexible  popup verify (defaults) {}: max M/M_w {:.4} at {}; {} round(s), dynamic limits x{:.3}",
                f.verdict.to_uppercase(),
                f.max_moment_ratio,
                f.at,
                f.rounds,
                f.dynamic_scale
            );
            if let Some([a, tol]) = f.residual {
                outln!(
                    "residual  EE oscillation after the end {:.1} mm ({} the {:.1} mm tolerance){}",
                    a * 1e3,
                    if a <= tol { "within" } else { "ABOVE" },
                    tol * 1e3,
                    f.shaper.as_ref().map_or(String::new(), |(k, hz)| format!(
                        "; motion shaped ({} at {hz:.3} Hz)",
                        k.to_uppercase()
                    ))
                );
            }
        }
    }
    let Some(o) = &args.output else {
        return Ok(ExitCode::SUCCESS);
    };
    if o.extension().and_then(|e| e.to_str()) == Some("csv") {
        let names: Vec<String> = model.joint_names().iter().map(|s| s.to_string()).collect();
        return write_trajectory(o, &names, &r.checked, &warnings, Some(&r.sections))
            .map(|_| ExitCode::SUCCESS);
    }
    let Some(plan) = plan else {
        let names: Vec<String> = model.joint_names().iter().map(|s| s.to_string()).collect();
        return write_trajectory(o, &names, &r.checked, &warnings, Some(&r.sections))
            .map(|_| ExitCode::SUCCESS);
    };
    plan.validate(o)
        .context("refusing to write an invalid plan")?;
    write_output(o, plan.to_json().as_bytes())?;
    outln!("wrote     {}", escaped(&o.display().to_string()));
    Ok(ExitCode::SUCCESS)
}

/// A sampled trajectory as `.json` ({status, warnings, duration, rate,
/// joint_names, samples}) or `.csv` (t, q, qd, qdd, tau per joint, moment and
/// ratio per section).
fn write_trajectory(
    file: &Path,
    names: &[String],
    checked: &CheckedScaling,
    warnings: &[String],
    sections: Option<&[popup_model::planfile::PlanSection]>,
) -> Result<()> {
    let traj: &Trajectory = &checked.trajectory;
    let bytes = if file.extension().and_then(|e| e.to_str()) == Some("csv") {
        let mut out = String::from("t [s]");
        for (suffix, unit) in [("", "rad"), ("_vel", "rad/s"), ("_acc", "rad/s²")] {
            for n in names {
                out.push_str(&format!(",{n}{suffix} [{unit}]"));
            }
        }
        let with_tau = traj.samples.first().is_some_and(|s| s.tau.is_some());
        if with_tau {
            for n in names {
                out.push_str(&format!(",{n}_tau [N·m]"));
            }
        }
        for s in sections.unwrap_or_default() {
            out.push_str(&format!(",{}_moment [N·m],{}_ratio [-]", s.name, s.name));
        }
        out.push('\n');
        for s in &traj.samples {
            out.push_str(&format!("{}", s.t));
            for v in
                s.q.iter()
                    .chain(&s.qd)
                    .chain(&s.qdd)
                    .chain(s.tau.iter().flatten())
            {
                out.push_str(&format!(",{v}"));
            }
            for (m, r) in s.bending.iter().zip(&s.ratio) {
                out.push_str(&format!(",{m},{r}"));
            }
            out.push('\n');
        }
        out.into_bytes()
    } else {
        serde_json::to_vec_pretty(&json!({
            "status": checked.status_name(),
            "warnings": warnings,
            "duration": traj.duration,
            "rate": traj.rate_hz,
            "joint_names": names,
            "samples": traj.samples,
        }))?
    };
    write_output(file, &bytes)?;
    outln!("wrote     {}", escaped(&file.display().to_string()));
    Ok(())
}
