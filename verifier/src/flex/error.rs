//! Errors of the flexible-link builders.

use thiserror::Error;

/// What can go wrong when building or reading a flexible link.
#[derive(Debug, Error, PartialEq)]
pub enum FlexError {
    /// A spec or settings field is out of its admissible range.
    #[error("flexible link `{link}`: field `{field}` = {value} is invalid: expected {expected}")]
    InvalidField {
        link: String,
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A PRBM stiffness table is unusable.
    #[error("flexible link `{link}`: stiffness table: {reason}")]
    InvalidTable { link: String, reason: String },
    /// The parent body handle is not in the body set.
    #[error("flexible link `{link}`: parent body {parent:?} is not in the rigid-body set")]
    MissingParent { link: String, parent: String },
    /// rapier refused a multibody joint (e.g. it would close a loop).
    #[error("flexible link `{link}`: rapier refused virtual joint {joint} (loop or bad body)")]
    JointRejected { link: String, joint: usize },
    /// A joint handle recorded by the builder is no longer in the joint set.
    #[error(
        "flexible link `{link}`: virtual joint {joint} is no longer in the multibody joint set"
    )]
    StaleJoint { link: String, joint: usize },
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(link: &str, field: &'static str, value: f64) -> Result<(), FlexError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FlexError::InvalidField {
            link: link.to_string(),
            field,
            value,
            expected: "a finite value > 0",
        })
    }
}

/// Checks `value` is finite and ≥ 0.
pub(crate) fn non_negative(link: &str, field: &'static str, value: f64) -> Result<(), FlexError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(FlexError::InvalidField {
            link: link.to_string(),
            field,
            value,
            expected: "a finite value >= 0",
        })
    }
}
