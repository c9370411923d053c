//! `popup verify`: replay plans in the flexible rapier model with defects,
//! monitor loads, EE error, clearance, torques and the base, and write a
//! report per run (plan × defect set), in parallel.
//!
//! Output per run, into DIR (default `<plan dir>/verify/`; with several plans
//! and `-o`, `DIR/<plan name>/`; with `--defects`, one subfolder per defect
//! set named after its files' stems, `-2`, `-3`, ... appended when two sets
//! have the same name; two runs that would still share a folder, e.g. two
//! plans of the same name with `-o`, are refused): `report.json`, `timeseries.csv`,
//! `moment_ratio.svg`, `ee_error.svg`, `deflection.svg`, and `capture.svg` after a
//! capture (EE distance to the target). All written atomically.
//!
//! `--from handover` replays only the terminal capture, from the plan's last
//! pose at rest (`replay::handover_plan`), as `popup campaign --from handover`.
//!
//! `--junit FILE` also writes JUnit XML: one test case per plan × defect set
//! (classname = plan name, name = defect set), a failure with the violations.
//!
//! Exit: 0 every run passed, 1 some run failed, 2 bad input (a plan whose
//! recorded input hashes no longer match, unless `--force`; unreadable
//! files; invalid settings or defects).

use anyhow::{bail, Result};
use clap::Args;
use popup_api::verify::{distinct_name, job, load_plan, run_jobs, DefectSet};
use popup_model::planfile::PlanFile;
use popup_verifier::campaign::junit::{self, CaseOutcome, TestCase, TestSuite};
use popup_verifier::campaign::CampaignStart;
use popup_verifier::capture::CaptureMode;
use popup_verifier::progress::{Progress, ProgressSlot};
use popup_verifier::replay::Outcome;
use popup_verifier::report::{Report, Violation, ViolationKind};
use popup_verifier::settings::VerifySettings;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::campaign::FromArg;
use crate::fsutil::{write_atomic, OutputSet};
use crate::plot::{render_svg, Band, Chart, Limit, Series};

/// Replay plans in the flexible verification model.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Plan files (`plan.json` of `popup plan` / `popup retime -o`).
    #[arg(required = true)]
    pub plans: Vec<PathBuf>,
    /// A defect set: a defect file (scenes/defects/*.toml), or several joined
    /// by `+` to combine them. Repeat for several sets (run in parallel).
    #[arg(long = "defects", value_name = "FILE[+FILE...]")]
    pub defects: Vec<String>,
    /// Output directory [default: `verify/` beside each plan].
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Verify even if the plan's input files changed since planning (recorded in the report).
    #[arg(long)]
    pub force: bool,
    /// Cells per inflatable link of the distributed model [default: 10].
    #[arg(long)]
    pub segments: Option<usize>,
    /// Verifier settings (TOML; keys of `VerifySettings`, missing keys take defaults).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Also write JUnit XML (one test case per plan x defect set) to FILE.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Print the report(s) as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// After the plan, run the rigid-model control to the goal without the EE
    /// camera (the open-loop comparison case) instead of visual servoing.
    #[arg(long, conflicts_with = "no_capture")]
    pub no_visual_servo: bool,
    /// After the plan, only hold the final setpoint for `settle_time` (no capture).
    #[arg(long)]
    pub no_capture: bool,
    /// Where the replay starts: `start` (the whole plan, then the capture) or
    /// `handover` (the plan's last pose at rest, in static equilibrium: the
    /// capture only; the report's plan name gets `_handover`).
    #[arg(long, value_enum, default_value = "start")]
    pub from: FromArg,
}

/// The verifier settings of a settings file (missing keys default) with
/// `--segments` applied, validated.
pub(crate) fn load_settings(
    file: Option<&Path>,
    segments: Option<usize>,
) -> Result<VerifySettings> {
    Ok(popup_api::verify::load_settings(file, segments)?)
}

/// The defect sets of `--defects`, each named after its files' stems; sets
/// whose names coincide (`a/x.toml` and `b/x.toml`) get `-2`, `-3`, ... so
/// that every set has its own output folder (and JUnit case).
fn load_defect_sets(args: &VerifyArgs) -> Result<Vec<Option<DefectSet>>> {
    if args.defects.is_empty() {
        return Ok(vec![None]);
    }
    let mut names: Vec<String> = Vec::new();
    let sets = args
        .defects
        .iter()
        .map(|spec| {
            let files: Vec<PathBuf> = spec.split('+').map(PathBuf::from).collect();
            if let Some(i) = files.iter().position(|f| f.as_os_str().is_empty()) {
                bail!(
                    "--defects `{}`: file {} of the set is empty: expected FILE or FILE+FILE+... (a defect file between every `+`)",
                    crate::fsutil::escaped(spec),
                    i + 1
                );
            }
            let mut set = DefectSet::load(&files)?;
            let unique = distinct_name(&set.name, &names);
            if unique != set.name {
                errln!(
                    "popup verify: note: defect set `{spec}` has the name `{}` of an earlier set; its outputs go to `{unique}`",
                    set.name
                );
            }
            names.push(unique.clone());
            set.name = unique;
            Ok(Some(set))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(sets)
}

fn out_dir(
    args: &VerifyArgs,
    plan_path: &Path,
    plan: &PlanFile,
    set: &Option<DefectSet>,
) -> PathBuf {
    let mut dir = match &args.out {
        Some(d) if args.plans.len() > 1 => d.join(&plan.name),
        Some(d) => d.clone(),
        None => plan_path.parent().unwrap_or(Path::new(".")).join("verify"),
    };
    if let Some(s) = set {
        dir = dir.join(&s.name);
    }
    dir
}

/// Plot size, px (the legend column included).
const WIDTH: u32 = 1130;
const HEIGHT: u32 = 500;

fn chart_svg(
    title: &str,
    y: &str,
    series: Vec<Series>,
    limits: Vec<Limit>,
    bands: Vec<Band>,
) -> Result<String> {
    let chart = Chart {
        title: title.into(),
        x_label: "t [s]".into(),
        y_label: y.into(),
        series,
        limits,
        bands,
        ..Default::default()
    };
    render_svg(&chart, WIDTH, HEIGHT)
}

/// The phases of a run for the plots: the hold or capture after the plan.
fn phases(r: &Report) -> Vec<Band> {
    let end = r.plan_end;
    let last = r.simulated_time.max(end);
    if !(end.is_finite() && last > end + 1e-9) {
        return Vec::new();
    }
    let name = match &r.capture {
        Some(c) => format!("capture ({})", c.mode),
        None => "hold".to_string(),
    };
    vec![Band {
        name,
        x0: end,
        x1: last,
    }]
}

/// Writes the report, the time series and the plots as one set into `dir`.
fn write_outputs(dir: &Path, out: &Outcome, set_name: &str) -> Result<()> {
    let set = OutputSet::begin(dir)?;
    write_files(set.path(), out, set_name)?;
    set.commit()?;
    Ok(())
}

fn write_files(dir: &Path, out: &Outcome, set_name: &str) -> Result<()> {
    let r = &out.report;
    let json = serde_json::to_string_pretty(r)?;
    write_atomic(&dir.join("report.json"), json.as_bytes())?;
    write_atomic(&dir.join("timeseries.csv"), out.series.to_csv().as_bytes())?;
    // Every plot names its plan and defect set.
    let title = |what: &str| format!("{} [{set_name}]: {what}", r.plan_name);
    let links: Vec<&str> = r.links.iter().map(|l| l.link.as_str()).collect();
    let ratio: Vec<(String, Vec<(f64, f64)>)> = links
        .iter()
        .map(|l| {
            (
                format!("{l} M/M_w"),
                out.series.series(&format!("moment_ratio_{l}")),
            )
        })
        .collect();
    let svg = chart_svg(
        &title("bending moment / wrinkling moment"),
        "M / M_w [-]",
        ratio
            .iter()
            .map(|(n, p)| Series::new(n.clone(), p))
            .collect(),
        vec![Limit {
            name: "wrinkling".into(),
            value: 1.0,
        }],
        phases(r),
    )?;
    write_atomic(&dir.join("moment_ratio.svg"), svg.as_bytes())?;
    let svg = ee_error_svg(r, out, &title)?;
    write_atomic(&dir.join("ee_error.svg"), svg.as_bytes())?;
    let defl: Vec<(String, Vec<(f64, f64)>)> = links
        .iter()
        .map(|l| {
            let s = out.series.series(&format!("deflection_{l}"));
            (
                format!("{l} tip"),
                s.iter().map(|(t, v)| (*t, v * 1e3)).collect(),
            )
        })
        .collect();
    let svg = chart_svg(
        &title("link tip deflection"),
        "deflection [mm]",
        defl.iter()
            .map(|(n, p)| Series::new(n.clone(), p))
            .collect(),
        Vec::new(),
        phases(r),
    )?;
    write_atomic(&dir.join("deflection.svg"), svg.as_bytes())?;
    if let Some(c) = &r.capture {
        let d: Vec<(f64, f64)> = out
            .series
            .series("target_distance")
            .into_iter()
            .filter(|(_, v)| v.is_finite())
            .map(|(t, v)| (t, v * 1e3))
            .collect();
        let what = format!(
            "capture ({}), EE distance to the target{}{}",
            c.mode,
            c.t_switch
                .map_or(String::new(), |t| format!(", EE camera from t = {t:.1} s")),
            c.t_grasp.map_or(", not grasped".to_string(), |t| format!(
                ", grasped at t = {t:.1} s"
            ))
        );
        let mut bands = phases(r);
        if let Some(ts) = c.t_switch {
            bands.push(Band {
                name: "EE camera".into(),
                x0: ts,
                x1: c.t_grasp.unwrap_or(r.simulated_time),
            });
        }
        let svg = chart_svg(
            &title(&what),
            "distance [mm]",
            vec![Series::new("EE to target", &d)],
            vec![Limit {
                name: "grasp tolerance".into(),
                value: c.tolerance_position * 1e3,
            }],
            bands,
        )?;
        write_atomic(&dir.join("capture.svg"), svg.as_bytes())?;
    }
    Ok(())
}

/// The EE error against the plan's EE, drawn for the span the tolerance
/// applies to; after the plan a capture follows its own target (judged by
/// the grasp), so that part is context, faded and off the scale's range.
fn ee_error_svg(r: &Report, out: &Outcome, title: &dyn Fn(&str) -> String) -> Result<String> {
    let ee: Vec<(f64, f64)> = out
        .series
        .series("ee_error")
        .iter()
        .map(|(t, v)| (*t, v * 1e3))
        .collect();
    let capture = r.capture.is_some();
    let split = ee.partition_point(|(t, _)| !capture || *t <= r.plan_end + 1e-9);
    let (checked, after) = ee.split_at(split);
    // The faded part starts at the last checked point so the curve is unbroken.
    let after: Vec<(f64, f64)> = checked.last().into_iter().chain(after).copied().collect();
    let mut series = vec![Series::new("EE error vs plan", checked)];
    if after.len() > 1 {
        series.push(Series::faded(
            "after the plan: capture, not checked",
            &after,
        ));
    }
    let (limit, what) = if r.ee_error_checked {
        ("tolerance", "EE error vs plan")
    } else {
        (
            "tolerance (a margin)",
            "EE error vs plan (the terminal servo on the actual EE corrects it: a margin, not a violation)",
        )
    };
    chart_svg(
        &title(what),
        "error [mm]",
        series,
        vec![Limit {
            name: limit.into(),
            value: r.ee_tolerance * 1e3,
        }],
        phases(r),
    )
}

/// A violation in words with its units (the report's `value` and `limit`
/// are in the kind's units: a ratio, m, s, rad).
fn violation_text(v: &Violation) -> String {
    let (what, value, limit) = match v.kind {
        ViolationKind::Wrinkling => (
            "M/M_w",
            format!("{:.4}", v.value),
            format!("{:.4}", v.limit),
        ),
        ViolationKind::Collapse => (
            "M/M_c",
            format!("{:.4}", v.value),
            format!("{:.4}", v.limit),
        ),
        ViolationKind::Collision => (
            "clearance",
            format!("{:.4} m", -v.value),
            format!("at least {:.4} m", -v.limit),
        ),
        ViolationKind::TorqueSaturation => (
            "time at peak torque",
            format!("{:.2} s", v.value),
            format!("{:.2} s", v.limit),
        ),
        ViolationKind::EeError => (
            "EE error",
            format!("{:.1} mm", v.value * 1e3),
            format!("{:.1} mm", v.limit * 1e3),
        ),
        ViolationKind::Tracking => (
            "joint tracking error",
            format!("{:.4} rad ({:.2} deg)", v.value, v.value.to_degrees()),
            format!("{:.4} rad", v.limit),
        ),
        ViolationKind::BaseDrift if v.at.contains("attitude") => (
            "base attitude drift",
            format!("{:.4} rad ({:.2} deg)", v.value, v.value.to_degrees()),
            format!("{:.4} rad", v.limit),
        ),
        ViolationKind::BaseDrift => (
            "base drift",
            format!("{:.4} m", v.value),
            format!("{:.4} m", v.limit),
        ),
        ViolationKind::MomentumDrift => (
            "momentum drift (relative)",
            format!("{:.3e}", v.value),
            format!("{:.3e}", v.limit),
        ),
        ViolationKind::Numerical => (
            "numerical error (fraction of tolerance)",
            format!("{:.3e}", v.value),
            format!("{:.3e}", v.limit),
        ),
        ViolationKind::Grasp => (
            "grasp position error / tolerance",
            format!("{:.3}", v.value),
            format!("{:.3}", v.limit),
        ),
    };
    format!(
        "{:?} at {}: t {:.3}-{:.3} s, worst {what} {value} at {:.3} s (limit {limit})",
        v.kind, v.at, v.t_start, v.t_end, v.t_worst
    )
}

fn summary(r: &Report, set: &str, dir: &Path) -> String {
    let mut s = String::new();
    let rt = if r.wall_time > 0.0 {
        r.simulated_time / r.wall_time
    } else {
        f64::INFINITY
    };
    s += &format!("popup verify: {} [{}] -> {}\n", r.plan, set, dir.display());
    s += &format!(
        "  robot {}, {:?} links, {} base, simulated {:.2} s in {:.2} s ({:.1}x real time){}\n",
        r.robot,
        r.flex_model,
        if r.free_base {
            "free-floating"
        } else {
            "fixed"
        },
        r.simulated_time,
        r.wall_time,
        rt,
        if r.forced {
            ", FORCED (inputs changed)"
        } else {
            ""
        }
    );
    if let Some(m) = &r.modal {
        let first = m
            .first_mode_hz
            .map_or("-".to_string(), |f| format!("{f:.3} Hz"));
        let resolved = match (m.resolved_hz, m.resolved_frequency_error) {
            (Some(f), Some(e)) => format!(
                "; step {:.2} ms resolves the modes up to {f:.3} Hz to {:+.2} %",
                m.step * 1e3,
                100.0 * e
            ),
            _ => format!("; step {:.2} ms", m.step * 1e3),
        };
        let cutoff = m
            .cutoff_hz
            .map_or(String::new(), |c| format!(" (none rings above {c:.2} Hz)"));
        s += &format!("  first mode {first}{resolved}{cutoff}\n");
    }
    if let Some(n) = &r.numerical {
        s += &format!(
            "  numerics: step doubling ({:.2} / {:.2} ms{}): moment ratio +-{:.4}, EE error +-{:.1} mm ({:.2} % of its tolerance){}\n",
            n.step * 1e3,
            n.coarse_step * 1e3,
            if n.refinements > 0 {
                format!(", {} refinement(s)", n.refinements)
            } else {
                String::new()
            },
            n.max_moment_ratio_error,
            n.ee_error_error * 1e3,
            100.0 * n.ee_error_fraction,
            if n.converged { "" } else { ": NOT CONVERGED" }
        );
    }
    s += &format!(
        "  verdict: {} ({} violation episode(s))\n",
        r.verdict.to_uppercase(),
        r.violations.len()
    );
    for l in &r.links {
        s += &format!(
            "  {}: p {:.1} kPa, M_w {:.2} N*m, M_c {:.2} N*m, max M {:.2} N*m ({:.3} M_w) at t {:.3} s x {:.3} m\n",
            l.link,
            l.pressure / 1e3,
            l.wrinkling_moment,
            l.collapse_moment,
            l.max_moment,
            l.max_moment / l.wrinkling_moment,
            l.max_moment_t,
            l.max_moment_x
        );
    }
    let m = &r.margins;
    if let Some(e) = &m.max_ee_error {
        let why = if e.value > r.ee_tolerance && !r.ee_error_checked {
            "; above it, but a margin only: the terminal servo on the actual EE corrects it"
        } else {
            ""
        };
        s += &format!(
            "  EE error max {:.1} mm at t {:.3} s (tolerance {:.1} mm{why})\n",
            e.value * 1e3,
            e.t,
            r.ee_tolerance * 1e3,
        );
    }
    // After a capture the EE follows its target, not the plan: no such line.
    if let (Some(e), Some(c), None) = (
        &m.final_ee_error,
        &m.final_ee_offset_from_commanded,
        &r.capture,
    ) {
        s += &format!(
            "  EE at the end (t {:.3} s): {:.1} mm from the planned EE, {:.1} mm from the rigid kinematics of the commanded joints\n",
            e.t,
            e.value * 1e3,
            c.value * 1e3
        );
    }
    match &m.min_clearance {
        Some(c) => {
            s += &format!(
                "  clearance min {:.3} m at t {:.3} s ({})\n",
                c.value, c.t, c.at
            )
        }
        None => s += "  clearance: no scene bodies checked\n",
    }
    if let Some(t) = &m.max_torque_ratio {
        s += &format!(
            "  torque max {:.2} x peak ({}) at t {:.3} s\n",
            t.value, t.at, t.t
        );
    }
    if let Some(d) = &m.max_base_drift {
        s += &format!("  base drift max {:.4} m at t {:.3} s\n", d.value, d.t);
    }
    if let Some(res) = &r.residual {
        let settle = match res.settle_time {
            Some(t) if t <= 0.0 => "never outside it".to_string(),
            Some(t) => format!("within it from {t:.1} s after the end"),
            None => "still outside it at the end of the hold".to_string(),
        };
        s += &format!(
            "  residual EE oscillation {:.1} mm (tolerance {:.1} mm: {settle}; {:.1} s hold{})\n",
            res.amplitude * 1e3,
            res.tolerance * 1e3,
            res.hold,
            res.mode_hz
                .map_or(String::new(), |f| format!(", lowest mode {f:.3} Hz"))
        );
    }
    if let Some(c) = &r.capture {
        let when = match c.t_grasp {
            Some(t) => format!("GRASPED at t {t:.2} s"),
            None => "NOT grasped".to_string(),
        };
        s += &format!(
            "  capture ({}): {when}; error {:.1} mm / {:.2} deg / {:.1} mm/s (tolerance {:.1} mm / {:.2} deg / {:.1} mm/s)
",
            c.mode,
            c.position_error * 1e3,
            c.orientation_error.to_degrees(),
            c.relative_speed * 1e3,
            c.tolerance_position * 1e3,
            c.tolerance_orientation.to_degrees(),
            c.tolerance_speed * 1e3,
        );
        if let Some(ts) = c.t_switch {
            s += &format!(
                "  EE camera sees the target from t {ts:.2} s; joint-velocity gap at the switch {:.2e} rad/s, largest step {:.2e} rad/s
",
                c.switch_velocity_gap, c.max_joint_velocity_jump
            );
        }
    }
    for (i, v) in r.violations.iter().enumerate() {
        if i == 8 {
            s += &format!("  ... {} more in report.json\n", r.violations.len() - 8);
            break;
        }
        s += &format!("  ! {}\n", violation_text(v));
    }
    s
}

/// Run `popup verify`.
pub fn run(args: &VerifyArgs) -> Result<ExitCode> {
    let settings = load_settings(args.settings.as_deref(), args.segments)?;
    let sets = load_defect_sets(args)?;
    let mode = if args.no_capture {
        CaptureMode::Hold
    } else if args.no_visual_servo {
        CaptureMode::OpenLoop
    } else {
        CaptureMode::VisualServo
    };
    let mut jobs = Vec::new();
    #[allow(clippy::type_complexity)]
    let mut meta: Vec<(PathBuf, String, String, PathBuf)> = Vec::new();
    let progress = Progress::new();
    let from = match args.from {
        FromArg::Start => CampaignStart::Start,
        FromArg::Handover => CampaignStart::Handover,
    };
    let mut loaded = Vec::new();
    for plan_path in &args.plans {
        loaded.push(load_plan(plan_path, from, args.force, &PrintWarnings)?);
    }
    for l in &loaded {
        let (plan_path, plan) = (&l.path, &l.plan);
        for set in &sets {
            let dir = out_dir(args, plan_path, plan, set);
            if let Some((_, _, _, other)) = meta.iter().find(|m| m.0 == dir) {
                bail!(
                    "{} and {} would write their reports to the same folder {} (one would overwrite the other); verify them in separate runs with -o",
                    other.display(),
                    plan_path.display(),
                    dir.display()
                );
            }
            meta.push((
                dir,
                set.as_ref()
                    .map_or("nominal".to_string(), |s| s.name.clone()),
                plan.name.clone(),
                plan_path.clone(),
            ));
            let slot = ProgressSlot {
                sink: progress.clone(),
                label: format!("{}/{}", meta.len(), meta[meta.len() - 1].1),
            };
            jobs.push((
                job(l, set.as_ref(), &settings, mode, Some(slot))?,
                l,
                set.as_ref(),
            ));
        }
    }
    let runs = jobs.len();
    let results = {
        let _shown = crate::progress::Ticker::start(
            "popup verify",
            Box::new(move || {
                progress.fraction().map(|(f, finest)| {
                    let step = if finest < 1.0 {
                        format!(", refining the step to h/{:.0}", 1.0 / finest)
                    } else {
                        String::new()
                    };
                    (
                        Some(f),
                        format!("{runs} replay(s) with step doubling{step}"),
                    )
                })
            }),
        );
        run_jobs(jobs)
    };
    let mut code = 0u8;
    let mut reports = Vec::new();
    let mut cases = Vec::new();
    for (res, (dir, set, plan_name, _)) in results.into_iter().zip(meta) {
        match res {
            Ok(out) => {
                cases.push(junit::case_from_report(&plan_name, &set, &out.report));
                write_outputs(&dir, &out, &set)?;
                if !out.report.passed() {
                    code = code.max(1);
                }
                if !args.json {
                    out!("{}", summary(&out.report, &set, &dir));
                }
                reports.push(out.report);
            }
            Err(e) => {
                errln!("popup verify: error: {e}");
                cases.push(TestCase {
                    classname: plan_name,
                    name: set,
                    outcome: CaseOutcome::Error {
                        message: e.to_string(),
                    },
                    output: String::new(),
                });
                code = 2;
            }
        }
    }
    if let Some(file) = &args.junit {
        let suite = TestSuite {
            name: "popup verify".into(),
            properties: Vec::new(),
            cases,
        };
        write_atomic(file, junit::to_xml("popup verify", &[suite]).as_bytes())?;
    }
    if args.json {
        let text = if reports.len() == 1 {
            serde_json::to_string_pretty(&reports[0])?
        } else {
            serde_json::to_string_pretty(&reports)?
        };
        outln!("{text}");
    }
    Ok(ExitCode::from(code))
}

pub(crate) use popup_api::verify::unstamped_warning;

/// Warnings of the library on standard error.
struct PrintWarnings;

impl popup_api::Observer for PrintWarnings {
    fn warn(&self, message: &str) {
        errln!("{message}");
    }
}
