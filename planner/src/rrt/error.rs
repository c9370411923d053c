//! Errors of the sampling planner.

use super::settings::RrtSettingsError;

/// Why no path was returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RrtError {
    #[error(transparent)]
    Settings(#[from] RrtSettingsError),
    #[error("rrt: start has {start} joints, goal {goal}, bounds {bounds}: expected equal lengths")]
    Dimension {
        start: usize,
        goal: usize,
        bounds: usize,
    },
    #[error("rrt: joint {joint} bounds [{lower}, {upper}]: expected finite lower <= upper (rad)")]
    Bounds {
        joint: usize,
        lower: f64,
        upper: f64,
    },
    #[error("rrt: {which} configuration {q:?} is outside the joint limits at joint {joint}")]
    OutOfBounds {
        which: &'static str,
        q: Vec<f64>,
        joint: usize,
    },
    #[error("rrt: {which} configuration {q:?} is in collision (or otherwise invalid)")]
    InvalidEndpoint { which: &'static str, q: Vec<f64> },
    #[error(
        "rrt: no path within {iterations} iterations ({nodes} tree nodes); closest approach: \
         {closest:?}, {distance:.4} rad from the goal"
    )]
    NoPath {
        /// Iterations spent (the whole budget).
        iterations: usize,
        /// Nodes in both trees.
        nodes: usize,
        /// The start-tree configuration nearest the goal.
        closest: Vec<f64>,
        /// rad, its Euclidean joint-space distance to the goal.
        distance: f64,
    },
    #[error("rrt: a validity check failed: {message}")]
    Check { message: String },
    #[error("rrt: the {stage} path failed its re-check at segment {segment}")]
    RecheckFailed { stage: &'static str, segment: usize },
}
