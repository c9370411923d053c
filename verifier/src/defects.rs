//! Defect files (`scenes/defects/*.toml`, documented in `scenes/defects/README.md`):
//! what makes the simulated robot differ from the planned one. Several files
//! combine ([`Defects::combine`]): lists concatenate, scales multiply,
//! deltas add.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::VerifyError;

/// `[[misalignment]]`: a fixed rotation pre-multiplied into a joint's local
/// frame (child frame = origin · R(axis, angle) · motion(q)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Misalignment {
    /// URDF joint name (actuated or fixed).
    pub joint: String,
    /// Rotation axis in the joint frame (normalised on load, must be non-zero).
    pub axis: [f64; 3],
    /// Angle, degrees, |angle| <= 45.
    pub angle_deg: f64,
}

/// `[[length_error]]`: a link longer or shorter than modelled. Inflatable
/// links: the free length becomes L·scale (or L + delta) and everything
/// distal moves along the tube axis. Rigid links: the origins of the joints
/// to its children are scaled (or lengthened by delta along their direction).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthError {
    /// URDF link name.
    pub link: String,
    /// Length factor, -, in [0.5, 2].
    pub scale: Option<f64>,
    /// Length change, m.
    pub delta: Option<f64>,
}

/// `[payload]`: error of the carried mass.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadError {
    /// Factor on the plan's payload mass, -, in [0, 10] (default 1).
    pub mass_scale: Option<f64>,
    /// Added mass, kg (default 0; applied after the scale; total must stay >= 0).
    pub mass_delta: Option<f64>,
    /// Shift of the centre of mass in the payload link frame, m.
    pub com_offset: Option<[f64; 3]>,
}

/// `[[encoder_offset]]`: the joint sensor reads q + offset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncoderOffset {
    /// Actuated joint name.
    pub joint: String,
    /// Offset, rad, |offset| <= 0.5.
    pub offset: f64,
}

/// `[[friction]]`: joint friction the plan does not know.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Actuated joint name.
    pub joint: String,
    /// Viscous coefficient, N·m·s/rad, >= 0.
    #[serde(default)]
    pub viscous: f64,
    /// Coulomb torque, N·m, >= 0 (smoothed: τ = −c·tanh(q̇/1e-3)).
    #[serde(default)]
    pub coulomb: f64,
}

/// One defect file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefectFile {
    /// Free text.
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub misalignment: Vec<Misalignment>,
    #[serde(default)]
    pub length_error: Vec<LengthError>,
    /// Factor on every link's bending/torsion stiffness, -, in (0, 10].
    pub stiffness_scale: Option<f64>,
    /// Factor on every link's pressure, -, in (0, 10].
    pub pressure_scale: Option<f64>,
    pub payload: Option<PayloadError>,
    #[serde(default)]
    pub encoder_offset: Vec<EncoderOffset>,
    #[serde(default)]
    pub friction: Vec<Friction>,
}

/// The combined defects of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Defects {
    /// Files combined, in order.
    pub sources: Vec<PathBuf>,
    pub misalignment: Vec<Misalignment>,
    pub length_error: Vec<LengthError>,
    pub stiffness_scale: f64,
    pub pressure_scale: f64,
    pub payload_mass_scale: f64,
    pub payload_mass_delta: f64,
    pub payload_com_offset: [f64; 3],
    pub encoder_offset: Vec<EncoderOffset>,
    pub friction: Vec<Friction>,
}

impl Default for Defects {
    fn default() -> Self {
        Self {
            sources: Vec::new(),
            misalignment: Vec::new(),
            length_error: Vec::new(),
            stiffness_scale: 1.0,
            pressure_scale: 1.0,
            payload_mass_scale: 1.0,
            payload_mass_delta: 0.0,
            payload_com_offset: [0.0; 3],
            encoder_offset: Vec::new(),
            friction: Vec::new(),
        }
    }
}

/// The admissible range of one defect value: `[lo, hi]`, or `(lo, hi]` when
/// `lo_open`. Campaign specs (`crate::campaign::spec`) check their
/// distributions against the same ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    pub lo_open: bool,
    /// Unit for messages.
    pub unit: &'static str,
}

impl Range {
    const fn closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self {
            lo,
            hi,
            lo_open: false,
            unit,
        }
    }

    const fn lo_open(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self {
            lo,
            hi,
            lo_open: true,
            unit,
        }
    }

    /// Whether `v` is admissible (finite and inside).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.lo_open {
                v > self.lo
            } else {
                v >= self.lo
            })
            && v <= self.hi
    }

    /// "(lo, hi] unit".
    pub fn interval(&self) -> String {
        let open = if self.lo_open { "(" } else { "[" };
        format!("{open}{}, {}] {}", self.lo, self.hi, self.unit)
    }

    /// "a value in (lo, hi] unit".
    pub fn describe(&self) -> String {
        format!("a value in {}", self.interval())
    }
}

/// The admissible ranges of the defect keys (`scenes/defects/README.md`).
pub mod ranges {
    use super::Range;
    /// `misalignment[].angle_deg`, deg.
    pub const MISALIGNMENT_ANGLE_DEG: Range = Range::closed(-45.0, 45.0, "deg");
    /// `length_error[].scale`, -.
    pub const LENGTH_SCALE: Range = Range::closed(0.5, 2.0, "-");
    /// `length_error[].delta`, m.
    pub const LENGTH_DELTA: Range = Range::closed(-1.0, 1.0, "m");
    /// `stiffness_scale`, -.
    pub const STIFFNESS_SCALE: Range = Range::lo_open(0.0, 10.0, "-");
    /// `pressure_scale`, -.
    pub const PRESSURE_SCALE: Range = Range::lo_open(0.0, 10.0, "-");
    /// `payload.mass_scale`, -.
    pub const PAYLOAD_MASS_SCALE: Range = Range::closed(0.0, 10.0, "-");
    /// `payload.mass_delta`, kg.
    pub const PAYLOAD_MASS_DELTA: Range = Range::closed(-1e4, 1e4, "kg");
    /// `payload.com_offset[k]`, m.
    pub const PAYLOAD_COM_OFFSET: Range = Range::closed(-10.0, 10.0, "m");
    /// `encoder_offset[].offset`, rad.
    pub const ENCODER_OFFSET: Range = Range::closed(-0.5, 0.5, "rad");
    /// `friction[].viscous`, N·m·s/rad.
    pub const FRICTION_VISCOUS: Range = Range::closed(0.0, 1e6, "N*m*s/rad");
    /// `friction[].coulomb`, N·m.
    pub const FRICTION_COULOMB: Range = Range::closed(0.0, 1e6, "N*m");
}

fn in_range(file: &Path, key: String, v: f64, range: Range) -> Result<(), VerifyError> {
    if range.contains(v) {
        Ok(())
    } else {
        Err(VerifyError::Defect {
            file: file.to_path_buf(),
            key,
            value: format!("{v}"),
            expected: range.describe(),
        })
    }
}

impl DefectFile {
    /// Parse and check the ranges (names are checked against the robot when
    /// the run is built).
    pub fn parse(text: &str, file: &Path) -> Result<Self, VerifyError> {
        let d: DefectFile = toml::from_str(text).map_err(|e| VerifyError::DefectParse {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        d.validate(file)?;
        Ok(d)
    }

    /// Read, parse and check a defect file.
    pub fn load(file: &Path) -> Result<Self, VerifyError> {
        let text = std::fs::read_to_string(file).map_err(|e| VerifyError::DefectParse {
            file: file.to_path_buf(),
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(&text, file)
    }

    /// Range checks; errors name the file and key.
    pub fn validate(&self, file: &Path) -> Result<(), VerifyError> {
        for (i, m) in self.misalignment.iter().enumerate() {
            let n = m.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(n.is_finite() && n > 1e-9) {
                return Err(VerifyError::Defect {
                    file: file.to_path_buf(),
                    key: format!("misalignment[{i}].axis"),
                    value: format!("{:?}", m.axis),
                    expected: "a finite non-zero vector".into(),
                });
            }
            in_range(
                file,
                format!("misalignment[{i}].angle_deg"),
                m.angle_deg,
                ranges::MISALIGNMENT_ANGLE_DEG,
            )?;
        }
        for (i, l) in self.length_error.iter().enumerate() {
            match (l.scale, l.delta) {
                (Some(s), None) => in_range(
                    file,
                    format!("length_error[{i}].scale"),
                    s,
                    ranges::LENGTH_SCALE,
                )?,
                (None, Some(d)) => in_range(
                    file,
                    format!("length_error[{i}].delta"),
                    d,
                    ranges::LENGTH_DELTA,
                )?,
                _ => {
                    return Err(VerifyError::Defect {
                        file: file.to_path_buf(),
                        key: format!("length_error[{i}]"),
                        value: format!("scale {:?}, delta {:?}", l.scale, l.delta),
                        expected: "exactly one of `scale` or `delta`".into(),
                    })
                }
            }
        }
        if let Some(s) = self.stiffness_scale {
            in_range(file, "stiffness_scale".into(), s, ranges::STIFFNESS_SCALE)?;
        }
        if let Some(s) = self.pressure_scale {
            in_range(file, "pressure_scale".into(), s, ranges::PRESSURE_SCALE)?;
        }
        if let Some(p) = &self.payload {
            if let Some(s) = p.mass_scale {
                in_range(
                    file,
                    "payload.mass_scale".into(),
                    s,
                    ranges::PAYLOAD_MASS_SCALE,
                )?;
            }
            if let Some(d) = p.mass_delta {
                in_range(
                    file,
                    "payload.mass_delta".into(),
                    d,
                    ranges::PAYLOAD_MASS_DELTA,
                )?;
            }
            if let Some(c) = p.com_offset {
                for (k, v) in c.iter().enumerate() {
                    in_range(
                        file,
                        format!("payload.com_offset[{k}]"),
                        *v,
                        ranges::PAYLOAD_COM_OFFSET,
                    )?;
                }
            }
        }
        for (i, e) in self.encoder_offset.iter().enumerate() {
            in_range(
                file,
                format!("encoder_offset[{i}].offset"),
                e.offset,
                ranges::ENCODER_OFFSET,
            )?;
        }
        for (i, f) in self.friction.iter().enumerate() {
            in_range(
                file,
                format!("friction[{i}].viscous"),
                f.viscous,
                ranges::FRICTION_VISCOUS,
            )?;
            in_range(
                file,
                format!("friction[{i}].coulomb"),
                f.coulomb,
                ranges::FRICTION_COULOMB,
            )?;
        }
        Ok(())
    }
}

/// The name of a defect set: its files' stems joined by `+` (the folder
/// `popup verify` writes the set's report into).
pub fn set_name(files: &[PathBuf]) -> String {
    files
        .iter()
        .map(|f| {
            f.file_stem()
                .map_or("defects".into(), |s| s.to_string_lossy().into_owned())
        })
        .collect::<Vec<_>>()
        .join("+")
}

impl Defects {
    /// Combine files in order.
    pub fn combine(files: &[(PathBuf, DefectFile)]) -> Self {
        let mut d = Defects::default();
        for (path, f) in files {
            d.sources.push(path.clone());
            d.misalignment.extend(f.misalignment.iter().cloned());
            d.length_error.extend(f.length_error.iter().cloned());
            d.stiffness_scale *= f.stiffness_scale.unwrap_or(1.0);
            d.pressure_scale *= f.pressure_scale.unwrap_or(1.0);
            if let Some(p) = &f.payload {
                d.payload_mass_scale *= p.mass_scale.unwrap_or(1.0);
                d.payload_mass_delta += p.mass_delta.unwrap_or(0.0);
                if let Some(c) = p.com_offset {
                    for (o, ck) in d.payload_com_offset.iter_mut().zip(c) {
                        *o += ck;
                    }
                }
            }
            d.encoder_offset.extend(f.encoder_offset.iter().cloned());
            d.friction.extend(f.friction.iter().cloned());
        }
        d
    }

    /// Load and combine files.
    pub fn load(files: &[PathBuf]) -> Result<Self, VerifyError> {
        let parsed = files
            .iter()
            .map(|p| DefectFile::load(p).map(|d| (p.clone(), d)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self::combine(&parsed))
    }

    /// The error naming the first file for a defect that names something the robot lacks.
    pub(crate) fn unknown(&self, key: &str, name: &str, what: &str) -> VerifyError {
        VerifyError::Defect {
            file: self.sources.first().cloned().unwrap_or_default(),
            key: key.to_string(),
            value: format!("{name:?}"),
            expected: format!("the name of a {what} of the robot"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_unknown_keys_and_bad_ranges_naming_file_and_key() {
        let f = Path::new("x.toml");
        let e = DefectFile::parse("pressure_scal = 0.3", f).unwrap_err();
        assert!(e.to_string().contains("x.toml") && e.to_string().contains("pressure_scal"));
        let e = DefectFile::parse("pressure_scale = -1.0", f).unwrap_err();
        assert!(e.to_string().contains("pressure_scale"), "{e}");
        let e = DefectFile::parse(
            "[[length_error]]\nlink = \"link1\"\nscale = 1.1\ndelta = 0.1",
            f,
        )
        .unwrap_err();
        assert!(e.to_string().contains("length_error[0]"), "{e}");
    }

    #[test]
    fn files_combine() {
        let a = DefectFile::parse(
            "pressure_scale = 0.5\n[payload]\nmass_delta = 1.0",
            Path::new("a"),
        )
        .unwrap();
        let b = DefectFile::parse(
            "pressure_scale = 0.5\n[[encoder_offset]]\njoint = \"joint1\"\noffset = 0.01",
            Path::new("b"),
        )
        .unwrap();
        let d = Defects::combine(&[("a".into(), a), ("b".into(), b)]);
        assert_eq!(d.pressure_scale, 0.25);
        assert_eq!(d.payload_mass_delta, 1.0);
        assert_eq!(d.encoder_offset.len(), 1);
        assert_eq!(d.sources.len(), 2);
    }
}
