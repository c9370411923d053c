//! Monte-Carlo campaigns: plan a scene once, verify N defect samples.
//! What `popup campaign` runs and `popup.campaign` returns.
//!
//! Defaults: the defects spec is `campaigns/<scene name>.toml` beside the
//! scene ([`default_spec`]); samples start from the plan's handover pose
//! ([`handover`], the terminal capture only) or from its start.

use popup_model::planfile::PlanFile;
use popup_model::robot::load_robot;
use popup_model::scene::Scene;
use popup_verifier::campaign::sample::draw;
use popup_verifier::campaign::summary::SampleRecord;
use popup_verifier::campaign::{
    plan_sha256, CampaignContext, CampaignHeader, CampaignModel, CampaignSpec, CampaignStart,
    CampaignSummary, Fidelity, Shard,
};
use popup_verifier::capture::CaptureMode;
use popup_verifier::replay::{handover_plan, load_inputs};
use popup_verifier::robot::build::resolve_flex_model;
use popup_verifier::robot::check_defect_names;
use popup_verifier::settings::VerifySettings;
use std::path::{Path, PathBuf};

use crate::plan::{plan_checked, PlanOptions};
use crate::{ApiError, Observer};

/// The default defects spec of a scene: `campaigns/<scene name>.toml` beside it.
pub fn default_spec(scene_path: &Path, scene: &Scene) -> Result<PathBuf, ApiError> {
    let p = scene_path
        .parent()
        .unwrap_or(Path::new("."))
        .join("campaigns")
        .join(format!("{}.toml", scene.name));
    if !p.exists() {
        return Err(ApiError::Input {
            file: scene_path.to_path_buf(),
            message: format!(
                "no defects spec for scene `{}`: {} does not exist; pass a defects spec file",
                scene.name,
                p.display()
            ),
        });
    }
    Ok(p)
}

/// What a campaign runs.
#[derive(Debug, Clone)]
pub struct CampaignRequest {
    pub samples: usize,
    pub seed: u64,
    /// Defects spec [default: [`default_spec`]].
    pub spec: Option<PathBuf>,
    pub shard: Option<Shard>,
    pub settings: VerifySettings,
    pub mode: CaptureMode,
    pub from: CampaignStart,
    /// The flexible model of the samples (default: reduced, validated).
    pub fidelity: Fidelity,
}

impl CampaignRequest {
    /// `popup campaign`'s defaults for `samples` samples of seed `seed`.
    pub fn new(samples: usize, seed: u64) -> Self {
        CampaignRequest {
            samples,
            seed,
            spec: None,
            shard: None,
            settings: VerifySettings::default(),
            mode: CaptureMode::VisualServo,
            from: CampaignStart::Handover,
            fidelity: Fidelity::default(),
        }
    }
}

/// A campaign set up: the plan made once, the plan every sample replays
/// (and where it sits), the context that draws and runs the samples.
pub struct Campaign {
    /// The scene's plan.
    pub plan: PlanFile,
    /// The plan the samples replay and its path (the handover plan's is
    /// `handover_plan.json` beside `plan.json`; the caller writes it).
    pub replayed: (PathBuf, PlanFile),
    pub spec_path: PathBuf,
    pub header: CampaignHeader,
    pub context: CampaignContext,
}

/// The plan the samples replay from `from`, and its path in `plan_dir`.
pub fn handover(plan_dir: &Path, full: &PlanFile, from: CampaignStart) -> (PathBuf, PlanFile) {
    match from {
        CampaignStart::Start => (plan_dir.join("plan.json"), full.clone()),
        CampaignStart::Handover => (plan_dir.join("handover_plan.json"), handover_plan(full)),
    }
}

/// A request checked against its scene before any planning: the spec read
/// and its names found on the scene's robot.
#[derive(Debug, Clone)]
pub struct CheckedRequest {
    pub spec_path: PathBuf,
    pub spec: CampaignSpec,
}

fn campaign_err(
    context: String,
) -> impl FnOnce(popup_verifier::campaign::CampaignError) -> ApiError {
    move |source| ApiError::Campaign {
        context,
        source: Box::new(source),
    }
}

/// Checks the request against the scene (minutes of planning come after).
pub fn check(
    scene_path: &Path,
    scene: &Scene,
    req: &CampaignRequest,
) -> Result<CheckedRequest, ApiError> {
    if req.samples == 0 {
        return Err(ApiError::argument("samples", 0, "at least 1 sample"));
    }
    let spec_path = match &req.spec {
        Some(p) => p.clone(),
        None => default_spec(scene_path, scene)?,
    };
    let spec = CampaignSpec::load(&spec_path).map_err(campaign_err("defects spec".into()))?;
    let robot = load_robot(&scene.robot.urdf).map_err(|e| ApiError::Input {
        file: scene.robot.urdf.clone(),
        message: format!("cannot load robot: {e}"),
    })?;
    let first = draw(&spec, req.seed, 0, &spec_path)
        .map_err(campaign_err(spec_path.display().to_string()))?;
    check_defect_names(&robot, &first.defects(&spec_path)).map_err(|e| {
        ApiError::verifier(
            format!("{}: does not fit the scene's robot", spec_path.display()),
            e,
        )
    })?;
    Ok(CheckedRequest { spec_path, spec })
}

/// Sets up the campaign's runs on the scene's plan `full` (made for `plan_dir`).
pub fn prepare_with_plan(
    checked: CheckedRequest,
    scene: &Scene,
    req: &CampaignRequest,
    plan_dir: &Path,
    full: PlanFile,
) -> Result<Campaign, ApiError> {
    let CheckedRequest { spec_path, spec } = checked;
    let (plan_path, plan) = handover(plan_dir, &full, req.from);
    let (model, urdf, scene_loaded) =
        load_inputs(&plan_path, &plan).map_err(|e| ApiError::verifier("plan inputs", e))?;
    let flex_model = CampaignModel::choose(
        req.fidelity,
        &req.settings,
        resolve_flex_model(&model, &req.settings),
    );
    let header = CampaignHeader {
        scene: scene.name.clone(),
        scene_sha256: full.inputs.scene.as_ref().map(|h| h.sha256.clone()),
        plan_name: full.name.clone(),
        plan_sha256: plan_sha256(&full).map_err(campaign_err("plan hash".into()))?,
        from: req.from,
        capture_mode: req.mode,
        seed: req.seed,
        n_samples: req.samples,
        spec: spec.clone(),
        settings: req.settings.clone(),
        model: flex_model,
    };
    let context = CampaignContext {
        plan_path: plan_path.clone(),
        plan: plan.clone(),
        model,
        urdf: Some(urdf),
        scene: scene_loaded,
        settings: req.settings.clone(),
        flex_model,
        mode: req.mode,
        spec,
        spec_file: spec_path.clone(),
        seed: req.seed,
    };
    context.check().map_err(campaign_err(format!(
        "{}: cannot set up the campaign's runs",
        spec_path.display()
    )))?;
    Ok(Campaign {
        plan: full,
        replayed: (plan_path, plan),
        spec_path,
        header,
        context,
    })
}

/// [`check`], plan the scene for `plan_dir` ([`plan_checked`]), [`prepare_with_plan`].
pub fn prepare(
    scene_path: &Path,
    scene: &Scene,
    req: &CampaignRequest,
    plan_dir: &Path,
    obs: &dyn Observer,
) -> Result<Campaign, ApiError> {
    let checked = check(scene_path, scene, req)?;
    let planned = plan_checked(scene_path, scene, plan_dir, PlanOptions::default(), obs)?;
    prepare_with_plan(checked, scene, req, plan_dir, planned.file)
}

impl Campaign {
    /// The sample indices of the request (its shard's, or all).
    pub fn indices(&self, req: &CampaignRequest) -> Vec<usize> {
        match req.shard {
            Some(s) => s.indices(req.samples),
            None => (0..req.samples).collect(),
        }
    }

    /// Runs the request's samples (rayon), calling `progress` after each,
    /// and summarises them.
    pub fn run(
        &self,
        req: &CampaignRequest,
        progress: &(dyn Fn(&SampleRecord) + Sync),
    ) -> CampaignSummary {
        let records = self.context.run_samples(&self.indices(req), progress);
        CampaignSummary::build(self.header.clone(), req.shard, records)
    }
}
