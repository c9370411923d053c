//! Terminal capture after the plan's end (thesis Sec. 4.2–4.3.2): visual
//! servoing with the base and EE cameras, or the open-loop comparison case.
//!
//! Work in progress: [`terminal_for`] is the entry point the CLI and the
//! campaigns call; it returns the controller for a scene's task.

use popup_model::planfile::PlanFile;
use popup_model::robot::Model;
use popup_model::scene::Scene;
use serde::{Deserialize, Serialize};

use crate::control::TerminalController;
use crate::error::VerifyError;
use crate::settings::VerifySettings;

/// What runs after the plan's last sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaptureMode {
    /// Closed-loop visual servoing to the scene's goal (base camera, then the
    /// EE camera once it sees the target).
    #[default]
    VisualServo,
    /// Open loop: the rigid-model motion from the plan's end to the goal,
    /// without camera feedback (`--no-visual-servo`).
    OpenLoop,
    /// Hold the plan's last setpoint for `settle_time` (no capture).
    Hold,
}

/// The terminal controller for a plan's scene, or `None` to hold the final
/// setpoint (no scene, `Hold`, or a goal without a capture target).
pub fn terminal_for(
    _plan: &PlanFile,
    _model: &Model,
    _scene: Option<&Scene>,
    _settings: &VerifySettings,
    _mode: CaptureMode,
) -> Result<Option<Box<dyn TerminalController>>, VerifyError> {
    Ok(None)
}
