//! In-process fuzz targets: one function per input kind, calling the library
//! parse and validate functions the CLI calls on that input. A target returns
//! `Ok(())` when the input is accepted and `Err(message)` when it is refused;
//! [`run`] runs it under `catch_unwind` so that a panic is reported with the
//! input instead of ending the run.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Once;

use popup_model::planfile::PlanFile;
use popup_model::robot::{load_robot, Model, Sidecar, SourceFiles};
use popup_model::scene::Scene;
use popup_model::waypoints::parse_waypoints;
use popup_planner::collision::shape::Shape;
use popup_planner::spline::CubicSpline;
use popup_verifier::campaign::{merge, CampaignSpec, CampaignSummary, Shard};
use popup_verifier::defects::{DefectFile, Defects};
use popup_verifier::settings::VerifySettings;

/// The input kinds, each with a folder under `corpus/` and `regressions/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A scene file (`popup plan`).
    Scene,
    /// A robot URDF, with the shipped sidecar beside it.
    Urdf,
    /// A robot sidecar, with the shipped URDF beside it.
    Sidecar,
    /// A plan file (`popup verify`, `popup export`).
    Plan,
    /// A joint-path CSV (`popup retime`).
    PathCsv,
    /// A defect file (`popup verify --defects`).
    Defects,
    /// A campaign defects spec (`popup campaign --defects-spec`).
    CampaignSpec,
    /// Verifier settings (`popup verify --settings`).
    Settings,
    /// A campaign shard `campaign.json` (`popup campaign merge`).
    Shard,
    /// The `--shard i/n` argument.
    ShardArg,
}

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 10] = [
        Kind::Scene,
        Kind::Urdf,
        Kind::Sidecar,
        Kind::Plan,
        Kind::PathCsv,
        Kind::Defects,
        Kind::CampaignSpec,
        Kind::Settings,
        Kind::Shard,
        Kind::ShardArg,
    ];

    /// The folder name under `corpus/` and `regressions/`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Scene => "scene",
            Kind::Urdf => "urdf",
            Kind::Sidecar => "sidecar",
            Kind::Plan => "plan",
            Kind::PathCsv => "path_csv",
            Kind::Defects => "defects",
            Kind::CampaignSpec => "campaign_spec",
            Kind::Settings => "settings",
            Kind::Shard => "shard",
            Kind::ShardArg => "shard_arg",
        }
    }

    /// The kind of a folder name.
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// File extension of inputs of this kind.
    pub fn extension(self) -> &'static str {
        match self {
            Kind::Urdf => "urdf",
            Kind::Plan | Kind::Shard => "json",
            Kind::PathCsv => "csv",
            Kind::ShardArg => "txt",
            _ => "toml",
        }
    }
}

/// The fuzz crate's folder (`fuzz/`).
pub fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The workspace root (the shipped `scenes/` and `urdf/`).
pub fn repo_dir() -> PathBuf {
    crate_dir()
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(".."))
}

/// What a target made of an input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Accepted (parsed and valid).
    Accepted,
    /// Refused with this error message.
    Rejected(String),
    /// The target panicked with this message.
    Panicked(String),
}

/// Silence the default panic hook's output for panics caught here (the
/// message is in [`Outcome::Panicked`]); other panics print as usual.
fn quiet_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_TARGET.with(|c| c.get()) {
                default(info);
            }
        }));
    });
}

thread_local! {
    static IN_TARGET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run the target of `kind` on `input` under `catch_unwind`.
pub fn run(kind: Kind, input: &[u8]) -> Outcome {
    quiet_hook();
    IN_TARGET.with(|c| c.set(true));
    let r = catch_unwind(AssertUnwindSafe(|| target(kind, input)));
    IN_TARGET.with(|c| c.set(false));
    match r {
        Ok(Ok(())) => Outcome::Accepted,
        Ok(Err(e)) => Outcome::Rejected(e),
        Err(payload) => Outcome::Panicked(
            payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "non-string panic payload".into()),
        ),
    }
}

/// The target of `kind` without the panic guard.
pub fn target(kind: Kind, input: &[u8]) -> Result<(), String> {
    // The CLI reads every file with `read_to_string`: invalid UTF-8 is refused there.
    let text = std::str::from_utf8(input).map_err(|e| format!("not UTF-8: {e}"))?;
    match kind {
        Kind::Scene => scene(text),
        Kind::Urdf => robot(text, &shipped("urdf/popup_prototype.toml")).map(|_| ()),
        Kind::Sidecar => robot(&shipped("urdf/popup_prototype.urdf"), text).map(|_| ()),
        Kind::Plan => plan(text),
        Kind::PathCsv => path_csv(text),
        Kind::Defects => defects(text),
        Kind::CampaignSpec => campaign_spec(text),
        Kind::Settings => settings(text),
        Kind::Shard => shard(text),
        Kind::ShardArg => Shard::parse(text).map(|_| ()).map_err(|e| e.to_string()),
    }
}

fn shipped(rel: &str) -> String {
    std::fs::read_to_string(repo_dir().join(rel)).unwrap_or_default()
}

/// `popup plan`'s loading: the scene, its robot, and the parry geometry of
/// every body.
fn scene(text: &str) -> Result<(), String> {
    // As if the file were in the shipped scenes/: `../urdf/...` resolves.
    let file = repo_dir().join("scenes").join("fuzz_case.toml");
    let scene = Scene::parse(text, &file).map_err(|e| e.to_string())?;
    for b in &scene.bodies {
        let shape = Shape::from_spec(&b.name, &b.shape).map_err(|e| e.to_string())?;
        shape.geometry(&b.name).map_err(|e| e.to_string())?;
    }
    if scene.robot.urdf.is_file() {
        load_robot(&scene.robot.urdf).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// `load_robot` on text: the URDF (urdf-rs), the sidecar and their conversion.
fn robot(urdf: &str, sidecar: &str) -> Result<Model, String> {
    let files = SourceFiles::in_memory();
    let u = urdf_rs::read_from_string(urdf).map_err(|e| e.to_string())?;
    let s = Sidecar::from_toml_str(sidecar, &files.sidecar).map_err(|e| e.to_string())?;
    Model::from_parts(&u, &s, &files).map_err(|e| e.to_string())
}

fn plan(text: &str) -> Result<(), String> {
    PlanFile::from_json(Path::new("fuzz_plan.json"), text)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// `popup retime`'s reading of the path (with and without the prototype's
/// joint count) and the spline through it.
fn path_csv(text: &str) -> Result<(), String> {
    let file = Path::new("fuzz_path.csv");
    if let Ok(w) = parse_waypoints(text, file, Some(3)) {
        // `popup retime --robot`: names and limits against the prototype.
        static ROBOT: std::sync::OnceLock<Option<Model>> = std::sync::OnceLock::new();
        let robot =
            ROBOT.get_or_init(|| load_robot(repo_dir().join("urdf/popup_prototype.urdf")).ok());
        if let Some(m) = robot {
            let _ = w.check_robot(file, m);
        }
    }
    let w = parse_waypoints(text, file, None).map_err(|e| e.to_string())?;
    CubicSpline::through_waypoints(&w)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn defects(text: &str) -> Result<(), String> {
    let file = PathBuf::from("fuzz_defects.toml");
    let d = DefectFile::parse(text, &file).map_err(|e| e.to_string())?;
    let _ = Defects::combine(&[(file.clone(), d.clone()), (file, d)]);
    Ok(())
}

fn campaign_spec(text: &str) -> Result<(), String> {
    let spec = CampaignSpec::parse(text, Path::new("fuzz_spec.toml")).map_err(|e| e.to_string())?;
    let keys = spec.keys();
    // Every distribution drawn at both ends and the middle of [0, 1).
    for k in &keys {
        for u in [0.0, 0.5, 1.0 - f64::EPSILON] {
            let v = k.dist.draw(u, &k.range);
            if !v.is_finite() {
                return Err(format!("{}: drew {v}", k.key));
            }
        }
    }
    spec.to_toml().map(|_| ()).map_err(|e| e.to_string())
}

fn settings(text: &str) -> Result<(), String> {
    let s: VerifySettings = toml::from_str(text).map_err(|e| e.to_string())?;
    s.validate().map_err(|e| e.to_string())
}

/// `popup campaign merge` of the input with the corpus' other shard.
fn shard(text: &str) -> Result<(), String> {
    let mut s: CampaignSummary = serde_json::from_str(text).map_err(|e| e.to_string())?;
    // A mutated shard no longer matches its content hash: drop it (as an
    // older file without one) so that the checks behind it are reached.
    s.content_sha256 = None;
    let other = crate_dir().join("corpus/shard/shard_2_of_2.json");
    let mut shards = vec![(PathBuf::from("fuzz_shard.json"), s)];
    if let Ok(t) = std::fs::read_to_string(&other) {
        if let Ok(o) = serde_json::from_str::<CampaignSummary>(&t) {
            shards.push((other, o));
        }
    }
    merge(shards)
        .map(|m| {
            let _ = m.to_json();
        })
        .map_err(|e| e.to_string())
}

/// The seed files of `kind` (`corpus/<kind>/*`), sorted by name.
pub fn corpus(kind: Kind) -> Vec<(PathBuf, Vec<u8>)> {
    files_in(&crate_dir().join("corpus").join(kind.name()))
}

/// The regression files of `kind` (`regressions/<kind>/*`), sorted by name.
pub fn regressions(kind: Kind) -> Vec<(PathBuf, Vec<u8>)> {
    files_in(&crate_dir().join("regressions").join(kind.name()))
}

fn files_in(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e != "md"))
        .filter_map(|p| std::fs::read(&p).ok().map(|b| (p, b)))
        .collect();
    out.sort();
    out
}
