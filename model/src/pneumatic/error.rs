//! Errors of the pneumatic-line settings and model.

use thiserror::Error;

use crate::beam::BeamError;

/// Why a pneumatic line cannot be built from its settings.
///
/// Every variant names the key (as it would appear under a scene's `[pneumatic]` table)
/// and what was expected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PneumaticError {
    /// A setting is outside its range.
    #[error("pneumatic: `{key}` = {value} is invalid, expected {expected}")]
    OutOfRange {
        /// Key of the setting, e.g. `pneumatic.valve_in.sonic_conductance`.
        key: &'static str,
        /// The rejected value.
        value: f64,
        /// The accepted range, with its unit.
        expected: &'static str,
    },
    /// The gas supply (tank, ambient, gas) is invalid (the `gas.*` keys of
    /// [`GasSupply`](crate::beam::gas::GasSupply)).
    #[error(transparent)]
    Supply(#[from] BeamError),
    /// A link volume is invalid (the tube did not validate).
    #[error("pneumatic: link {link}: {source}")]
    Link {
        /// 0-based link index.
        link: usize,
        /// The tube's error.
        source: BeamError,
    },
    /// The line has no link.
    #[error("pneumatic: the line has no link, expected at least 1")]
    NoLinks,
    /// The integration step is too long for the fastest time constant of the line: the
    /// explicit RK4 step must stay below a tenth of it.
    #[error(
        "pneumatic: `pneumatic.step` = {step} s is too long for link {link}, whose valve time \
         constant V/(C p_ref) is {time_constant} s: expected a step <= {max_step} s"
    )]
    StepTooLong {
        /// The step, s.
        step: f64,
        /// 0-based link index with the fastest time constant.
        link: usize,
        /// That time constant, s.
        time_constant: f64,
        /// The longest accepted step (a tenth of the time constant), s.
        max_step: f64,
    },
}

/// `Ok(value)` if `ok`, else [`PneumaticError::OutOfRange`].
pub(crate) fn require(
    key: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, PneumaticError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(PneumaticError::OutOfRange {
            key,
            value,
            expected,
        })
    }
}
