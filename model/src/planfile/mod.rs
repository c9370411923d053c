//! The plan file (`plan.json`): what `popup plan` and `popup retime -o` write and
//! `popup verify` / `popup export` read. Shared by the planner and the verifier
//! as a file format only.
//!
//! - [`PlanFile`] — inputs (with their SHA-256), robot conditions, limits,
//!   status, duration, binding constraints, margins and the samples.
//! - [`hash`] — SHA-256 of input files, and the check `verify` runs.
//! - [`deployment`](mod@deployment) — the optional `deployment` object: valve timeline,
//!   pressures, gas and the motions' wrinkling check around the task.
//! - [`check`] — the range checks [`PlanFile::load`] runs (every physical
//!   value finite and in range, the samples consistent), by key path.
//!
//! **Integrity.** [`PlanFile::to_json`] (what `popup plan`, `popup retime -o`
//! and `popup campaign` write) stamps the file with `content_sha256`: the
//! SHA-256 of the plan's canonical JSON (compact, in field order) without that
//! key. [`PlanFile::load`] recomputes it and refuses a plan edited after it was
//! written ([`PlanFileError::Edited`]); it covers every key of the file. A plan
//! without the key (older plans, plans built by hand) loads as
//! [`Integrity::Unstamped`] (the CLI warns). The stamp detects edits, it does
//! not authenticate: whoever edits the file can recompute it. The input files
//! are covered by their own SHA-256 in `inputs` ([`hash::check_inputs`]).
//!
//! Paths inside a plan are relative to the directory of the plan file (so a
//! plan and its inputs can move together); [`PlanFile::resolve`] makes them
//! usable.

pub mod check;
pub mod deployment;
pub mod hash;
pub mod resample;

use crate::scene::Issues;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Schema version of [`PlanFile`]; bumped on any incompatible change.
pub const PLAN_SCHEMA_VERSION: u32 = 1;

/// The top-level key of the content hash ([`PlanFile::to_json`]).
pub const CONTENT_HASH_KEY: &str = "content_sha256";

/// Whether a loaded plan carried a content hash (it matched: a mismatch is an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrity {
    /// `content_sha256` present and equal to the content's hash.
    Verified,
    /// No `content_sha256` (an older plan, or one built by hand): edits cannot be detected.
    Unstamped,
}

/// An input file and its SHA-256 (lower-case hex) when the plan was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HashedFile {
    /// Path relative to the plan file's directory (forward slashes).
    pub path: String,
    pub sha256: String,
}

/// The files a plan was made from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanInputs {
    /// The scene (absent for `popup retime` plans).
    pub scene: Option<HashedFile>,
    pub urdf: HashedFile,
    /// The robot's sidecar (absent for a robot without one: rigid links,
    /// the URDF's limits).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sidecar: Option<HashedFile>,
    /// The joint path CSV of `popup retime`.
    pub path: Option<HashedFile>,
}

/// A payload held by the EE link during the whole plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanPayload {
    /// URDF link it is attached to.
    pub link: String,
    /// kg
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: [f64; 3],
    /// Inertia about the COM in the link frame [ixx, iyy, izz, ixy, ixz, iyz], kg·m².
    pub inertia: [f64; 6],
}

/// The physical conditions the plan assumes (what the verifier replays in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanConditions {
    /// Gravity in the robot base frame, m/s².
    pub gravity: [f64; 3],
    /// Base pose in the world: xyz (m), rpy (rad, URDF convention).
    pub base_xyz: [f64; 3],
    pub base_rpy: [f64; 3],
    pub payload: Option<PlanPayload>,
    /// Pressure of each inflatable link, Pa, by URDF link name.
    pub pressures: Vec<LinkPressure>,
    /// Wrinkling formulation (lower-case name) and the safety factor on M_w.
    pub formulation: String,
    pub safety_factor: f64,
}

/// Pressure of one inflatable link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkPressure {
    pub link: String,
    pub pressure: f64,
}

/// A configured cross-section and its limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSection {
    pub name: String,
    /// The inflatable URDF link.
    pub link: String,
    /// N·m
    pub wrinkling_moment: f64,
    pub collapse_moment: f64,
    /// M_w / safety factor, N·m: `ratio` = bending / allowed.
    pub allowed_moment: f64,
}

/// A constraint that binds (is active within tolerance) somewhere on the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Binding {
    /// Constraint name, e.g. `wrinkling link1_root`.
    pub constraint: String,
    /// Number of grid points where it binds.
    pub points: usize,
    /// First and last s, and times, where it binds.
    pub s_first: f64,
    pub s_last: f64,
    pub t_first: f64,
    pub t_last: f64,
}

/// A margin: its value and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Margin {
    pub value: f64,
    pub t: f64,
    /// What (section name, or the pair of bodies).
    pub at: String,
}

/// The worst margins of the sampled plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanMargins {
    /// Largest bending / allowed moment ratio.
    pub max_moment_ratio: Option<Margin>,
    /// Smallest distance between robot and scene or robot and itself, m.
    pub min_clearance: Option<Margin>,
    /// How well the EE camera sees the handle at the end of the plan (grasp goals
    /// with `task.goal.camera`); absent in plans without a camera and in older plans.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraMargin>,
    /// The flexible model's verdict on this plan (`popup plan` verifies its
    /// own plan at the verifier's defaults and tightens its dynamic limits
    /// until it passes); absent in plans not checked so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flexible: Option<FlexibleMargin>,
    /// Largest ‖F‖ / allowed of the arm's reaction on a station-kept spacecraft bus
    /// (`at` = the bus); absent for a fixed base and in older plans.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_base_force_ratio: Option<Margin>,
    /// Largest ‖T‖ (about the bus COM) / allowed of that reaction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_base_torque_ratio: Option<Margin>,
}

/// What the flexible model said of a plan when it was made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlexibleMargin {
    /// `pass` or `fail` of `popup verify` at its defaults.
    pub verdict: String,
    /// Largest flexible bending moment / M_w over the links, and where.
    pub max_moment_ratio: f64,
    pub at: String,
    /// Step-doubling estimate of that ratio's numerical error.
    pub numerical_error: Option<f64>,
    /// The factor the planner's dynamic limits (wrinkling moment, joint and
    /// EE accelerations, pseudo-jerk) were scaled by to get there (1 = none).
    pub dynamic_scale: f64,
    /// Plan-and-verify rounds it took.
    pub rounds: usize,
    /// m, the EE's residual oscillation after the plan (plans without a capture),
    /// and the tolerance it was held to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual: Option<[f64; 2]>,
    /// The input shaper the motion went through for a quiet end (`zv`, `zvd`) and its
    /// design frequency, Hz; absent when not shaped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaper: Option<(String, f64)>,
}

/// The end-of-plan camera check (pinhole model, thesis Sec. 4.3.2): the corners of
/// the target's bounding box in the camera frame at the final configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraMargin {
    /// URDF frame of the camera (z = optical axis).
    pub frame: String,
    /// The scene body it must see (the handle).
    pub target: String,
    /// rad, smallest angular margin of a corner to the edge of the field of view.
    pub angular_margin: f64,
    /// rad, the margin required (`task.goal.camera.margin`).
    pub required_margin: f64,
    /// m, distance of the farthest corner from the camera.
    pub distance: f64,
    /// m, the camera's detection range (`task.goal.camera.max_range`).
    pub max_range: f64,
}

/// One section's load in a sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSample {
    /// Bending moment magnitude ‖(M_y, M_z)‖ in the section frame, N·m.
    pub moment: f64,
    /// moment / allowed moment (1.0 = at the limit).
    pub ratio: f64,
}

/// The EE in a sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EeSample {
    /// Position in the base frame, m.
    pub position: [f64; 3],
    /// Orientation in the base frame, unit quaternion [x, y, z, w].
    pub quaternion: [f64; 4],
    /// ‖v‖ m/s, ‖ω‖ rad/s, ‖a‖ m/s², ‖α‖ rad/s².
    pub speed: f64,
    pub angular_speed: f64,
    pub accel: f64,
    pub angular_accel: f64,
}

/// One sample of the trajectory (joint order of [`PlanFile::joint_names`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSample {
    pub t: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub tau: Vec<f64>,
    /// In the order of [`PlanFile::sections`].
    pub sections: Vec<SectionSample>,
    pub ee: EeSample,
}

/// `plan.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    pub schema_version: u32,
    /// `popup <version>`.
    pub generator: String,
    /// Scene name (file stem) or path name.
    pub name: String,
    pub inputs: PlanInputs,
    pub robot: String,
    pub joint_names: Vec<String>,
    pub conditions: PlanConditions,
    pub sections: Vec<PlanSection>,
    /// The limits and settings used (as the planner resolved them).
    pub limits: serde_json::Value,
    pub settings: serde_json::Value,
    /// `optimal`, or the outcome's status text.
    pub status: String,
    /// s
    pub duration: f64,
    /// Duration of the thesis' trapezoidal law (Eq. 4.11) on the same path, s.
    pub thesis_law_duration: Option<f64>,
    pub binding: Vec<Binding>,
    pub margins: PlanMargins,
    /// Sample rate, Hz.
    pub rate: f64,
    /// The EE frame the plan's `ee` samples are of (absent in older files:
    /// the robot's default, [`crate::robot::default_ee_frame`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ee_frame: Option<String>,
    /// With elastostatic compensation the samples' `q` are the commanded
    /// joints (the deflected arm's EE on the planned EE path, `ee`); this
    /// records the rigid plan and the prediction. Absent without compensation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compensation: Option<Compensation>,
    /// The deployment before the task and the withdrawal after it, the mission's gas and
    /// the wrinkling check of each motion ([`deployment`](mod@deployment): its times are on
    /// this plan's clock, the deployment ending at t = 0). Absent for scenes without
    /// `[deployment]` and in older plans.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployment: Option<deployment::PlanDeployment>,
    pub samples: Vec<PlanSample>,
}

/// Elastostatic compensation of a plan (thesis Sec. 4.1.2): set points such
/// that the deflected arm's EE follows the planned path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Compensation {
    /// `elastostatic`.
    pub kind: String,
    /// How each link was modelled, by link: `prbm k=… N·m/rad at l1=… m` or
    /// `beam EI=… N·m²`.
    pub links: Vec<String>,
    /// m, largest EE offset the rigid plan would have had on the deflected arm.
    pub max_uncompensated_offset: Margin,
    /// rad, largest commanded-minus-rigid joint correction (`at`: the joint).
    pub max_correction: Margin,
    /// m, largest predicted distance of the deflected EE from the planned EE
    /// with the commanded joints (the solver's residual).
    pub max_residual: f64,
    /// s, the window the inertial loads were smoothed over (0: static loads
    /// only; `task.compensation_window`).
    #[serde(default)]
    pub inertial_window: f64,
    /// The rigid plan's joints per sample (before compensation).
    pub rigid_q: Vec<Vec<f64>>,
    /// The deflected EE position predicted per sample at the commanded
    /// joints, base frame, m.
    pub predicted_ee: Vec<[f64; 3]>,
}

/// Errors reading a plan file.
#[derive(Debug, thiserror::Error)]
pub enum PlanFileError {
    #[error("{}: cannot read plan: {source}", file.display())]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a popup plan: {message}", file.display())]
    Parse { file: PathBuf, message: String },
    #[error("{}: schema_version {found}, expected {expected}", file.display())]
    Version {
        file: PathBuf,
        found: u32,
        expected: u32,
    },
    /// Values out of range (the first ones; `more` not listed).
    #[error(
        "{}: {count} invalid value(s) in the plan{tail}:\n{issues}",
        file.display(),
        count = issues.0.len() + more,
        tail = if *more > 0 { format!(" ({more} not listed)") } else { String::new() }
    )]
    Invalid {
        file: PathBuf,
        issues: Issues,
        more: usize,
    },
    /// The content does not hash to the recorded `content_sha256`.
    #[error(
        "{}: plan.json was edited after it was written: `content_sha256` records {recorded}, the content hashes to {found}; re-plan (popup plan / popup retime -o) instead of editing the plan",
        file.display()
    )]
    Edited {
        file: PathBuf,
        recorded: String,
        found: String,
    },
}

/// Issues listed in a [`PlanFileError::Invalid`] message.
const LISTED_ISSUES: usize = 12;

/// The plan and its content hash, as written: the plan's keys then `content_sha256`.
#[derive(Serialize)]
struct Stamped<'a> {
    #[serde(flatten)]
    plan: &'a PlanFile,
    content_sha256: String,
}

impl PlanFile {
    /// Read, check the schema version, the values ([`check::validate`]) and
    /// the content hash if the file has one ([`PlanFile::load_checked`]).
    pub fn load(file: &Path) -> Result<Self, PlanFileError> {
        Self::load_checked(file).map(|(plan, _)| plan)
    }

    /// [`PlanFile::load`], and whether the file carried a content hash.
    pub fn load_checked(file: &Path) -> Result<(Self, Integrity), PlanFileError> {
        let text = std::fs::read_to_string(file).map_err(|source| PlanFileError::Io {
            file: file.to_path_buf(),
            source,
        })?;
        Self::from_json(file, &text)
    }

    /// [`PlanFile::load_checked`] of the text of `file`.
    pub fn from_json(file: &Path, text: &str) -> Result<(Self, Integrity), PlanFileError> {
        let parse = |e: serde_json::Error| PlanFileError::Parse {
            file: file.to_path_buf(),
            message: e.to_string(),
        };
        let mut value: serde_json::Value = serde_json::from_str(text).map_err(parse)?;
        let recorded = match value
            .as_object_mut()
            .and_then(|m| m.remove(CONTENT_HASH_KEY))
        {
            None => None,
            Some(serde_json::Value::String(h)) => Some(h),
            Some(other) => {
                return Err(PlanFileError::Parse {
                    file: file.to_path_buf(),
                    message: format!(
                        "key `{CONTENT_HASH_KEY}` = {other}: expected a SHA-256 string"
                    ),
                })
            }
        };
        let plan: PlanFile = match serde_json::from_value(value) {
            Ok(p) => p,
            // The text's error has the line and column (unless it is about the hash key).
            Err(e) => {
                return Err(parse(match serde_json::from_str::<PlanFile>(text) {
                    Err(t) if !t.to_string().contains(CONTENT_HASH_KEY) => t,
                    _ => e,
                }))
            }
        };
        if plan.schema_version != PLAN_SCHEMA_VERSION {
            return Err(PlanFileError::Version {
                file: file.to_path_buf(),
                found: plan.schema_version,
                expected: PLAN_SCHEMA_VERSION,
            });
        }
        plan.validate(file)?;
        let integrity = match recorded {
            None => Integrity::Unstamped,
            Some(recorded) => {
                let found = plan.content_sha256();
                if recorded != found {
                    return Err(PlanFileError::Edited {
                        file: file.to_path_buf(),
                        recorded,
                        found,
                    });
                }
                Integrity::Verified
            }
        };
        Ok((plan, integrity))
    }

    /// The range checks of [`check::validate`] as an error naming `file`.
    pub fn validate(&self, file: &Path) -> Result<(), PlanFileError> {
        let mut issues = check::validate(self);
        if issues.is_empty() {
            return Ok(());
        }
        let more = issues.len().saturating_sub(LISTED_ISSUES);
        issues.truncate(LISTED_ISSUES);
        Err(PlanFileError::Invalid {
            file: file.to_path_buf(),
            issues: Issues(issues),
            more,
        })
    }

    /// SHA-256 of the plan's canonical JSON (compact, in field order), the
    /// `content_sha256` of [`PlanFile::to_json`].
    pub fn content_sha256(&self) -> String {
        hash::sha256_hex(serde_json::to_string(self).unwrap_or_default().as_bytes())
    }

    /// The file's text: pretty JSON of the plan with `content_sha256` as the
    /// last key, and a final newline.
    pub fn to_json(&self) -> String {
        let stamped = Stamped {
            plan: self,
            content_sha256: self.content_sha256(),
        };
        let mut s = serde_json::to_string_pretty(&stamped).unwrap_or_default();
        s.push('\n');
        s
    }

    /// An input path of this plan, resolved lexically against the plan file's
    /// directory ([`hash::lexical`]: the directory need not exist).
    pub fn resolve(plan_file: &Path, input: &HashedFile) -> PathBuf {
        let dir = plan_file.parent().unwrap_or(Path::new("."));
        hash::lexical(&dir.join(&input.path))
    }
}
