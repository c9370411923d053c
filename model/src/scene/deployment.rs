//! `[deployment]`: deploy the inflatable links before the task and withdraw them after it
//! (thesis Sec. 2.1.2, Fig. 2.3) on the pneumatic line of Fig. 2.2 (Sec. 2.1.1).
//!
//! The table's sub-tables are the library settings, each with its own defaults:
//! - `[deployment.sequence]` — [`SequenceSettings`]: when motions start and valves close;
//! - `[deployment.pneumatic]` — [`LineSettings`] with `regulator.pressure` (p_R) defaulting
//!   to `inflation.pressure` ([`PneumaticSpec`]);
//! - `[deployment.gas]` — [`GasSupply`]: the tank, ambient and gas;
//! - `[deployment.mission]` — [`MissionSettings`]: cycles, working phase, leaks;
//! - `deployment.unroll_angle` — the travel of the rolling joint during an unroll or roll,
//!   for the wrinkling check of the motion (`popup_api::deployment`).
//!
//! The line has one regulated pressure p_R: every inflatable link is planned at it, so a
//! `inflation.pressure` or an `inflation.pressure_by_link` entry that differs from an
//! explicit `deployment.pneumatic.regulator.pressure` is rejected, naming both keys.

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::robot::Inflation;
use crate::beam::gas::GasSupply;
use crate::beam::BeamError;
use crate::deployment::{DeploymentError, MissionSettings, SequenceSettings};
use crate::pneumatic::{LineSettings, PneumaticError, TankProcess, Valve};

/// `[deployment]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DeploymentSpec {
    /// `[deployment.sequence]`.
    pub sequence: SequenceSettings,
    /// `[deployment.pneumatic]`.
    pub pneumatic: PneumaticSpec,
    /// `[deployment.gas]`.
    pub gas: GasSupply,
    /// `[deployment.mission]`.
    pub mission: MissionSettings,
    /// `deployment.unroll_angle`: rotation of the rolling joint's shaft during one unroll or
    /// roll, rad (the motion is a rest-to-rest quintic move of that joint over
    /// `sequence.motion_duration`). Default π/2. Range (0, 100].
    pub unroll_angle: f64,
}

impl Default for DeploymentSpec {
    fn default() -> Self {
        Self {
            sequence: SequenceSettings::default(),
            pneumatic: PneumaticSpec::default(),
            gas: GasSupply::default(),
            mission: MissionSettings::default(),
            unroll_angle: std::f64::consts::FRAC_PI_2,
        }
    }
}

/// `[deployment.pneumatic]`: [`LineSettings`] whose regulator pressure may be left out
/// (then it is `inflation.pressure`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PneumaticSpec {
    /// `tank_process`, as [`LineSettings::tank_process`].
    pub tank_process: TankProcess,
    /// `heat_capacity_ratio`, as [`LineSettings::heat_capacity_ratio`].
    pub heat_capacity_ratio: f64,
    /// `[deployment.pneumatic.regulator]`.
    pub regulator: RegulatorSpec,
    /// `[deployment.pneumatic.valve_in]`, as [`LineSettings::valve_in`].
    pub valve_in: Valve,
    /// `[deployment.pneumatic.valve_out]`, as [`LineSettings::valve_out`].
    pub valve_out: Valve,
    /// `step`, as [`LineSettings::step`].
    pub step: f64,
}

/// `[deployment.pneumatic.regulator]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegulatorSpec {
    /// p_R, Pa gauge [default: `inflation.pressure`].
    pub pressure: Option<f64>,
    /// Pa, as [`Regulator::dropout`](crate::pneumatic::Regulator::dropout).
    pub dropout: f64,
}

impl Default for RegulatorSpec {
    fn default() -> Self {
        Self {
            pressure: None,
            dropout: crate::pneumatic::Regulator::default().dropout,
        }
    }
}

impl Default for PneumaticSpec {
    fn default() -> Self {
        let d = LineSettings::default();
        Self {
            tank_process: d.tank_process,
            heat_capacity_ratio: d.heat_capacity_ratio,
            regulator: RegulatorSpec::default(),
            valve_in: d.valve_in,
            valve_out: d.valve_out,
            step: d.step,
        }
    }
}

impl PneumaticSpec {
    /// The line settings, p_R from `regulator.pressure` or else `inflation_pressure`.
    pub fn line_settings(&self, inflation_pressure: f64) -> LineSettings {
        let mut s = LineSettings {
            tank_process: self.tank_process,
            heat_capacity_ratio: self.heat_capacity_ratio,
            valve_in: self.valve_in,
            valve_out: self.valve_out,
            step: self.step,
            ..LineSettings::default()
        };
        s.regulator.pressure = self.regulator.pressure.unwrap_or(inflation_pressure);
        s.regulator.dropout = self.regulator.dropout;
        s
    }
}

impl DeploymentSpec {
    /// The line settings of this scene (p_R defaulting to `inflation.pressure`).
    pub fn line_settings(&self, inflation: Option<&Inflation>) -> LineSettings {
        let p = inflation.map_or(crate::pneumatic::Regulator::default().pressure, |i| {
            i.pressure
        });
        self.pneumatic.line_settings(p)
    }

    /// p_R, Pa gauge.
    pub fn regulator_pressure(&self, inflation: Option<&Inflation>) -> f64 {
        self.line_settings(inflation).regulator.pressure
    }

    pub(crate) fn validate(&self, inflation: Option<&Inflation>, c: &mut Checker) {
        let Some(inflation) = inflation else {
            c.fail(
                "deployment",
                "a [deployment] table",
                "an [inflation] table as well (the links the line inflates, p_R by default)",
            );
            return;
        };
        if let Err(e) = self.sequence.validate() {
            fail_deployment(c, e);
        }
        if let Err(e) = self.mission.validate(&self.sequence) {
            fail_deployment(c, e);
        }
        if let Err(e) = self.line_settings(Some(inflation)).validate() {
            fail_pneumatic(c, e);
        }
        if let Err(e) = self.gas.validate() {
            fail_beam(c, e);
        }
        if self.sequence.motion_duration <= 0.0 {
            c.fail(
                "deployment.sequence.motion_duration",
                self.sequence.motion_duration,
                "a finite number in (0, 1e5] (s): an instant unroll cannot be checked for wrinkling",
            );
        }
        let a = self.unroll_angle;
        if !(a.is_finite() && a > 0.0 && a <= 100.0) {
            c.fail(
                "deployment.unroll_angle",
                a,
                "a finite number in (0, 100] (rad)",
            );
        }
        // one line, one p_R
        let p_r = self.regulator_pressure(Some(inflation));
        if let Some(explicit) = self.pneumatic.regulator.pressure {
            if inflation.pressure != explicit {
                c.fail(
                    "inflation.pressure",
                    inflation.pressure,
                    format!(
                        "the line's one regulated pressure `deployment.pneumatic.regulator.pressure` = {explicit} Pa \
                         (the links are planned at the pressure the line gives them; leave the regulator \
                         pressure out to take inflation.pressure)"
                    ),
                );
            }
        }
        for (link, &p) in &inflation.pressure_by_link {
            if p != p_r {
                c.fail(
                    &format!("inflation.pressure_by_link.{}", link.escape_debug()),
                    p,
                    format!(
                        "the line's one regulated pressure p_R = {p_r} Pa \
                         (`deployment.pneumatic.regulator.pressure`, default inflation.pressure): \
                         a [deployment] line cannot give links different pressures"
                    ),
                );
            }
        }
    }
}

/// A library key (`deployment.close_fraction`, `mission.leak_rate`, `pneumatic.step`,
/// `gas.tank_volume`) as its scene key under `[deployment]`.
pub fn scene_key(key: &str) -> String {
    if let Some(rest) = key.strip_prefix("deployment.") {
        format!("deployment.sequence.{rest}")
    } else {
        format!("deployment.{key}")
    }
}

fn fail_deployment(c: &mut Checker, e: DeploymentError) {
    match e {
        DeploymentError::OutOfRange {
            key,
            value,
            expected,
        } => {
            let expected = expected.replace("deployment.", "deployment.sequence.");
            c.fail(&scene_key(key), value, expected)
        }
        other => c.fail("deployment", "", other.to_string()),
    }
}

fn fail_pneumatic(c: &mut Checker, e: PneumaticError) {
    match e {
        PneumaticError::OutOfRange {
            key,
            value,
            expected,
        } => c.fail(&scene_key(key), value, expected),
        PneumaticError::Supply(b) => fail_beam(c, b),
        other => c.fail("deployment.pneumatic", "", other.to_string()),
    }
}

fn fail_beam(c: &mut Checker, e: BeamError) {
    match e {
        BeamError::NotPositive { field, value } => {
            c.fail(&scene_key(field), value, "a finite number > 0")
        }
        BeamError::Negative { field, value } => {
            c.fail(&scene_key(field), value, "a finite number >= 0")
        }
        BeamError::NotFinite { field, value } => {
            c.fail(&scene_key(field), value, "a finite number")
        }
        other => c.fail("deployment.gas", "", other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inflation(p: f64, by_link: &[(&str, f64)]) -> Inflation {
        Inflation {
            pressure: p,
            pressure_by_link: by_link.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        }
    }

    fn issues(spec: &DeploymentSpec, inf: Option<&Inflation>) -> Vec<String> {
        let mut c = Checker::new();
        spec.validate(inf, &mut c);
        c.issues().iter().map(|i| i.to_string()).collect()
    }

    #[test]
    fn defaults_take_p_r_from_inflation_and_validate() {
        let spec: DeploymentSpec = toml::from_str("").unwrap();
        assert_eq!(spec, DeploymentSpec::default());
        let inf = inflation(60e3, &[]);
        assert_eq!(spec.regulator_pressure(Some(&inf)), 60e3);
        assert!(issues(&spec, Some(&inf)).is_empty());
        let s = spec.line_settings(Some(&inf));
        assert_eq!(s.regulator.dropout, 100e3);
        assert_eq!(s.step, LineSettings::default().step);
    }

    #[test]
    fn keys_are_strict_and_errors_name_scene_keys() {
        assert!(toml::from_str::<DeploymentSpec>("[sequence]\nclose = 0.9\n").is_err());
        assert!(toml::from_str::<DeploymentSpec>("[pneumatic.regulator]\np = 1.0\n").is_err());
        assert!(toml::from_str::<DeploymentSpec>("tank_volume = 1.0\n").is_err());
        let spec: DeploymentSpec = toml::from_str(
            "unroll_angle = 0.0\n[sequence]\nclose_fraction = 1.2\n[gas]\ntank_volume = -1.0\n\
             [mission]\nleak_rate = -1.0\n[pneumatic]\nstep = 0.0\n",
        )
        .unwrap();
        let all = issues(&spec, Some(&inflation(60e3, &[]))).join("\n");
        for key in [
            "deployment.sequence.close_fraction",
            "deployment.gas.tank_volume",
            "deployment.pneumatic.step",
            "deployment.unroll_angle",
        ] {
            assert!(all.contains(&format!("`{key}`")), "{key} in {all}");
        }
        // the mission check stops at close_fraction out of range: a valid sequence shows it
        let spec: DeploymentSpec = toml::from_str("[mission]\nleak_rate = -1.0\n").unwrap();
        let all = issues(&spec, Some(&inflation(60e3, &[]))).join("\n");
        assert!(all.contains("`deployment.mission.leak_rate`"), "{all}");
        assert!(issues(&spec, None)[0].contains("[inflation]"));
    }

    #[test]
    fn one_line_one_pressure() {
        let spec: DeploymentSpec =
            toml::from_str("[pneumatic.regulator]\npressure = 50000.0\n").unwrap();
        let all = issues(&spec, Some(&inflation(60e3, &[("link2", 50e3)]))).join("\n");
        assert!(
            all.contains("`inflation.pressure`")
                && all.contains("deployment.pneumatic.regulator.pressure"),
            "{all}"
        );
        // link2's override equals p_R: accepted; link1's differs: named
        let all = issues(
            &DeploymentSpec::default(),
            Some(&inflation(60e3, &[("link1", 55e3), ("link2", 60e3)])),
        )
        .join("\n");
        assert!(
            all.contains("`inflation.pressure_by_link.link1`") && !all.contains("link2"),
            "{all}"
        );
    }
}
