//! `popup retime PATH.csv`: the time-optimal scaling of a joint path given as
//! waypoints, under joint limits and, with `--robot`, torque and wrinkling limits.

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use popup_api::retime::{retime_path, status_text, RetimeRequest};
use popup_api::ApiError;
use popup_model::bounds::MAX_GRAVITY;
use popup_planner::timescale::{CheckedScaling, Solver, Trajectory};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::size::FormulationArg;
use crate::fsutil::{escaped, write_output};
use crate::progress::{Stage, StageObserver};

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
    /// Time-scaling solver: auto (reachability analysis, and the convex
    /// program only where reachability's duration is more than 1e-6 relative
    /// above the lower bound on every feasible duration, or with
    /// pseudo-jerk), the convex program, or reachability analysis [default:
    /// auto, falling back to ra (with a warning) where the convex program
    /// fails, stops at reduced accuracy or fails the post-check].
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
    Auto,
    Socp,
    Ra,
}

impl From<SolverArg> for Solver {
    fn from(s: SolverArg) -> Self {
        match s {
            SolverArg::Socp => Solver::Socp,
            SolverArg::Ra => Solver::Ra,
            SolverArg::Auto => Solver::Auto,
        }
    }
}

impl RetimeArgs {
    /// The library's request for these flags (`plan_path`: where a plan file goes).
    fn request(&self, plan_path: Option<PathBuf>) -> Result<RetimeRequest> {
        if self.gravity.len() != 3 {
            bail!(
                "--gravity {:?}: expected three numbers x,y,z in m/s², each within ±{MAX_GRAVITY:e}",
                self.gravity
            );
        }
        Ok(RetimeRequest {
            path: self.path.clone(),
            robot: self.robot.clone(),
            vmax: self.vmax.clone(),
            amax: self.amax.clone(),
            ee_frame: self.ee_frame.clone(),
            pressure: self.pressure,
            formulation: self.formulation.into(),
            safety_factor: self.safety_factor,
            payload: self.payload,
            gravity: [self.gravity[0], self.gravity[1], self.gravity[2]],
            grid: self.grid,
            solver: self.solver.map(Solver::from),
            rate: self.rate,
            start_speed: self.start_speed,
            end_speed: self.end_speed,
            plan_path,
            flex_check: !self.no_flex_check,
        })
    }
}

/// A library error with its argument shown as the flag (`payload` → `--payload`).
fn flagged(e: ApiError) -> anyhow::Error {
    match e {
        ApiError::Argument {
            key,
            value,
            expected,
        } => {
            let flag = key.replace('_', "-").replace("/", "/--");
            if value == "(none)" {
                anyhow!("--{flag} is required without --robot ({expected})")
            } else {
                anyhow!("--{flag} {value}: expected {expected}")
            }
        }
        e => anyhow::Error::new(e),
    }
}

pub fn run(args: &RetimeArgs) -> Result<ExitCode> {
    args.request(None)?.settings().map_err(flagged)?;
    if let Some(o) = &args.output {
        if o == Path::new("-") {
            if args.json {
                bail!("-o - and --json both write to standard output: choose one");
            }
            crate::fsutil::stdio::reserve();
        }
        crate::fsutil::atomic::check_writable(o)?;
    }
    // With `-o FILE.json` and a robot: a plan file that `popup verify` reads,
    // checked in the flexible model first (popup_api::flex_check).
    let plan_out = args
        .output
        .as_ref()
        .filter(|o| args.robot.is_some() && o.extension().and_then(|e| e.to_str()) != Some("csv"))
        .cloned();
    let req = args.request(plan_out.clone())?;
    let obs = StageObserver {
        stage: Stage::default(),
        indent: "",
    };
    let shown = obs.stage.ticker("popup retime");
    let r = retime_path(&req, &obs).map_err(flagged)?;
    drop(shown);
    for n in &r.notes {
        errln!("popup retime: note: {}", escaped(n));
    }
    let robot = r.robot.as_ref();
    if let (Some(why), true) = (&r.infeasible, robot.is_some()) {
        bail!("{}: {why}", args.path.display());
    }
    report(
        args,
        &r.checked,
        &r.warnings,
        r.solve_time,
        r.checked.outcome.grid.len() - 1,
    )?;
    if let Some(why) = &r.infeasible {
        bail!("{}: {why}", args.path.display());
    }
    if let (Some(rr), false) = (robot, args.json) {
        for b in &rr.binding {
            outln!(
                "binds     {} at {} grid points, t = {:.3}…{:.3} s",
                b.constraint,
                b.points,
                b.t_first,
                b.t_last
            );
        }
        if let Some(m) = &rr.max_ratio {
            outln!(
                "moment    max ratio to M_w/SF {:.4} at {} (t = {:.3} s)",
                m.value,
                m.at,
                m.t
            );
        }
        if let Some(f) = r.plan.as_ref().and_then(|p| p.margins.flexible.as_ref()) {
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
    match (&r.plan, &plan_out) {
        (Some(plan), Some(_)) => {
            plan.validate(o)
                .context("refusing to write an invalid plan")?;
            write_output(o, plan.to_json().as_bytes())?;
            outln!("wrote     {}", escaped(&o.display().to_string()));
        }
        _ => write_trajectory(o, &r.joint_names, &r.checked, &r.warnings, r.sections())?,
    }
    Ok(ExitCode::SUCCESS)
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
