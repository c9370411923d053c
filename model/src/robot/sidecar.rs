//! The robot sidecar `<robot>.toml`: what a URDF cannot carry (schema in
//! urdf/SIDECAR.md). Parsed strictly (`deny_unknown_fields`); ranges are
//! checked by [`Sidecar::validate`].

/// Largest inflatable tube radius the sidecar accepts, m.
pub const MAX_TUBE_RADIUS_M: f64 = 10.0;
/// Largest inflatable tube free length the sidecar accepts, m.
pub const MAX_TUBE_LENGTH_M: f64 = 100.0;

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::check::{finite, positive};
use crate::bounds::{MAX_RATE_LIMIT, MIN_RATE_LIMIT};

/// Smallest rated or peak drive torque (N·m, N for prismatic joints): 1e-3.
pub const MIN_TORQUE: f64 = 1e-3;
/// Largest rated or peak drive torque (N·m, N for prismatic joints): 1e7.
pub const MAX_TORQUE: f64 = 1e7;
use super::error::RobotError;

/// The whole sidecar file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    /// `[robot]`.
    pub robot: RobotSection,
    /// `[[joint]]`: one per actuated URDF joint.
    #[serde(default, rename = "joint")]
    pub joints: Vec<JointEntry>,
    /// `[[inflatable]]`: one per inflatable URDF link.
    #[serde(default, rename = "inflatable")]
    pub inflatables: Vec<InflatableEntry>,
}

/// `[robot]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// Robot name.
    pub name: String,
    /// s, Rayleigh stiffness-proportional damping `D = βK` of the links.
    pub damping_beta: f64,
}

/// `[[joint]]`: actuator data of one actuated URDF joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointEntry {
    /// URDF joint name.
    pub name: String,
    /// N·m (N for prismatic) at the joint output, continuous.
    pub rated_torque: f64,
    /// N·m (N for prismatic) at the joint output, peak.
    pub peak_torque: f64,
    /// Gear ratio, -.
    pub gear_ratio: f64,
    /// rad/s² (m/s² for prismatic). Optional: without it the scene's
    /// `limits.joint.acceleration` (or `--amax`) must give one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<f64>,
    /// Rotor inertia on the motor side (motor rotor plus the gear's input
    /// stage), kg·m² (kg for prismatic). The joint output sees it as the
    /// reflected inertia `rotor_inertia · gear_ratio²`; the verifier's drive
    /// model closes its servo on that inertia. Default 0 (a drive without
    /// rotor inertia: the servo then acts on the rigid bodies next to it).
    #[serde(default)]
    pub rotor_inertia: f64,
}

/// One point of a measured stiffness-vs-pressure table (Table 3.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessPoint {
    /// Pa.
    pub pressure: f64,
    /// N·m/rad.
    pub stiffness: f64,
    /// N·m·s/rad.
    pub damping: f64,
}

/// `[[inflatable.section]]`: a named cross-section of an inflatable link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionEntry {
    /// Unique frame name.
    pub name: String,
    /// m along `axis` from `root`, in `[0, free_length]`.
    pub offset: f64,
}

/// `[[inflatable]]`: the tube data of one inflatable URDF link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InflatableEntry {
    /// URDF link whose body is the tube.
    pub link: String,
    /// m, mid-surface radius.
    pub radius: f64,
    /// m, wall thickness.
    pub thickness: f64,
    /// m, free (unsupported) tube length.
    pub free_length: f64,
    /// Tube axis, unit vector in the link frame.
    pub axis: [f64; 3],
    /// Root (clamped end) of the tube in the link frame, m.
    pub root: [f64; 3],
    /// Pa, axial Young's modulus of the wall.
    pub e_x: f64,
    /// Pa, hoop Young's modulus.
    pub e_theta: f64,
    /// Poisson ratio, -.
    pub nu_xtheta: f64,
    /// Pa, in-plane shear modulus.
    pub shear_modulus: f64,
    /// kg/m³ of the wall material.
    pub density: f64,
    /// Pa, design pressure.
    pub nominal_pressure: f64,
    /// Optional measured stiffness vs pressure.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stiffness_table: Vec<StiffnessPoint>,
    /// Cross-sections; empty means one section `<link>_root` at offset 0.
    #[serde(default, rename = "section", skip_serializing_if = "Vec::is_empty")]
    pub sections: Vec<SectionEntry>,
}

impl InflatableEntry {
    /// The configured sections, or the default `<link>_root` at offset 0.
    pub fn sections_or_default(&self) -> Vec<SectionEntry> {
        if self.sections.is_empty() {
            vec![SectionEntry {
                name: format!("{}_root", self.link),
                offset: 0.0,
            }]
        } else {
            self.sections.clone()
        }
    }
}

impl Sidecar {
    /// Parse sidecar TOML text; `file` is used in error messages only.
    pub fn from_toml_str(text: &str, file: &Path) -> Result<Self, RobotError> {
        let sidecar: Sidecar = toml::from_str(text).map_err(|e| RobotError::SidecarParse {
            file: file.to_path_buf(),
            source: Box::new(e),
        })?;
        sidecar.validate(file)?;
        Ok(sidecar)
    }

    /// Read and validate a sidecar file.
    pub fn from_file(file: &Path) -> Result<Self, RobotError> {
        let text = std::fs::read_to_string(file).map_err(|source| RobotError::Io {
            file: file.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, file)
    }

    /// Check every number is finite and in range (independent of the URDF).
    /// The sidecar of a robot that has none: rigid links, no `[[joint]]`
    /// entries (the URDF's efforts drive), no damping.
    pub fn rigid(name: &str) -> Self {
        Self {
            robot: RobotSection {
                name: name.to_string(),
                damping_beta: 0.0,
            },
            joints: Vec::new(),
            inflatables: Vec::new(),
        }
    }

    pub fn validate(&self, file: &Path) -> Result<(), RobotError> {
        let invalid = |key: String, value: f64, expected: &'static str| RobotError::InvalidValue {
            file: file.to_path_buf(),
            key,
            value,
            expected,
        };
        let beta = self.robot.damping_beta;
        finite(file, "[robot]", "damping_beta", beta)?;
        if beta < 0.0 {
            return Err(invalid("robot.damping_beta".into(), beta, "a value >= 0 s"));
        }
        for j in &self.joints {
            let el = format!("[[joint]] \"{}\"", j.name);
            let mut required = vec![
                ("rated_torque", j.rated_torque),
                ("peak_torque", j.peak_torque),
                ("gear_ratio", j.gear_ratio),
            ];
            required.extend(j.max_acceleration.map(|a| ("max_acceleration", a)));
            for (field, v) in required {
                finite(file, &el, field, v)?;
                positive(file, &format!("joint.{}.{field}", j.name), v)?;
            }
            // A drive below 1 mN·m only makes plans of days (1e-9 N·m planned
            // for more than 20 s); a joint acceleration limit like the scenes'.
            let mut ranges = vec![
                (
                    "rated_torque",
                    j.rated_torque,
                    MIN_TORQUE,
                    MAX_TORQUE,
                    "a value in [1e-3, 1e7] N*m (N)",
                ),
                (
                    "peak_torque",
                    j.peak_torque,
                    MIN_TORQUE,
                    MAX_TORQUE,
                    "a value in [1e-3, 1e7] N*m (N)",
                ),
                (
                    "gear_ratio",
                    j.gear_ratio,
                    1e-3,
                    1e5,
                    "a ratio in [1e-3, 1e5]",
                ),
            ];
            ranges.extend(j.max_acceleration.map(|a| {
                (
                    "max_acceleration",
                    a,
                    MIN_RATE_LIMIT,
                    MAX_RATE_LIMIT,
                    "a value in [1e-9, 1e6] rad/s^2 (m/s^2)",
                )
            }));
            for (field, v, lo, hi, expected) in ranges {
                if !(lo..=hi).contains(&v) {
                    return Err(invalid(format!("joint.{}.{field}", j.name), v, expected));
                }
            }
            finite(file, &el, "rotor_inertia", j.rotor_inertia)?;
            if j.rotor_inertia < 0.0 {
                return Err(invalid(
                    format!("joint.{}.rotor_inertia", j.name),
                    j.rotor_inertia,
                    "a value >= 0 kg*m^2",
                ));
            }
            if j.peak_torque < j.rated_torque {
                return Err(invalid(
                    format!("joint.{}.peak_torque", j.name),
                    j.peak_torque,
                    "peak_torque >= rated_torque",
                ));
            }
        }
        for inf in &self.inflatables {
            let el = format!("[[inflatable]] \"{}\"", inf.link);
            let key = |f: &str| format!("inflatable.{}.{f}", inf.link);
            for (field, v) in [
                ("radius", inf.radius),
                ("thickness", inf.thickness),
                ("free_length", inf.free_length),
                ("e_x", inf.e_x),
                ("e_theta", inf.e_theta),
                ("shear_modulus", inf.shear_modulus),
                ("density", inf.density),
                ("nominal_pressure", inf.nominal_pressure),
            ] {
                finite(file, &el, field, v)?;
                positive(file, &key(field), v)?;
            }
            // A tube of 6 km ran `popup retime` for minutes (fuzz, sidecar
            // free_length = 6e3): the sizes of a boom, not of a tether.
            for (field, v, max, expected) in [
                (
                    "radius",
                    inf.radius,
                    MAX_TUBE_RADIUS_M,
                    "a radius in (0, 10] m",
                ),
                (
                    "free_length",
                    inf.free_length,
                    MAX_TUBE_LENGTH_M,
                    "a length in (0, 100] m",
                ),
            ] {
                if v > max {
                    return Err(invalid(key(field), v, expected));
                }
            }
            let (lo, hi) = (
                crate::bounds::MIN_PRESSURE_PA,
                crate::bounds::MAX_PRESSURE_PA,
            );
            if !(lo..=hi).contains(&inf.nominal_pressure) {
                return Err(invalid(
                    key("nominal_pressure"),
                    inf.nominal_pressure,
                    "a gauge pressure in [1, 1e7] Pa",
                ));
            }
            finite(file, &el, "nu_xtheta", inf.nu_xtheta)?;
            for (i, v) in inf.axis.iter().enumerate() {
                finite(file, &el, &format!("axis[{i}]"), *v)?;
            }
            for (i, v) in inf.root.iter().enumerate() {
                finite(file, &el, &format!("root[{i}]"), *v)?;
                if v.abs() > crate::bounds::MAX_POSITION_M {
                    return Err(invalid(
                        key(&format!("root[{i}]")),
                        *v,
                        "a coordinate in [-1e3, 1e3] m",
                    ));
                }
            }
            let n = inf.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
            if (n - 1.0).abs() > 1e-6 {
                return Err(invalid(
                    key("axis") + " (norm)",
                    n,
                    "a unit vector (norm 1 ± 1e-6)",
                ));
            }
            if inf.thickness >= inf.radius {
                return Err(invalid(
                    key("thickness"),
                    inf.thickness,
                    "thickness < radius",
                ));
            }
            for p in &inf.stiffness_table {
                for (field, v) in [
                    ("pressure", p.pressure),
                    ("stiffness", p.stiffness),
                    ("damping", p.damping),
                ] {
                    finite(file, &el, &format!("stiffness_table.{field}"), v)?;
                    if v < 0.0 {
                        return Err(invalid(
                            key(&format!("stiffness_table.{field}")),
                            v,
                            "a value >= 0",
                        ));
                    }
                }
            }
            if let Some(w) = inf
                .stiffness_table
                .windows(2)
                .find(|w| w[1].pressure <= w[0].pressure)
            {
                return Err(invalid(
                    key("stiffness_table.pressure"),
                    w[1].pressure,
                    "pressures increasing from row to row",
                ));
            }
            for s in &inf.sections {
                finite(
                    file,
                    &el,
                    &format!("section \"{}\" offset", s.name),
                    s.offset,
                )?;
                if s.offset < 0.0 || s.offset > inf.free_length {
                    return Err(invalid(
                        format!("inflatable.{}.section.{}.offset", inf.link, s.name),
                        s.offset,
                        "an offset in [0, free_length]",
                    ));
                }
            }
        }
        Ok(())
    }
}
