//! Sampling-based path planning in joint space: RRT-Connect with shortcutting and
//! smoothing, generic over a configuration-validity and a motion-validity closure,
//! seeded and iteration-bounded (deterministic).
//!
//! - [`settings`]: the settings struct [`RrtSettings`] (budget, step, seed, post-processing)
//! - [`tree`]: the search tree and its nearest-neighbour query
//! - [`connect`]: the planner, [`plan`] (and [`try_plan`] for fallible checks)
//! - [`postprocess`]: shortcutting, smoothing, re-checking
//! - [`error`]: the error type [`RrtError`], including "no path within the budget" with the closest
//!   approach reached

pub mod connect;
pub mod error;
pub mod postprocess;
pub mod settings;
pub mod tree;

pub use connect::{plan, try_plan, JointBounds, RrtPath};
pub use error::RrtError;
pub use postprocess::{max_turn_angle, path_length};
pub use settings::{RrtSettings, RrtSettingsError};
