//! Mission-level gas accounting against the tank: deployments, top-ups during the working
//! phase (re-inflation after leaks), withdrawals.
//!
//! Each cycle: [`deploy`] (the line ODE, tank state carried from the cycle before), a
//! working phase of `work_duration` with the valves closed, then [`withdraw`]. Leaks
//! (closed form, Sec. 3.2.2: "a by-pass should be considered to compensate for air losses
//! and maintain constant internal pressure"): a closed rigid link loses `leak_rate` Pa/s of
//! gauge pressure; when it falls to `top_up_fraction` p_R it is re-inflated to the pressure
//! its deployment left, p₀, drawing Δm = (p₀ − f p_R) V / (R T) from the tank each time. So
//! a link tops up n = ⌊leak_rate · work_duration / (p₀ − f p_R)⌋ times per working phase
//! and leaks leak_rate · work_duration · V / (R T). A top-up needs the tank above the
//! regulator's dropout: it draws from [`Line::usable_gas`]. The time a top-up takes is not
//! modelled (the gas is what the budget counts).
//!
//! Running short is an outcome of the mission, not an error: [`BudgetStatus::Short`] says
//! at which cycle, stage and link, with the gas needed and available.

use serde::{Deserialize, Serialize};

use super::error::{require, DeploymentError};
use super::rules::SequenceSettings;
use super::sequence::{deploy, withdraw};
use crate::pneumatic::tank::tank_mass_at;
use crate::pneumatic::{Line, LineState};

/// Mission settings (`[mission]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MissionSettings {
    /// `mission.deployments`: deploy–work–withdraw cycles, -. Default 1. Range [1, 1e6].
    pub deployments: u32,
    /// `mission.work_duration`: working phase of each cycle, s. Default 3600. Range
    /// [0, 1e9].
    pub work_duration: f64,
    /// `mission.leak_rate`: gauge-pressure loss of a closed inflated link, Pa/s (the
    /// pressure-decay test figure). Default 0 (no leak). Range [0, 1e6].
    pub leak_rate: f64,
    /// `mission.top_up_fraction`: a leaking link is re-inflated when it falls to this × p_R,
    /// -. Default 0.9. Range (0, `deployment.close_fraction`).
    pub top_up_fraction: f64,
}

impl Default for MissionSettings {
    fn default() -> Self {
        Self {
            deployments: 1,
            work_duration: 3600.0,
            leak_rate: 0.0,
            top_up_fraction: 0.9,
        }
    }
}

impl MissionSettings {
    /// Checks the ranges documented on the fields (`close_fraction` from `rules`).
    pub fn validate(&self, rules: &SequenceSettings) -> Result<(), DeploymentError> {
        let n = f64::from(self.deployments);
        require(
            "mission.deployments",
            n,
            (1.0..=1e6).contains(&n),
            "a count in [1, 1e6]",
        )?;
        let w = self.work_duration;
        require(
            "mission.work_duration",
            w,
            (0.0..=1e9).contains(&w),
            "a duration in [0, 1e9] s",
        )?;
        let l = self.leak_rate;
        require(
            "mission.leak_rate",
            l,
            (0.0..=1e6).contains(&l),
            "a rate in [0, 1e6] Pa/s",
        )?;
        let f = self.top_up_fraction;
        require(
            "mission.top_up_fraction",
            f,
            f > 0.0 && f < rules.close_fraction,
            "a fraction in (0, deployment.close_fraction)",
        )?;
        Ok(())
    }
}

/// Which stage of a cycle ran short.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The deployment's inflation.
    Deployment,
    /// A top-up during the working phase.
    TopUp,
}

/// Whether the tank covers the mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum BudgetStatus {
    /// Every cycle completed; `margin` kg of gas is still usable at p_R.
    Sufficient {
        /// kg.
        margin: f64,
    },
    /// Cycle `cycle` (0-based) could not complete `stage` of link `link`.
    Short {
        /// 0-based cycle.
        cycle: usize,
        /// Deployment or top-up.
        stage: Stage,
        /// 0-based link.
        link: usize,
        /// Gas the stage needed, kg.
        gas_needed: f64,
        /// Gas the tank had usable at p_R, kg.
        gas_available: f64,
        /// Gauge pressure the link reached (deployment) or would have fallen to
        /// (top-up, at the end of the working phase), Pa.
        pressure_reached: f64,
    },
}

/// Gas of one completed cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleBudget {
    /// Gas drawn by the deployment, kg.
    pub deployment_gas: f64,
    /// Top-ups per link during the working phase.
    pub top_ups: Vec<u64>,
    /// Gas drawn by the top-ups, kg.
    pub top_up_gas: f64,
    /// Gas leaked during the working phase, kg.
    pub leaked_gas: f64,
    /// Gas vented by the withdrawal, kg.
    pub withdrawal_vented: f64,
    /// Deployment duration, s.
    pub deployment_duration: f64,
    /// Withdrawal duration, s.
    pub withdrawal_duration: f64,
    /// Absolute tank pressure after the cycle, Pa.
    pub tank_pressure_after: f64,
}

/// The mission's gas account.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissionBudget {
    /// The completed cycles.
    pub cycles: Vec<CycleBudget>,
    /// Gas drawn from the tank in all, kg (deployments and top-ups, including a
    /// deployment that ran short).
    pub gas_drawn: f64,
    /// Gas vented by the withdrawals, kg.
    pub gas_vented: f64,
    /// Gas leaked, kg.
    pub gas_leaked: f64,
    /// Gas usable at p_R at the start, kg.
    pub usable_gas_start: f64,
    /// Sufficient, or where it ran short.
    pub status: BudgetStatus,
}

/// Runs the gas account of `mission` from `start` (module doc). Errors only for invalid
/// settings or a phase that times out; a tank that runs short is
/// [`BudgetStatus::Short`].
pub fn mission_budget(
    line: &Line,
    start: &LineState,
    rules: &SequenceSettings,
    mission: &MissionSettings,
) -> Result<MissionBudget, DeploymentError> {
    mission.validate(rules)?;
    let p_r = line.settings().regulator.pressure;
    let gas = line.gas();
    let rt = gas.gas_constant * gas.temperature;
    let mut budget = MissionBudget {
        cycles: Vec::new(),
        gas_drawn: 0.0,
        gas_vented: 0.0,
        gas_leaked: 0.0,
        usable_gas_start: line.usable_gas(start),
        status: BudgetStatus::Sufficient { margin: 0.0 },
    };
    let mut s = start.clone();
    for cycle in 0..mission.deployments as usize {
        let deployed = match deploy(line, &s, rules) {
            Ok(t) => t,
            Err(DeploymentError::TankShort {
                link,
                pressure_reached,
                gas_needed,
                gas_available,
                tank_pressure,
                ..
            }) => {
                // what the failed inflation drew still counts
                let settings = line.settings();
                let left = tank_mass_at(
                    settings.tank_process,
                    settings.heat_capacity_ratio,
                    gas,
                    tank_pressure,
                );
                budget.gas_drawn += s.tank_mass - left;
                budget.status = BudgetStatus::Short {
                    cycle,
                    stage: Stage::Deployment,
                    link,
                    gas_needed,
                    gas_available,
                    pressure_reached,
                };
                return Ok(budget);
            }
            Err(e) => return Err(e),
        };
        budget.gas_drawn += deployed.gas_drawn;
        s = deployed.end.clone();
        // working phase: leaks and top-ups, closed form per link
        let drop = mission.leak_rate * mission.work_duration;
        let mut top_ups = Vec::with_capacity(line.links());
        let (mut top_up_gas, mut leaked) = (0.0, 0.0);
        for (k, &v) in line.volumes().iter().enumerate() {
            let p0 = line.link_pressure(&s, k);
            let band = p0 - mission.top_up_fraction * p_r;
            let n = if drop > 0.0 && band > 0.0 {
                (drop / band).floor()
            } else {
                0.0
            };
            let need = n * band * v / rt;
            let available = line.usable_gas(&s);
            if need > available {
                budget.status = BudgetStatus::Short {
                    cycle,
                    stage: Stage::TopUp,
                    link: k,
                    gas_needed: need,
                    gas_available: available,
                    pressure_reached: (p0 - drop).max(0.0),
                };
                return Ok(budget);
            }
            // the link stays above f p_R > 0: it loses the whole drop
            let leak = drop * v / rt;
            s.tank_mass -= need;
            s.link_mass[k] += need - leak;
            top_ups.push(n as u64);
            top_up_gas += need;
            leaked += leak;
        }
        s.time += mission.work_duration;
        budget.gas_drawn += top_up_gas;
        budget.gas_leaked += leaked;
        let withdrawn = withdraw(line, &s, rules)?;
        budget.gas_vented += withdrawn.gas_vented;
        s = withdrawn.end.clone();
        budget.cycles.push(CycleBudget {
            deployment_gas: deployed.gas_drawn,
            top_ups,
            top_up_gas,
            leaked_gas: leaked,
            withdrawal_vented: withdrawn.gas_vented,
            deployment_duration: deployed.duration(),
            withdrawal_duration: withdrawn.duration(),
            tank_pressure_after: line.tank_pressure(&s),
        });
    }
    budget.status = BudgetStatus::Sufficient {
        margin: line.usable_gas(&s),
    };
    Ok(budget)
}
