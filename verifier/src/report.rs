//! The verification report (`report.json`) and time series (`timeseries.csv`).

use serde::{Deserialize, Serialize};

use crate::defects::Defects;
use crate::settings::{FlexModel, VerifySettings};

/// Schema version of [`Report`].
pub const REPORT_SCHEMA_VERSION: u32 = 1;

/// What was violated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// Bending moment ≥ M_w (or M_w / SF) at a virtual joint: wrinkling alarm.
    Wrinkling,
    /// Bending moment ≥ M_c: collapse.
    Collapse,
    /// A robot part closer to a scene body than the clearance tolerance.
    Collision,
    /// A joint at its peak torque for longer than the tolerance.
    TorqueSaturation,
    /// EE farther from the plan's EE than the tolerance.
    EeError,
    /// Joint tracking error above the tolerance (only if one is set).
    Tracking,
    /// Free base moved or turned beyond the tolerance.
    BaseDrift,
    /// Total momentum of the free system drifted beyond the tolerance.
    MomentumDrift,
    /// The simulation produced non-finite values.
    Numerical,
    /// The terminal capture ended without a grasp within the scene's tolerances.
    Grasp,
}

/// One violation episode: from `t_start` to `t_end`, worst at `t_worst`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    pub kind: ViolationKind,
    /// Where: link and position along it, joint, or body pair.
    pub at: String,
    /// s
    pub t_start: f64,
    pub t_end: f64,
    pub t_worst: f64,
    /// Worst value and its limit (units of the kind: ratio, m, s, rad, ...).
    pub value: f64,
    pub limit: f64,
}

/// A margin: value, time and place.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Margin {
    pub value: f64,
    pub t: f64,
    pub at: String,
}

/// Worst values of the run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Margins {
    /// Largest bending / M_w (or / allowed with `apply_safety_factor`).
    pub max_moment_ratio: Option<Margin>,
    /// Largest bending / M_c.
    pub max_collapse_ratio: Option<Margin>,
    /// Largest EE error vs the plan's EE, m.
    pub max_ee_error: Option<Margin>,
    /// EE offset from the rigid kinematics at the measured joint state at the
    /// end of the run, m (the flexible-vs-rigid difference of Sec. 4.2).
    pub final_ee_flex_offset: Option<Margin>,
    /// Smallest clearance robot ↔ scene, m.
    pub min_clearance: Option<Margin>,
    /// Largest joint tracking error, rad.
    pub max_tracking_error: Option<Margin>,
    /// Largest |τ| / peak torque.
    pub max_torque_ratio: Option<Margin>,
    /// Largest link tip deflection, m.
    pub max_deflection: Option<Margin>,
    /// Free base: largest position drift (m) and attitude drift (rad).
    pub max_base_drift: Option<Margin>,
    pub max_base_attitude_drift: Option<Margin>,
    /// Free base, zero gravity: largest momentum drift relative to the largest
    /// sum of the parts' momenta; linear and angular.
    pub linear_momentum_drift: Option<Margin>,
    pub angular_momentum_drift: Option<Margin>,
}

/// One flexible link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkReport {
    pub link: String,
    /// Replay pressure, Pa.
    pub pressure: f64,
    /// N·m at the replay pressure.
    pub wrinkling_moment: f64,
    pub collapse_moment: f64,
    pub allowed_moment: f64,
    /// Simulated free length, m.
    pub length: f64,
    /// Virtual joints (stations).
    pub virtual_joints: usize,
    /// Largest bending moment, N·m, where and when.
    pub max_moment: f64,
    pub max_moment_t: f64,
    pub max_moment_x: f64,
}

/// `report.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub schema_version: u32,
    pub generator: String,
    /// The plan file as given, and its name.
    pub plan: String,
    pub plan_name: String,
    pub robot: String,
    /// `pass` or `fail`.
    pub verdict: String,
    /// The plan's inputs had changed and `--force` was given.
    pub forced: bool,
    /// The inputs that had changed (paths as recorded in the plan).
    pub changed_inputs: Vec<String>,
    pub violations: Vec<Violation>,
    pub margins: Margins,
    pub links: Vec<LinkReport>,
    /// Link model used and whether the base floats.
    pub flex_model: FlexModel,
    pub free_base: bool,
    pub ee_frame: String,
    pub terminal_controller: String,
    /// The EE-error tolerance used, m.
    pub ee_tolerance: f64,
    /// Scene bodies not checked for collision (meshes).
    pub unchecked_bodies: Vec<String>,
    /// s
    pub simulated_time: f64,
    pub wall_time: f64,
    pub settings: VerifySettings,
    pub defects: Defects,
    /// The terminal capture (visual servoing or open loop), when one ran.
    #[serde(default)]
    pub capture: Option<CaptureReport>,
    /// The simulated model's modes at the start pose and the time step's effect.
    #[serde(default)]
    pub modal: Option<ModalCheck>,
    /// The step-doubling estimate of the figures' numerical error
    /// ([`crate::convergence`]; `None` when the check is off).
    #[serde(default)]
    pub numerical: Option<crate::convergence::NumericalCheck>,
}

/// Modal check of the replay model (`flex::modal`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalCheck {
    /// Lowest non-rigid mode, Hz (servo loops included).
    pub first_mode_hz: Option<f64>,
    /// Lowest mode with most of its strain energy in the flexible links, Hz,
    /// at the start pose and at the end pose. (With the drives on the motor
    /// side the lowest modes are shared by drives and links, so this can be
    /// far above the first mode that bends the links; the step uses
    /// `resolved_hz`.)
    pub first_bending_hz: Option<f64>,
    pub first_bending_end_hz: Option<f64>,
    /// Integration step h = dt / substeps, s.
    pub step: f64,
    /// The frequency error of the higher of the two from rapier's implicit
    /// springs, −(2π f h)²/3.
    pub bending_frequency_error: Option<f64>,
    /// Above this frequency no mode rings (links critically damped by
    /// D = βK, or held by the drives), Hz; the step resolves every mode below.
    #[serde(default)]
    pub cutoff_hz: Option<f64>,
    /// The highest mode below the cutoff (start or end pose), Hz, and its
    /// frequency error at the step.
    #[serde(default)]
    pub resolved_hz: Option<f64>,
    #[serde(default)]
    pub resolved_frequency_error: Option<f64>,
}

/// How the terminal capture went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaptureReport {
    /// `visual_servo` or `open_loop`.
    pub mode: String,
    /// Whether the grasp conditions held (position, orientation, relative speed).
    pub grasped: bool,
    /// Time of the grasp, s (plan clock), if any.
    pub t_grasp: Option<f64>,
    /// At the grasp or at the end: EE position error to the grasp pose, m.
    pub position_error: f64,
    /// EE orientation error to the grasp pose, rad.
    pub orientation_error: f64,
    /// EE speed relative to the handle, m/s.
    pub relative_speed: f64,
    /// When the EE camera first saw the handle (switch to EE-frame control), s.
    pub t_switch: Option<f64>,
    /// At the first EE-camera detection: the largest difference between the
    /// EE-camera and base-camera joint-velocity commands, rad/s — the jump a
    /// hard switch makes there.
    pub switch_velocity_gap: f64,
    /// Largest step change of the commanded joint velocity between two control
    /// updates, rad/s (the switch discontinuity of Sec. 4.3.2; small with the blend).
    pub max_joint_velocity_jump: f64,
    /// Tolerances used: position m, orientation rad, relative speed m/s.
    pub tolerance_position: f64,
    pub tolerance_orientation: f64,
    pub tolerance_speed: f64,
    /// Time the EE had to stay within the tolerances before the grasp (the
    /// gripper closing), s.
    #[serde(default)]
    pub tolerance_hold: f64,
    /// Start of the EE's last continuous stay within the tolerances, s (the
    /// hold ran from here to `t_grasp`), if it was inside at the end.
    #[serde(default)]
    pub t_within: Option<f64>,
}

impl Report {
    /// True when no violation was found.
    pub fn passed(&self) -> bool {
        self.violations.is_empty()
    }
}

/// Time series at the record rate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeSeries {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// CSV text (header line, then one line per row; shortest round-trip floats).
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }

    /// Index of a column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// (t, value) pairs of a column.
    pub fn series(&self, name: &str) -> Vec<(f64, f64)> {
        match self.column(name) {
            Some(i) => self.rows.iter().map(|r| (r[0], r[i])).collect(),
            None => Vec::new(),
        }
    }
}
