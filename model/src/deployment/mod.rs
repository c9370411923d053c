//! Deployment and withdrawal of the inflatable links (thesis Sec. 2.1.2, Fig. 2.3) on the
//! pneumatic line of [`crate::pneumatic`]: the sequence as data (valve commands and motion
//! phases in time, each link's p(t), the gas drawn), the mission's gas account against the
//! tank, and the wrinkling moment M_w(p(t)) the links have while the pressure ramps.
//!
//! Table of contents:
//! - [`rules`] — [`SequenceSettings`] (`[deployment]`): when motions start, when valves close.
//! - [`timeline`] — [`Timeline`], [`Event`], [`LinkPhase`]: the sequence as data.
//! - [`sequence`] — [`deploy`], [`withdraw`] for an N-link arm.
//! - [`mission`] — [`MissionSettings`] (`[mission]`), [`mission_budget`]: deployments,
//!   top-ups after leaks, withdrawals against the tank.
//! - [`wrinkling`] — [`wrinkling_history`], [`window_wrinkling_moment`],
//!   [`ramp_wrinkling_moment`], [`motion_bounds`].
//! - [`error`] — [`DeploymentError`].
//! - [`arm`] — a robot's links on the line and their joints, both sequences, the budget and
//!   the wrinkling check of each motion, as `plan.json` records it ([`plan_arm_deployment`]).

pub mod arm;
pub mod error;
pub mod mission;
pub mod rules;
pub mod sequence;
pub mod timeline;
pub mod wrinkling;

pub use arm::{plan_arm_deployment, ArmDeployment, ArmDeploymentError, ArmDeploymentInput};
pub use error::DeploymentError;
pub use mission::{
    mission_budget, BudgetStatus, CycleBudget, MissionBudget, MissionSettings, Stage,
};
pub use rules::SequenceSettings;
pub use sequence::{deploy, withdraw};
pub use timeline::{Event, LinkPhase, MotionKind, Port, SequenceKind, Timeline, ValveCommand};
pub use wrinkling::{
    motion_bounds, ramp_wrinkling_moment, window_min_pressure, window_wrinkling_moment,
    wrinkling_history, MotionBound,
};
