//! Running a campaign's samples: one [`Job`] per sample ([`sample_job`], the
//! single place that decides what a sample runs), in parallel with rayon,
//! results in index order.

use std::path::PathBuf;

use popup_model::planfile::PlanFile;
use popup_model::robot::Model;
use popup_model::scene::Scene;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::error::CampaignError;
use super::fidelity::{CampaignModel, FullModelCheck};
use super::sample::{draw, Sample};
use super::spec::CampaignSpec;
use super::summary::SampleRecord;
use crate::capture::{terminal_for, CaptureMode};
use crate::defects::Defects;
use crate::error::VerifyError;
use crate::replay::{run, Job};
use crate::robot::build_robot;
use crate::settings::VerifySettings;

/// Where each sample starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CampaignStart {
    /// The plan's first sample: the whole plan, then the terminal capture.
    Start,
    /// The plan's end (the handover pose, [`crate::replay::handover_plan`]) in
    /// static equilibrium: the terminal capture only.
    #[default]
    Handover,
}

/// What every sample shares.
pub struct CampaignContext {
    /// The verified plan (the handover plan with [`CampaignStart::Handover`]) and its file.
    pub plan_path: PathBuf,
    pub plan: PlanFile,
    pub model: Model,
    pub urdf: Option<urdf_rs::Robot>,
    pub scene: Option<Scene>,
    /// The full model's settings.
    pub settings: VerifySettings,
    /// The flexible model the samples run (reduced: validated on some against `settings`).
    pub flex_model: CampaignModel,
    pub mode: CaptureMode,
    pub spec: CampaignSpec,
    /// The spec file (recorded as the defects' source; errors name it).
    pub spec_file: PathBuf,
    pub seed: u64,
}

/// The verification job of one drawn sample: the one function that decides
/// what a campaign sample runs (plan, robot, scene, settings, terminal
/// controller). The settings are [`CampaignModel::sample_settings`]'s.
pub fn sample_job(ctx: &CampaignContext, defects: Defects) -> Result<Job, VerifyError> {
    job_with(ctx, defects, ctx.flex_model.sample_settings(&ctx.settings))
}

/// The same sample on the full model (the campaign's settings as given): the
/// validation run of a reduced-model campaign.
pub fn full_model_job(ctx: &CampaignContext, defects: Defects) -> Result<Job, VerifyError> {
    job_with(ctx, defects, ctx.settings.clone())
}

fn job_with(
    ctx: &CampaignContext,
    defects: Defects,
    settings: VerifySettings,
) -> Result<Job, VerifyError> {
    let terminal = terminal_for(
        &ctx.plan,
        &ctx.model,
        ctx.scene.as_ref(),
        &settings,
        ctx.mode,
    )?;
    Ok(Job {
        plan_path: ctx.plan_path.clone(),
        plan: ctx.plan.clone(),
        model: ctx.model.clone(),
        urdf: ctx.urdf.clone(),
        scene: ctx.scene.clone(),
        defects,
        settings,
        changed_inputs: Vec::new(),
        forced: false,
        terminal,
        progress: None,
    })
}

impl CampaignContext {
    /// Draws sample `index`.
    pub fn draw(&self, index: usize) -> Result<Sample, CampaignError> {
        draw(&self.spec, self.seed, index, &self.spec_file)
    }

    /// Checks before the campaign that the spec's names fit the robot and the
    /// settings are valid: draws sample 0 and builds its robot (no stepping).
    pub fn check(&self) -> Result<(), CampaignError> {
        let s = self.draw(0)?;
        build_robot(
            &self.model,
            &self.plan,
            self.scene.as_ref(),
            &s.defects(&self.spec_file),
            &self.settings,
        )?;
        // The terminal controller must be constructible too.
        sample_job(self, Defects::default())?;
        Ok(())
    }

    /// Runs one sample; a verifier error is recorded in the sample. A sample
    /// the model validates ([`CampaignModel::validates`]) runs on the full
    /// model too (the two runs in parallel), recorded in `full_model`.
    pub fn run_sample(&self, index: usize) -> SampleRecord {
        let sample = match self.draw(index) {
            Ok(s) => s,
            Err(e) => return SampleRecord::error(index, self.seed, e.to_string()),
        };
        let defects = || sample.defects(&self.spec_file);
        let record = |outcome: Result<crate::replay::Outcome, VerifyError>| match outcome {
            Ok(out) => (
                SampleRecord::from_report(&sample, &out.report),
                Some(out.report),
            ),
            Err(e) => (SampleRecord::error_of(&sample, e.to_string()), None),
        };
        let reduced = || record(sample_job(self, defects()).and_then(run));
        if !self.flex_model.validates(index) {
            return reduced().0;
        }
        let full = || record(full_model_job(self, defects()).and_then(run));
        let ((mut r, _), (f, report)) = rayon::join(reduced, full);
        r.full_model = Some(match report {
            Some(rep) => FullModelCheck::new(&f, &rep),
            None => FullModelCheck::refused(&f),
        });
        r
    }

    /// Runs the samples `indices` in parallel (rayon); `progress` is called
    /// after each one (from the worker threads). Records in the order of `indices`.
    pub fn run_samples(
        &self,
        indices: &[usize],
        progress: &(dyn Fn(&SampleRecord) + Sync),
    ) -> Vec<SampleRecord> {
        indices
            .par_iter()
            .map(|&i| {
                let r = self.run_sample(i);
                progress(&r);
                r
            })
            .collect()
    }
}
