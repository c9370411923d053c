//! Errors for bad input (an infeasible problem is an outcome, not an error).
use thiserror::Error;

/// Input the time scaling cannot work with.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TimeScalingError {
    #[error("time-scaling setting `{field}` = {value}, expected {expected}")]
    InvalidSettings {
        field: &'static str,
        value: String,
        expected: &'static str,
    },
    #[error("grid has {points} points, expected at least 3")]
    GridTooShort { points: usize },
    #[error("grid point {index} = {value} does not strictly increase from {previous}")]
    GridNotIncreasing {
        index: usize,
        value: f64,
        previous: f64,
    },
    #[error("path has {path} joints but the dynamics has {dynamics}")]
    DofMismatch { path: usize, dynamics: usize },
    #[error("constraint `{constraint}` needs the path dynamics, but none was given")]
    MissingDynamics { constraint: String },
    #[error("constraint `{constraint}` (#{index}) is invalid: {reason}")]
    InvalidConstraint {
        constraint: String,
        index: usize,
        reason: String,
    },
}
