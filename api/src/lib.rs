//! What `popup` (the CLI) and the Python package both call: planning with
//! the flexible check, retiming waypoints, verification under the input
//! policy, campaigns with their defaults. The CLI adds parsing, printing,
//! plots and exit codes; the Python package adds numpy arrays and
//! exceptions. Neither holds logic the other lacks.
//!
//! | module | what |
//! |---|---|
//! | [`plan`] | plan a scene, verify it in the flexible model, slow down until it passes |
//! | [`deployment`] | `[deployment]` scenes: the valve timeline, gas budget and motion checks around the plan |
//! | [`retime`] | waypoints CSV → spline → time-optimal trajectory (→ plan file) |
//! | [`verify`] | replay plan files with defect sets, under the changed-input policy |
//! | [`size`] | a tube's moments, allowed loads, stiffness and gas budget |
//! | [`robust`] | plan–campaign rounds until the pass rate reaches a target |
//! | [`campaign`] | plan once, verify N defect samples; the default spec and handover plan |
//! | [`flex_check`] | the plan-and-verify rounds' rules (next scale, shaper, futility) |
//! | [`fallback`] | the convex program's fallback to reachability |
//! | [`observer`] | progress, warnings and notes of a long call |
//! | [`error`] | [`ApiError`] |
//!
//! Formulas the CLI shows live in the model crate, e.g.
//! [`popup_model::beam::pressure_for_moment`] and
//! [`popup_model::planfile::resample::resample`] (export at a fixed rate).

pub mod campaign;
pub mod deployment;
pub mod error;
pub mod fallback;
pub mod flex_check;
pub mod observer;
pub mod plan;
pub mod retime;
pub mod robust;
pub mod size;
pub mod verify;

pub use error::ApiError;
pub use observer::{Observer, Silent};
