//! `popup export PLAN`: the joint trajectory the prototype uploads, at a fixed
//! rate, as CSV or JSON, at the joints or at the motors (through the gear ratio).

use anyhow::{bail, Context, Result};
use clap::Args;
use popup_model::planfile::hash::sha256_hex;
use popup_model::planfile::{HashedFile, Integrity, PlanFile, PlanSample};
use popup_model::robot::load_robot;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::fsutil::write_output;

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
    /// Output file [default: `trajectory_<rate>hz.<csv|json>` beside the plan];
    /// its extension must be the format's (`.csv` or `.json`); `-` writes to
    /// standard output (the format from --format, else CSV).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// `t` then positions then velocities, one row per time step, header with units.
    Csv,
    /// `{ joint_names, units, rate, t: [...], positions: [[...]], velocities: [[...]] }`.
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AngleUnit {
    Rad,
    Deg,
}

/// Cubic Hermite interpolation of (q, q̇) between two samples at time `t`.
fn hermite(a: &PlanSample, b: &PlanSample, t: f64) -> (Vec<f64>, Vec<f64>) {
    let h = b.t - a.t;
    if h <= 0.0 {
        return (a.q.clone(), a.qd.clone());
    }
    let u = ((t - a.t) / h).clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    let (d00, d10, d01, d11) = (
        6.0 * u2 - 6.0 * u,
        3.0 * u2 - 4.0 * u + 1.0,
        -6.0 * u2 + 6.0 * u,
        3.0 * u2 - 2.0 * u,
    );
    let q = (0..a.q.len())
        .map(|j| h00 * a.q[j] + h10 * h * a.qd[j] + h01 * b.q[j] + h11 * h * b.qd[j])
        .collect();
    let qd = (0..a.q.len())
        .map(|j| (d00 * a.q[j] + d01 * b.q[j]) / h + d10 * a.qd[j] + d11 * b.qd[j])
        .collect();
    (q, qd)
}

/// The plan resampled at `rate` Hz from t = 0 to its last sample (included).
pub fn resample(samples: &[PlanSample], rate: f64) -> Vec<(f64, Vec<f64>, Vec<f64>)> {
    let Some(last) = samples.last() else {
        return Vec::new();
    };
    let n = (last.t * rate).floor() as usize;
    let mut out = Vec::with_capacity(n + 2);
    let mut k = 0;
    for i in 0..=n {
        let t = i as f64 / rate;
        while k + 2 < samples.len() && samples[k + 1].t < t {
            k += 1;
        }
        let b = &samples[(k + 1).min(samples.len() - 1)];
        out.push((t, hermite(&samples[k], b, t)));
    }
    if out.last().is_some_and(|(t, _)| *t < last.t - 1e-12) {
        out.push((last.t, (last.q.clone(), last.qd.clone())));
    }
    out.into_iter().map(|(t, (q, qd))| (t, q, qd)).collect()
}

impl ExportFormat {
    fn extension(self) -> &'static str {
        match self {
            ExportFormat::Csv => "csv",
            ExportFormat::Json => "json",
        }
    }

    fn of_extension(ext: &str) -> Option<Self> {
        [ExportFormat::Csv, ExportFormat::Json]
            .into_iter()
            .find(|f| f.extension().eq_ignore_ascii_case(ext))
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
        (Some(f), Some(e)) if f == e => f,
        (None, Some(e)) => e,
        (f, _) => {
            let found = if ext.is_empty() {
                "no extension".to_string()
            } else {
                format!("the extension `.{ext}`")
            };
            match f {
                Some(f) => bail!(
                    "-o {}: {found}, expected `.{}` for --format {} (the formats' extensions: `.csv`, `.json`)",
                    out.display(),
                    f.extension(),
                    f.extension()
                ),
                None => bail!(
                    "-o {}: {found}, expected `.csv` or `.json` (the export formats)",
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
    if args.motor {
        // The gear ratios come from the sidecar: it must be the plan's.
        let urdf = check_input(&args.plan, "inputs.urdf", &plan.inputs.urdf)?;
        check_input(&args.plan, "inputs.sidecar", &plan.inputs.sidecar)?;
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
    let rows = resample(&plan.samples, args.rate);
    if let Some((t, _, _)) = rows.iter().find(|(t, q, qd)| {
        !t.is_finite()
            || q.iter()
                .chain(qd)
                .zip(scale.iter().chain(&scale))
                .any(|(v, s)| !(v * s).is_finite())
    }) {
        bail!(
            "{}: the exported trajectory is not finite at t = {t} s",
            args.plan.display()
        );
    }
    let unit = match args.units {
        AngleUnit::Rad => "rad",
        AngleUnit::Deg => "deg",
    };
    let side = if args.motor { "motor" } else { "joint" };
    let bytes = match format {
        ExportFormat::Csv => {
            let mut s = format!(
                "# popup export of {} ({side} side), {} Hz\nt [s]",
                plan.name, args.rate
            );
            for j in &plan.joint_names {
                s.push_str(&format!(",{j} [{unit}]"));
            }
            for j in &plan.joint_names {
                s.push_str(&format!(",{j}_vel [{unit}/s]"));
            }
            s.push('\n');
            for (t, q, qd) in &rows {
                s.push_str(&format!("{t:.6}"));
                for (j, v) in q.iter().enumerate() {
                    s.push_str(&format!(",{:.9}", v * scale[j] + 0.0)); // + 0.0: no "-0"
                }
                for (j, v) in qd.iter().enumerate() {
                    s.push_str(&format!(",{:.9}", v * scale[j] + 0.0)); // + 0.0: no "-0"
                }
                s.push('\n');
            }
            s.into_bytes()
        }
        ExportFormat::Json => serde_json::to_vec_pretty(&json!({
            "plan": plan.name,
            "side": side,
            "joint_names": plan.joint_names,
            "units": { "t": "s", "position": unit, "velocity": format!("{unit}/s") },
            "rate": args.rate,
            "t": rows.iter().map(|r| r.0).collect::<Vec<_>>(),
            "positions": rows.iter().map(|r| r.1.iter().zip(&scale).map(|(v, s)| v * s).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "velocities": rows.iter().map(|r| r.2.iter().zip(&scale).map(|(v, s)| v * s).collect::<Vec<_>>()).collect::<Vec<_>>(),
        }))?,
    };
    write_output(&out, &bytes)?;
    let line = format!(
        "wrote {} ({} rows at {} Hz, {side} side, {unit})",
        out.display(),
        rows.len(),
        args.rate
    );
    // The data on standard output (`-o -`, `-o /dev/stdout`) stays clean.
    if crate::fsutil::atomic::is_stream(&out) {
        errln!("{line}");
    } else {
        outln!("{line}");
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use popup_model::planfile::EeSample;

    fn sample(t: f64, q: f64, qd: f64) -> PlanSample {
        PlanSample {
            t,
            q: vec![q],
            qd: vec![qd],
            qdd: vec![0.0],
            tau: vec![],
            sections: vec![],
            ee: EeSample {
                position: [0.0; 3],
                quaternion: [0.0, 0.0, 0.0, 1.0],
                speed: 0.0,
                angular_speed: 0.0,
                accel: 0.0,
                angular_accel: 0.0,
            },
        }
    }

    /// Hermite interpolation reproduces a cubic exactly: q = t³, q̇ = 3t².
    #[test]
    fn resampling_reproduces_a_cubic() {
        let samples: Vec<_> = (0..=10)
            .map(|i| i as f64 * 0.1)
            .map(|t| sample(t, t * t * t, 3.0 * t * t))
            .collect();
        let rows = resample(&samples, 37.0);
        assert_eq!(rows.first().unwrap().0, 0.0);
        assert!((rows.last().unwrap().0 - 1.0).abs() < 1e-12);
        for (t, q, qd) in rows {
            assert!((q[0] - t * t * t).abs() < 1e-12, "t = {t}");
            assert!((qd[0] - 3.0 * t * t).abs() < 1e-10, "t = {t}");
        }
    }
}
