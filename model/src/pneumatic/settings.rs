//! Settings of the pneumatic line (`[pneumatic]`; the tank itself is `[gas]`,
//! [`GasSupply`](crate::beam::gas::GasSupply)).

use serde::{Deserialize, Serialize};

use super::error::{require, PneumaticError};
use super::regulator::Regulator;
use super::tank::TankProcess;
use super::valve::{Valve, ValveKey};

/// Everything of the line of Fig. 2.2 except the tank's gas (`[pneumatic]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LineSettings {
    /// `pneumatic.tank_process`: blow-down law of the tank, `"isothermal"` (default) or
    /// `"adiabatic"` ([`TankProcess`]).
    pub tank_process: TankProcess,
    /// `pneumatic.heat_capacity_ratio`: γ = c_p / c_v of the gas, -, used by the adiabatic
    /// tank only. Default 1.4 (air, N₂). Range (1, 5/3].
    pub heat_capacity_ratio: f64,
    /// `pneumatic.regulator`: the pressure reducing valve, p_R and its dropout.
    pub regulator: Regulator,
    /// `pneumatic.valve_in`: the Vk_in valves (one per link, all alike).
    pub valve_in: Valve,
    /// `pneumatic.valve_out`: the Vk_out valves (one per link, all alike).
    pub valve_out: Valve,
    /// `pneumatic.step`: fixed RK4 step of the line ODE, s. Default 0.02 s. Range
    /// (0, 10] s, and at most a tenth of the fastest valve time constant V/(C p_ref)
    /// (checked when the line is built).
    pub step: f64,
}

impl Default for LineSettings {
    fn default() -> Self {
        Self {
            tank_process: TankProcess::default(),
            heat_capacity_ratio: 1.4,
            regulator: Regulator::default(),
            valve_in: Valve::default(),
            valve_out: Valve::default(),
            step: 0.02,
        }
    }
}

impl LineSettings {
    /// Checks every range documented on the fields (the step against the valves is
    /// checked by [`Line::new`](super::Line::new), which knows the link volumes).
    pub fn validate(&self) -> Result<(), PneumaticError> {
        let g = self.heat_capacity_ratio;
        require(
            "pneumatic.heat_capacity_ratio",
            g,
            g > 1.0 && g <= 5.0 / 3.0,
            "a ratio in (1, 5/3]",
        )?;
        self.regulator.validate()?;
        self.valve_in.validate(ValveKey::In)?;
        self.valve_out.validate(ValveKey::Out)?;
        require(
            "pneumatic.step",
            self.step,
            self.step > 0.0 && self.step <= 10.0,
            "a step in (0, 10] s",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_keys_are_strict() {
        LineSettings::default().validate().unwrap();
        let s: LineSettings = toml::from_str(
            "tank_process = \"adiabatic\"\n[regulator]\npressure = 60000.0\n[valve_in]\nsonic_conductance = 2e-9\n",
        )
        .unwrap();
        assert_eq!(s.tank_process, TankProcess::Adiabatic);
        assert_eq!(s.regulator.pressure, 60e3);
        assert_eq!(s.regulator.dropout, Regulator::default().dropout);
        assert_eq!(s.valve_in.sonic_conductance, 2e-9);
        assert!(toml::from_str::<LineSettings>("stepp = 0.1\n").is_err());
        assert!(toml::from_str::<LineSettings>("[regulator]\np_r = 1.0\n").is_err());
        let err = LineSettings {
            heat_capacity_ratio: 1.0,
            ..LineSettings::default()
        }
        .validate()
        .unwrap_err();
        assert!(matches!(
            err,
            PneumaticError::OutOfRange {
                key: "pneumatic.heat_capacity_ratio",
                ..
            }
        ));
        assert!(LineSettings {
            step: f64::NAN,
            ..LineSettings::default()
        }
        .validate()
        .is_err());
    }
}
