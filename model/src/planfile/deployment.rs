//! The `deployment` object of `plan.json`: the deployment before the task and the
//! withdrawal after it (thesis Sec. 2.1.2, Fig. 2.3) on the pneumatic line (Fig. 2.2), the
//! mission's gas against the tank, and the wrinkling check of each unroll and roll.
//!
//! **Clock.** Every time here is on the plan's clock, the clock of `samples[].t`: the
//! deployment ends at t = 0, when the task starts (its times are ≤ 0), and the withdrawal
//! starts at t = `duration`, when the task ends. The task's samples are unchanged.
//!
//! Links are named by their URDF link; `index` k is the line's 0-based link (thesis link
//! k + 1, valves `V<k+1>in` / `V<k+1>out`), proximal first. Plans without the object
//! (older plans, scenes without `[deployment]`) load as before.

use serde::{Deserialize, Serialize};

/// `deployment`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanDeployment {
    /// Regulated link pressure p_R, Pa gauge.
    pub regulator_pressure: f64,
    /// The line's links, proximal first (line order).
    pub links: Vec<DeployedLink>,
    /// Before the task: ends at t = 0.
    pub deployment: PlanSequence,
    /// After the task: starts at t = `duration`.
    pub withdrawal: PlanSequence,
    /// The gas account.
    pub gas: PlanGas,
    /// The wrinkling check of every unroll and roll, in time order.
    pub motions: Vec<MotionCheck>,
}

/// One inflatable link on the line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeployedLink {
    /// 0-based line index (thesis link `index + 1`).
    pub index: usize,
    /// URDF link.
    pub link: String,
    /// The actuated joint whose motor rolls and unrolls it (its parent joint).
    pub joint: String,
    /// `V<index+1>in`, `V<index+1>out`.
    pub valve_in: String,
    pub valve_out: String,
    /// Enclosed volume π r² L, m³.
    pub volume: f64,
}

/// A deployment or a withdrawal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSequence {
    /// s, plan clock.
    pub start: f64,
    pub end: f64,
    /// Valve commands and motions, by time.
    pub events: Vec<PlanEvent>,
    /// One step per link, in the order run (distal first).
    pub phases: Vec<PlanPhase>,
    /// Sampled line (every event sampled).
    pub samples: Vec<PressureSample>,
    /// Gas drawn from the tank, kg.
    pub gas_drawn: f64,
    /// Gas vented, kg.
    pub gas_vented: f64,
}

/// A valve command or a motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanEvent {
    /// s, plan clock (the start of a motion).
    pub t: f64,
    /// `open`, `close` (valve), `unroll`, `roll` (motion).
    pub action: String,
    /// The valve (`V2in`), for `open` / `close`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valve: Option<String>,
    /// The URDF link.
    pub link: String,
    /// The joint whose motor moves, for `unroll` / `roll`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<String>,
    /// s, end of a motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end: Option<f64>,
}

/// One link's step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanPhase {
    pub link: String,
    pub joint: String,
    /// s, plan clock.
    pub valve_open: f64,
    pub motion_start: f64,
    pub motion_end: f64,
    pub valve_close: f64,
    /// Pa gauge, when the valve opened and closed.
    pub pressure_start: f64,
    pub pressure_end: f64,
    /// kg.
    pub gas_drawn: f64,
    pub gas_vented: f64,
}

/// The line at one time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureSample {
    /// s, plan clock.
    pub t: f64,
    /// Pa absolute.
    pub tank_pressure: f64,
    /// Pa gauge, line order.
    pub link_pressure: Vec<f64>,
    /// kg drawn from the full tank so far.
    pub gas_drawn: f64,
}

/// The gas account, kg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanGas {
    /// Gas the full tank can deliver at p_R (above the regulator's least tank pressure).
    pub usable: f64,
    /// Drawn by this plan's deployment (Σ of its phases).
    pub deployment: f64,
    /// Σ_k (p_close + p_ambient) V_k / (R T): the closed form of `deployment`
    /// (`beam::gas`, the links at `close_fraction` p_R).
    pub closed_form: f64,
    /// Mission cycles (`deployment.mission.deployments`).
    pub deployments: u32,
    /// Drawn by the whole mission (deployments and top-ups).
    pub mission_drawn: f64,
    /// Leaked during the mission's working phases.
    pub mission_leaked: f64,
    /// Vented by the mission's withdrawals.
    pub mission_vented: f64,
    /// Usable gas left after the mission.
    pub margin: f64,
}

/// The wrinkling check of one unroll or roll.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionCheck {
    /// `deployment` or `withdrawal`.
    pub sequence: String,
    /// `unroll` or `roll`.
    pub kind: String,
    /// The link that moves and its joint.
    pub link: String,
    pub joint: String,
    /// s, plan clock.
    pub start: f64,
    pub end: f64,
    /// rad, the joint's travel; rad/s and rad/s², the peaks of its quintic profile.
    pub travel: f64,
    pub peak_velocity: f64,
    pub peak_acceleration: f64,
    /// The inflated links checked in the window (a rolling link is flattened on purpose
    /// and is listed with `checked = false`).
    pub links: Vec<WindowLink>,
    /// Largest `ratio` of the checked links.
    pub max_ratio: f64,
}

/// One link in a motion window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowLink {
    pub link: String,
    /// Pa gauge, the least pressure the samples guarantee over the window.
    pub pressure: f64,
    /// N·m, M_w at that pressure / safety factor.
    pub allowed_moment: f64,
    /// N·m, the largest bending moment of the motion at the link's sections.
    pub moment: f64,
    /// moment / allowed (absent when nothing is allowed: a flat rolling link, M_w(0) = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    /// Whether the ratio is held to ≤ 1.
    pub checked: bool,
}
