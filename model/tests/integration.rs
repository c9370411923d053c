//! The integration tests of popup-model as one test binary: each module is
//! one file of this folder. Apart, 9 binaries each compiled and linked
//! the crate's inlined dependencies again, the larger part of a cold
//! `cargo test --release` (issue 16). One file's tests:
//! `cargo test --release -p popup-model --test integration <file>::`.
//! A file left out of the list below would not run: the workspace's
//! `tests/integration_modules.rs` fails then.

#[path = "beam_validation.rs"]
mod beam_validation;
#[path = "deployment_sequence.rs"]
mod deployment_sequence;
#[path = "dynamics_identities.rs"]
mod dynamics_identities;
#[path = "elastostatic.rs"]
mod elastostatic;
#[path = "lumped_identities.rs"]
mod lumped_identities;
#[path = "mimic_identities.rs"]
mod mimic_identities;
#[path = "pneumatic_closed_forms.rs"]
mod pneumatic_closed_forms;
#[path = "scene_errors.rs"]
mod scene_errors;
#[path = "scene_shipped.rs"]
mod scene_shipped;
#[path = "urdf_errors.rs"]
mod urdf_errors;
