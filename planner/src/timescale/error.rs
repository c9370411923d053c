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
    #[error("grid has {points} points, at most {max} are allowed")]
    GridTooLong { points: usize, max: usize },
    #[error("{rows} row sets for a grid of {points} points, expected one per grid point")]
    RowCountMismatch { points: usize, rows: usize },
    #[error(
        "time scaling has {grid} grid points but {sd} values of ṡ and {sdd} of s̈, expected {grid} and {grid} − 1"
    )]
    OutcomeShape { grid: usize, sd: usize, sdd: usize },
    #[error(
        "a trajectory of {duration:.6e} s sampled at {rate_hz} Hz has {samples:.3e} samples, at most {max} are allowed (lower the rate, raise the limits or shorten the path)"
    )]
    TooManySamples {
        duration: f64,
        rate_hz: f64,
        samples: f64,
        max: usize,
    },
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
