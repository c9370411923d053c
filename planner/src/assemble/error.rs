//! Errors of plan assembly (bad input; an infeasible problem is an outcome).

use thiserror::Error;

use crate::timescale::TimeScalingError;

/// Why a path could not be retimed or planned.
#[derive(Debug, Error)]
pub enum AssembleError {
    #[error(transparent)]
    TimeScaling(#[from] TimeScalingError),
    #[error("inflatable link data: {0}")]
    Beam(#[from] popup_model::beam::BeamError),
    #[error("robot: {0}")]
    Robot(#[from] popup_model::robot::RobotError),
    #[error("joint path: {0}")]
    Spline(#[from] crate::spline::SplineError),
    #[error("{what}: {message}")]
    Invalid { what: String, message: String },
}
