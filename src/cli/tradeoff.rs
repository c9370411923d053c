//! `popup tradeoff SCENE --pressure LO:HI:N`: how hard to inflate. For each
//! pressure (every inflatable link at it) the scene's plan: its duration, its
//! rigid and flexible largest moment ratio, what binds, and the gas one
//! inflation draws and the inflations a tank gives; then the lowest feasible
//! pressure, found by bisection on plans (not only sampled), or with
//! `--max-duration` the lowest whose plan fits the budget; and the lowest
//! sampled pressure whose rigid-optimal plan passes `popup verify`'s flexible
//! model (where it fails, `popup plan` would slow the plan down until it
//! passes). Prints a table; writes
//! `tradeoff.json`, `duration.svg` and `gas.svg` into `-o DIR` (default
//! `outputs/tradeoff_<scene>/`) as one output set. The pressures run in
//! parallel.

use anyhow::{bail, Context, Result};
use clap::Args;
use popup_model::beam::gas::{inflation_gas_mass, inflations_per_tank, GasSupply};
use popup_model::beam::Tube;
use popup_model::scene::Scene;
use popup_planner::plan::{plan_file, plan_scene_with, PlanSettings};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::fsutil::{escaped, write_atomic, OutputSet};
use crate::plot::{render_svg, Chart, Series};
use popup_api::flex_check;

/// The largest number of pressures one study plans.
pub const MAX_PRESSURES: usize = 200;

#[derive(Debug, Args)]
pub struct TradeoffArgs {
    /// Scene file (TOML), as for `popup plan`.
    pub scene: PathBuf,
    /// Pressures, Pa: `LO:HI:N` (N values from LO to HI, both included).
    #[arg(long)]
    pub pressure: String,
    /// Absolute tank pressure, Pa, for the gas budget (default 30 MPa, Sec. 2.1.1).
    #[arg(long, default_value_t = 30e6)]
    pub tank_pressure: f64,
    /// Tank volume, m³ (default 2 dm³, the prototype tank of Sec. 3.2.2).
    #[arg(long, default_value_t = 2e-3)]
    pub tank_volume: f64,
    /// Duration budget, s: the lowest pressure is then the lowest whose plan
    /// is no longer (in orbit a slow enough motion holds at any pressure).
    #[arg(long)]
    pub max_duration: Option<f64>,
    /// Skip the flexible check of each plan (rigid figures only; faster).
    #[arg(long)]
    pub no_flex_check: bool,
    /// Output directory [default: outputs/tradeoff_<scene-name>/].
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Print the study as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// One pressure of the study.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// Pa, every inflatable link.
    pub pressure: f64,
    pub feasible: bool,
    /// s (feasible only).
    pub duration: Option<f64>,
    /// Largest M/(M_w/SF) of the rigid model over the plan.
    pub rigid_max_ratio: Option<f64>,
    /// Largest M/M_w of `popup verify`'s flexible model at its defaults, and its verdict.
    pub flexible_max_ratio: Option<f64>,
    pub flexible_verdict: Option<String>,
    /// Constraints that bind (feasible), or why it is infeasible.
    pub binding: Vec<String>,
    pub reason: Option<String>,
    /// kg of gas for one inflation of every inflatable link.
    pub gas_per_inflation: f64,
    /// Complete inflations the tank gives.
    pub inflations_per_tank: u64,
}

/// The lowest pressure whose rigid plan exists (and meets `--max-duration`).
#[derive(Debug, Clone, Serialize)]
pub struct Lowest {
    /// Pa (None: not bracketed by the samples; `method` says which way).
    pub pressure: Option<f64>,
    /// How it was found.
    pub method: String,
    /// s, the plan at `pressure`.
    pub check_duration: Option<f64>,
    /// Pa, the bisection's lower end, where no plan meets the criterion, and why.
    pub below: Option<f64>,
    pub below_reason: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Study {
    pub scene: String,
    pub tank_pressure: f64,
    pub tank_volume: f64,
    /// s, `--max-duration` (None: any duration).
    pub max_duration: Option<f64>,
    pub points: Vec<Point>,
    pub lowest_feasible: Lowest,
    /// Pa, the lowest sampled pressure whose rigid-optimal plan passes the
    /// flexible model at `popup verify`'s defaults (None: none, or not checked).
    pub lowest_flexible_pass: Option<f64>,
}

/// `LO:HI:N` as N pressures, Pa.
pub fn pressures(spec: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = spec.split(':').collect();
    let bad = || {
        anyhow::anyhow!(
            "--pressure `{}`: expected LO:HI:N (Pa, Pa, count), e.g. 30000:90000:7",
            escaped(spec)
        )
    };
    let [lo, hi, n] = parts.as_slice() else {
        return Err(bad());
    };
    let (lo, hi): (f64, f64) = (
        lo.parse().map_err(|_| bad())?,
        hi.parse().map_err(|_| bad())?,
    );
    let n: usize = n.parse().map_err(|_| bad())?;
    let max = popup_model::bounds::MAX_PRESSURE_PA;
    let min = popup_model::bounds::MIN_PRESSURE_PA;
    if !(lo >= min && lo <= max && hi >= lo && hi <= max) {
        bail!(
            "--pressure `{}`: expected 1 <= LO <= HI <= {max:e} Pa",
            escaped(spec)
        );
    }
    if n == 0 || n > MAX_PRESSURES || (n == 1) != (lo == hi) {
        bail!(
            "--pressure `{}`: expected N in [2, {MAX_PRESSURES}] (or N = 1 with LO = HI)",
            escaped(spec)
        );
    }
    Ok((0..n)
        .map(|i| {
            if n == 1 {
                lo
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect())
}

pub fn run(args: &TradeoffArgs) -> Result<ExitCode> {
    let list = pressures(&args.pressure)?;
    for (flag, v) in [
        ("tank-pressure", args.tank_pressure),
        ("tank-volume", args.tank_volume),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("--{flag} {v}: expected a finite positive value");
        }
    }
    let scene = Scene::load(&args.scene)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("outputs").join(format!("tradeoff_{}", scene.name)));
    let set = OutputSet::begin(&dir)?;
    let supply = GasSupply {
        tank_pressure: args.tank_pressure,
        tank_volume: args.tank_volume,
        ..Default::default()
    };
    let tubes = tubes_of(&scene)?;
    let flex = !args.no_flex_check;
    let points = list
        .par_iter()
        .map(|&p| point(&args.scene, &scene, p, &tubes, &supply, set.path(), flex))
        .collect::<Result<Vec<_>>>()?;
    if let Some(t) = args.max_duration {
        if !(t.is_finite() && t > 0.0) {
            bail!("--max-duration {t}: expected a finite positive duration, s");
        }
    }
    let lowest = lowest_feasible(&args.scene, &scene, &points, args.max_duration)?;
    let study = Study {
        scene: scene.name.clone(),
        tank_pressure: args.tank_pressure,
        tank_volume: args.tank_volume,
        max_duration: args.max_duration,
        lowest_flexible_pass: lowest_pass(&points),
        points,
        lowest_feasible: lowest,
    };
    let json = serde_json::to_string_pretty(&study)? + "\n";
    write_atomic(&set.path().join("tradeoff.json"), json.as_bytes())?;
    for (name, svg) in plots(&study)? {
        write_atomic(&set.path().join(name), svg.as_bytes())?;
    }
    set.commit()?;
    if args.json {
        out!("{json}");
    } else {
        out!("{}", table(&study, &dir));
    }
    Ok(ExitCode::SUCCESS)
}

/// The lowest sampled pressure whose plan passes the flexible model.
fn lowest_pass(points: &[Point]) -> Option<f64> {
    points
        .iter()
        .find(|p| p.flexible_verdict.as_deref() == Some("pass"))
        .map(|p| p.pressure)
}

/// Every inflatable link of the scene's robot as a tube (for the gas).
fn tubes_of(scene: &Scene) -> Result<Vec<Tube>> {
    let model = popup_model::robot::load_robot(&scene.robot.urdf)
        .with_context(|| format!("cannot load robot {}", scene.robot.urdf.display()))?;
    model
        .inflatables()
        .iter()
        .map(|i| i.tube())
        .collect::<Result<Vec<_>, _>>()
        .with_context(|| format!("{}: inflatable links", scene.robot.urdf.display()))
}

/// The plan at pressure `p`, and its figures.
fn point(
    scene_path: &Path,
    scene: &Scene,
    p: f64,
    tubes: &[Tube],
    supply: &GasSupply,
    staging: &Path,
    flex: bool,
) -> Result<Point> {
    let s = scene.at_pressure(p);
    let gas_per_inflation = inflation_gas_mass(tubes, p, supply)?;
    let inflations = inflations_per_tank(tubes, p, supply)?;
    let plan = plan_scene_with(&s, PlanSettings::of_scene(&s))
        .with_context(|| format!("{}: planning at {p} Pa failed", scene_path.display()))?;
    let mut pt = Point {
        pressure: p,
        feasible: false,
        duration: None,
        rigid_max_ratio: None,
        flexible_max_ratio: None,
        flexible_verdict: None,
        binding: Vec::new(),
        reason: None,
        gas_per_inflation,
        inflations_per_tank: inflations,
    };
    if let Some(why) = popup_api::plan::infeasible(&plan) {
        pt.reason = Some(why);
        return Ok(pt);
    }
    pt.feasible = true;
    pt.duration = Some(plan.retimed.checked.outcome.duration);
    pt.rigid_max_ratio = plan.retimed.max_ratio.as_ref().map(|m| m.value);
    pt.binding = plan
        .retimed
        .binding
        .iter()
        .map(|b| b.constraint.clone())
        .collect();
    if flex {
        // As if written beside the output: the plan's inputs resolve from there.
        let file = plan_file(&plan, &s, staging, "popup tradeoff")
            .with_context(|| format!("cannot hash the inputs of {}", scene_path.display()))?;
        let report = flex_check::verify_default(&staging.join("plan.json"), &file, None)
            .with_context(|| format!("{}: verifying the plan at {p} Pa", scene_path.display()))?;
        pt.flexible_max_ratio = report.margins.max_moment_ratio.as_ref().map(|m| m.value);
        pt.flexible_verdict = Some(report.verdict.clone());
    }
    Ok(pt)
}

/// Relative width at which the bisection for the lowest pressure stops.
pub const BISECTION_TOLERANCE: f64 = 1e-3;

/// Whether the rigid plan at `p` meets the study's criterion: a trajectory
/// exists and, with a budget, it is no longer than the budget. Its duration,
/// or why not.
fn meets(
    scene_path: &Path,
    scene: &Scene,
    p: f64,
    budget: Option<f64>,
) -> Result<Result<f64, String>> {
    let s = scene.at_pressure(p);
    let plan = plan_scene_with(&s, PlanSettings::of_scene(&s))
        .with_context(|| format!("{}: planning at {p} Pa failed", scene_path.display()))?;
    if let Some(why) = popup_api::plan::infeasible(&plan) {
        return Ok(Err(why));
    }
    let d = plan.retimed.checked.outcome.duration;
    Ok(match budget {
        Some(t) if d > t => Err(format!("{d:.2} s > the {t} s budget")),
        _ => Ok(d),
    })
}

/// The lowest pressure whose rigid plan exists (and meets `--max-duration`):
/// bisection between the highest sample below the first that meets it and
/// that sample, each step a plan at that pressure, to
/// [`BISECTION_TOLERANCE`]; both ends are reported (a plan at the lower
/// fails, at the upper meets it).
fn lowest_feasible(
    scene_path: &Path,
    scene: &Scene,
    points: &[Point],
    budget: Option<f64>,
) -> Result<Lowest> {
    let ok = |p: &Point| p.feasible && budget.is_none_or(|t| p.duration.is_some_and(|d| d <= t));
    let what = match budget {
        Some(t) => format!("a plan of at most {t} s"),
        None => "a plan".to_string(),
    };
    let none = |method: String| Lowest {
        pressure: None,
        method,
        check_duration: None,
        below: None,
        below_reason: None,
    };
    let Some(first_ok) = points.iter().position(ok) else {
        return Ok(none(format!("no sampled pressure gives {what}: raise HI")));
    };
    if first_ok == 0 {
        return Ok(none(format!(
            "every sampled pressure gives {what}: the lowest lies below {} Pa{}",
            points[0].pressure,
            if budget.is_none() {
                " (without gravity a slow enough motion holds at any pressure: give --max-duration)"
            } else {
                ""
            }
        )));
    }
    let (mut lo, mut hi) = (points[first_ok - 1].pressure, points[first_ok].pressure);
    let mut lo_reason = points[first_ok - 1].reason.clone().unwrap_or_else(|| {
        format!(
            "{:.2} s over the budget",
            points[first_ok - 1].duration.unwrap_or(f64::NAN)
        )
    });
    let mut hi_duration = points[first_ok].duration.unwrap_or(f64::NAN);
    let mut steps = 0;
    while (hi - lo) > BISECTION_TOLERANCE * hi {
        let mid = 0.5 * (lo + hi);
        match meets(scene_path, scene, mid, budget)? {
            Ok(d) => (hi, hi_duration) = (mid, d),
            Err(why) => (lo, lo_reason) = (mid, why),
        }
        steps += 1;
    }
    Ok(Lowest {
        pressure: Some(hi),
        method: format!(
            "bisection between {} and {} Pa, {steps} plans, to {BISECTION_TOLERANCE:e} relative",
            points[first_ok - 1].pressure,
            points[first_ok].pressure
        ),
        check_duration: Some(hi_duration),
        below: Some(lo),
        below_reason: Some(lo_reason),
    })
}

fn plots(study: &Study) -> Result<Vec<(&'static str, String)>> {
    let feasible: Vec<(f64, f64)> = study
        .points
        .iter()
        .filter_map(|p| p.duration.map(|d| (p.pressure * 1e-3, d)))
        .collect();
    let gas: Vec<(f64, f64)> = study
        .points
        .iter()
        .map(|p| (p.pressure * 1e-3, p.gas_per_inflation * 1e3))
        .collect();
    let boundary = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.1), b.max(p.1))
            });
        match study.lowest_feasible.pressure {
            Some(p) if lo.is_finite() => vec![(p * 1e-3, lo), (p * 1e-3, hi)],
            _ => Vec::new(),
        }
    };
    let (b1, b2) = (boundary(&feasible), boundary(&gas));
    let chart = |title: &str, y: &str, name: &str, pts: &[(f64, f64)], b: &[(f64, f64)]| {
        let mut series = vec![Series::new(name, pts)];
        if !b.is_empty() {
            series.push(Series::new("lowest feasible pressure", b));
        }
        render_svg(
            &Chart {
                title: title.into(),
                x_label: "link pressure [kPa]".into(),
                y_label: y.into(),
                series,
                ..Default::default()
            },
            900 + crate::plot::LEGEND_WIDTH,
            500,
        )
    };
    Ok(vec![
        (
            "duration.svg",
            chart(
                &format!("{}: plan duration against pressure", study.scene),
                "duration [s]",
                "feasible plans",
                &feasible,
                &b1,
            )?,
        ),
        (
            "gas.svg",
            chart(
                &format!("{}: gas per inflation against pressure", study.scene),
                "gas per inflation [g]",
                "all links",
                &gas,
                &b2,
            )?,
        ),
    ])
}

fn table(study: &Study, dir: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "popup tradeoff: {} -> {}", study.scene, dir.display());
    let _ = writeln!(
        s,
        "  {:>10}  {:>10}  {:>7}  {:>9}  {:>9}  {:>11}  binding",
        "p [Pa]", "T [s]", "rigid", "flexible", "gas [g]", "inflations"
    );
    for p in &study.points {
        let f = |v: Option<f64>, prec: usize| v.map_or("-".to_string(), |v| format!("{v:.prec$}"));
        let flex = match (&p.flexible_max_ratio, &p.flexible_verdict) {
            (Some(r), Some(v)) if v != "pass" => format!("{r:.3} FAIL"),
            (r, _) => f(*r, 3),
        };
        let what = if p.feasible {
            p.binding.join(", ")
        } else {
            format!("infeasible: {}", p.reason.as_deref().unwrap_or("?"))
        };
        let _ = writeln!(
            s,
            "  {:>10.0}  {:>10}  {:>7}  {:>9}  {:>9.3}  {:>11}  {}",
            p.pressure,
            f(p.duration, 2),
            f(p.rigid_max_ratio, 3),
            flex,
            p.gas_per_inflation * 1e3,
            p.inflations_per_tank,
            escaped(&what)
        );
    }
    let l = &study.lowest_feasible;
    match l.pressure {
        Some(p) => {
            let _ = writeln!(
                s,
                "  lowest feasible pressure: {p:.0} Pa, plan {:.2} s ({}); at {:.0} Pa: {}",
                l.check_duration.unwrap_or(f64::NAN),
                l.method,
                l.below.unwrap_or(f64::NAN),
                escaped(l.below_reason.as_deref().unwrap_or("-"))
            );
        }
        None => {
            let _ = writeln!(s, "  lowest feasible pressure: {}", l.method);
        }
    }
    if let Some(p) = study.lowest_flexible_pass {
        let _ = writeln!(
            s,
            "  lowest sampled pressure whose rigid-optimal plan passes the flexible model: {p:.0} Pa"
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_ranges_parse_and_bad_ones_name_the_flag() {
        assert_eq!(
            pressures("1000:3000:3").unwrap(),
            vec![1000.0, 2000.0, 3000.0]
        );
        assert_eq!(pressures("5e4:5e4:1").unwrap(), vec![5e4]);
        for bad in [
            "1000:3000",
            "a:b:c",
            "0:1000:3",
            "3000:1000:3",
            "1000:3000:0",
            "1000:3000:1",
            "1:2:100000",
        ] {
            let e = pressures(bad).unwrap_err().to_string();
            assert!(e.contains("--pressure"), "{bad}: {e}");
        }
    }
}
