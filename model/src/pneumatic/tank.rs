//! The tank of Fig. 2.2: its blow-down law, the pressure p_T of its remaining gas mass.
//!
//! The tank's volume V_t, initial absolute pressure p_S, gas and temperature are those of
//! [`GasSupply`] (`gas.tank_volume`, `gas.tank_pressure`, ...): the static budget of
//! [`crate::beam::gas`] and this dynamic line read the same tank.

use serde::{Deserialize, Serialize};

use crate::beam::gas::GasSupply;

/// How the tank's gas expands as it is drawn (setting `pneumatic.tank_process`).
///
/// Serde names: `"isothermal"` (default), `"adiabatic"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TankProcess {
    /// The tank stays at `gas.temperature` (slow draw, heat from the tank wall):
    /// p_T = m_T R T / V_t. The thesis has "no requirements about the time needed for the
    /// inflation" (Sec. 2.1.1), so the draw is slow; and it is the assumption of
    /// [`crate::beam::gas`], hence the default.
    #[default]
    Isothermal,
    /// Reversible adiabatic (isentropic) expansion of the gas left in the tank:
    /// p_T = p_S (m_T / m_T0)^γ, T_T = T (m_T / m_T0)^(γ−1). The fast-draw bound: the
    /// pressure falls faster, so the regulator drops out with more gas left in the tank.
    Adiabatic,
}

/// Initial gas mass of the tank m_T0 = p_S V_t / (R T), kg.
pub fn initial_tank_mass(gas: &GasSupply) -> f64 {
    gas.tank_pressure * gas.tank_volume / (gas.gas_constant * gas.temperature)
}

/// Absolute tank pressure p_T when `mass` kg of gas is left, Pa: p_T = m R T / V_t
/// (isothermal) or p_S (m / m_T0)^γ (adiabatic), γ = `heat_capacity_ratio`.
pub fn tank_pressure(
    process: TankProcess,
    heat_capacity_ratio: f64,
    gas: &GasSupply,
    mass: f64,
) -> f64 {
    let mass = mass.max(0.0);
    match process {
        TankProcess::Isothermal => mass * gas.gas_constant * gas.temperature / gas.tank_volume,
        TankProcess::Adiabatic => {
            gas.tank_pressure * (mass / initial_tank_mass(gas)).powf(heat_capacity_ratio)
        }
    }
}

/// Gas mass left in the tank at absolute pressure `pressure`, kg (inverse of
/// [`tank_pressure`]): m = p V_t / (R T) or m_T0 (p / p_S)^(1/γ).
pub fn tank_mass_at(
    process: TankProcess,
    heat_capacity_ratio: f64,
    gas: &GasSupply,
    pressure: f64,
) -> f64 {
    let pressure = pressure.max(0.0);
    match process {
        TankProcess::Isothermal => {
            pressure * gas.tank_volume / (gas.gas_constant * gas.temperature)
        }
        TankProcess::Adiabatic => {
            initial_tank_mass(gas) * (pressure / gas.tank_pressure).powf(1.0 / heat_capacity_ratio)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Isothermal: p V = m R T at every mass; adiabatic: p / ρ^γ constant, so drawing half
    /// the gas leaves p_S / 2^γ; both inverses round-trip.
    #[test]
    fn blow_down_laws() {
        let gas = GasSupply::default();
        let m0 = initial_tank_mass(&gas);
        assert!((m0 - 30e6 * 2e-3 / (287.05 * 293.15)).abs() < 1e-15);
        let iso = tank_pressure(TankProcess::Isothermal, 1.4, &gas, 0.5 * m0);
        assert!((iso - 15e6).abs() < 1e-6);
        let adi = tank_pressure(TankProcess::Adiabatic, 1.4, &gas, 0.5 * m0);
        assert!((adi - 30e6 / 2f64.powf(1.4)).abs() < 1e-6);
        assert!(adi < iso);
        for process in [TankProcess::Isothermal, TankProcess::Adiabatic] {
            let p = tank_pressure(process, 1.4, &gas, 0.3 * m0);
            let m = tank_mass_at(process, 1.4, &gas, p);
            assert!((m - 0.3 * m0).abs() < 1e-12 * m0);
            assert!((tank_pressure(process, 1.4, &gas, m0) - 30e6).abs() < 1e-6);
        }
    }
}
