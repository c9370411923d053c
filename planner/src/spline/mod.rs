//! Interpolating splines through joint waypoints.
//!
//! - [`cubic`]: C² cubic spline with not-a-knot end conditions, vector valued.
//! - [`error`]: construction errors.
pub mod cubic;
pub mod error;

pub use cubic::CubicSpline;
pub use error::SplineError;
