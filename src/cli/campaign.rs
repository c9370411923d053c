//! `popup campaign SCENE --samples N --seed S [--defects-spec FILE] [-o DIR] [--shard i/n]
//! [--junit FILE] [--no-visual-servo] [--from start|handover] [--segments N]
//! [--settings FILE] [--json]`: plan the scene once, draw N defect samples
//! from the spec, verify each (rayon), and write into DIR (default
//! `outputs/campaign_<scene>/`, with `--shard i/n` `…/shard_<i>_of_<n>/`):
//!
//! - `plan/` — the plan (`popup plan`'s files) and, from the handover,
//!   `plan/handover_plan.json` (the plan every sample verifies);
//! - `campaign.json` — [`popup_verifier::campaign::summary`]: byte-identical for
//!   a single run and the merge of its shards;
//! - `timing.json` — wall time, samples per second (not in campaign.json);
//! - `hist_max_moment_ratio.svg`, `hist_ee_error.svg`, `hist_min_clearance.svg`;
//! - `worst_<margin>.defects.toml` — the defects of the sample with the worst
//!   value of each margin, for `popup verify PLAN --defects FILE`;
//! - `settings.toml` (the verifier settings used), `defects_spec.toml` (the spec).
//!
//! `popup campaign merge DIR... -o DIR [--junit FILE] [--json]` merges shards.
//! Everything is written atomically. Exit 0 every sample passed, 1 some
//! failed, 2 bad input (or a sample the verifier refused).

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use popup_api::campaign::CampaignRequest;
use popup_model::scene::Scene;
use popup_verifier::campaign::junit::campaign_xml;
use popup_verifier::campaign::sample::draw;
use popup_verifier::campaign::summary::{SampleVerdict, METRICS};
use popup_verifier::campaign::{merge, CampaignStart, CampaignSummary, Fidelity, Shard};
use popup_verifier::capture::CaptureMode;
use popup_verifier::settings::VerifySettings;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::fsutil::atomic::check_writable;
use crate::fsutil::{write_atomic, OutputSet};
use crate::plot::{render_histogram_svg, Histogram, Limit};

/// Monte-Carlo campaign of a scene (or `merge` of shards).
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct CampaignArgs {
    #[command(subcommand)]
    pub command: Option<CampaignCommand>,
    #[command(flatten)]
    pub run: RunArgs,
}

/// `popup campaign merge`.
#[derive(Debug, Subcommand)]
pub enum CampaignCommand {
    /// Merge shard outputs into the campaign.json a single run gives.
    Merge(MergeArgs),
}

/// Where each sample starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FromArg {
    /// The plan's start: the whole plan, then the terminal capture.
    Start,
    /// The plan's end (handover pose) at rest: the terminal capture only.
    Handover,
}

/// The flexible model of the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FidelityArg {
    /// 3 cells per inflatable link; every 100th sample (0, 100, ...) also runs the full
    /// model, and the campaign is validated when their figures agree within 1 %.
    Reduced,
    /// The settings' model for every sample (default 10 cells per link).
    Full,
}

impl From<FidelityArg> for Fidelity {
    fn from(f: FidelityArg) -> Self {
        match f {
            FidelityArg::Reduced => Fidelity::Reduced,
            FidelityArg::Full => Fidelity::Full,
        }
    }
}

/// `popup campaign SCENE ...`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML, see scenes/README.md).
    #[arg(required = true)]
    pub scene: Option<PathBuf>,
    /// Number of samples N (indices 0..N).
    #[arg(long, required = true)]
    pub samples: Option<usize>,
    /// Campaign seed (sample i's seed derives from it: verifier/src/campaign/sample.rs).
    #[arg(long, required = true)]
    pub seed: Option<u64>,
    /// Defects spec (TOML, scenes/campaigns/README.md) [default: campaigns/<scene name>.toml beside the scene].
    #[arg(long = "defects-spec", value_name = "FILE")]
    pub defects_spec: Option<PathBuf>,
    /// Output directory [default: outputs/campaign_<scene name>/, with --shard .../shard_<i>_of_<n>/].
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run only shard i of n (1-based): samples i-1, i-1+n, i-1+2n, ...
    #[arg(long, value_name = "i/n")]
    pub shard: Option<String>,
    /// Also write JUnit XML (one test case per sample) to FILE.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Open-loop terminal capture instead of visual servoing.
    #[arg(long)]
    pub no_visual_servo: bool,
    /// Where each sample starts.
    #[arg(long, value_enum, default_value = "handover")]
    pub from: FromArg,
    /// Cells per inflatable link of the full distributed model [default: 10].
    #[arg(long)]
    pub segments: Option<usize>,
    /// Flexible model of the samples (`reduced` changes nothing where the full model
    /// has 3 cells or fewer, or is the PRBM).
    #[arg(long, value_enum, default_value = "reduced")]
    pub fidelity: FidelityArg,
    /// Verifier settings (TOML; keys of `VerifySettings`, missing keys take defaults).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Print campaign.json instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// `popup campaign merge DIR... -o DIR`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard output directories (or their campaign.json files).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory of the merged campaign.
    #[arg(short = 'o', long = "out", value_name = "DIR", required = true)]
    pub out: PathBuf,
    /// Also write JUnit XML (one test case per sample) to FILE.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Print campaign.json instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Run `popup campaign`.
pub fn run(args: &CampaignArgs) -> Result<ExitCode> {
    match &args.command {
        Some(CampaignCommand::Merge(m)) => run_merge(m),
        None => run_campaign(&args.run),
    }
}

/// The model line (and the validation's) of the summary.
pub(crate) fn model_text(s: &CampaignSummary) -> String {
    let m = &s.campaign.model;
    let cells =
        |n: Option<usize>| n.map_or("PRBM links".to_string(), |n| format!("{n} cells/link"));
    let mut t = match m.fidelity {
        Fidelity::Full => format!("  model: full, {}\n", cells(m.cells)),
        Fidelity::Reduced => format!(
            "  model: reduced-order, {} (the full model: {}), every {}th sample also on the full model\n",
            cells(m.cells),
            cells(m.full_cells),
            m.validate_every
        ),
    };
    if let Some(v) = &s.model_validation {
        let worst: Vec<String> = v
            .worst
            .iter()
            .map(|(k, d)| {
                format!(
                    "{k} {:.2} % (sample {}: {} vs {})",
                    100.0 * d.deviation,
                    d.index,
                    number(d.reduced),
                    number(d.full)
                )
            })
            .collect();
        let _ = writeln!(
            t,
            "  validation on {} sample(s): {}",
            v.samples.len(),
            if worst.is_empty() {
                "no figures".into()
            } else {
                worst.join(", ")
            }
        );
        if v.passed {
            let _ = writeln!(
                t,
                "    VALIDATED: every figure within {:.0} % of the full model's, the same verdicts",
                100.0 * v.tolerance
            );
        } else if let Some(why) = v.why_not() {
            let _ = writeln!(
                t,
                "    NOT VALIDATED ({why}): the reduced model does not stand for the full one here; rerun with --fidelity full"
            );
        }
    }
    t
}

/// 2: a sample refused; 1: a sample failed, or the reduced model is not validated; 0.
fn exit_code(s: &CampaignSummary) -> ExitCode {
    let unvalidated = s.model_validation.as_ref().is_some_and(|v| !v.passed);
    ExitCode::from(if s.errors > 0 {
        2
    } else if s.failed > 0 || unvalidated {
        1
    } else {
        0
    })
}

fn run_campaign(args: &RunArgs) -> Result<ExitCode> {
    let scene_path = args.scene.as_deref().context("missing SCENE")?;
    let n = args.samples.context("missing --samples")?;
    let seed = args.seed.context("missing --seed")?;
    if n == 0 {
        bail!("--samples 0: expected at least 1 sample");
    }
    let scene = Scene::load(scene_path)?;
    let settings = super::verify::load_settings(args.settings.as_deref(), args.segments)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let from = match args.from {
        FromArg::Start => CampaignStart::Start,
        FromArg::Handover => CampaignStart::Handover,
    };
    let mode = if args.no_visual_servo {
        CaptureMode::OpenLoop
    } else {
        CaptureMode::VisualServo
    };
    let req = CampaignRequest {
        samples: n,
        seed,
        spec: args.defects_spec.clone(),
        shard,
        settings,
        mode,
        from,
        fidelity: args.fidelity.into(),
    };
    let dir = args.out.clone().unwrap_or_else(|| {
        let d = Path::new("outputs").join(format!("campaign_{}", scene.name));
        match shard {
            Some(s) => d.join(format!("shard_{}_of_{}", s.index, s.count)),
            None => d,
        }
    });
    // The spec's names against the scene's robot, and the JUnit target,
    // before minutes of planning.
    let checked = popup_api::campaign::check(scene_path, &scene, &req)?;
    if let Some(j) = &args.junit {
        check_writable(j)?;
    }
    // The campaign folder is one output set: staged beside `dir`, renamed
    // when complete (the plan, the records, the plots, the JUnit file).
    let set = OutputSet::begin(&dir)?;
    let staged = set.path().to_path_buf();

    // Plan once (as `popup plan` does, with its files).
    let plan_dir = staged.join("plan");
    let (full, _) = super::plan::plan_into(scene_path, &scene, &plan_dir)?;
    let campaign = popup_api::campaign::prepare_with_plan(checked, &scene, &req, &plan_dir, full)?;
    if req.from == CampaignStart::Handover {
        let (path, plan) = &campaign.replayed;
        write_atomic(path, plan.to_json().as_bytes())?;
    }
    let plan_path = campaign.replayed.0.clone();
    let spec_path = campaign.spec_path.clone();
    let ctx = &campaign.context;

    let indices = campaign.indices(&req);
    let failed = Arc::new(AtomicUsize::new(0));
    let done = Arc::new(AtomicUsize::new(0));
    let total = indices.len();
    let shown = {
        let (failed, done) = (failed.clone(), done.clone());
        crate::progress::Ticker::start(
            "popup campaign",
            Box::new(move || {
                let d = done.load(Ordering::Relaxed);
                Some((
                    Some(d as f64 / total.max(1) as f64),
                    format!(
                        "{d}/{total} samples, {} not passed",
                        failed.load(Ordering::Relaxed)
                    ),
                ))
            }),
        )
    };
    let wall = Instant::now();
    let summary = campaign.run(&req, &|r| {
        if r.verdict != SampleVerdict::Pass {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        done.fetch_add(1, Ordering::Relaxed);
    });
    let wall = wall.elapsed().as_secs_f64();
    drop(shown);

    let sim: f64 = summary
        .samples
        .iter()
        .filter_map(|s| s.simulated_time)
        .sum();
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let k = summary.evaluated.max(1) as f64;
    let timing = serde_json::json!({
        "wall_time": wall,
        "samples": summary.evaluated,
        "samples_per_second": summary.evaluated as f64 / wall.max(1e-9),
        "wall_per_sample": wall / k,
        "simulated_time_per_sample": sim / k,
        "threads": threads,
    });
    write_atomic(
        &staged.join("timing.json"),
        format!("{}\n", serde_json::to_string_pretty(&timing)?).as_bytes(),
    )?;
    write_atomic(
        &staged.join("defects_spec.toml"),
        ctx.spec.to_toml()?.as_bytes(),
    )?;
    let written = write_outputs(&staged, &summary, args.junit.as_deref(), &spec_path)?;
    set.commit()?;
    let plan_path = dir
        .join("plan")
        .join(plan_path.file_name().unwrap_or_default());
    if args.json {
        out!("{}", summary.to_json());
    } else {
        let mut text = summary_text(&summary, &dir, Some(&plan_path), &written);
        let _ = writeln!(
            text,
            "  wall {wall:.1} s: {:.2} samples/s, {:.2} s per sample on {threads} thread(s) ({:.2} s simulated per sample)",
            summary.evaluated as f64 / wall.max(1e-9),
            wall / k,
            sim / k
        );
        out!("{text}");
    }
    Ok(exit_code(&summary))
}

/// The largest campaign.json a merge reads (~1 kB per sample: 2·10⁵ samples).
const MAX_SHARD_BYTES: u64 = 256 << 20;

/// A text file of at most `max` bytes, read without allocating more (a
/// device such as /dev/zero would otherwise fill memory before the error).
fn read_bounded(file: &Path, max: u64) -> Result<String> {
    use std::io::Read;
    if std::fs::metadata(file).is_ok_and(|m| !m.is_file()) {
        bail!(
            "{}: not a regular file: not a popup campaign.json",
            file.display()
        );
    }
    let f = std::fs::File::open(file).with_context(|| format!("cannot read {}", file.display()))?;
    let mut bytes = Vec::new();
    f.take(max + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("cannot read {}", file.display()))?;
    if bytes.len() as u64 > max {
        bail!(
            "{}: larger than {} MiB: not a popup campaign.json",
            file.display(),
            max >> 20
        );
    }
    String::from_utf8(bytes).map_err(|_| {
        anyhow::anyhow!(
            "{}: not UTF-8 text: not a popup campaign.json",
            file.display()
        )
    })
}

fn run_merge(args: &MergeArgs) -> Result<ExitCode> {
    let mut shards = Vec::new();
    for d in &args.dirs {
        let file = if d.is_dir() {
            d.join("campaign.json")
        } else {
            d.clone()
        };
        let text = read_bounded(&file, MAX_SHARD_BYTES)?;
        let s: CampaignSummary = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a popup campaign.json", file.display()))?;
        if s.content_sha256.is_none() {
            errln!(
                "popup campaign merge: warning: {}: no `content_sha256` (written by an older popup): an edit of it cannot be detected",
                file.display()
            );
        }
        shards.push((file, s));
    }
    // The verified plan of the first shard, for the reproduce hint.
    let plan = args.dirs.first().and_then(|d| {
        ["plan/handover_plan.json", "plan/plan.json"]
            .iter()
            .map(|p| d.join(p))
            .find(|p| p.exists())
    });
    let from_handover = shards
        .first()
        .is_some_and(|(_, s)| s.campaign.from == CampaignStart::Handover);
    let plan = plan.filter(|p| from_handover == p.ends_with("handover_plan.json"));
    let summary = merge(shards)?;
    if let Some(j) = &args.junit {
        check_writable(j)?;
    }
    let set = OutputSet::begin(&args.out)?;
    let written = write_outputs(
        set.path(),
        &summary,
        args.junit.as_deref(),
        Path::new("campaign.json"),
    )?;
    write_atomic(
        &set.path().join("defects_spec.toml"),
        summary.campaign.spec.to_toml()?.as_bytes(),
    )?;
    set.commit()?;
    if args.json {
        out!("{}", summary.to_json());
    } else {
        out!(
            "{}",
            summary_text(&summary, &args.out, plan.as_deref(), &written)
        );
    }
    Ok(exit_code(&summary))
}

/// Writes campaign.json, the histograms, the worst samples' defect files,
/// settings.toml and the JUnit file; returns the file names written in `dir`.
fn write_outputs(
    dir: &Path,
    s: &CampaignSummary,
    junit: Option<&Path>,
    spec_file: &Path,
) -> Result<Vec<String>> {
    let mut names = Vec::new();
    let mut put = |name: &str, bytes: &[u8]| -> Result<()> {
        write_atomic(&dir.join(name), bytes)?;
        names.push(name.to_string());
        Ok(())
    };
    put("campaign.json", s.to_json().as_bytes())?;
    let settings = settings_toml(&s.campaign.settings)?;
    put("settings.toml", settings.as_bytes())?;
    for (name, svg) in histograms(s)? {
        put(name, svg.as_bytes())?;
    }
    let c = &s.campaign;
    for (metric, w) in &s.worst {
        let sample = draw(&c.spec, c.seed, w.index, spec_file)?;
        let header = format!(
            "popup campaign {} (seed {}, {} samples): sample {} (seed {}), the worst {metric} = {}\n\
             ({:?}). Reproduce: popup verify <campaign dir>/plan/{} --defects <this file> \
             --settings <campaign dir>/settings.toml",
            c.scene,
            c.seed,
            c.n_samples,
            w.index,
            w.seed,
            w.value,
            w.verdict,
            match c.from {
                CampaignStart::Handover => "handover_plan.json",
                CampaignStart::Start => "plan.json",
            }
        );
        put(
            &format!("worst_{metric}.defects.toml"),
            sample.to_toml(&header)?.as_bytes(),
        )?;
    }
    if let Some(j) = junit {
        write_atomic(j, campaign_xml(s).as_bytes())?;
    }
    Ok(names)
}

/// The settings as TOML that `--settings` reads back to the same values.
fn settings_toml(s: &VerifySettings) -> Result<String> {
    let text = toml::to_string(s).context("cannot write the verifier settings as TOML")?;
    let back: VerifySettings =
        toml::from_str(&text).context("the written verifier settings do not parse back")?;
    if &back != s {
        bail!("the verifier settings do not round-trip through TOML (an unset option with a non-empty default?)");
    }
    Ok(text)
}

fn histograms(s: &CampaignSummary) -> Result<Vec<(&'static str, String)>> {
    let n = s.samples.len();
    let bins = ((n as f64).sqrt().ceil() as usize).clamp(5, 40);
    let values = |f: &dyn Fn(&popup_verifier::campaign::SampleRecord) -> Option<f64>| -> Vec<f64> {
        s.samples.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
    };
    let ratio = values(&|r| r.margins.max_moment_ratio);
    let capture = s
        .samples
        .iter()
        .any(|r| r.margins.capture_position_error.is_some());
    let (ee, ee_title) = if capture {
        (
            values(&|r| r.margins.capture_position_error.map(|v| v * 1e3)),
            "Capture position error at the end",
        )
    } else {
        (
            values(&|r| r.margins.max_ee_error.map(|v| v * 1e3)),
            "Largest EE error vs plan",
        )
    };
    let ee_tol = s.samples.iter().find_map(|r| r.ee_tolerance);
    let clearance = values(&|r| r.margins.min_clearance);
    let title = |t: &str| format!("{}: {t} ({} samples)", s.campaign.scene, n);
    let out = vec![
        (
            "hist_max_moment_ratio.svg",
            render_histogram_svg(
                &Histogram {
                    title: title("largest M/M_w"),
                    x_label: "max M / M_w [-]".into(),
                    values: &ratio,
                    bins,
                    limits: vec![Limit {
                        name: "wrinkling".into(),
                        value: 1.0,
                    }],
                },
                900 + crate::plot::LEGEND_WIDTH,
                500,
            )?,
        ),
        (
            "hist_ee_error.svg",
            render_histogram_svg(
                &Histogram {
                    title: title(ee_title),
                    x_label: "error [mm]".into(),
                    values: &ee,
                    bins,
                    limits: ee_tol
                        .filter(|_| !capture)
                        .map(|t| Limit {
                            name: "tolerance".into(),
                            value: t * 1e3,
                        })
                        .into_iter()
                        .collect(),
                },
                900 + crate::plot::LEGEND_WIDTH,
                500,
            )?,
        ),
        (
            "hist_min_clearance.svg",
            render_histogram_svg(
                &Histogram {
                    title: title("smallest clearance to the scene"),
                    x_label: "clearance [m]".into(),
                    values: &clearance,
                    bins,
                    limits: vec![Limit {
                        name: "tolerance".into(),
                        value: s.campaign.settings.tolerances.clearance,
                    }],
                },
                900 + crate::plot::LEGEND_WIDTH,
                500,
            )?,
        ),
    ];
    Ok(out)
}

fn kind(v: &impl serde::Serialize) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// 5 decimals, or 4 significant digits in exponent form when tiny or huge.
fn number(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        format!("{v:.5}")
    } else {
        format!("{v:.4e}")
    }
}

/// The one-screen summary.
fn summary_text(
    s: &CampaignSummary,
    dir: &Path,
    plan: Option<&Path>,
    written: &[String],
) -> String {
    let c = &s.campaign;
    let mut t = String::new();
    let shard = s.shard.map_or(String::new(), |sh| format!(", shard {sh}"));
    let _ = writeln!(
        t,
        "popup campaign: {} — {} of {} samples{shard} (seed {}), from {}, capture {} -> {}",
        c.scene,
        s.evaluated,
        c.n_samples,
        c.seed,
        kind(&c.from),
        kind(&c.capture_mode),
        dir.display()
    );
    let _ = writeln!(
        t,
        "  plan {} (sha256 {}), dt {} s",
        c.plan_name,
        c.plan_sha256.chars().take(12).collect::<String>(),
        c.settings.dt
    );
    t.push_str(&model_text(s));
    let _ = writeln!(
        t,
        "  pass rate {} ({}/{}), 95 % CI [{:.3}, {:.3}] (Wilson){}",
        s.pass_rate.map_or("n/a".into(), |p| format!("{p:.3}")),
        s.passed,
        s.evaluated,
        s.pass_rate_ci95[0],
        s.pass_rate_ci95[1],
        if s.errors > 0 {
            format!("; {} sample(s) REFUSED by the verifier", s.errors)
        } else {
            String::new()
        }
    );
    if !s.failures_by_kind.is_empty() {
        let f: Vec<String> = s
            .failures_by_kind
            .iter()
            .map(|(k, n)| format!("{} {n}", kind(k)))
            .collect();
        let _ = writeln!(t, "  failing samples by kind: {}", f.join(", "));
    }
    if let Some(g) = s.grasped {
        let _ = writeln!(t, "  grasped: {g}/{}", s.evaluated);
    }
    if let Some(e) = s.samples.iter().find_map(|r| r.error.as_ref()) {
        let _ = writeln!(t, "  first error: {e}");
    }
    let _ = writeln!(t, "  worst margins (value, sample, seed, verdict):");
    for (name, _, _) in METRICS {
        if let Some(w) = s.worst.get(name) {
            let _ = writeln!(
                t,
                "    {name:<24} {:>12}  sample {:<5} seed {:<20} {}",
                number(w.value),
                w.index,
                w.seed,
                kind(&w.verdict)
            );
        }
    }
    // The worst sample to show: the first margin whose worst sample failed, else the moment ratio.
    let focus = METRICS
        .iter()
        .map(|(name, _, _)| *name)
        .find(|m| {
            s.worst
                .get(*m)
                .is_some_and(|w| w.verdict == SampleVerdict::Fail)
        })
        .or_else(|| {
            ["max_moment_ratio", "capture_position_error", "max_ee_error"]
                .into_iter()
                .find(|m| s.worst.contains_key(*m))
        });
    if let (Some(m), Some(p)) = (focus, plan) {
        let _ = writeln!(
            t,
            "  reproduce the worst {m} sample:\n    popup verify {} --defects {} --settings {}",
            p.display(),
            dir.join(format!("worst_{m}.defects.toml")).display(),
            dir.join("settings.toml").display()
        );
    }
    let _ = writeln!(t, "  wrote {}/{{{}}}", dir.display(), written.join(", "));
    t
}
