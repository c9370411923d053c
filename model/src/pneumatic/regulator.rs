//! The pressure reducing valve of Fig. 2.2: it regulates the tank pressure p_S (falling as
//! the tank is drawn) down to the link pressure p_R.
//!
//! Model (an ideal, non-relieving regulator with a dropout):
//! - outlet (absolute) = min(p_R + p_ambient, p_T − Δp_dropout), and ≥ 0: while the tank
//!   is above p_R + p_ambient + Δp_dropout the outlet is exactly p_R, with no droop and no
//!   flow limit (the link valve is the only restriction of the line);
//! - below that the regulator is wide open and passes the tank pressure less the dropout,
//!   so a link can no longer reach p_R;
//! - at or below `gas.residual_pressure` the tank is shut (outlet 0);
//! - non-relieving: gas never flows back from a link into the line (see
//!   [`super::line`]).
//!
//! The line volume between regulator and valves is neglected.

use serde::{Deserialize, Serialize};

use super::error::{require, PneumaticError};
use crate::beam::gas::GasSupply;
use crate::bounds::{MAX_PRESSURE_PA, MIN_PRESSURE_PA};

/// Regulator settings (`pneumatic.regulator.*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Regulator {
    /// `pneumatic.regulator.pressure`: regulated link pressure p_R relative to the outside
    /// (gauge), Pa. Default 50 kPa (the prototype's links, Sec. 3.2.2). Range
    /// [1 Pa, 1e7 Pa], as `inflation.pressure`.
    pub pressure: f64,
    /// `pneumatic.regulator.dropout`: the least tank-minus-outlet pressure difference at
    /// which the regulator still regulates, Pa. Default 100 kPa (1 bar; the thesis gives
    /// none). Range [0, 1e7 Pa].
    pub dropout: f64,
}

impl Default for Regulator {
    fn default() -> Self {
        Self {
            pressure: 50e3,
            dropout: 100e3,
        }
    }
}

impl Regulator {
    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), PneumaticError> {
        require(
            "pneumatic.regulator.pressure",
            self.pressure,
            (MIN_PRESSURE_PA..=MAX_PRESSURE_PA).contains(&self.pressure),
            "a pressure in [1, 1e7] Pa (gauge)",
        )?;
        require(
            "pneumatic.regulator.dropout",
            self.dropout,
            (0.0..=MAX_PRESSURE_PA).contains(&self.dropout),
            "a pressure difference in [0, 1e7] Pa",
        )?;
        Ok(())
    }

    /// Absolute regulated pressure p_R + p_ambient, Pa.
    pub fn absolute_set_point(&self, gas: &GasSupply) -> f64 {
        self.pressure + gas.ambient_pressure
    }

    /// Least absolute tank pressure at which the outlet is still p_R:
    /// max(p_R + p_ambient + Δp_dropout, p_residual), Pa.
    pub fn minimum_tank_pressure(&self, gas: &GasSupply) -> f64 {
        (self.absolute_set_point(gas) + self.dropout).max(gas.residual_pressure)
    }

    /// Absolute outlet pressure for an absolute tank pressure `tank_pressure`, Pa (see the
    /// module doc).
    pub fn outlet_pressure(&self, gas: &GasSupply, tank_pressure: f64) -> f64 {
        if tank_pressure <= gas.residual_pressure {
            return 0.0;
        }
        (tank_pressure - self.dropout)
            .min(self.absolute_set_point(gas))
            .max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regulates_then_drops_out() {
        let gas = GasSupply {
            ambient_pressure: 101_325.0,
            residual_pressure: 120e3,
            ..GasSupply::default()
        };
        let r = Regulator::default();
        assert_eq!(r.outlet_pressure(&gas, 30e6), 151_325.0);
        assert_eq!(r.minimum_tank_pressure(&gas), 251_325.0);
        assert_eq!(r.outlet_pressure(&gas, 251_325.0), 151_325.0);
        // below the dropout the outlet follows the tank
        assert!((r.outlet_pressure(&gas, 200e3) - 100e3).abs() < 1e-9);
        // at the residual pressure the tank is shut
        assert_eq!(r.outlet_pressure(&gas, 120e3), 0.0);
        let err = Regulator { pressure: 0.0, ..r }
            .validate()
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("pneumatic.regulator.pressure") && err.contains("[1, 1e7]"),
            "{err}"
        );
        assert!(Regulator { dropout: -1.0, ..r }.validate().is_err());
    }
}
