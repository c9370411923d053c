//! A link as a gas volume: V = π r² L of its tube
//! ([`enclosed_volume`](crate::beam::section::enclosed_volume), the volume of
//! [`crate::beam::gas`]), filled from flat.
//!
//! Model (isothermal link gas at `gas.temperature`, the assumption of
//! [`crate::beam::gas`]): a deflated link is flat and holds no gas. It fills like a bag at
//! the ambient pressure until its gas occupies V, then like a rigid volume:
//! p_abs = max(p_ambient, m R T / V). In vacuum (ambient 0, the default) the link is rigid
//! from the first gram. The link pressure the beam formulas take is the gauge pressure
//! p = p_abs − p_ambient ≥ 0 (Sec. 2.3: pressure relative to the outside).

/// Absolute pressure of a link of volume `volume` (m³) holding `mass` kg of gas, Pa:
/// max(p_ambient, m R T / V).
pub fn absolute_pressure(mass: f64, volume: f64, gas: &crate::beam::gas::GasSupply) -> f64 {
    (mass.max(0.0) * gas.gas_constant * gas.temperature / volume).max(gas.ambient_pressure)
}

/// Gauge pressure of the link, p_abs − p_ambient ≥ 0, Pa.
pub fn gauge_pressure(mass: f64, volume: f64, gas: &crate::beam::gas::GasSupply) -> f64 {
    absolute_pressure(mass, volume, gas) - gas.ambient_pressure
}

/// Gas mass of a full link of volume `volume` at gauge pressure `pressure`,
/// m = (p + p_ambient) V / (R T), kg (as
/// [`inflation_gas_mass`](crate::beam::gas::inflation_gas_mass)).
pub fn mass_at(pressure: f64, volume: f64, gas: &crate::beam::gas::GasSupply) -> f64 {
    gas.absolute_link_pressure(pressure) * volume / (gas.gas_constant * gas.temperature)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::gas::GasSupply;

    #[test]
    fn bag_then_rigid() {
        let lab = GasSupply {
            ambient_pressure: 101_325.0,
            ..GasSupply::default()
        };
        let v = 5.7e-3;
        // half of the ambient-pressure gas: still a bag at ambient
        let half = 0.5 * mass_at(0.0, v, &lab);
        assert_eq!(gauge_pressure(half, v, &lab), 0.0);
        let m = mass_at(50e3, v, &lab);
        assert!((gauge_pressure(m, v, &lab) - 50e3).abs() < 1e-8);
        let space = GasSupply::default();
        assert!((gauge_pressure(half, v, &space) - half * 287.05 * 293.15 / v).abs() < 1e-9);
    }
}
