//! The assembled line of Fig. 2.2: tank → reducing valve → Vk_in → link k → Vk_out →
//! outside, its state and the ODE of its gas masses.
//!
//! State: tank mass m_T, link masses m_k, and the vented mass m_v (all kg). With the valve
//! positions held, the ODE is
//!
//! dm_T/dt = −Σ_k q_in,k,   dm_k/dt = q_in,k − q_out,k,   dm_v/dt = Σ_k q_out,k,
//!
//! q_in,k = [Valve::mass_flow](super::Valve::mass_flow)(p_reg(p_T), p_k) if Vk_in is open
//! (non-relieving regulator: never negative), q_out,k = mass_flow(p_k, p_ambient) if Vk_out
//! is open. p_T from [`tank_pressure`], p_reg from
//! [`Regulator::outlet_pressure`](super::Regulator::outlet_pressure), p_k from
//! [`link::absolute_pressure`]. The flows use the line
//! temperature `gas.temperature` (the gas warms to it in the line, also after an adiabatic
//! tank). The masses are conserved: m_T + Σ m_k + m_v is constant, and stays so under
//! the RK4 step (a linear invariant), to round-off.

use serde::{Deserialize, Serialize};

use super::error::PneumaticError;
use super::link;
use super::settings::LineSettings;
use super::tank::{initial_tank_mass, tank_mass_at, tank_pressure};
use super::valve::ISO_REFERENCE_PRESSURE;
use crate::beam::gas::GasSupply;
use crate::beam::section::enclosed_volume;
use crate::beam::Tube;

/// Gas masses of the line at one time. Link k is index k − 1 (thesis link 1 = index 0,
/// the proximal link).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineState {
    /// Time, s.
    pub time: f64,
    /// Gas left in the tank, kg.
    pub tank_mass: f64,
    /// Gas in each link, kg.
    pub link_mass: Vec<f64>,
    /// Gas vented to the outside since the start, kg.
    pub vented: f64,
}

/// Valve positions; `true` = open (energised; the valves are normally closed).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Valves {
    /// Vk_in, line → link k.
    pub inlet: Vec<bool>,
    /// Vk_out, link k → outside.
    pub outlet: Vec<bool>,
}

impl Valves {
    /// All `links` valve pairs closed (the de-energised state).
    pub fn closed(links: usize) -> Self {
        Self {
            inlet: vec![false; links],
            outlet: vec![false; links],
        }
    }
}

/// Mass flows through the valves at one state, kg/s.
#[derive(Debug, Clone, PartialEq)]
pub struct Flows {
    /// Through Vk_in, ≥ 0.
    pub inlet: Vec<f64>,
    /// Through Vk_out, ≥ 0.
    pub outlet: Vec<f64>,
}

/// A pneumatic line for a given set of links: validated settings and link volumes.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    gas: GasSupply,
    settings: LineSettings,
    volumes: Vec<f64>,
}

impl Line {
    /// Builds the line for `tubes` (link 1 first), V_k = π r_k² L_k. Validates the gas
    /// supply, the settings, the tubes, and the step against the fastest valve time
    /// constant.
    pub fn new(
        gas: &GasSupply,
        settings: &LineSettings,
        tubes: &[Tube],
    ) -> Result<Self, PneumaticError> {
        for (link, tube) in tubes.iter().enumerate() {
            tube.validate()
                .map_err(|source| PneumaticError::Link { link, source })?;
        }
        let volumes: Vec<f64> = tubes.iter().map(enclosed_volume).collect();
        Self::from_volumes(gas, settings, &volumes)
    }

    /// Builds the line for link volumes `volumes` (m³, each > 0).
    pub fn from_volumes(
        gas: &GasSupply,
        settings: &LineSettings,
        volumes: &[f64],
    ) -> Result<Self, PneumaticError> {
        gas.validate()?;
        settings.validate()?;
        if volumes.is_empty() {
            return Err(PneumaticError::NoLinks);
        }
        for (link, &v) in volumes.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return Err(PneumaticError::Link {
                    link,
                    source: crate::beam::BeamError::NotPositive {
                        field: "link volume",
                        value: v,
                    },
                });
            }
        }
        let line = Self {
            gas: *gas,
            settings: *settings,
            volumes: volumes.to_vec(),
        };
        let (link, tau) = line.fastest_time_constant();
        if settings.step > 0.1 * tau {
            return Err(PneumaticError::StepTooLong {
                step: settings.step,
                link,
                time_constant: tau,
                max_step: 0.1 * tau,
            });
        }
        Ok(line)
    }

    /// The smallest valve time constant V_k / (C p_ref) of the links and its link: the
    /// time scale of a choked fill or vent at T = T₀.
    fn fastest_time_constant(&self) -> (usize, f64) {
        let c = self
            .settings
            .valve_in
            .sonic_conductance
            .max(self.settings.valve_out.sonic_conductance);
        let (link, v) = self
            .volumes
            .iter()
            .copied()
            .enumerate()
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        (link, v / (c * ISO_REFERENCE_PRESSURE))
    }

    /// The gas supply.
    pub fn gas(&self) -> &GasSupply {
        &self.gas
    }

    /// The line settings.
    pub fn settings(&self) -> &LineSettings {
        &self.settings
    }

    /// Link volumes, m³.
    pub fn volumes(&self) -> &[f64] {
        &self.volumes
    }

    /// Number of links.
    pub fn links(&self) -> usize {
        self.volumes.len()
    }

    /// Full tank (p_S), flat links, nothing vented, t = 0.
    pub fn initial_state(&self) -> LineState {
        LineState {
            time: 0.0,
            tank_mass: initial_tank_mass(&self.gas),
            link_mass: vec![0.0; self.links()],
            vented: 0.0,
        }
    }

    /// Absolute tank pressure, Pa.
    pub fn tank_pressure(&self, s: &LineState) -> f64 {
        tank_pressure(
            self.settings.tank_process,
            self.settings.heat_capacity_ratio,
            &self.gas,
            s.tank_mass,
        )
    }

    /// Absolute regulator outlet pressure, Pa.
    pub fn regulator_pressure(&self, s: &LineState) -> f64 {
        self.settings
            .regulator
            .outlet_pressure(&self.gas, self.tank_pressure(s))
    }

    /// Gauge pressure of link `link` (0-based), Pa.
    pub fn link_pressure(&self, s: &LineState, link: usize) -> f64 {
        link::gauge_pressure(s.link_mass[link], self.volumes[link], &self.gas)
    }

    /// Gas mass of link `link` full at gauge pressure `pressure`, kg.
    pub fn link_mass_at(&self, link: usize, pressure: f64) -> f64 {
        link::mass_at(pressure, self.volumes[link], &self.gas)
    }

    /// Gas drawn from a full tank to reach `s`, m_T0 − m_T, kg.
    pub fn gas_drawn(&self, s: &LineState) -> f64 {
        initial_tank_mass(&self.gas) - s.tank_mass
    }

    /// Gas the tank can still deliver at the regulated pressure p_R: its mass above the
    /// [`minimum_tank_pressure`](super::Regulator::minimum_tank_pressure), kg (≥ 0).
    pub fn usable_gas(&self, s: &LineState) -> f64 {
        let p_min = self.settings.regulator.minimum_tank_pressure(&self.gas);
        let m_min = tank_mass_at(
            self.settings.tank_process,
            self.settings.heat_capacity_ratio,
            &self.gas,
            p_min,
        );
        (s.tank_mass - m_min).max(0.0)
    }

    /// Valve mass flows at `s` with `valves`, kg/s.
    pub fn flows(&self, s: &LineState, valves: &Valves) -> Flows {
        self.flows_of(s.tank_mass, &s.link_mass, valves)
    }

    fn flows_of(&self, tank_mass: f64, link_mass: &[f64], valves: &Valves) -> Flows {
        let (t, r) = (self.gas.temperature, self.gas.gas_constant);
        let p_reg = self.settings.regulator.outlet_pressure(
            &self.gas,
            tank_pressure(
                self.settings.tank_process,
                self.settings.heat_capacity_ratio,
                &self.gas,
                tank_mass,
            ),
        );
        let n = self.links();
        let mut flows = Flows {
            inlet: vec![0.0; n],
            outlet: vec![0.0; n],
        };
        for (k, (&m, &v)) in link_mass.iter().zip(&self.volumes).enumerate() {
            let p = link::absolute_pressure(m, v, &self.gas);
            if valves.inlet[k] {
                flows.inlet[k] = self.settings.valve_in.mass_flow(p_reg, p, t, r);
            }
            if valves.outlet[k] {
                flows.outlet[k] =
                    self.settings
                        .valve_out
                        .mass_flow(p, self.gas.ambient_pressure, t, r);
            }
        }
        flows
    }

    /// One classical RK4 step of length `dt` (s) with the valves held.
    pub fn step(&self, s: &LineState, valves: &Valves, dt: f64) -> LineState {
        let n = self.links();
        // y = [m_T, m_1..m_n, m_v]
        let deriv = |y: &[f64]| -> Vec<f64> {
            let f = self.flows_of(y[0], &y[1..=n], valves);
            let mut d = vec![0.0; n + 2];
            for k in 0..n {
                d[0] -= f.inlet[k];
                d[1 + k] = f.inlet[k] - f.outlet[k];
                d[n + 1] += f.outlet[k];
            }
            d
        };
        let mut y0 = Vec::with_capacity(n + 2);
        y0.push(s.tank_mass);
        y0.extend_from_slice(&s.link_mass);
        y0.push(s.vented);
        let add = |a: &[f64], b: &[f64], h: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x + h * y).collect()
        };
        let k1 = deriv(&y0);
        let k2 = deriv(&add(&y0, &k1, 0.5 * dt));
        let k3 = deriv(&add(&y0, &k2, 0.5 * dt));
        let k4 = deriv(&add(&y0, &k3, dt));
        let y: Vec<f64> = (0..n + 2)
            .map(|i| y0[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect();
        LineState {
            time: s.time + dt,
            tank_mass: y[0],
            link_mass: y[1..=n].to_vec(),
            vented: y[n + 1],
        }
    }
}
