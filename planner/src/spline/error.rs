//! Errors raised when building a spline.
use thiserror::Error;

/// Why a spline could not be built from the given knots and waypoints.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SplineError {
    /// Fewer than two waypoints.
    #[error("spline needs at least 2 waypoints, got {got}")]
    TooFewPoints { got: usize },
    /// Knot values and waypoints differ in number.
    #[error("spline has {knots} knot values but {points} waypoints")]
    CountMismatch { knots: usize, points: usize },
    /// Waypoints do not all have the same dimension.
    #[error("waypoint {index} has dimension {got}, expected {expected}")]
    DimensionMismatch {
        index: usize,
        got: usize,
        expected: usize,
    },
    /// Knots not strictly increasing (or not finite).
    #[error("knot {index} = {value} does not strictly increase from the previous knot {previous}")]
    KnotsNotIncreasing {
        index: usize,
        value: f64,
        previous: f64,
    },
    /// A waypoint coordinate is NaN or infinite.
    #[error("waypoint {index} coordinate {coordinate} is not finite")]
    NonFinite { index: usize, coordinate: usize },
}
