//! Plan a scene and check the plan in the flexible model: what `popup plan`
//! prints and writes, and what `popup.plan` returns.
//!
//! The plan is verified at `popup verify`'s defaults and planned again with
//! tighter dynamic limits until the flexible model passes it
//! ([`crate::flex_check`]); `flex_check = false` skips that (the plan file
//! then has no `margins.flexible`). Nothing is written here: the plan file
//! records its inputs relative to `dir`, the folder it is meant for.

use popup_model::planfile::PlanFile;
use popup_model::scene::task::Compensation;
use popup_model::scene::Scene;
use popup_planner::plan::{compensate, plan_file, plan_scene_with, PlanSettings, ScenePlan};
use popup_planner::timescale::{Solver, Status};
use std::fmt::Write as _;
use std::path::Path;

use crate::fallback::{fallback_warning, needs_fallback, take_fallback};
use crate::flex_check::{self, Decision, Rounds};
use crate::{ApiError, Observer};

/// How [`plan_checked`] plans.
#[derive(Debug, Clone, Copy)]
pub struct PlanOptions {
    /// Verify in the flexible model and slow down until it passes.
    pub flex_check: bool,
    /// Starting factor on the dynamic limits, (0, 1].
    pub dynamic_scale: f64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            flex_check: true,
            dynamic_scale: 1.0,
        }
    }
}

impl PlanOptions {
    /// Checks that the dynamic scale is in (0, 1].
    pub fn validate(&self) -> Result<(), ApiError> {
        if !(self.dynamic_scale > 0.0 && self.dynamic_scale <= 1.0) {
            return Err(ApiError::argument(
                "dynamic_scale",
                self.dynamic_scale,
                "a factor in (0, 1]",
            ));
        }
        Ok(())
    }
}

/// A plan that passed its checks: the planner's result, the plan file and
/// the flexible-check rounds (one line each).
pub struct Planned {
    pub plan: ScenePlan,
    pub file: PlanFile,
    pub rounds: Vec<String>,
}

/// `popup plan`'s default output folder of a scene: `outputs/<scene name>/`.
pub fn default_dir(scene: &Scene) -> std::path::PathBuf {
    Path::new("outputs").join(&scene.name)
}

/// Plans `scene` (read from `scene_path`) for a plan file in `dir`.
pub fn plan_checked(
    scene_path: &Path,
    scene: &Scene,
    dir: &Path,
    options: PlanOptions,
    obs: &dyn Observer,
) -> Result<Planned, ApiError> {
    options.validate()?;
    let deployment = crate::deployment::prepare(scene_path, scene, obs)?;
    let failed = |e: popup_planner::plan::PlanError| {
        ApiError::planner(format!("{}: planning failed", scene_path.display()), e)
    };
    let generator = format!("popup {}", env!("CARGO_PKG_VERSION"));
    let mut settings = PlanSettings::of_scene(scene);
    settings.dynamic_scale = options.dynamic_scale;
    let mut rounds = Rounds::default();
    let plan_path = dir.join("plan.json");
    loop {
        obs.stage(&format!(
            "route and time scaling, round {} (dynamic scale {:.3})",
            rounds.verifies + 1,
            settings.dynamic_scale
        ));
        let mut plan = plan_scene_with(scene, settings.clone()).map_err(failed)?;
        if settings.time_scaling.solver != Solver::Ra && needs_fallback(&plan.retimed.checked) {
            let mut ra = settings.clone();
            ra.time_scaling.solver = Solver::Ra;
            let alt = plan_scene_with(scene, ra).map_err(failed)?;
            if take_fallback(&plan.retimed.checked, &alt.retimed.checked) {
                obs.warn(&fallback_warning(&plan.retimed.checked));
                rounds.lines.push(format!(
                    "scale {:.3}: the convex solver did not solve cleanly, reachability (ra) used",
                    settings.dynamic_scale
                ));
                plan = alt;
            }
        }
        for w in &plan.retimed.checked.outcome.warnings {
            obs.warn(w);
        }
        if let Some(message) = infeasible(&plan) {
            let tightened = if settings.dynamic_scale < 1.0 && !rounds.lines.is_empty() {
                format!(
                    " (after {} flexible-check round(s) that scaled the dynamic limits to {:.3}: {})",
                    rounds.lines.len(),
                    settings.dynamic_scale,
                    rounds.lines.join("; ")
                )
            } else if settings.dynamic_scale < 1.0 {
                format!(
                    " (with the dynamic limits, and the allowed wrinkling moment, scaled to {:.3})",
                    settings.dynamic_scale
                )
            } else {
                String::new()
            };
            return Err(ApiError::Infeasible {
                input: scene_path.to_path_buf(),
                reason: format!("no feasible trajectory: {message}{tightened}"),
            });
        }
        let mut file = plan_file(&plan, scene, dir, &generator).map_err(|e| {
            ApiError::planner(
                format!("cannot hash the inputs of {}", scene_path.display()),
                e,
            )
        })?;
        file.deployment = deployment.as_ref().map(|d| d.record(file.duration));
        if scene.task.compensation == Compensation::Elastostatic {
            obs.stage("elastostatic compensation");
            compensate(
                &plan.setup.model,
                plan.setup.ee,
                &plan.setup.gravity,
                &[],
                scene.task.compensation_window,
                &mut file,
            )
            .map_err(|e| {
                ApiError::planner(
                    format!("{}: elastostatic compensation", scene_path.display()),
                    e,
                )
            })?;
        }
        // The flexible check is about the inflatable links' bending: a robot
        // without any has nothing to check (`popup verify` still replays it).
        if !options.flex_check || plan.setup.model.inflatables().is_empty() {
            return finish(plan, file, rounds.lines, dir);
        }
        let subject = flex_check::Subject {
            input: scene_path,
            noun: "plan",
            rounds_of: "plan and verify",
        };
        let scheme = (
            settings.dynamic_scale,
            settings.shaper.as_ref(),
            settings.sampling.rate_hz,
        );
        match rounds.check(&plan_path, &mut file, scheme, obs, &subject)? {
            Decision::Accept => return finish(plan, file, rounds.lines, dir),
            Decision::Reshape(shaper) => settings.shaper = Some(shaper),
            Decision::Rescale(scale) => settings.dynamic_scale = scale,
        }
    }
}

/// Never hand out a plan that `popup verify` would refuse.
fn finish(
    plan: ScenePlan,
    file: PlanFile,
    rounds: Vec<String>,
    dir: &Path,
) -> Result<Planned, ApiError> {
    let at = dir.join("plan.json");
    file.validate(&at).map_err(|e| ApiError::Input {
        file: at.clone(),
        message: format!("refusing to write an invalid plan: {e}"),
    })?;
    Ok(Planned { plan, file, rounds })
}

/// The reason a plan is infeasible (None if optimal): the binding
/// constraint, where, and what would make it feasible.
pub fn infeasible(plan: &ScenePlan) -> Option<String> {
    let r = &plan.retimed;
    match &r.checked.outcome.status {
        Status::Optimal => {
            let tol = plan.settings.sampling.tolerance;
            let report = r.checked.report.as_ref()?;
            (report.max_violation > tol).then(|| {
                let (t, s, what) = report.worst.clone().unwrap_or((f64::NAN, f64::NAN, "?".into()));
                format!(
                    "the sampled trajectory violates `{what}` by {:.3e} (relative, tolerance {tol}) at \
                     t = {t:.3} s, s = {s:.4}, after {} grid refinements",
                    report.max_violation, r.checked.refinements
                )
            })
        }
        Status::Infeasible {
            stage,
            s,
            constraint,
            detail,
        } => {
            let mut m = format!(
                "constraint `{constraint}` cannot hold at s = {s:.4} (grid stage {stage}, before any \
                 time is assigned: t is undefined): {detail}"
            );
            if let Some(a) = plan
                .setup
                .limits
                .base
                .as_ref()
                .and_then(|b| b.advice(constraint))
            {
                let _ = write!(m, "; {a}");
            }
            if let Some(a) = &r.pressure_advice {
                let p: Vec<String> = a
                    .pressures
                    .iter()
                    .map(|(l, p)| format!("{l} {:.0} Pa", p))
                    .collect();
                let _ = write!(
                    m,
                    "; wrinkling binds: raise the pressure x{:.3} ({}) for a {:.1} s plan",
                    a.scale,
                    p.join(", "),
                    a.duration
                );
            } else if let Some(n) = &r.pressure_note {
                let _ = write!(m, "; {n}");
            }
            Some(m)
        }
        Status::SolverFailure { clarabel_status } => {
            Some(format!("the convex solver failed ({clarabel_status})"))
        }
    }
}
