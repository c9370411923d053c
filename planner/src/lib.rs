//! popup-planner
pub mod spline;
pub mod timescale;
