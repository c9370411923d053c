//! `popup export PLAN`: the joint trajectory the prototype uploads, at a fixed
//! rate, as CSV, JSON or a ROS 2 `trajectory_msgs/msg/JointTrajectory` (YAML,
//! also wrapped as a `FollowJointTrajectory` goal), at the joints or at the
//! motors (through the gear ratio): positions, velocities, accelerations and
//! efforts. Only a verified plan is exported ([`super::export_gate`]): a PASS
//! report of exactly the plan's bytes for the nominal run and every defect
//! set its scene requires; `--unverified` exports anyway, stamped UNVERIFIED.
//! Every export carries the plan's and the reports' SHA-256.

use anyhow::{bail, Context, Result};
use clap::Args;
use popup_model::planfile::hash::sha256_hex;
use popup_model::planfile::{HashedFile, Integrity, PlanFile};
use popup_model::robot::load_robot;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::export_format::{self, Export};
use crate::fsutil::write_output;
use popup_model::planfile::resample::resample;

/// Export a plan's joint trajectory for upload.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The plan file (`plan.json` of `popup plan` or `popup retime -o`).
    pub plan: PathBuf,
    /// Output rate, Hz (cubic Hermite interpolation of the plan's q and q̇).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// File format [default: from the extension of -o (`.csv`, `.json`), else csv].
    #[arg(long, value_enum)]
    pub format: Option<ExportFormat>,
    /// Angle unit of positions and velocities.
    #[arg(long, value_enum, default_value_t = AngleUnit::Rad)]
    pub units: AngleUnit,
    /// Motor-side values: joint values times each joint's gear ratio (sidecar).
    #[arg(long)]
    pub motor: bool,
    /// Output file [default: `trajectory_<rate>hz.<csv|json|yaml>` beside the
    /// plan]; its extension must be the format's (`.csv`, `.json`, `.yaml`);
    /// `-` writes to standard output (the format from --format, else CSV).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// `report.json` files of `popup verify` that verified this plan
    /// [default: `verify/report.json` and `verify/*/report.json` beside it].
    #[arg(long = "report", value_name = "FILE", num_args = 1..)]
    pub reports: Vec<PathBuf>,
    /// The topic of the MCAP channel (`--format mcap`).
    #[arg(long, default_value = "/popup/joint_trajectory")]
    pub topic: String,
    /// Export a plan without the PASS reports its scene requires; the output
    /// is stamped UNVERIFIED (never upload it to hardware).
    #[arg(long)]
    pub unverified: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// `t`, positions, velocities, accelerations, efforts: one row per time
    /// step, header with units, `#` lines with the plan's and reports' hashes.
    Csv,
    /// `{ joint_names, units, rate, t, positions, velocities, accelerations,
    /// efforts, verification }`.
    Json,
    /// A ROS 2 `trajectory_msgs/msg/JointTrajectory` in YAML, as
    /// `ros2 topic pub TOPIC trajectory_msgs/msg/JointTrajectory "$(cat FILE)"`
    /// takes it (SI units, joint side).
    #[value(name = "ros2-yaml")]
    Ros2Yaml,
    /// The same trajectory as a `control_msgs/action/FollowJointTrajectory`
    /// goal (`trajectory:` …) for `ros2 action send_goal`.
    #[value(name = "ros2-goal-yaml")]
    Ros2GoalYaml,
    /// The JointTrajectory CDR-encoded in an MCAP file (profile `ros2`), one
    /// message on `--topic`.
    Mcap,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AngleUnit {
    Rad,
    Deg,
}

impl ExportFormat {
    fn extension(self) -> &'static str {
        match self {
            ExportFormat::Csv => "csv",
            ExportFormat::Json => "json",
            ExportFormat::Ros2Yaml | ExportFormat::Ros2GoalYaml => "yaml",
            ExportFormat::Mcap => "mcap",
        }
    }

    fn name(self) -> &'static str {
        match self {
            ExportFormat::Csv => "csv",
            ExportFormat::Json => "json",
            ExportFormat::Ros2Yaml => "ros2-yaml",
            ExportFormat::Ros2GoalYaml => "ros2-goal-yaml",
            ExportFormat::Mcap => "mcap",
        }
    }

    /// The format an extension implies (`.yaml`: the message itself).
    fn of_extension(ext: &str) -> Option<Self> {
        [
            ExportFormat::Csv,
            ExportFormat::Json,
            ExportFormat::Ros2Yaml,
            ExportFormat::Mcap,
        ]
        .into_iter()
        .find(|f| f.extension().eq_ignore_ascii_case(ext))
    }

    fn is_ros(self) -> bool {
        matches!(
            self,
            ExportFormat::Ros2Yaml | ExportFormat::Ros2GoalYaml | ExportFormat::Mcap
        )
    }
}

/// The format and the output file: `--format`, else the extension of `-o`,
/// else CSV; an `-o` whose extension is not the format's is an error.
fn format_and_output(args: &ExportArgs) -> Result<(ExportFormat, PathBuf)> {
    let Some(out) = &args.output else {
        let format = args.format.unwrap_or(ExportFormat::Csv);
        let name = format!("trajectory_{}hz.{}", args.rate, format.extension());
        return Ok((format, args.plan.with_file_name(name)));
    };
    if out == Path::new("-") {
        crate::fsutil::stdio::reserve();
    }
    crate::fsutil::atomic::check_writable(out)?;
    if crate::fsutil::atomic::is_stream(out) {
        // `-`, /dev/stdout, a FIFO: no extension to go by.
        return Ok((args.format.unwrap_or(ExportFormat::Csv), out.clone()));
    }
    let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("");
    let from_ext = ExportFormat::of_extension(ext);
    let format = match (args.format, from_ext) {
        (Some(f), Some(_)) if f.extension().eq_ignore_ascii_case(ext) => f,
        (None, Some(e)) => e,
        (f, _) => {
            let found = if ext.is_empty() {
                "no extension".to_string()
            } else {
                format!("the extension `.{ext}`")
            };
            match f {
                Some(f) => bail!(
                    "-o {}: {found}, expected `.{}` for --format {} (the formats' extensions: `.csv`, `.json`, `.yaml`, `.mcap`)",
                    out.display(),
                    f.extension(),
                    f.name()
                ),
                None => bail!(
                    "-o {}: {found}, expected `.csv`, `.json`, `.yaml` or `.mcap` (the export formats)",
                    out.display()
                ),
            }
        }
    };
    if same_file(out, &args.plan) {
        bail!(
            "-o {}: that is the plan being exported; choose another output file",
            out.display()
        );
    }
    Ok((format, out.clone()))
}

/// Whether `a` and `b` name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// An input file of `plan` read for the export: refused if it is not the
/// file the plan was made from (`key`: the plan's key, e.g. `inputs.sidecar`).
fn check_input(plan_file: &Path, key: &str, input: &HashedFile) -> Result<PathBuf> {
    let path = PlanFile::resolve(plan_file, input);
    let bytes = std::fs::read(&path).with_context(|| {
        format!(
            "{}: cannot read `{key}` of {}",
            path.display(),
            plan_file.display()
        )
    })?;
    let found = sha256_hex(&bytes);
    if found != input.sha256 {
        bail!(
            "{}: changed since the plan was made: {} records `{key}.sha256` = {}, the file now hashes to {}; re-plan, or restore the file",
            path.display(),
            plan_file.display(),
            input.sha256,
            found
        );
    }
    Ok(path)
}

/// The most rows an export writes.
const MAX_ROWS: f64 = 1e7;

pub fn run(args: &ExportArgs) -> Result<ExitCode> {
    if !args.rate.is_finite() || args.rate <= 0.0 || args.rate > 1e6 {
        bail!(
            "--rate must be a frequency > 0 and <= 1e6 Hz, got {}",
            args.rate
        );
    }
    let (format, out) = format_and_output(args)?;
    let (plan, integrity) = PlanFile::load_checked(&args.plan)?;
    if integrity == Integrity::Unstamped {
        errln!("{}", super::verify::unstamped_warning("export", &args.plan));
    }
    if plan.samples.is_empty() {
        bail!("{}: the plan has no samples", args.plan.display());
    }
    let n = plan.joint_names.len();
    let mut scale = vec![1.0; n];
    let mut effort_scale = vec![1.0; n];
    if args.motor {
        // The gear ratios come from the sidecar: it must be the plan's.
        let urdf = check_input(&args.plan, "inputs.urdf", &plan.inputs.urdf)?;
        if let Some(s) = &plan.inputs.sidecar {
            check_input(&args.plan, "inputs.sidecar", s)?;
        }
        let model = load_robot(&urdf)
            .with_context(|| format!("{}: robot of the plan", args.plan.display()))?;
        for (j, name) in plan.joint_names.iter().enumerate() {
            let idx = model.joint_index(name).with_context(|| {
                format!(
                    "{}: joint {name} not in {}",
                    args.plan.display(),
                    urdf.display()
                )
            })?;
            scale[j] = model.joints()[idx].actuator.gear_ratio;
            // The motor gives the joint torque through the gear (losses not modelled).
            effort_scale[j] = 1.0 / scale[j];
        }
    }
    if args.units == AngleUnit::Deg {
        scale
            .iter_mut()
            .for_each(|s| *s *= 180.0 / std::f64::consts::PI);
    }
    let last_t = plan.samples[plan.samples.len() - 1].t;
    if last_t * args.rate > MAX_ROWS {
        bail!(
            "--rate {} Hz: {:.3e} rows for the plan's {last_t} s, expected at most {MAX_ROWS:e}; choose a lower rate",
            args.rate,
            last_t * args.rate
        );
    }
    if format.is_ros() && (args.motor || args.units == AngleUnit::Deg) {
        bail!(
            "--format {}: a ROS 2 JointTrajectory is at the joints in SI units (rad, rad/s, N*m); drop --motor and --units deg",
            format.name()
        );
    }
    // The upload gate: a PASS report of exactly these bytes, for the nominal
    // run and every defect set the scene requires.
    let gate = super::export_gate::check(&args.plan, &plan, &args.reports)?;
    if !gate.passed() {
        let by = gate.required_by.as_ref().map_or(String::new(), |s| {
            format!(
                " (the nominal run and the defect sets of {} [verification])",
                s.display()
            )
        });
        let list = gate
            .missing
            .iter()
            .enumerate()
            .map(|(i, m)| format!(" ({}) {m}", i + 1))
            .collect::<Vec<_>>()
            .join(";");
        if !args.unverified {
            bail!(
                "{}: not verified{by}, so not exported:{list}. (--report FILE names reports kept elsewhere; --unverified exports anyway, stamped UNVERIFIED)",
                args.plan.display()
            );
        }
        errln!(
            "warning: {}: exporting UNVERIFIED (--unverified){by}:{list}",
            args.plan.display()
        );
    }
    let rows = resample(&plan.samples, args.rate);
    if let Some(r) = rows.iter().find(|r| {
        !r.t.is_finite()
            || r.q
                .iter()
                .chain(&r.qd)
                .chain(&r.qdd)
                .zip(scale.iter().chain(&scale).chain(&scale))
                .any(|(v, s)| !(v * s).is_finite())
            || r.tau
                .as_ref()
                .is_some_and(|t| t.iter().any(|v| !v.is_finite()))
    }) {
        bail!(
            "{}: the exported trajectory is not finite at t = {} s",
            args.plan.display(),
            r.t
        );
    }
    let unit = match args.units {
        AngleUnit::Rad => "rad",
        AngleUnit::Deg => "deg",
    };
    let side = if args.motor { "motor" } else { "joint" };
    // the deployment's and the withdrawal's steps, in time order (plan.json `deployment`)
    let events: Vec<_> = plan
        .deployment
        .iter()
        .flat_map(|d| d.deployment.events.iter().chain(&d.withdrawal.events))
        .cloned()
        .collect();
    let export = Export {
        plan_name: &plan.name,
        joint_names: &plan.joint_names,
        side,
        unit,
        rate: args.rate,
        rows: &rows,
        scale: &scale,
        effort_scale: &effort_scale,
        gate: &gate,
        events: &events,
    };
    let bytes = match format {
        ExportFormat::Csv => export_format::csv(&export).into_bytes(),
        ExportFormat::Json => export_format::json(&export)?,
        ExportFormat::Ros2Yaml => export_format::ros2_yaml(&export).into_bytes(),
        ExportFormat::Ros2GoalYaml => export_format::ros2_goal_yaml(&export).into_bytes(),
        ExportFormat::Mcap => super::export_mcap::mcap(&export, &args.topic),
    };
    write_output(&out, &bytes)?;
    let line = format!(
        "wrote {} ({} rows at {} Hz, {side} side, {unit}, {}; {})",
        out.display(),
        rows.len(),
        args.rate,
        format.name(),
        if gate.passed() {
            format!(
                "verified: {}",
                gate.accepted
                    .iter()
                    .map(|a| format!("{} PASS", a.set))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            "UNVERIFIED".to_string()
        }
    );
    // The data on standard output (`-o -`, `-o /dev/stdout`) stays clean.
    if crate::fsutil::atomic::is_stream(&out) {
        errln!("{line}");
    } else {
        outln!("{line}");
    }
    Ok(ExitCode::SUCCESS)
}
