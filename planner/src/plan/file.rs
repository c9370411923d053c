//! The plan file (`plan.json`) and the fixed-rate CSV of a [`ScenePlan`].

use std::path::Path;

use popup_model::planfile::hash::hashed_file;
use popup_model::planfile::{
    LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins, PlanPayload,
    PLAN_SCHEMA_VERSION,
};
use popup_model::scene::{PayloadPhase, Scene};
use serde_json::json;

use super::scene_plan::ScenePlan;
use crate::timescale::Status;

/// The status text of a plan file: `optimal` (or `almost_solved`,
/// `post_check_failed`: [`crate::timescale::CheckedScaling::status_name`]),
/// or the outcome's status.
fn status_text(checked: &crate::timescale::CheckedScaling) -> String {
    match &checked.outcome.status {
        Status::Optimal => checked.status_name().into(),
        Status::Infeasible {
            stage,
            s,
            constraint,
            detail,
        } => format!("infeasible: {constraint} at stage {stage} (s = {s}): {detail}"),
        Status::SolverFailure { clarabel_status } => format!("solver failure: {clarabel_status}"),
    }
}

/// The plan file of `plan` made from `scene`, to be written in directory `dir` (input
/// paths are stored relative to it). `generator` is e.g. `popup 0.1.0`.
pub fn plan_file(
    plan: &ScenePlan,
    scene: &Scene,
    dir: &Path,
    generator: &str,
) -> std::io::Result<PlanFile> {
    let setup = &plan.setup;
    let model = &setup.model;
    let r = &plan.retimed;
    let payload = scene
        .payload
        .as_ref()
        .filter(|p| p.held_from == PayloadPhase::Start)
        .map(|p| PlanPayload {
            link: p.frame.clone(),
            mass: p.mass,
            com: p.com,
            inertia: p.inertia,
        });
    let w = setup.limits.wrinkling.as_ref();
    let pressures = model
        .inflatables()
        .iter()
        .enumerate()
        .map(|(i, infl)| LinkPressure {
            link: model.bodies()[infl.body].name.clone(),
            pressure: w
                .and_then(|w| w.pressures.get(i).copied())
                .unwrap_or(f64::NAN),
        })
        .collect();
    let formulation = serde_json::to_value(scene.wrinkling.formulation)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    let base = &scene.robot.base;
    Ok(PlanFile {
        schema_version: PLAN_SCHEMA_VERSION,
        generator: generator.to_string(),
        name: scene.name.clone(),
        inputs: PlanInputs {
            scene: Some(hashed_file(dir, &scene.source)?),
            urdf: hashed_file(dir, &scene.robot.urdf)?,
            sidecar: match popup_model::robot::load::has_sidecar(&scene.robot.urdf) {
                Some(s) => Some(hashed_file(dir, &s)?),
                None => None,
            },
            path: None,
        },
        robot: model.name().to_string(),
        joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(),
        conditions: PlanConditions {
            gravity: [setup.gravity.x, setup.gravity.y, setup.gravity.z],
            base_xyz: base.xyz,
            base_rpy: base.rpy,
            payload,
            pressures,
            formulation,
            safety_factor: scene.wrinkling.safety_factor,
        },
        sections: r.sections.clone(),
        limits: json!({
            "robot": setup.limits,
            "joint_lower": setup.lower.as_slice(),
            "joint_upper": setup.upper.as_slice(),
            "clearance": scene.planner.clearance,
        }),
        settings: json!({
            "planner": scene.planner,
            "plan": plan.settings,
            "request": plan.request_kind,
            "route": plan.route.kind,
            "knots": plan.route.knots.len(),
            "densified": plan.route.densified,
            "grid_points": r.checked.outcome.grid.len(),
            "grid_refinements": r.checked.refinements,
            "warnings": r.checked.outcome.warnings,
            // The solver that answered where `auto` chose (null otherwise).
            "time_scaling_solver": r.checked.outcome.solver_used,
        }),
        status: status_text(&r.checked),
        duration: r.checked.outcome.duration,
        // The thesis' law (Eq. 4.11) is the inflatable arm's comparison.
        thesis_law_duration: plan
            .thesis_law_duration
            .filter(|_| !model.inflatables().is_empty()),
        binding: r.binding.clone(),
        margins: PlanMargins {
            max_moment_ratio: r.max_ratio.clone(),
            min_clearance: plan.min_clearance.clone(),
            camera: plan.camera.clone(),
            flexible: None,
            max_base_force_ratio: r.max_base_force_ratio.clone(),
            max_base_torque_ratio: r.max_base_torque_ratio.clone(),
        },
        rate: plan.settings.sampling.rate_hz,
        ee_frame: Some(model.frame(setup.ee).name.clone()),
        compensation: None,
        deployment: None,
        samples: r.samples.clone(),
    })
}

/// The trajectory as CSV: a header with joint names and units, then `t`, the joint
/// positions and the joint velocities of every sample (fixed rate, plus the final
/// sample at the end time). `prismatic[j]` selects m and m/s for joint j.
pub fn trajectory_csv(plan: &PlanFile, prismatic: &[bool]) -> String {
    use std::fmt::Write;
    let mut out = String::from("t [s]");
    let unit = |prismatic: bool, d: bool| match (prismatic, d) {
        (false, false) => "rad",
        (false, true) => "rad/s",
        (true, false) => "m",
        (true, true) => "m/s",
    };
    let lin = |j: usize| prismatic.get(j).copied().unwrap_or(false);
    for (j, n) in plan.joint_names.iter().enumerate() {
        let _ = write!(out, ",{n} [{}]", unit(lin(j), false));
    }
    for (j, n) in plan.joint_names.iter().enumerate() {
        let _ = write!(out, ",{n}_vel [{}]", unit(lin(j), true));
    }
    out.push('\n');
    for s in &plan.samples {
        let _ = write!(out, "{}", s.t);
        for v in s.q.iter().chain(&s.qd) {
            let _ = write!(out, ",{v}");
        }
        out.push('\n');
    }
    out
}
