//! `popup robust SCENE --samples N --seed S [--target P] [--defects-spec FILE]
//! [--settings FILE] [--pressure PA] [--max-rounds K] [-o DIR] [--json]`: a plan robust to
//! the defects of the scene's campaign spec — iterated plan–campaign rounds
//! ([`popup_api::robust`]) until the pass rate's lower 95 % bound reaches the
//! target. Prints the nominal and the robust plan side by side (duration,
//! pass rate with its interval, worst margins) and writes into DIR (default
//! `outputs/robust_<scene>/`) `round_<k>/plan.json` and `round_<k>/campaign.json`
//! for every round and `robust.json` (the outcome), as one set.
//! Exit 0 when the target is reached, 1 when not (the rounds ran out, or
//! slowing down cannot help: the reason is printed), 2 on bad input.

use anyhow::Result;
use clap::Args;
use popup_api::campaign::CampaignRequest;
use popup_api::robust::{robust_plan, RobustRequest, RobustRound, RobustStatus};
use popup_model::scene::Scene;
use popup_verifier::campaign::CampaignStart;
use popup_verifier::capture::CaptureMode;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::campaign::FromArg;
use crate::fsutil::{write_atomic, OutputSet};
use crate::progress::{Stage, StageObserver};

/// A plan robust to the defects of a campaign spec.
#[derive(Debug, Args)]
pub struct RobustArgs {
    /// Scene file (TOML, see scenes/README.md).
    pub scene: PathBuf,
    /// Samples per round's campaign (the target needs n >= 3.84 t/(1 - t)).
    #[arg(long)]
    pub samples: usize,
    /// Campaign seed (the same samples every round).
    #[arg(long)]
    pub seed: u64,
    /// Pass rate the lower 95 % bound must reach.
    #[arg(long, default_value_t = 0.95)]
    pub target: f64,
    /// Defects spec [default: campaigns/<scene name>.toml beside the scene].
    #[arg(long = "defects-spec", value_name = "FILE")]
    pub defects_spec: Option<PathBuf>,
    /// Verifier settings (TOML; keys of `VerifySettings`).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Cells per inflatable link of the distributed model [default: 10].
    #[arg(long)]
    pub segments: Option<usize>,
    /// Flexible model of the campaigns' samples (as `popup campaign --fidelity`).
    #[arg(long, value_enum, default_value = "reduced")]
    pub fidelity: super::campaign::FidelityArg,
    /// Where each sample starts (default: the whole plan, where the defects act).
    #[arg(long, value_enum, default_value = "start")]
    pub from: FromArg,
    /// Inflation pressure of every inflatable link, Pa [default: the
    /// scene's]: a design point of `popup tradeoff` (the campaign's
    /// `pressure_scale` draws around it).
    #[arg(long, value_name = "PA")]
    pub pressure: Option<f64>,
    /// Plan–campaign rounds at most (the nominal one included).
    #[arg(long, default_value_t = 4)]
    pub max_rounds: usize,
    /// Output directory [default: outputs/robust_<scene name>/].
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print robust.json instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Run `popup robust`.
pub fn run(args: &RobustArgs) -> Result<ExitCode> {
    let mut scene = Scene::load(&args.scene)?;
    if let Some(p) = args.pressure {
        if !(p.is_finite() && p > 0.0) {
            anyhow::bail!("--pressure {p}: expected a finite pressure > 0 Pa");
        }
        scene = scene.at_pressure(p);
    }
    let req = RobustRequest {
        campaign: CampaignRequest {
            spec: args.defects_spec.clone(),
            settings: super::verify::load_settings(args.settings.as_deref(), args.segments)?,
            mode: CaptureMode::VisualServo,
            from: match args.from {
                FromArg::Start => CampaignStart::Start,
                FromArg::Handover => CampaignStart::Handover,
            },
            fidelity: args.fidelity.into(),
            ..CampaignRequest::new(args.samples, args.seed)
        },
        target: args.target,
        max_rounds: args.max_rounds,
    };
    req.validate()?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("outputs").join(format!("robust_{}", scene.name)));
    let set = OutputSet::begin(&dir)?;
    let staged = set.path().to_path_buf();
    let obs = StageObserver {
        stage: Stage::default(),
        indent: "  ",
    };
    let shown = obs.stage.ticker("popup robust");
    let round_dir = |k: usize| staged.join(format!("round_{}", k + 1));
    let outcome = robust_plan(&args.scene, &scene, &req, &round_dir, &obs)?;
    drop(shown);
    for (k, r) in outcome.rounds.iter().enumerate() {
        let d = round_dir(k);
        write_atomic(&d.join("plan.json"), r.plan.to_json().as_bytes())?;
        write_atomic(&d.join("campaign.json"), r.summary.to_json().as_bytes())?;
    }
    let json = format!("{}\n", serde_json::to_string_pretty(&outcome)?);
    write_atomic(&staged.join("robust.json"), json.as_bytes())?;
    set.commit()?;
    if args.json {
        out!("{json}");
    } else {
        out!("{}", table(&outcome, &args.scene, &dir));
    }
    Ok(match outcome.status {
        RobustStatus::Reached => ExitCode::SUCCESS,
        _ => ExitCode::from(1),
    })
}

fn cell(r: &RobustRound) -> [String; 6] {
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or("-".into(), f);
    [
        format!("{:.3}", r.dynamic_scale),
        format!("{:.2}", r.duration),
        format!(
            "{}/{} ({})",
            r.passed,
            r.evaluated,
            opt(r.pass_rate, &|p| format!("{:.3}", p))
        ),
        format!("[{:.3}, {:.3}]", r.pass_rate_ci95[0], r.pass_rate_ci95[1]),
        opt(r.max_moment_ratio, &|m| format!("{m:.3}")),
        opt(r.max_ee_error, &|e| format!("{:.1}", e * 1e3)),
    ]
}

fn table(o: &popup_api::robust::RobustOutcome, scene: &Path, dir: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "popup robust: {} (target: lower 95 % bound of the pass rate >= {})",
        scene.display(),
        o.target
    );
    let _ = writeln!(
        s,
        "  {:<8} {:>7} {:>10} {:>16} {:>18} {:>11} {:>12}  failures",
        "round", "scale", "duration", "passed", "95 % interval", "max M/M_w", "max EE [mm]"
    );
    for (k, r) in o.rounds.iter().enumerate() {
        let c = cell(r);
        let name = if k == 0 {
            "nominal".to_string()
        } else {
            format!("{}", k + 1)
        };
        let fails: Vec<String> = r
            .failures_by_kind
            .iter()
            .map(|(k, n)| format!("{k:?} {n}"))
            .collect();
        let _ = writeln!(
            s,
            "  {name:<8} {:>7} {:>10} {:>16} {:>18} {:>11} {:>12}  {}",
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
            c[5],
            if fails.is_empty() {
                "none".into()
            } else {
                fails.join(", ")
            }
        );
    }
    let _ = match &o.status {
        RobustStatus::Reached => writeln!(
            s,
            "  reached: round {} is the robust plan ({:.2} s against the nominal {:.2} s)",
            o.rounds.len(),
            o.last().duration,
            o.nominal().duration
        ),
        RobustStatus::Futile { why } => writeln!(s, "  NOT reached: {why}"),
        RobustStatus::Unvalidated { why } => writeln!(s, "  NOT decided: {why}"),
        RobustStatus::Infeasible { dynamic_scale, why } => writeln!(
            s,
            "  NOT reached: slowing to dynamic scale {dynamic_scale:.3} has no feasible plan: {why}"
        ),
        RobustStatus::RoundsExhausted => writeln!(
            s,
            "  NOT reached after {} rounds (raise --max-rounds)",
            o.rounds.len()
        ),
    };
    let _ = writeln!(
        s,
        "  wrote:  {}/{{robust.json, round_<k>/plan.json, round_<k>/campaign.json}}",
        dir.display()
    );
    s
}
