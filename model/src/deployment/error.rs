//! Errors of the deployment and withdrawal sequences.

use thiserror::Error;

use super::timeline::SequenceKind;
use crate::pneumatic::PneumaticError;

/// Why a sequence could not be built. Link indices are 0-based (thesis link k = index
/// k − 1, valves Vk_in / Vk_out).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeploymentError {
    /// A sequence or mission setting is outside its range.
    #[error("deployment: `{key}` = {value} is invalid, expected {expected}")]
    OutOfRange {
        /// Key, e.g. `deployment.close_fraction`.
        key: &'static str,
        /// The rejected value.
        value: f64,
        /// The accepted range, with its unit.
        expected: &'static str,
    },
    /// The line could not be built.
    #[error(transparent)]
    Line(#[from] PneumaticError),
    /// The start state is not one of this line (another number of links).
    #[error("deployment: the start state has {state_links} links, the line {line_links}")]
    StateMismatch {
        /// Links of the state.
        state_links: usize,
        /// Links of the line.
        line_links: usize,
    },
    /// The tank cannot inflate link `link` to the pressure at which its inlet valve closes:
    /// the regulator dropped out (tank below p_R + p_ambient + dropout, or at its residual
    /// pressure) and the link stalled.
    #[error(
        "deployment: the tank cannot inflate link index {link} (valve V{}in): it reached \
         {pressure_reached:.1} Pa of the {pressure_needed:.1} Pa needed (gauge); it needed \
         {gas_needed:.6e} kg of gas, the tank had {gas_available:.6e} kg usable at p_R \
         (tank now at {tank_pressure:.1} Pa absolute)", link + 1
    )]
    TankShort {
        /// 0-based link.
        link: usize,
        /// Gauge pressure the link stalled at, Pa.
        pressure_reached: f64,
        /// Gauge pressure at which its inlet valve would have closed, Pa.
        pressure_needed: f64,
        /// Gas to bring the link from its pressure at the phase start to
        /// `pressure_needed`, kg.
        gas_needed: f64,
        /// Gas the tank could deliver at p_R at the phase start, kg.
        gas_available: f64,
        /// Absolute tank pressure at the stall, Pa.
        tank_pressure: f64,
    },
    /// A phase did not reach its pressure within `deployment.max_phase_duration`.
    #[error(
        "deployment: {kind:?} of link index {link} did not reach {pressure_needed:.1} Pa \
         within `deployment.max_phase_duration` = {limit} s (at {pressure_reached:.1} Pa)"
    )]
    PhaseTimeout {
        /// 0-based link.
        link: usize,
        /// Deployment or withdrawal.
        kind: SequenceKind,
        /// Gauge pressure reached, Pa.
        pressure_reached: f64,
        /// Gauge pressure the phase waits for, Pa.
        pressure_needed: f64,
        /// The limit, s.
        limit: f64,
    },
    /// Venting stalled before the pressure at which the outlet valve closes.
    #[error(
        "deployment: venting link index {link} stalled at {pressure_reached:.1} Pa, above the \
         {pressure_needed:.1} Pa (gauge) at which V{}out closes", link + 1
    )]
    VentStalled {
        /// 0-based link.
        link: usize,
        /// Gauge pressure reached, Pa.
        pressure_reached: f64,
        /// Gauge pressure waited for, Pa.
        pressure_needed: f64,
    },
}

/// `Ok(value)` if `ok` and finite, else [`DeploymentError::OutOfRange`].
pub(crate) fn require(
    key: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, DeploymentError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(DeploymentError::OutOfRange {
            key,
            value,
            expected,
        })
    }
}
