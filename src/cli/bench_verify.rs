//! `popup bench --verify`: the speed of `popup verify` on the debris capture
//! (issue "popup verify", Speed): the shipped scene is planned, then the plan
//! and its visual-servo capture are replayed with the verifier's default
//! model — 3-D (spherical) virtual joints, n = 10 cells per link, one
//! substep, the step chosen so every mode that rings shifts by ≤ 1 %, with
//! the step-doubling twin at 2h running on the other core.

use anyhow::{bail, Context, Result};
use popup_model::scene::Scene;
use popup_planner::plan::{plan_file, plan_scene};
use popup_verifier::capture::{terminal_for, CaptureMode};
use popup_verifier::defects::Defects;
use popup_verifier::replay::{load_inputs, run, Job};
use popup_verifier::settings::VerifySettings;
use std::path::Path;

/// Plans `scene` into `outputs/bench_verify/`, verifies it once and prints the figures.
pub fn verify_figures(scene_path: &Path) -> Result<()> {
    let scene = Scene::load(scene_path)?;
    let plan = plan_scene(&scene).with_context(|| format!("{}: planning", scene_path.display()))?;
    let dir = Path::new("outputs").join("bench_verify");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let generator = format!("popup {}", env!("CARGO_PKG_VERSION"));
    let file = plan_file(&plan, &scene, &dir, &generator)?;
    let plan_path = dir.join("plan.json");
    crate::fsutil::write_atomic(&plan_path, file.to_json().as_bytes())?;
    let (model, urdf, scene) = load_inputs(&plan_path, &file)?;
    let settings = VerifySettings::default();
    let terminal = terminal_for(
        &file,
        &model,
        scene.as_ref(),
        &settings,
        CaptureMode::VisualServo,
    )?;
    let cpu_before = super::cpu_steal::now();
    let out = run(Job {
        plan_path: plan_path.clone(),
        plan: file,
        model,
        urdf: Some(urdf),
        scene,
        defects: Defects::default(),
        settings: settings.clone(),
        changed_inputs: Vec::new(),
        forced: false,
        terminal,
        progress: None,
    })?;
    let steal = cpu_before
        .zip(super::cpu_steal::now())
        .and_then(|(a, b)| super::cpu_steal::steal_share(a, b));
    let r = &out.report;
    if r.wall_time <= 0.0 {
        bail!("no wall time measured");
    }
    let m = r.modal.as_ref();
    outln!();
    outln!(
        "popup verify, {} ({} cells per link, {:?} virtual joints, {} substep(s)):",
        scene_path.display(),
        settings.n_segments,
        settings.virtual_joint,
        settings.substeps
    );
    outln!(
        "  simulated {:.1} s (plan + capture) in {:.2} s wall: {:.1}x real time, verdict {}",
        r.simulated_time,
        r.wall_time,
        r.simulated_time / r.wall_time,
        r.verdict
    );
    if let Some(st) = steal {
        outln!(
            "  CPU time stolen by the host during the replay: {:.0} % (/proc/stat; the figure scales with it)",
            100.0 * st
        );
    }
    if let Some(m) = m {
        outln!(
            "  step {:.2} ms; modes resolved up to {:.3} Hz (none rings above {:.2} Hz); frequency error {:+.2} %",
            m.step * 1e3,
            m.resolved_hz.unwrap_or(f64::NAN),
            m.cutoff_hz.unwrap_or(f64::NAN),
            100.0 * m.resolved_frequency_error.unwrap_or(f64::NAN)
        );
    }
    Ok(())
}
