//! The integration tests of popup-verifier as one test binary: each module is
//! one file of this folder. Apart, 13 binaries each compiled and linked
//! the crate's inlined dependencies again, the larger part of a cold
//! `cargo test --release` (issue 16). One file's tests:
//! `cargo test --release -p popup-verifier --test integration <file>::`.
//! A file left out of the list below would not run: the workspace's
//! `tests/integration_modules.rs` fails then.

#[path = "arm_fixture.rs"]
mod arm_fixture;
/// Helpers shared by the modules (`use crate::common;`).
mod common;

#[path = "drive_limits.rs"]
mod drive_limits;
#[path = "flex_ramp_response.rs"]
mod flex_ramp_response;
#[path = "flex_validation.rs"]
mod flex_validation;
#[path = "free_base_and_monitor.rs"]
mod free_base_and_monitor;
#[path = "free_base_replay.rs"]
mod free_base_replay;
#[path = "mimic_replay.rs"]
mod mimic_replay;
#[path = "misalignment.rs"]
mod misalignment;
#[path = "momentum_conservation.rs"]
mod momentum_conservation;
#[path = "prbm_collapse.rs"]
mod prbm_collapse;
#[path = "prbm_prototype.rs"]
mod prbm_prototype;
#[path = "rapier_mass_matrix.rs"]
mod rapier_mass_matrix;
#[path = "wrinkling_alarm.rs"]
mod wrinkling_alarm;
