//! `popup estimate LOG.csv --robot URDF`: load and pose estimation from motor
//! positions and torques (thesis Sec. 4.1.1, Fig. 4.1).
//!
//! From each row's joint positions and torques (q̇, q̈ by central differences
//! of q): the external force at the EE frame
//! ([`popup_model::dynamics::estimate::external_wrench`]), the link
//! deflections it and gravity cause and the deflected EE position
//! ([`popup_model::kinematics::deflected`]), and each inflatable link's root
//! bending moment against M_w at its pressure: a wrinkling alarm from motor
//! torques alone. Rows where the arm is at rest (‖q̇‖∞ < 1e-3 rad/s, ‖q̈‖∞ <
//! 1e-2 rad/s²) are flagged quasi-static: there the rigid model's inertia
//! terms are negligible and the estimate is meant to hold.
//!
//! The log: a header naming `t`, then `q_<joint>` and `tau_<joint>` for every
//! actuated joint of the URDF (any order, other columns ignored, a ` [unit]`
//! suffix allowed): the verifier's `timeseries.csv`, or a prototype log in SI
//! units (rad, N·m). Writes `estimate.csv` and `estimate.json` into `-o DIR`
//! (default `estimate/` beside the log).

use anyhow::{bail, Context, Result};
use clap::Args;
use nalgebra::{DVector, Vector3};
use popup_model::beam::wrinkling_moment;
use popup_model::dynamics::estimate::external_wrench;
use popup_model::dynamics::ExternalWrench;
use popup_model::kinematics::central_differences;
use popup_model::kinematics::deflected::{compliances, deflected_poses, LinkLoads};
use popup_model::robot::{load_robot, Data};
use popup_verifier::report::column_name;
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

use super::size::FormulationArg;
use crate::fsutil::{write_atomic, OutputSet};

/// Estimate loads, deflections and wrinkling from motor torques.
#[derive(Debug, Args)]
pub struct EstimateArgs {
    /// The log: `t`, `q_<joint>`, `tau_<joint>` columns (e.g. a verify `timeseries.csv`).
    pub log: PathBuf,
    /// The robot (URDF with its sidecar beside it).
    #[arg(long)]
    pub robot: PathBuf,
    /// Link pressure, Pa [default: each link's sidecar `nominal_pressure`].
    #[arg(long)]
    pub pressure: Option<f64>,
    /// Gravity in the robot base frame, m/s².
    #[arg(long, value_delimiter = ',', default_value = "0,0,-9.81")]
    pub gravity: Vec<f64>,
    /// The frame the external load acts at.
    #[arg(long, default_value = "ee")]
    pub frame: String,
    /// Wrinkling formulation for M_w.
    #[arg(long, value_enum, default_value_t = FormulationArg::Wielgosz)]
    pub formulation: FormulationArg,
    /// Output directory [default: `estimate/` beside the log].
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Largest log the estimate reads, rows.
const MAX_ROWS: usize = 10_000_000;

pub fn run(args: &EstimateArgs) -> Result<ExitCode> {
    let model = load_robot(&args.robot)?;
    if args.gravity.len() != 3 || args.gravity.iter().any(|g| !g.is_finite() || g.abs() > 1e3) {
        bail!(
            "--gravity {:?}: expected three numbers x,y,z in m/s², each within ±1e3",
            args.gravity
        );
    }
    let gravity = Vector3::new(args.gravity[0], args.gravity[1], args.gravity[2]);
    let frame = model.frame_id(&args.frame).with_context(|| {
        format!(
            "--frame {}: not a frame of {}",
            args.frame,
            args.robot.display()
        )
    })?;
    if let Some(p) = args.pressure {
        if !(p.is_finite() && p > 0.0 && p <= 1e7) {
            bail!("--pressure {p}: expected a pressure in (0, 1e7] Pa");
        }
    }
    let text = std::fs::read_to_string(&args.log)
        .with_context(|| format!("{}: cannot read the log", args.log.display()))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .with_context(|| format!("{}: empty log, expected a header", args.log.display()))?
        .split(',')
        .map(column_name)
        .collect();
    let col = |name: &str| -> Result<usize> {
        header.iter().position(|h| *h == name).with_context(|| {
            format!(
                "{}: no column `{name}` (expected `t`, then `q_<joint>` and `tau_<joint>` for the joints {:?})",
                args.log.display(),
                model.joint_names()
            )
        })
    };
    let t_col = col("t")?;
    let names = model.joint_names();
    let q_cols: Vec<usize> = names
        .iter()
        .map(|n| col(&format!("q_{n}")))
        .collect::<Result<_>>()?;
    let tau_cols: Vec<usize> = names
        .iter()
        .map(|n| col(&format!("tau_{n}")))
        .collect::<Result<_>>()?;
    let mut t = Vec::new();
    let mut q: Vec<DVector<f64>> = Vec::new();
    let mut tau: Vec<DVector<f64>> = Vec::new();
    for (i, line) in lines.enumerate() {
        if i >= MAX_ROWS {
            bail!("{}: more than {MAX_ROWS} rows", args.log.display());
        }
        let cells: Vec<&str> = line.split(',').collect();
        let get = |c: usize| -> Result<f64> {
            let s = cells.get(c).map(|s| s.trim()).unwrap_or("");
            let v: f64 = s.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{}: row {}, column `{}`: {s:?} is not a number",
                    args.log.display(),
                    i + 2,
                    header[c]
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{}: row {}, column `{}`: {v} is not finite",
                    args.log.display(),
                    i + 2,
                    header[c]
                );
            }
            Ok(v)
        };
        let ti = get(t_col)?;
        if t.last().is_some_and(|&l| ti <= l) {
            bail!(
                "{}: row {}: t = {ti} s does not increase",
                args.log.display(),
                i + 2
            );
        }
        t.push(ti);
        q.push(DVector::from_iterator(
            names.len(),
            q_cols.iter().map(|&c| get(c)).collect::<Result<Vec<_>>>()?,
        ));
        tau.push(DVector::from_iterator(
            names.len(),
            tau_cols
                .iter()
                .map(|&c| get(c))
                .collect::<Result<Vec<_>>>()?,
        ));
    }
    if t.len() < 3 {
        bail!(
            "{}: {} row(s), expected at least 3 (velocities by differences)",
            args.log.display(),
            t.len()
        );
    }
    let n = t.len();
    let qd = central_differences(&t, &q);
    let qdd = central_differences(&t, &qd);
    let pressures: Vec<f64> = model
        .inflatables()
        .iter()
        .map(|i| args.pressure.unwrap_or(i.params.nominal_pressure))
        .collect();
    let comp = compliances(&model, &pressures);
    let formulation = args.formulation.into();
    let m_w: Vec<f64> = model
        .inflatables()
        .iter()
        .zip(&pressures)
        .map(|(i, &p)| {
            i.tube()
                .map_or(f64::NAN, |tube| wrinkling_moment(formulation, &tube, p))
        })
        .collect();
    let links: Vec<String> = model
        .inflatables()
        .iter()
        .map(|i| model.bodies()[i.body].name.clone())
        .collect();
    let root_sections: Vec<Option<usize>> = model
        .inflatables()
        .iter()
        .map(|i| {
            i.sections
                .iter()
                .copied()
                .find(|&s| model.sections()[s].offset == 0.0)
        })
        .collect();
    let mut data = Data::new(&model);
    let mut csv = String::from("t [s],f_x [N],f_y [N],f_z [N],f [N],ee_x [m],ee_y [m],ee_z [m]");
    for l in &links {
        csv += &format!(",moment_ratio_{l} [-]");
    }
    csv += ",quasi_static [-]\n";
    let (mut f_sum, mut f_n) = (Vector3::zeros(), 0usize);
    let mut worst: (f64, f64, String) = (0.0, 0.0, String::new());
    let mut alarm: Option<(f64, String)> = None;
    for k in 0..n {
        let w = external_wrench(
            &model, &mut data, &q[k], &qd[k], &qdd[k], &tau[k], &gravity, frame,
        );
        let f = Vector3::new(w[3], w[4], w[5]);
        let ext = [ExternalWrench { frame, wrench: w }];
        let loads = LinkLoads {
            qd: &qd[k],
            qdd: &qdd[k],
            gravity: &gravity,
            external: &ext,
        };
        let (_, pose, _) = deflected_poses(&model, &mut data, &comp, &q[k], &loads, frame);
        let quasi = qd[k].amax() < 1e-3 && qdd[k].amax() < 1e-2;
        if quasi {
            f_sum += f;
            f_n += 1;
        }
        let p = pose.translation.vector;
        csv += &format!(
            "{},{},{},{},{},{},{},{}",
            t[k],
            f.x,
            f.y,
            f.z,
            f.norm(),
            p.x,
            p.y,
            p.z
        );
        for (i, s) in root_sections.iter().enumerate() {
            let r = s.map_or(f64::NAN, |s| {
                data.loads.sections[s].bending_magnitude() / m_w[i]
            });
            if r > worst.0 {
                worst = (r, t[k], links[i].clone());
            }
            if r >= 1.0 && alarm.is_none() {
                alarm = Some((t[k], links[i].clone()));
            }
            csv += &format!(",{r}");
        }
        csv += if quasi { ",1\n" } else { ",0\n" };
    }
    let mean = (f_n > 0).then(|| f_sum / f_n as f64);
    let summary = json!({
        "log": args.log.display().to_string(),
        "robot": args.robot.display().to_string(),
        "rows": n,
        "quasi_static_rows": f_n,
        "mean_quasi_static_force": mean.map(|m| [m.x, m.y, m.z]),
        "mean_quasi_static_force_norm": mean.map(|m| m.norm()),
        "max_moment_ratio": { "value": worst.0, "t": worst.1, "at": worst.2 },
        "wrinkling_alarm": alarm.as_ref().map(|(t, l)| json!({ "t": t, "link": l })),
        "pressures": links.iter().zip(&pressures).map(|(l, p)| json!({ "link": l, "pressure": p })).collect::<Vec<_>>(),
    });
    let dir = args.output.clone().unwrap_or_else(|| {
        args.log
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join("estimate")
    });
    let set = OutputSet::begin(&dir)?;
    write_atomic(&set.path().join("estimate.csv"), csv.as_bytes())?;
    write_atomic(
        &set.path().join("estimate.json"),
        format!("{}\n", serde_json::to_string_pretty(&summary)?).as_bytes(),
    )?;
    set.commit()?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        outln!(
            "popup estimate: {} -> {}",
            args.log.display(),
            dir.display()
        );
        match mean {
            Some(m) => outln!(
                "  external force at {} (mean of {f_n} quasi-static rows): [{:.2}, {:.2}, {:.2}] N, |f| = {:.2} N",
                args.frame,
                m.x,
                m.y,
                m.z,
                m.norm()
            ),
            None => outln!("  no quasi-static rows (the arm never rests in the log)"),
        }
        outln!(
            "  largest bending moment {:.3} M_w at {} (t = {:.3} s){}",
            worst.0,
            worst.2,
            worst.1,
            match &alarm {
                Some((t, l)) => format!("; WRINKLING ALARM from t = {t:.3} s at {l}"),
                None => String::new(),
            }
        );
    }
    Ok(if alarm.is_some() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
