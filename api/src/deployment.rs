//! The deployment and withdrawal around a plan (`[deployment]` scenes, thesis Sec. 2.1.2):
//! computed before the task is planned, so a tank that cannot supply the mission or an
//! unroll that would wrinkle a link fails at once ([`ApiError::Infeasible`], naming the
//! link, the stage, the pressures and the gas, and what would make it feasible), and
//! recorded in plan.json `deployment` once the task's duration is known
//! ([`popup_model::planfile::deployment`]).

use std::path::Path;

use popup_model::beam::collapse::CollapseSettings;
use popup_model::deployment::{
    plan_arm_deployment, ArmDeployment, ArmDeploymentError, ArmDeploymentInput,
};
use popup_model::scene::Scene;
use popup_planner::plan::{formulation, RobotSetup};

use crate::{ApiError, Observer};

/// The scene's deployment (None without `[deployment]`), or why it cannot be made.
pub fn prepare(
    scene_path: &Path,
    scene: &Scene,
    obs: &dyn Observer,
) -> Result<Option<ArmDeployment>, ApiError> {
    let Some(spec) = &scene.deployment else {
        return Ok(None);
    };
    obs.stage("deployment and withdrawal on the pneumatic line");
    let setup = RobotSetup::new(scene).map_err(|e| {
        ApiError::planner(format!("{}: loading the robot", scene_path.display()), e)
    })?;
    let input = ArmDeploymentInput {
        sequence: spec.sequence,
        line: spec.line_settings(scene.inflation.as_ref()),
        gas: spec.gas,
        mission: spec.mission,
        unroll_angle: spec.unroll_angle,
        collapse: CollapseSettings {
            formulation: formulation(scene.wrinkling.formulation),
            ..CollapseSettings::default()
        },
        safety_factor: scene.wrinkling.safety_factor,
    };
    match plan_arm_deployment(&setup.model, &setup.q0, &setup.gravity, &input) {
        Ok(d) => Ok(Some(d)),
        Err(e @ (ArmDeploymentError::TankShort { .. } | ArmDeploymentError::Wrinkling { .. })) => {
            Err(ApiError::Infeasible {
                input: scene_path.to_path_buf(),
                reason: e.to_string(),
            })
        }
        Err(e) => Err(ApiError::Input {
            file: scene_path.to_path_buf(),
            message: e.to_string(),
        }),
    }
}
