//! Gas budget of the deployment: gas for one inflation of the links and how many
//! inflations a tank gives (Secs. 1.2.1, 2.1.1, 3.2.2).
//!
//! Assumptions (isothermal ideal gas, p V = m R T):
//! - a deflated link is flat, so its enclosed volume V = π r² L is filled from zero volume;
//!   the gas needed is all the gas of the inflated link, at the absolute pressure
//!   p + p_ambient (p is the link pressure relative to the outside, as in the thesis).
//!   `ambient_pressure` = 0 is vacuum (space, the default); 101 325 Pa is the laboratory.
//! - the tank delivers gas only while it is above the absolute link pressure (the
//!   reducing valve needs p_tank > p_link) and above `residual_pressure`, so the usable
//!   gas of a tank of volume V_t is (p_tank − p_residual,eff) V_t / (R T).
//! - temperature equal in tank and links (slow inflation); the gas is air by default.

use super::error::{non_negative, positive, BeamError};
use super::section::enclosed_volume;
use super::tube::Tube;

/// Pressurised gas supply of the pneumatic line (Fig. 2.2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GasSupply {
    /// Absolute tank pressure p_S, Pa (default 30 MPa, Sec. 2.1.1).
    pub tank_pressure: f64,
    /// Tank volume, m³ (default 2 dm³, the prototype tank of Sec. 3.2.2).
    pub tank_volume: f64,
    /// Absolute pressure outside the links, Pa (default 0: vacuum).
    pub ambient_pressure: f64,
    /// Absolute pressure below which the tank is not drained, Pa (default 0: only the
    /// link pressure limits it).
    pub residual_pressure: f64,
    /// Gas temperature, K (default 293.15 K).
    pub temperature: f64,
    /// Specific gas constant R, J/(kg·K) (default 287.05, dry air).
    pub gas_constant: f64,
}

impl Default for GasSupply {
    fn default() -> Self {
        Self {
            tank_pressure: 30e6,
            tank_volume: 2e-3,
            ambient_pressure: 0.0,
            residual_pressure: 0.0,
            temperature: 293.15,
            gas_constant: 287.05,
        }
    }
}

impl GasSupply {
    /// Checks pressures are finite and ≥ 0, tank pressure, volume, temperature and gas
    /// constant > 0.
    pub fn validate(&self) -> Result<(), BeamError> {
        positive("gas.tank_pressure", self.tank_pressure)?;
        positive("gas.tank_volume", self.tank_volume)?;
        non_negative("gas.ambient_pressure", self.ambient_pressure)?;
        non_negative("gas.residual_pressure", self.residual_pressure)?;
        positive("gas.temperature", self.temperature)?;
        positive("gas.gas_constant", self.gas_constant)?;
        Ok(())
    }

    /// Absolute link pressure p + p_ambient for a link pressure `pressure` relative to
    /// the outside, Pa.
    pub fn absolute_link_pressure(&self, pressure: f64) -> f64 {
        pressure + self.ambient_pressure
    }

    /// Pressure the tank keeps, max(p_residual, p + p_ambient), Pa.
    pub fn effective_residual_pressure(&self, pressure: f64) -> f64 {
        self.residual_pressure
            .max(self.absolute_link_pressure(pressure))
    }
}

/// Total enclosed volume of `tubes`, m³.
pub fn links_volume(tubes: &[Tube]) -> f64 {
    tubes.iter().map(enclosed_volume).sum()
}

/// Mass of gas for one inflation of all `tubes` to `pressure` (relative), kg:
/// m = (p + p_ambient) V / (R T).
pub fn inflation_gas_mass(
    tubes: &[Tube],
    pressure: f64,
    supply: &GasSupply,
) -> Result<f64, BeamError> {
    supply.validate()?;
    non_negative("link pressure", pressure)?;
    Ok(
        supply.absolute_link_pressure(pressure) * links_volume(tubes)
            / (supply.gas_constant * supply.temperature),
    )
}

/// Tank volume used by one inflation of all `tubes` to `pressure`, m³: the volume of tank
/// whose drop from p_tank to the effective residual pressure delivers the gas,
/// V = (p + p_ambient) V_links / (p_tank − p_residual,eff). (`supply.tank_volume` is not
/// used.) Error if the tank is not above the residual pressure.
pub fn tank_volume_per_inflation(
    tubes: &[Tube],
    pressure: f64,
    supply: &GasSupply,
) -> Result<f64, BeamError> {
    supply.validate()?;
    non_negative("link pressure", pressure)?;
    let usable = usable_tank_pressure(pressure, supply)?;
    Ok(supply.absolute_link_pressure(pressure) * links_volume(tubes) / usable)
}

/// Number of complete inflations of all `tubes` to `pressure` that the tank of `supply`
/// gives: ⌊(p_tank − p_residual,eff) V_tank / ((p + p_ambient) V_links)⌋. Returns
/// `u64::MAX` if the links need no gas (zero volume or vacuum at p = 0).
pub fn inflations_per_tank(
    tubes: &[Tube],
    pressure: f64,
    supply: &GasSupply,
) -> Result<u64, BeamError> {
    supply.validate()?;
    non_negative("link pressure", pressure)?;
    let usable = usable_tank_pressure(pressure, supply)?;
    let need = supply.absolute_link_pressure(pressure) * links_volume(tubes);
    if need <= 0.0 {
        return Ok(u64::MAX);
    }
    let cycles = (usable * supply.tank_volume / need).floor();
    // `as` saturates for huge values; cycles is finite and ≥ 0 here.
    Ok(cycles as u64)
}

fn usable_tank_pressure(pressure: f64, supply: &GasSupply) -> Result<f64, BeamError> {
    let residual = supply.effective_residual_pressure(pressure);
    if supply.tank_pressure > residual {
        Ok(supply.tank_pressure - residual)
    } else {
        Err(BeamError::TankExhausted {
            tank_pressure: supply.tank_pressure,
            residual_pressure: residual,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::tube::Wall;
    use std::f64::consts::PI;

    fn link() -> Tube {
        Tube::new(
            0.055,
            0.0005,
            0.6,
            Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn gas_mass_and_errors() {
        let s = GasSupply::default();
        let v = PI * 0.055 * 0.055 * 0.6;
        let m = inflation_gas_mass(&[link()], 50e3, &s).unwrap();
        assert!((m - 50e3 * v / (287.05 * 293.15)).abs() < 1e-15);
        let lab = GasSupply {
            ambient_pressure: 101_325.0,
            ..s
        };
        let m_lab = inflation_gas_mass(&[link()], 50e3, &lab).unwrap();
        assert!((m_lab / m - 151_325.0 / 50e3).abs() < 1e-12);
        // volume per inflation times the number of inflations never exceeds the tank
        let per = tank_volume_per_inflation(&[link()], 50e3, &s).unwrap();
        let n = inflations_per_tank(&[link()], 50e3, &s).unwrap();
        assert!(n as f64 * per <= s.tank_volume && (n + 1) as f64 * per > s.tank_volume);
        // a tank at the link pressure delivers nothing
        let empty = GasSupply {
            tank_pressure: 50e3,
            ..s
        };
        assert!(matches!(
            inflations_per_tank(&[link()], 50e3, &empty),
            Err(BeamError::TankExhausted { .. })
        ));
        let high_residual = GasSupply {
            residual_pressure: 1e6,
            ..s
        };
        let n_res = inflations_per_tank(&[link()], 50e3, &high_residual).unwrap();
        assert!(n_res < n);
        assert!(GasSupply {
            temperature: 0.0,
            ..s
        }
        .validate()
        .is_err());
        assert!(inflation_gas_mass(&[link()], -1.0, &s).is_err());
        assert_eq!(inflations_per_tank(&[], 50e3, &s).unwrap(), u64::MAX);
    }
}
