//! Errors of the beam physics module.

use thiserror::Error;

/// Everything that can go wrong in the beam formulas that take user data or solve numerically.
///
/// Every variant names the offending quantity and what was expected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BeamError {
    /// A quantity that must be strictly positive and finite is not.
    #[error("beam: `{field}` = {value} is invalid, expected a finite value > 0")]
    NotPositive {
        /// Name of the field (e.g. `tube.radius`).
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A quantity that must be finite is NaN or infinite.
    #[error("beam: `{field}` = {value} is invalid, expected a finite value")]
    NotFinite {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A quantity that must be non-negative and finite is not.
    #[error("beam: `{field}` = {value} is invalid, expected a finite value >= 0")]
    Negative {
        /// Name of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The orthotropic Poisson ratios give a non-positive `1 - nu_xtheta * nu_thetax`.
    #[error(
        "beam: `wall.nu_xtheta` = {nu_xtheta} with e_x = {e_x} Pa, e_theta = {e_theta} Pa gives \
         1 - nu_xtheta*nu_thetax = {determinant}, expected > 0"
    )]
    PoissonOutOfRange {
        /// Major Poisson ratio.
        nu_xtheta: f64,
        /// Axial modulus, Pa.
        e_x: f64,
        /// Hoop modulus, Pa.
        e_theta: f64,
        /// The value of `1 - nu_xtheta * nu_thetax`.
        determinant: f64,
    },
    /// The wall is not thin: thickness must be smaller than the mid-surface radius.
    #[error(
        "beam: `tube.thickness` = {thickness} m must be smaller than `tube.radius` = {radius} m"
    )]
    WallTooThick {
        /// Wall thickness, m.
        thickness: f64,
        /// Mid-surface radius, m.
        radius: f64,
    },
    /// The bending moment reaches or exceeds the collapse moment: Eq. (2.34) has no solution.
    #[error(
        "beam: bending moment {moment} N*m >= collapse moment {collapse} N*m, the tube has \
         collapsed (Veldman post-wrinkling, Eq. 2.34, has no solution)"
    )]
    Collapsed {
        /// The requested bending moment magnitude, N*m.
        moment: f64,
        /// The collapse moment, N*m.
        collapse: f64,
    },
    /// A count (segments, samples) is below its minimum.
    #[error("beam: `{field}` = {value} is invalid, expected at least {min}")]
    TooFew {
        /// Name of the count.
        field: &'static str,
        /// The rejected value.
        value: usize,
        /// The minimum accepted.
        min: usize,
    },
    /// The tank cannot deliver gas: its pressure is not above the residual pressure.
    #[error(
        "beam: tank pressure {tank_pressure} Pa is not above the residual pressure \
         {residual_pressure} Pa the tank must keep to fill the links"
    )]
    TankExhausted {
        /// Tank (absolute) pressure, Pa.
        tank_pressure: f64,
        /// Residual (absolute) pressure, Pa.
        residual_pressure: f64,
    },
    /// A generalised eigenvalue problem failed (mass matrix not positive definite).
    #[error("beam: lumped chain with {segments} segments: mass matrix is not positive definite")]
    Eigen {
        /// Number of segments of the chain.
        segments: usize,
    },
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BeamError::NotPositive { field, value })
    }
}

/// Checks `value` is finite and non-negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(BeamError::Negative { field, value })
    }
}

/// Checks `value` is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BeamError::NotFinite { field, value })
    }
}
