//! `[robot]`, `[environment]`, `[inflation]` and `[wrinkling]` sections.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::pose::Pose;

/// `[robot]`: which robot, and where its base sits in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF file. Written relative to the scene file; after [`super::Scene::load`] this
    /// holds the resolved path (scene directory joined with the written path).
    pub urdf: PathBuf,
    /// Pose of the robot's root link in the world frame.
    #[serde(default)]
    pub base: Pose,
    /// Where `package://` mesh URIs are looked up first (written relative
    /// to the scene file, resolved like `urdf`); then ROS_PACKAGE_PATH,
    /// AMENT_PREFIX_PATH and the folders above the URDF
    /// ([`crate::mesh::uri`]).
    #[serde(default)]
    pub package_paths: Vec<PathBuf>,
    /// Name of the URDF frame (link) that is the end effector [default: `ee`
    /// if the robot has it, else the tip of its chain;
    /// [`crate::robot::default_ee_frame`]].
    #[serde(default)]
    pub ee_frame: Option<String>,
    /// Name of the scene body the base is mounted on; the robot's root link is not
    /// collision-checked against it.
    #[serde(default)]
    pub mounted_on: Option<String>,
}

impl RobotSpec {
    /// The inflatable-link sidecar: the URDF path with the extension `.toml`.
    pub fn sidecar(&self) -> PathBuf {
        self.urdf.with_extension("toml")
    }

    pub(crate) fn validate(&self, c: &mut Checker) {
        if self.urdf.as_os_str().is_empty() {
            c.fail(
                "robot.urdf",
                "\"\"",
                "a path to a URDF file, relative to the scene file",
            );
        } else if self.urdf.extension().and_then(|e| e.to_str()) != Some("urdf") {
            c.fail(
                "robot.urdf",
                format!("{:?}", self.urdf),
                "a path ending in `.urdf`",
            );
        }
        self.base.validate("robot.base", c);
        if let Some(ee) = &self.ee_frame {
            c.name("robot.ee_frame", ee);
        }
    }
}

/// `[environment]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// m/s^2, gravity in the world frame: `[0, 0, -9.81]` in the lab, `[0, 0, 0]` in orbit.
    pub gravity: [f64; 3],
}

/// Largest accepted |gravity|, m/s^2 (a typo guard).
pub const MAX_GRAVITY: f64 = 30.0;

impl Environment {
    pub(crate) fn validate(&self, c: &mut Checker) {
        if c.finite_all("environment.gravity", &self.gravity, "m/s^2") {
            let g = self.gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
            if g > MAX_GRAVITY {
                c.fail(
                    "environment.gravity",
                    format!("{:?} (|g| = {g})", self.gravity),
                    format!("|g| <= {MAX_GRAVITY} m/s^2"),
                );
            }
        }
    }
}

/// `[inflation]`: the internal pressure of the inflatable links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inflation {
    /// Pa (gauge), pressure of every inflatable link of the sidecar not listed in
    /// `pressure_by_link`.
    pub pressure: f64,
    /// Pa, per-link overrides keyed by URDF link name: `pressure_by_link = { link1 = 55000.0 }`.
    #[serde(default)]
    pub pressure_by_link: BTreeMap<String, f64>,
}

impl Inflation {
    /// Pa, the pressure of inflatable link `link`.
    pub fn pressure_of(&self, link: &str) -> f64 {
        self.pressure_by_link
            .get(link)
            .copied()
            .unwrap_or(self.pressure)
    }

    pub(crate) fn validate(&self, c: &mut Checker) {
        let (min, max) = (
            crate::bounds::MIN_PRESSURE_PA,
            crate::bounds::MAX_PRESSURE_PA,
        );
        c.positive_within("inflation.pressure", self.pressure, min, max, "Pa");
        for (link, p) in &self.pressure_by_link {
            c.name("inflation.pressure_by_link", link);
            c.positive_within(
                &format!("inflation.pressure_by_link.{}", link.escape_debug()),
                *p,
                min,
                max,
                "Pa",
            );
        }
    }
}

/// Name of a wrinkling formulation (Sec. 2.2); the integrator maps it onto
/// `beam::Formulation`. Serde names: `"stein"`, `"wielgosz"`, ..., `"wood_baruch"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormulationName {
    /// Eq. (2.4).
    Stein,
    /// Eq. (2.5), the thesis design rule.
    #[default]
    Wielgosz,
    /// Eq. (2.6).
    Brazier,
    /// Eq. (2.7).
    Wood,
    /// Eq. (2.8).
    Baruch,
    /// Eq. (2.9).
    WoodBaruch,
    /// Eq. (2.10).
    Zender,
    /// Eqs. (2.11)-(2.13), NASA SP-8007.
    Nasa,
    /// Eq. (2.14).
    Veldman,
}

/// `[wrinkling]`: which closed form gives M_w and how much margin to keep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wrinkling {
    /// Formulation of the wrinkling moment M_w = M_c / 2 (Eq. 2.3).
    #[serde(default)]
    pub formulation: FormulationName,
    /// -, the bending moment must stay below M_w / safety_factor; >= 1.
    #[serde(default = "one")]
    pub safety_factor: f64,
}

pub(crate) fn one() -> f64 {
    1.0
}

impl Default for Wrinkling {
    fn default() -> Self {
        Wrinkling {
            formulation: FormulationName::default(),
            safety_factor: 1.0,
        }
    }
}

impl Wrinkling {
    pub(crate) fn validate(&self, c: &mut Checker) {
        c.at_least("wrinkling.safety_factor", self.safety_factor, 1.0, "-");
    }
}
