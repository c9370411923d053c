//! Terminal capture after the plan's end (thesis Sec. 4.2–4.3.2): visual
//! servoing with the base and EE cameras, or the open-loop comparison case.
//!
//! - [`law`] — Eqs. (4.13)–(4.17): trapezoidal velocity laws, quaternion
//!   error, right pseudo-inverse.
//! - [`target`] — the scene's goal as a capture target with tolerances.
//! - [`servo`] — [`servo::CaptureController`], the [`TerminalController`].
//!
//! [`terminal_for`] picks the controller for a plan's scene.

pub mod law;
pub mod servo;
pub mod target;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use popup_model::planfile::PlanFile;
use popup_model::robot::Model;
use popup_model::scene::Scene;
use popup_model::trapezoid;
use serde::{Deserialize, Serialize};

use crate::control::TerminalController;
use crate::error::VerifyError;
use crate::settings::VerifySettings;

pub use servo::CaptureController;
pub use target::{target_of, Target};

/// What runs after the plan's last sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaptureMode {
    /// Closed-loop visual servoing to the scene's goal (base camera, then the
    /// EE camera once it sees the target).
    #[default]
    VisualServo,
    /// The rigid-model control of Fig. 4.6 from the plan's end to the goal:
    /// base camera and rigid kinematics only, no EE camera (`--no-visual-servo`).
    OpenLoop,
    /// Hold the plan's last setpoint for `settle_time` (no capture).
    Hold,
}

fn plan_err(plan: &PlanFile, message: String) -> VerifyError {
    VerifyError::Plan {
        plan: plan.name.clone(),
        message,
    }
}

/// The terminal controller for a plan's scene, or `None` to hold the final
/// setpoint (no scene, [`CaptureMode::Hold`], or a goal without a capture
/// target: waypoint and joint paths, or no EE limits v₀/a₀ in the scene).
pub fn terminal_for(
    plan: &PlanFile,
    model: &Model,
    scene: Option<&Scene>,
    settings: &VerifySettings,
    mode: CaptureMode,
) -> Result<Option<Box<dyn TerminalController>>, VerifyError> {
    let Some(scene) = scene else { return Ok(None) };
    if mode == CaptureMode::Hold {
        return Ok(None);
    }
    let Some(target) = target_of(scene) else {
        return Ok(None);
    };
    let Some(last) = plan.samples.last() else {
        return Ok(None);
    };
    let (ee_name, _, _) = crate::robot::build::ee_frame(model, plan, Some(scene), settings)?;
    let ee = model
        .frame_id(&ee_name)
        .ok_or_else(|| plan_err(plan, format!("EE frame `{ee_name}` is not in the robot")))?;
    let camera = match &target.camera {
        Some((name, _)) => {
            let id = model.frame_id(name).ok_or_else(|| {
                plan_err(
                    plan,
                    format!(
                        "task.goal.camera.frame `{name}` of scene {} is not a frame of the robot",
                        scene.source.display()
                    ),
                )
            })?;
            let f = model.frame(id);
            Some((f.body, f.placement))
        }
        None => None,
    };
    let duration = match settings.capture.timeout {
        Some(t) => t,
        None => {
            let base = scene.robot.base.to_isometry();
            let e = &last.ee;
            let ee_end = base
                * Isometry3::from_parts(
                    Translation3::new(e.position[0], e.position[1], e.position[2]),
                    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                        e.quaternion[3],
                        e.quaternion[0],
                        e.quaternion[1],
                        e.quaternion[2],
                    )),
                );
            // The servo corrects what the plan's end leaves: the planned
            // distance to the target and up to the EE error the replay
            // tolerates (a misalignment's static offset, the links' sag).
            let f = model.frame(ee);
            let offset = crate::replay::ee_tolerance(model, f.body, &f.placement, settings);
            let d = (ee_end.translation.vector - target.pose.translation.vector).norm() + offset;
            // The law's time, or the capped gain's exponential approach from
            // d to the position tolerance, whichever is longer.
            let gain = target.gain(&settings.capture);
            let mut t = trapezoid::duration(d, target.v0, target.a0)
                .0
                .max((d / target.tol_position).max(1.0).ln() / gain);
            if target.orientation {
                let a = ee_end.rotation.angle_to(&target.pose.rotation);
                t = t.max(trapezoid::duration(a, target.omega0, target.alpha0).0);
            }
            1.5 * t + 20.0
        }
    };
    Ok(Some(Box::new(CaptureController::new(
        model.clone(),
        ee,
        camera,
        target,
        settings.capture,
        mode == CaptureMode::VisualServo,
        duration,
        last.q.clone(),
    ))))
}
