//! `popup bench --campaign N`: campaign samples per minute at `popup
//! campaign`'s defaults (issue "Speed", campaigns at full fidelity): the scene
//! is planned into `outputs/bench_campaign/`, then N samples of its default
//! defects spec (seed 1, from the handover, visual-servo capture, the
//! reduced-order model with its validation on every 100th sample) run on all
//! cores, as `popup campaign SCENE --samples N --seed 1` runs them.

use anyhow::Result;
use popup_api::campaign::{check, prepare_with_plan, CampaignRequest};
use popup_model::scene::Scene;
use std::path::Path;
use std::time::Instant;

/// Runs `samples` samples of `scene_path`'s default campaign and prints the rate.
pub fn campaign_figures(scene_path: &Path, samples: usize) -> Result<()> {
    let scene = Scene::load(scene_path)?;
    let req = CampaignRequest::new(samples.max(1), 1);
    let checked = check(scene_path, &scene, &req)?;
    let plan_dir = Path::new("outputs").join("bench_campaign").join("plan");
    let (full, _) = super::plan::plan_into(scene_path, &scene, &plan_dir)?;
    let campaign = prepare_with_plan(checked, &scene, &req, &plan_dir, full)?;
    let (path, plan) = &campaign.replayed;
    crate::fsutil::write_atomic(path, plan.to_json().as_bytes())?;
    let wall = Instant::now();
    let summary = campaign.run(&req, &|_| {});
    let wall = wall.elapsed().as_secs_f64();
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let n = summary.evaluated.max(1) as f64;
    outln!();
    outln!(
        "popup campaign, {}, {} samples, seed 1, {threads} thread(s):",
        scene_path.display(),
        summary.evaluated
    );
    out!("{}", super::campaign::model_text(&summary));
    outln!(
        "  {:.1} s wall: {:.1} samples/min ({:.2} s per sample); 1000 samples in {:.1} min at this rate",
        wall,
        60.0 * n / wall,
        wall / n,
        1000.0 * wall / n / 60.0
    );
    Ok(())
}
