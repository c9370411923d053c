//! Monte-Carlo campaigns (`popup campaign`): sample defect distributions,
//! verify every sample of one plan in parallel, summarise.
//!
//! - [`spec`] — the defects spec (`scenes/campaigns/*.toml`): defect keys with distributions.
//! - [`distribution`] — fixed / uniform / (truncated) normal values and their draws.
//! - [`sample`] — deterministic sampling: sample seeds (SplitMix64), one ChaCha8 stream per key.
//! - [`fidelity`] — the model the samples run: the full one, or a reduced one validated on every 100th sample.
//! - [`run`] — [`run::CampaignContext`]: the job of a sample ([`run::sample_job`]), rayon runs.
//! - [`summary`] — `campaign.json`: records, pass rate with the Wilson interval, worst margins.
//! - [`shard`] — `--shard i/n` slices and [`shard::merge`].
//! - [`junit`] — JUnit XML of campaigns and verify runs.
//! - [`error`] — [`error::CampaignError`].

pub mod distribution;
pub mod error;
pub mod fidelity;
pub mod junit;
pub mod run;
pub mod sample;
pub mod shard;
pub mod spec;
pub mod summary;

pub use error::CampaignError;
pub use fidelity::{CampaignModel, Fidelity};
pub use run::{sample_job, CampaignContext, CampaignStart};
pub use shard::{merge, Shard};
pub use spec::CampaignSpec;
pub use summary::{CampaignHeader, CampaignSummary, SampleRecord, SampleVerdict};

use popup_model::planfile::hash::sha256_hex;
use popup_model::planfile::PlanFile;

/// SHA-256 of a plan's content, independent of where the plan was written:
/// the plan's JSON with the input paths blanked (their SHA-256 kept). An
/// error if the plan cannot be serialised (never the hash of nothing).
pub fn plan_sha256(plan: &PlanFile) -> Result<String, CampaignError> {
    let mut p = plan.clone();
    for h in [
        p.inputs.scene.as_mut(),
        Some(&mut p.inputs.urdf),
        p.inputs.sidecar.as_mut(),
        p.inputs.path.as_mut(),
    ]
    .into_iter()
    .flatten()
    {
        h.path.clear();
    }
    let json = serde_json::to_string(&p).map_err(|e| CampaignError::Serialize {
        what: format!("plan `{}`", plan.name),
        message: e.to_string(),
    })?;
    Ok(sha256_hex(json.as_bytes()))
}
