//! Verify plan files in the flexible model: what `popup verify` runs and
//! `popup.verify` returns.
//!
//! The input policy lives here: a plan whose recorded input hashes no
//! longer match its files is refused unless forced (and a forced run says
//! which inputs changed in its report); a plan without a content hash is
//! verified with a warning; a report records the SHA-256 of the plan bytes
//! it verified (the upload gate of `popup export`) and of its settings.

use popup_model::planfile::hash::{check_inputs, sha256_hex};
use popup_model::planfile::{Integrity, PlanFile, CONTENT_HASH_KEY};
use popup_model::robot::Model;
use popup_model::scene::Scene;
use popup_verifier::campaign::CampaignStart;
use popup_verifier::capture::{terminal_for, CaptureMode};
use popup_verifier::defects::Defects;
use popup_verifier::progress::ProgressSlot;
use popup_verifier::replay::{handover_plan, load_inputs, run_all, Job, Outcome};
use popup_verifier::settings::VerifySettings;
use std::path::{Path, PathBuf};

use crate::{ApiError, Observer};

/// A defect set: defects from one or more files, named after their stems.
#[derive(Debug, Clone)]
pub struct DefectSet {
    pub name: String,
    pub defects: Defects,
    /// The files, as given.
    pub files: Vec<String>,
}

impl DefectSet {
    /// The set of `files` (applied in order).
    pub fn load(files: &[PathBuf]) -> Result<Self, ApiError> {
        let defects = Defects::load(files).map_err(|e| ApiError::verifier("defect set", e))?;
        Ok(DefectSet {
            name: popup_verifier::defects::set_name(files),
            defects,
            files: files.iter().map(|f| f.display().to_string()).collect(),
        })
    }
}

/// `name`, or `name-2`, `name-3`, ... : the first not in `taken`.
pub fn distinct_name(name: &str, taken: &[String]) -> String {
    let mut candidate = name.to_string();
    let mut k = 1;
    while taken.contains(&candidate) {
        k += 1;
        candidate = format!("{name}-{k}");
    }
    candidate
}

/// The verifier settings of a settings file (missing keys default) with
/// `segments` applied, validated.
pub fn load_settings(
    file: Option<&Path>,
    segments: Option<usize>,
) -> Result<VerifySettings, ApiError> {
    let mut s = match file {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|source| ApiError::Io {
                file: p.to_path_buf(),
                source,
            })?;
            toml::from_str::<VerifySettings>(&text).map_err(|e| ApiError::Input {
                file: p.to_path_buf(),
                message: format!("invalid verifier settings: {e}"),
            })?
        }
        None => VerifySettings::default(),
    };
    if let Some(n) = segments {
        s.n_segments = n;
    }
    s.validate().map_err(|e| match file {
        Some(p) => ApiError::Input {
            file: p.to_path_buf(),
            message: format!("verifier settings: {e}"),
        },
        None => ApiError::verifier("verifier settings", e),
    })?;
    Ok(s)
}

/// A plan file read and checked against its inputs, ready to replay.
#[derive(Clone)]
pub struct LoadedPlan {
    pub path: PathBuf,
    /// The plan to replay (from the handover: the plan's end at rest).
    pub plan: PlanFile,
    /// SHA-256 of the plan file's bytes.
    pub sha256: String,
    /// Inputs that changed since planning (non-empty only when forced).
    pub changed: Vec<String>,
    pub model: Model,
    pub urdf: urdf_rs::Robot,
    pub scene: Option<Scene>,
}

/// The warning for a plan without `content_sha256` (`command`: the subcommand).
pub fn unstamped_warning(command: &str, plan: &Path) -> String {
    format!(
        "popup {command}: warning: {}: no `{CONTENT_HASH_KEY}` (a plan from an older popup, or built by hand): an edit of it cannot be detected; re-plan to stamp it",
        plan.display()
    )
}

fn short(h: &str) -> String {
    h.chars().take(12).collect()
}

/// Reads `plan_path` under the input policy (module docs).
pub fn load_plan(
    plan_path: &Path,
    from: CampaignStart,
    force: bool,
    obs: &dyn Observer,
) -> Result<LoadedPlan, ApiError> {
    let (plan, integrity) = PlanFile::load_checked(plan_path).map_err(|e| ApiError::Input {
        file: plan_path.to_path_buf(),
        message: e.to_string(),
    })?;
    let bytes = std::fs::read(plan_path).map_err(|source| ApiError::Io {
        file: plan_path.to_path_buf(),
        source,
    })?;
    admit(
        plan_path,
        plan,
        integrity,
        sha256_hex(&bytes),
        from,
        force,
        obs,
    )
}

/// A plan file's text (not read from disk) as if it sat at `plan_path`
/// (its inputs resolve from there), under the input policy.
pub fn load_plan_text(
    plan_path: &Path,
    text: &str,
    from: CampaignStart,
    force: bool,
    obs: &dyn Observer,
) -> Result<LoadedPlan, ApiError> {
    let (plan, integrity) = PlanFile::from_json(plan_path, text).map_err(|e| ApiError::Input {
        file: plan_path.to_path_buf(),
        message: e.to_string(),
    })?;
    admit(
        plan_path,
        plan,
        integrity,
        sha256_hex(text.as_bytes()),
        from,
        force,
        obs,
    )
}

/// The input policy on a parsed plan.
fn admit(
    plan_path: &Path,
    plan: PlanFile,
    integrity: Integrity,
    sha256: String,
    from: CampaignStart,
    force: bool,
    obs: &dyn Observer,
) -> Result<LoadedPlan, ApiError> {
    if integrity == Integrity::Unstamped {
        obs.warn(&unstamped_warning("verify", plan_path));
    }
    let changed = check_inputs(plan_path, &plan);
    if !changed.is_empty() && !force {
        return Err(ApiError::ChangedInputs {
            plan: plan_path.to_path_buf(),
            changed: changed
                .iter()
                .map(|c| {
                    format!(
                        "{} (recorded {}, now {})",
                        c.path.display(),
                        short(&c.expected),
                        c.found.as_deref().map_or("unreadable".into(), short)
                    )
                })
                .collect(),
        });
    }
    let (model, urdf, scene) =
        load_inputs(plan_path, &plan).map_err(|e| ApiError::verifier("plan inputs", e))?;
    let plan = match from {
        CampaignStart::Start => plan,
        CampaignStart::Handover => handover_plan(&plan),
    };
    Ok(LoadedPlan {
        path: plan_path.to_path_buf(),
        plan,
        sha256,
        changed: changed
            .iter()
            .map(|c| c.path.display().to_string())
            .collect(),
        model,
        urdf,
        scene,
    })
}

/// The replay of `loaded` with `set`'s defects (none: the nominal run).
pub fn job(
    loaded: &LoadedPlan,
    set: Option<&DefectSet>,
    settings: &VerifySettings,
    mode: CaptureMode,
    progress: Option<ProgressSlot>,
) -> Result<Job, ApiError> {
    let terminal = terminal_for(
        &loaded.plan,
        &loaded.model,
        loaded.scene.as_ref(),
        settings,
        mode,
    )
    .map_err(|e| ApiError::verifier(format!("{}: terminal capture", loaded.path.display()), e))?;
    Ok(Job {
        plan_path: loaded.path.clone(),
        plan: loaded.plan.clone(),
        model: loaded.model.clone(),
        urdf: Some(loaded.urdf.clone()),
        scene: loaded.scene.clone(),
        defects: set.map(|s| s.defects.clone()).unwrap_or_default(),
        settings: settings.clone(),
        changed_inputs: loaded.changed.clone(),
        forced: !loaded.changed.is_empty(),
        terminal,
        progress,
    })
}

/// Stamps a finished run's report with what it verified: the plan bytes,
/// the settings and the defect files.
pub fn stamp(out: &mut Outcome, loaded: &LoadedPlan, set: Option<&DefectSet>) {
    out.report.plan_file_sha256 = Some(loaded.sha256.clone());
    out.report.settings_sha256 = Some(sha256_hex(
        serde_json::to_string(&out.report.settings)
            .unwrap_or_default()
            .as_bytes(),
    ));
    out.report.defect_files = set.map_or(Vec::new(), |s| s.files.clone());
}

/// Runs prepared jobs in parallel (rayon), stamping each report.
pub fn run_jobs(
    jobs: Vec<(Job, &LoadedPlan, Option<&DefectSet>)>,
) -> Vec<Result<Outcome, ApiError>> {
    let (jobs, meta): (Vec<Job>, Vec<_>) = jobs.into_iter().map(|(j, l, s)| (j, (l, s))).unzip();
    run_all(jobs)
        .into_iter()
        .zip(meta)
        .map(|(res, (loaded, set))| {
            let mut out =
                res.map_err(|e| ApiError::verifier(loaded.path.display().to_string(), e))?;
            stamp(&mut out, loaded, set);
            Ok(out)
        })
        .collect()
}

/// What [`verify`] replays.
#[derive(Debug, Clone)]
pub struct VerifyRequest {
    /// Defect sets (empty: the nominal run only).
    pub defects: Vec<DefectSet>,
    pub settings: VerifySettings,
    pub mode: CaptureMode,
}

impl Default for VerifyRequest {
    fn default() -> Self {
        VerifyRequest {
            defects: Vec::new(),
            settings: VerifySettings::default(),
            mode: CaptureMode::VisualServo,
        }
    }
}

/// Verifies a loaded plan with every defect set of `req` (in parallel);
/// one outcome per set, in order (the nominal run alone without sets).
pub fn verify(loaded: &LoadedPlan, req: &VerifyRequest) -> Result<Vec<Outcome>, ApiError> {
    let sets: Vec<Option<&DefectSet>> = if req.defects.is_empty() {
        vec![None]
    } else {
        req.defects.iter().map(Some).collect()
    };
    let mut jobs = Vec::new();
    for set in sets {
        jobs.push((
            job(loaded, set, &req.settings, req.mode, None)?,
            loaded,
            set,
        ));
    }
    run_jobs(jobs).into_iter().collect()
}
