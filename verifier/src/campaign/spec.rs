//! The defects spec of a campaign (`scenes/campaigns/*.toml`, documented in
//! `scenes/campaigns/README.md`): the keys of a defect file
//! ([`crate::defects::DefectFile`]), each number replaced by a
//! [`Distribution`]. Typed, unknown keys are errors, [`CampaignSpec::validate`]
//! checks every distribution against the key's admissible range.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::distribution::Distribution;
use super::error::CampaignError;
use crate::defects::{ranges, Range};

/// `[[misalignment]]`: joint and axis fixed, the angle drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MisalignmentSpec {
    /// URDF joint name (actuated or fixed).
    pub joint: String,
    /// Rotation axis in the joint frame (non-zero).
    pub axis: [f64; 3],
    /// deg, in [−45, 45].
    pub angle_deg: Distribution,
}

/// `[[length_error]]`: exactly one of `scale` (-, [0.5, 2]) or `delta` (m, [−1, 1]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthErrorSpec {
    pub link: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<Distribution>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta: Option<Distribution>,
}

/// `[payload]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    /// Factor on the plan's payload mass, -, [0, 10].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_scale: Option<Distribution>,
    /// Added mass, kg, [−1e4, 1e4].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_delta: Option<Distribution>,
    /// COM shift in the payload link frame, m, each in [−10, 10].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com_offset: Option<[Distribution; 3]>,
}

/// `[[encoder_offset]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncoderOffsetSpec {
    pub joint: String,
    /// rad, [−0.5, 0.5].
    pub offset: Distribution,
}

/// `[[friction]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    pub joint: String,
    /// N·m·s/rad, [0, 1e6] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous: Option<Distribution>,
    /// N·m, [0, 1e6] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coulomb: Option<Distribution>,
}

/// A campaign's defects spec.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Free text.
    #[serde(default)]
    pub description: String,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub misalignment: Vec<MisalignmentSpec>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub length_error: Vec<LengthErrorSpec>,
    /// Factor on every link's stiffness, -, (0, 10].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_scale: Option<Distribution>,
    /// Factor on every link's pressure, -, (0, 10].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_scale: Option<Distribution>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<PayloadSpec>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub encoder_offset: Vec<EncoderOffsetSpec>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub friction: Vec<FrictionSpec>,
}

/// One drawn value of a spec: its key path (e.g. `misalignment[0].angle_deg`),
/// distribution and admissible range.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecKey {
    pub key: String,
    pub dist: Distribution,
    pub range: Range,
}

impl CampaignSpec {
    /// Parse and validate a spec's text (`file` names it in errors).
    pub fn parse(text: &str, file: &Path) -> Result<Self, CampaignError> {
        let spec: CampaignSpec = toml::from_str(text).map_err(|e| CampaignError::SpecParse {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        spec.validate(file)?;
        Ok(spec)
    }

    /// Read, parse and validate a spec file.
    pub fn load(file: &Path) -> Result<Self, CampaignError> {
        let text = std::fs::read_to_string(file).map_err(|e| CampaignError::SpecParse {
            file: file.to_path_buf(),
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(&text, file)
    }

    /// Every value of the spec in draw order (the order of the file's keys as
    /// listed in the README), with its range.
    pub fn keys(&self) -> Vec<SpecKey> {
        let mut out = Vec::new();
        let mut push =
            |key: String, dist: Distribution, range: Range| out.push(SpecKey { key, dist, range });
        for (i, m) in self.misalignment.iter().enumerate() {
            push(
                format!("misalignment[{i}].angle_deg"),
                m.angle_deg,
                ranges::MISALIGNMENT_ANGLE_DEG,
            );
        }
        for (i, l) in self.length_error.iter().enumerate() {
            if let Some(d) = l.scale {
                push(format!("length_error[{i}].scale"), d, ranges::LENGTH_SCALE);
            }
            if let Some(d) = l.delta {
                push(format!("length_error[{i}].delta"), d, ranges::LENGTH_DELTA);
            }
        }
        if let Some(d) = self.stiffness_scale {
            push("stiffness_scale".into(), d, ranges::STIFFNESS_SCALE);
        }
        if let Some(d) = self.pressure_scale {
            push("pressure_scale".into(), d, ranges::PRESSURE_SCALE);
        }
        if let Some(p) = &self.payload {
            if let Some(d) = p.mass_scale {
                push("payload.mass_scale".into(), d, ranges::PAYLOAD_MASS_SCALE);
            }
            if let Some(d) = p.mass_delta {
                push("payload.mass_delta".into(), d, ranges::PAYLOAD_MASS_DELTA);
            }
            if let Some(c) = p.com_offset {
                for (k, d) in c.iter().enumerate() {
                    push(
                        format!("payload.com_offset[{k}]"),
                        *d,
                        ranges::PAYLOAD_COM_OFFSET,
                    );
                }
            }
        }
        for (i, e) in self.encoder_offset.iter().enumerate() {
            push(
                format!("encoder_offset[{i}].offset"),
                e.offset,
                ranges::ENCODER_OFFSET,
            );
        }
        for (i, f) in self.friction.iter().enumerate() {
            if let Some(d) = f.viscous {
                push(
                    format!("friction[{i}].viscous"),
                    d,
                    ranges::FRICTION_VISCOUS,
                );
            }
            if let Some(d) = f.coulomb {
                push(
                    format!("friction[{i}].coulomb"),
                    d,
                    ranges::FRICTION_COULOMB,
                );
            }
        }
        out
    }

    /// Checks every distribution against its key's range, the axes and the
    /// length entries; errors name the file, key and what was expected.
    pub fn validate(&self, file: &Path) -> Result<(), CampaignError> {
        let err = |key: String, value: String, expected: String| CampaignError::Spec {
            file: file.to_path_buf(),
            key,
            value,
            expected,
        };
        for (i, m) in self.misalignment.iter().enumerate() {
            let n = m.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(n.is_finite() && n > 1e-9) {
                return Err(err(
                    format!("misalignment[{i}].axis"),
                    format!("{:?}", m.axis),
                    "a finite non-zero vector".into(),
                ));
            }
        }
        for (i, l) in self.length_error.iter().enumerate() {
            if l.scale.is_some() == l.delta.is_some() {
                return Err(err(
                    format!("length_error[{i}]"),
                    format!("scale {:?}, delta {:?}", l.scale, l.delta),
                    "exactly one of `scale` or `delta`".into(),
                ));
            }
        }
        for k in self.keys() {
            k.dist
                .check(&k.range)
                .map_err(|expected| err(k.key.clone(), dist_text(&k.dist), expected))?;
        }
        Ok(())
    }

    /// The spec as TOML (written beside a campaign's outputs).
    pub fn to_toml(&self) -> Result<String, CampaignError> {
        toml::to_string(self).map_err(|e| CampaignError::Write {
            file: PathBuf::from("<spec>"),
            message: e.to_string(),
        })
    }
}

fn dist_text(d: &Distribution) -> String {
    match *d {
        Distribution::Fixed(v) => format!("{v}"),
        Distribution::Uniform { lo, hi } => format!("{{ uniform = [{lo}, {hi}] }}"),
        Distribution::Normal { mean, sd, truncate } => match truncate {
            Some((a, b)) => format!("{{ normal = [{mean}, {sd}], truncate = [{a}, {b}] }}"),
            None => format!("{{ normal = [{mean}, {sd}] }}"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = r#"
description = "test"
pressure_scale = { uniform = [0.9, 1.1] }
stiffness_scale = { normal = [1.0, 0.1], truncate = [0.8, 1.2] }
[[misalignment]]
joint = "link1_mount_to_tube"
axis = [0.0, 1.0, 0.0]
angle_deg = { uniform = [-4.0, 4.0] }
[[length_error]]
link = "link1"
scale = { normal = [1.0, 0.01] }
[payload]
mass_scale = { uniform = [0.9, 1.1] }
com_offset = [0.0, 0.0, { uniform = [-0.01, 0.01] }]
[[encoder_offset]]
joint = "joint1"
offset = { normal = [0.0, 0.001] }
[[friction]]
joint = "joint2"
viscous = 0.5
"#;

    #[test]
    fn parses_every_key_in_draw_order() {
        let s = CampaignSpec::parse(SPEC, Path::new("s.toml")).unwrap();
        let keys: Vec<String> = s.keys().into_iter().map(|k| k.key).collect();
        assert_eq!(
            keys,
            [
                "misalignment[0].angle_deg",
                "length_error[0].scale",
                "stiffness_scale",
                "pressure_scale",
                "payload.mass_scale",
                "payload.com_offset[0]",
                "payload.com_offset[1]",
                "payload.com_offset[2]",
                "encoder_offset[0].offset",
                "friction[0].viscous",
            ]
        );
        // Round trip through TOML.
        let again = CampaignSpec::parse(&s.to_toml().unwrap(), Path::new("t")).unwrap();
        assert_eq!(again, s);
    }

    #[test]
    fn errors_name_file_key_and_expectation() {
        let e = CampaignSpec::parse("pressure_scal = 1.0", Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.toml") && e.contains("pressure_scal"), "{e}");
        let e = CampaignSpec::parse(
            "pressure_scale = { uniform = [-0.5, 1.1] }",
            Path::new("bad.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("bad.toml") && e.contains("`pressure_scale`") && e.contains("(0, 10]"),
            "{e}"
        );
        let e = CampaignSpec::parse(
            "[[misalignment]]\njoint = \"j\"\naxis = [0.0, 0.0, 0.0]\nangle_deg = 1.0",
            Path::new("bad.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("misalignment[0].axis"), "{e}");
        let e = CampaignSpec::parse(
            "[[misalignment]]\njoint = \"j\"\naxis = [0.0, 1.0, 0.0]\nangle_deg = { uniform = [-50.0, 4.0] }",
            Path::new("bad.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("misalignment[0].angle_deg") && e.contains("[-45, 45]"),
            "{e}"
        );
        let e = CampaignSpec::parse("[[length_error]]\nlink = \"l\"", Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("length_error[0]") && e.contains("exactly one"),
            "{e}"
        );
    }

    #[test]
    fn the_shipped_specs_and_settings_are_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/campaigns");
        let s = CampaignSpec::load(&dir.join("debris_capture.toml")).unwrap();
        let keys: Vec<String> = s.keys().into_iter().map(|k| k.key).collect();
        assert_eq!(
            keys,
            [
                "misalignment[0].angle_deg",
                "stiffness_scale",
                "pressure_scale"
            ]
        );
        assert_eq!(s.misalignment[0].joint, "link1_mount_to_tube");
        assert_eq!(
            s.misalignment[0].angle_deg,
            Distribution::Uniform { lo: -4.0, hi: 4.0 }
        );
        let s = CampaignSpec::load(&dir.join("lab_target_a.toml")).unwrap();
        assert_eq!(s.keys().len(), 4);
        let text = std::fs::read_to_string(dir.join("verify_fast.toml")).unwrap();
        let v: crate::settings::VerifySettings = toml::from_str(&text).unwrap();
        v.validate().unwrap();
        assert_eq!(v.n_segments, 2);
        assert_eq!(v.max_bending_frequency_error, 0.03);
        assert_eq!(v.record_rate, 10.0);
    }
}
