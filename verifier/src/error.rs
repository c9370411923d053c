//! Errors of a verification run.

use std::path::PathBuf;

use thiserror::Error;

use crate::flex::FlexError;

/// What can stop a verification before it produces a verdict (bad input).
#[derive(Debug, Error)]
pub enum VerifyError {
    /// A setting is out of range.
    #[error("setting `{key}` = {} is invalid: expected {expected}", popup_model::bounds::shown(*value))]
    Setting {
        key: String,
        value: f64,
        expected: &'static str,
    },
    /// A defect file cannot be read or parsed.
    #[error("{}: {message}", file.display())]
    DefectParse { file: PathBuf, message: String },
    /// A defect file value is out of range or names nothing.
    #[error("{}: `{key}` = {value}: expected {expected}", file.display())]
    Defect {
        file: PathBuf,
        key: String,
        value: String,
        expected: String,
    },
    /// The plan does not fit the robot.
    #[error("plan `{plan}`: {message}")]
    Plan { plan: String, message: String },
    /// The robot cannot be modelled.
    #[error("robot `{robot}`: {message}")]
    Robot { robot: String, message: String },
    /// The free-floating base cannot be set up (no bus, a missing or bad bus value).
    #[error("free base: {0}")]
    Base(String),
    /// A collision shape is degenerate, or a pair of shapes cannot be measured.
    #[error("collision geometry of {part}: {message}")]
    Geometry { part: String, message: String },
    /// A handle of the built multibody does not resolve: a bug of popup's
    /// model building, not of the input (named, never skipped).
    #[error("internal: the multibody has no DoF for {what}")]
    Multibody { what: String },
    /// Building a flexible link failed.
    #[error(transparent)]
    Flex(#[from] FlexError),
}
