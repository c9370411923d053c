//! popup-verifier: rapier flexible multibody replay with defects, monitors, reports.
//!
//! - [`campaign`] — Monte-Carlo campaigns: defect distributions, shards, summaries, JUnit.
//! - [`capture`] — terminal capture: visual servoing / open loop after the plan.
//! - [`flex`] — flexible links (distributed and PRBM) in a rapier multibody.
//! - [`robot`] — the robot builder: description + plan conditions + defects → rapier.
//! - [`control`] — joint servo loops, the plan reference, [`control::TerminalController`].
//! - [`coupling`] — URDF mimic joints: servo'd couplings on their masters' set points.
//! - [`defects`] — defect files and their combination.
//! - [`collision`] — robot ↔ scene clearance.
//! - [`episodes`] — violation intervals.
//! - [`momentum`] — momentum of the free-floating system and its conservation check.
//! - [`replay`] — [`replay::run`]: one verification; [`replay::run_all`] in parallel.
//! - [`convergence`] — the step-doubling estimate every verdict carries.
//! - [`progress`] — simulated time of running replays, for a progress display.
//! - [`report`] — `report.json` and the time series.
//! - [`settings`] — [`settings::VerifySettings`].
//! - [`error`] — [`error::VerifyError`].
//!
//! Independence: the verifier reads the plan, the robot description and the
//! scene, and computes every load from its own rapier model; it never calls
//! popup-model's dynamics or the planner.

pub mod base_control;
pub mod campaign;
pub mod capture;
pub mod collision;
pub mod control;
pub mod convergence;
pub mod coupling;
pub mod defects;
pub mod episodes;
pub mod error;
pub mod flex;
pub mod momentum;
pub mod progress;
pub mod replay;
pub mod report;
pub mod robot;
pub mod settings;
