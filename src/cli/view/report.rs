//! A `popup verify` folder read for the replay: `report.json` (verdict,
//! violations, capture phases) and `timeseries.csv` (simulated joint angles,
//! EE position, moment ratio and tip deflection per inflatable link).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

/// One violation episode of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViolationView {
    /// `wrinkling`, `collision`, `ee_error`, ...
    pub kind: String,
    pub at: String,
    pub t_start: f64,
    pub t_end: f64,
    pub t_worst: f64,
    pub value: f64,
    pub limit: f64,
}

/// The simulated run of one verify folder.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRun {
    /// The folder, as given.
    pub dir: PathBuf,
    pub verdict: String,
    /// The frame whose position `ee` is (`ee_frame` of the report).
    pub ee_frame: Option<String>,
    /// s, recorded times (strictly increasing).
    pub t: Vec<f64>,
    /// Simulated joint angles per row, in the plan's joint order.
    pub q: Vec<Vec<f64>>,
    /// Simulated EE position per row (world), m.
    pub ee: Vec<[f64; 3]>,
    /// Per row, per entry of `links`: bending moment / M_w and tip deflection (m).
    pub ratio: Vec<Vec<f64>>,
    pub deflection: Vec<Vec<f64>>,
    /// The inflatable links, in the order asked for.
    pub links: Vec<String>,
    /// s, the capture's switch to the EE camera and its grasp (when reported).
    pub t_switch: Option<f64>,
    pub t_grasp: Option<f64>,
    pub violations: Vec<ViolationView>,
    /// Messages for the page (rows dropped, ...).
    pub notes: Vec<String>,
}

#[derive(Deserialize)]
struct ReportIn {
    #[serde(default)]
    plan_name: Option<String>,
    verdict: String,
    #[serde(default)]
    ee_frame: Option<String>,
    #[serde(default)]
    violations: Vec<ViolationIn>,
    #[serde(default)]
    capture: Option<CaptureIn>,
}

#[derive(Deserialize)]
struct ViolationIn {
    kind: serde_json::Value,
    at: String,
    t_start: f64,
    t_end: f64,
    t_worst: f64,
    value: f64,
    limit: f64,
}

#[derive(Deserialize)]
struct CaptureIn {
    #[serde(default)]
    t_switch: Option<f64>,
    #[serde(default)]
    t_grasp: Option<f64>,
}

/// Read `dir` (a `popup verify` output folder) for a plan named `plan_name`
/// with joints `joints` and inflatable links `links`. Missing files, a
/// malformed report, or a time series without the columns of these joints
/// and links are errors naming the file and what was expected.
pub fn read_run(
    dir: &Path,
    plan_name: &str,
    joints: &[String],
    links: &[String],
) -> Result<SimRun> {
    if !dir.is_dir() {
        bail!(
            "--report {}: not a folder; expected the folder `popup verify` writes (report.json, timeseries.csv)",
            dir.display()
        );
    }
    let report_path = dir.join("report.json");
    let text = std::fs::read_to_string(&report_path).with_context(|| {
        format!(
            "{}: cannot read the report; expected the folder `popup verify` writes (report.json, timeseries.csv)",
            report_path.display()
        )
    })?;
    let report: ReportIn = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a report of `popup verify` (expected `verdict`, `violations`, `capture`)",
            report_path.display()
        )
    })?;
    let mut notes = Vec::new();
    if let Some(p) = report.plan_name.as_deref().filter(|p| *p != plan_name) {
        notes.push(format!(
            "{}: the report is of plan `{p}`, the plan shown is `{plan_name}`",
            report_path.display()
        ));
    }
    let csv_path = dir.join("timeseries.csv");
    let csv = std::fs::read_to_string(&csv_path).with_context(|| {
        format!(
            "{}: cannot read the time series written beside report.json",
            csv_path.display()
        )
    })?;
    let mut run = parse_timeseries(&csv_path, &csv, joints, links)?;
    run.dir = dir.to_path_buf();
    run.verdict = report.verdict;
    run.ee_frame = report.ee_frame;
    run.t_switch = report.capture.as_ref().and_then(|c| c.t_switch);
    run.t_grasp = report.capture.as_ref().and_then(|c| c.t_grasp);
    run.violations = report
        .violations
        .into_iter()
        .map(|v| ViolationView {
            kind: v
                .kind
                .as_str()
                .map_or_else(|| v.kind.to_string(), str::to_string),
            at: v.at,
            t_start: v.t_start,
            t_end: v.t_end,
            t_worst: v.t_worst,
            value: v.value,
            limit: v.limit,
        })
        .collect();
    notes.append(&mut run.notes);
    run.notes = notes;
    Ok(run)
}

/// Parse `timeseries.csv` (`file` names it in errors). Rows after the first
/// with a non-finite joint angle or EE coordinate are dropped (noted).
pub fn parse_timeseries(
    file: &Path,
    text: &str,
    joints: &[String],
    links: &[String],
) -> Result<SimRun> {
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        bail!(
            "{}: empty; expected a header `t,q_ref_<joint>,q_<joint>,...`",
            file.display()
        );
    };
    // Names without their ` [unit]` (`timeseries.csv` headers carry units).
    let columns: Vec<&str> = header
        .split(',')
        .map(popup_verifier::report::column_name)
        .collect();
    let col = |name: &str, what: &str| -> Result<usize> {
        columns.iter().position(|c| *c == name).with_context(|| {
            format!(
                "{}: no column `{name}` ({what}); expected the time series of `popup verify` of this plan (joints {}; inflatable links {})",
                file.display(),
                joints.join(", "),
                if links.is_empty() { "none".to_string() } else { links.join(", ") }
            )
        })
    };
    let t_col = col("t", "time")?;
    let q_cols: Vec<usize> = joints
        .iter()
        .map(|j| col(&format!("q_{j}"), "a simulated joint angle"))
        .collect::<Result<_>>()?;
    let ee_cols: Vec<usize> = ["ee_x", "ee_y", "ee_z"]
        .iter()
        .map(|c| col(c, "the simulated EE position"))
        .collect::<Result<_>>()?;
    let ratio_cols: Vec<usize> = links
        .iter()
        .map(|l| col(&format!("moment_ratio_{l}"), "a link's moment ratio"))
        .collect::<Result<_>>()?;
    let defl_cols: Vec<usize> = links
        .iter()
        .map(|l| col(&format!("deflection_{l}"), "a link's tip deflection"))
        .collect::<Result<_>>()?;
    let mut run = SimRun {
        dir: PathBuf::new(),
        verdict: String::new(),
        ee_frame: None,
        t: Vec::new(),
        q: Vec::new(),
        ee: Vec::new(),
        ratio: Vec::new(),
        deflection: Vec::new(),
        links: links.to_vec(),
        t_switch: None,
        t_grasp: None,
        violations: Vec::new(),
        notes: Vec::new(),
    };
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != columns.len() {
            bail!(
                "{}: line {}: {} values, expected {} (one per header column)",
                file.display(),
                i + 1,
                fields.len(),
                columns.len()
            );
        }
        let value = |c: usize| -> Result<f64> {
            fields[c].parse::<f64>().with_context(|| {
                format!(
                    "{}: line {}, column `{}`: `{}` is not a number",
                    file.display(),
                    i + 1,
                    columns[c],
                    fields[c]
                )
            })
        };
        let t = value(t_col)?;
        let q: Vec<f64> = q_cols.iter().map(|&c| value(c)).collect::<Result<_>>()?;
        let ee = [value(ee_cols[0])?, value(ee_cols[1])?, value(ee_cols[2])?];
        if !t.is_finite() || q.iter().chain(&ee).any(|v| !v.is_finite()) {
            run.notes.push(format!(
                "{}: rows from line {} on are not drawn (non-finite time, joint angle or EE position)",
                file.display(),
                i + 1
            ));
            break;
        }
        if run.t.last().is_some_and(|&last| t <= last) {
            bail!(
                "{}: line {}: t = {t} s does not increase (previous row {} s)",
                file.display(),
                i + 1,
                run.t.last().copied().unwrap_or_default()
            );
        }
        let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
        run.ratio.push(
            ratio_cols
                .iter()
                .map(|&c| value(c).map(finite))
                .collect::<Result<_>>()?,
        );
        run.deflection.push(
            defl_cols
                .iter()
                .map(|&c| value(c).map(finite))
                .collect::<Result<_>>()?,
        );
        run.t.push(t);
        run.q.push(q);
        run.ee.push(ee);
    }
    if run.t.is_empty() {
        bail!("{}: no rows to draw", file.display());
    }
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn columns_are_found_by_name() {
        let csv = "t,q_ref_j1,q_j1,moment_ratio_l1,deflection_l1,ee_x,ee_y,ee_z\n\
                   0.1,0,0.5,0.2,0.01,1,2,3\n0.2,0,0.6,NaN,0.02,1,2,4\n";
        let run =
            parse_timeseries(Path::new("ts.csv"), csv, &names(&["j1"]), &names(&["l1"])).unwrap();
        assert_eq!(run.t, vec![0.1, 0.2]);
        assert_eq!(run.q, vec![vec![0.5], vec![0.6]]);
        assert_eq!(run.ee[1], [1.0, 2.0, 4.0]);
        assert_eq!(run.ratio, vec![vec![0.2], vec![0.0]]);
        assert_eq!(run.deflection[1], vec![0.02]);
    }

    #[test]
    fn a_missing_joint_column_names_the_file_and_the_joints() {
        let csv = "t,q_j1,ee_x,ee_y,ee_z\n0,0,0,0,0\n";
        let err = parse_timeseries(Path::new("x/ts.csv"), csv, &names(&["j1", "j2"]), &[])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("x/ts.csv") && err.contains("q_j2") && err.contains("j1, j2"),
            "{err}"
        );
    }

    #[test]
    fn bad_rows_are_errors_and_non_finite_rows_end_the_run() {
        let head = "t,q_j1,ee_x,ee_y,ee_z\n";
        let j = names(&["j1"]);
        let short = format!("{head}0,0,0,0\n");
        let e = parse_timeseries(Path::new("ts.csv"), &short, &j, &[]).unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        let word = format!("{head}0,zero,0,0,0\n");
        let e = parse_timeseries(Path::new("ts.csv"), &word, &j, &[]).unwrap_err();
        assert!(e.to_string().contains("`q_j1`"), "{e}");
        let back = format!("{head}1,0,0,0,0\n0.5,0,0,0,0\n");
        assert!(parse_timeseries(Path::new("ts.csv"), &back, &j, &[]).is_err());
        let nan = format!("{head}0,0,0,0,0\n1,NaN,0,0,0\n2,0,0,0,0\n");
        let run = parse_timeseries(Path::new("ts.csv"), &nan, &j, &[]).unwrap();
        assert_eq!(run.t, vec![0.0]);
        assert!(run.notes[0].contains("line 3"));
    }
}
