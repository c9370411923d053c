//! Errors of the path module.

use nalgebra::DVector;
use thiserror::Error;

/// Everything that can go wrong building or resolving a Cartesian path.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PathError {
    /// A settings field is out of range.
    #[error("path settings: `{field}` = {value} is invalid, expected {expected}")]
    InvalidSettings {
        /// Name of the settings field, e.g. `"ik.max_step_length"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },

    /// A function argument is out of range.
    #[error("path: argument `{name}` = {value} is invalid, expected {expected}")]
    InvalidArgument {
        /// Argument name.
        name: &'static str,
        /// The rejected value (a norm for vectors).
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },

    /// A vector or matrix has the wrong size.
    #[error("path: `{what}` has size {found}, expected {expected}")]
    DimensionMismatch {
        /// Which quantity.
        what: &'static str,
        /// Expected size (usually the robot's dof).
        expected: usize,
        /// Size found.
        found: usize,
    },

    /// A pose or configuration contains NaN or infinity.
    #[error("path: `{what}` is not finite")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },

    /// A Cartesian path needs at least two waypoints.
    #[error("Cartesian path: {found} waypoint(s) given, expected at least 2")]
    TooFewWaypoints {
        /// Number of waypoints given.
        found: usize,
    },

    /// Two consecutive waypoints have the same pose (zero-length segment).
    #[error("Cartesian path: waypoints {index} and {} coincide (zero-length segment)", index + 1)]
    CoincidentWaypoints {
        /// Index of the first of the two waypoints.
        index: usize,
    },

    /// The robot's joint limits are inconsistent.
    #[error(
        "joint {joint}: limits [{lower}, {upper}] are invalid, expected lower <= upper and not NaN"
    )]
    InvalidLimits {
        /// Joint index (0-based).
        joint: usize,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },

    /// The start configuration violates a joint limit.
    #[error(
        "start configuration: joint {joint} = {value} is outside its limits [{lower}, {upper}]"
    )]
    StartOutsideLimits {
        /// Joint index (0-based).
        joint: usize,
        /// Its value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },

    /// The start configuration does not put the EE on the start of the path.
    #[error(
        "start configuration is {position_error:.3e} m / {orientation_error:.3e} rad from the path start, \
         expected within {position_tolerance:.1e} m / {orientation_tolerance:.1e} rad (solve the start pose first)"
    )]
    StartNotOnPath {
        /// Distance of the EE from the path start, m.
        position_error: f64,
        /// Rotation angle between the EE and the path start orientation, rad.
        orientation_error: f64,
        /// Allowed position error, m.
        position_tolerance: f64,
        /// Allowed orientation error, rad.
        orientation_tolerance: f64,
    },

    /// The IK iterations stalled: the target (the path point at `fraction`) is
    /// out of reach of the arm within its joint limits. The closest approach is
    /// reported.
    #[error(
        "target unreachable at path fraction s = {fraction:.4}: closest approach {position_error:.3e} m, \
         {orientation_error:.3e} rad (path tracked up to s = {reached_fraction:.4})"
    )]
    Unreachable {
        /// Path parameter of the point that could not be reached (1 for a pose goal).
        fraction: f64,
        /// Last path parameter that was tracked within tolerance.
        reached_fraction: f64,
        /// Smallest EE position error reached for that point, m.
        position_error: f64,
        /// Orientation error (rotation angle) at the closest approach, rad.
        orientation_error: f64,
        /// Configuration at the closest approach.
        q: DVector<f64>,
    },

    /// The IK iterations still made progress but ran out of iterations.
    #[error(
        "IK did not converge in {iterations} iterations at path fraction s = {fraction:.4}: \
         closest approach {position_error:.3e} m, {orientation_error:.3e} rad \
         (path tracked up to s = {reached_fraction:.4})"
    )]
    NotConverged {
        /// Path parameter of the point being solved (1 for a pose goal).
        fraction: f64,
        /// Last path parameter that was tracked within tolerance.
        reached_fraction: f64,
        /// Iterations spent on that point.
        iterations: usize,
        /// Smallest EE position error reached, m.
        position_error: f64,
        /// Orientation error (rotation angle) at the closest approach, rad.
        orientation_error: f64,
        /// Configuration at the closest approach.
        q: DVector<f64>,
    },

    /// Decimation could not meet the tolerance within the allowed knot count.
    #[error(
        "decimation: {knots} knots give a joint deviation of {deviation:.3e} rad from the dense IK \
         solution, expected at most {tolerance:.1e} rad (raise `max_knots` or the tolerance)"
    )]
    DecimationFailed {
        /// Knots used (= `max_knots` or all dense samples).
        knots: usize,
        /// Largest joint deviation of the interpolant, rad.
        deviation: f64,
        /// Allowed deviation, rad.
        tolerance: f64,
    },
}
