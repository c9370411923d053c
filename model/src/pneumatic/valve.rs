//! The digital valves of Fig. 2.2 (V1in, V2in, V1out, V2out, normally closed) and their
//! flow: ISO 6358 (1989) sonic conductance C and critical pressure ratio b.
//!
//! Mass flow through an open valve from upstream absolute pressure p₁ (temperature T₁) to
//! downstream p₂ < p₁:
//!
//! q_m = C p₁ ρ₀ √(T₀ / T₁) · φ(p₂/p₁),
//! φ = 1 for p₂/p₁ ≤ b (choked), φ = √(1 − ((p₂/p₁ − b) / (1 − b))²) above (subsonic),
//!
//! with the ISO 6358 reference state T₀ = 293.15 K, p_ref = 100 kPa and
//! ρ₀ = p_ref / (R T₀) for the gas of `gas.gas_constant` (1.188 kg/m³ for air). b = 0.528
//! is an ideal convergent nozzle; solenoid valves measure 0.2–0.5. The flow is zero for
//! p₂ ≥ p₁: the direction is the caller's (an "in" valve only fills, an "out" valve only
//! vents).

use serde::{Deserialize, Serialize};

use super::error::{require, PneumaticError};

/// ISO 6358 reference temperature T₀, K.
pub const ISO_REFERENCE_TEMPERATURE: f64 = 293.15;
/// ISO 6358 reference pressure p_ref (ANR), Pa.
pub const ISO_REFERENCE_PRESSURE: f64 = 100e3;
/// 1 dm³/(s·bar), the unit of C in valve catalogues, in m³/(s·Pa).
pub const DM3_PER_S_BAR: f64 = 1e-8;

/// Flow characteristics of one valve (`pneumatic.valve_in.*`, `pneumatic.valve_out.*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Valve {
    /// `sonic_conductance`: ISO 6358 C, m³/(s·Pa) (1 dm³/(s·bar) = 1e-8 m³/(s·Pa)).
    /// Default 1e-9 (0.1 dm³/(s·bar), a small digital valve: the thesis picks "small
    /// dimension digital valves", Sec. 2.1.1). Range (0, 1e-3].
    pub sonic_conductance: f64,
    /// `critical_pressure_ratio`: ISO 6358 b, -. Default 0.3. Range [0, 1).
    pub critical_pressure_ratio: f64,
}

impl Default for Valve {
    fn default() -> Self {
        Self {
            sonic_conductance: 0.1 * DM3_PER_S_BAR,
            critical_pressure_ratio: 0.3,
        }
    }
}

impl Valve {
    /// Checks the ranges documented on the fields; `key` is the table (`pneumatic.valve_in`
    /// or `pneumatic.valve_out`).
    pub fn validate(&self, key: ValveKey) -> Result<(), PneumaticError> {
        let (c_key, b_key) = match key {
            ValveKey::In => (
                "pneumatic.valve_in.sonic_conductance",
                "pneumatic.valve_in.critical_pressure_ratio",
            ),
            ValveKey::Out => (
                "pneumatic.valve_out.sonic_conductance",
                "pneumatic.valve_out.critical_pressure_ratio",
            ),
        };
        let c = self.sonic_conductance;
        require(
            c_key,
            c,
            c > 0.0 && c <= 1e-3,
            "a conductance in (0, 1e-3] m^3/(s*Pa)",
        )?;
        let b = self.critical_pressure_ratio;
        require(b_key, b, (0.0..1.0).contains(&b), "a ratio in [0, 1)")?;
        Ok(())
    }

    /// Mass flow q_m from `p_up` to `p_down` (absolute, Pa) of gas at `temperature` (K)
    /// with gas constant `gas_constant` (J/(kg·K)), kg/s (module doc). Zero if
    /// p_down ≥ p_up or p_up ≤ 0.
    pub fn mass_flow(&self, p_up: f64, p_down: f64, temperature: f64, gas_constant: f64) -> f64 {
        if p_up <= 0.0 || p_down >= p_up {
            return 0.0;
        }
        let rho0 = ISO_REFERENCE_PRESSURE / (gas_constant * ISO_REFERENCE_TEMPERATURE);
        let choked =
            self.sonic_conductance * p_up * rho0 * (ISO_REFERENCE_TEMPERATURE / temperature).sqrt();
        let ratio = p_down.max(0.0) / p_up;
        let b = self.critical_pressure_ratio;
        if ratio <= b {
            choked
        } else {
            let u = (ratio - b) / (1.0 - b);
            choked * (1.0 - u * u).max(0.0).sqrt()
        }
    }

    /// Filling/venting rate constant of a rigid volume `volume` (m³) through this valve,
    /// K = C ρ₀ R T √(T₀/T) / V = C p_ref √(T/T₀) / V, 1/s: a choked valve changes the
    /// volume's absolute pressure at dp/dt = ±K p₁.
    pub fn rate_constant(&self, volume: f64, temperature: f64) -> f64 {
        self.sonic_conductance
            * ISO_REFERENCE_PRESSURE
            * (temperature / ISO_REFERENCE_TEMPERATURE).sqrt()
            / volume
    }
}

/// Which valve table a [`Valve`] is read from (for the key in error messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValveKey {
    /// `pneumatic.valve_in`: the Vk_in valves (line → link).
    In,
    /// `pneumatic.valve_out`: the Vk_out valves (link → outside).
    Out,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Choked flow is C p₁ ρ₀ √(T₀/T₁); the subsonic ellipse is continuous at b, zero at
    /// p₂ = p₁ and decreasing in p₂.
    #[test]
    fn iso_6358_flow() {
        let v = Valve::default();
        let r = 287.05;
        let rho0 = 100e3 / (r * 293.15);
        let q = v.mass_flow(200e3, 0.0, 250.0, r);
        assert!((q - 1e-9 * 200e3 * rho0 * (293.15f64 / 250.0).sqrt()).abs() < 1e-18);
        let at_b = v.mass_flow(200e3, 0.3 * 200e3, 250.0, r);
        let above_b = v.mass_flow(200e3, 0.3 * 200e3 * (1.0 + 1e-9), 250.0, r);
        assert!((at_b - q).abs() < 1e-18 && (above_b - q).abs() < 1e-9 * q);
        assert_eq!(v.mass_flow(200e3, 200e3, 250.0, r), 0.0);
        assert_eq!(v.mass_flow(200e3, 300e3, 250.0, r), 0.0);
        // half-way up the ellipse: u = 0.5 gives √0.75
        let mid = v.mass_flow(200e3, 200e3 * (0.3 + 0.5 * 0.7), 250.0, r);
        assert!((mid / q - 0.75f64.sqrt()).abs() < 1e-12);
        assert!(Valve {
            critical_pressure_ratio: 1.0,
            ..v
        }
        .validate(ValveKey::Out)
        .is_err());
        let err = Valve {
            sonic_conductance: 0.0,
            ..v
        }
        .validate(ValveKey::In)
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("pneumatic.valve_in.sonic_conductance"),
            "{err}"
        );
    }
}
