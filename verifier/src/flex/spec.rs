//! Specs and settings of a flexible (inflatable) link model.

use serde::{Deserialize, Serialize};

use super::error::{non_negative, positive, FlexError};
use super::section;

/// One inflatable link to be lumped into rigid segments (distributed model).
///
/// The link frame ("section frame" of the working agreement): origin at the
/// clamped root, x along the tube axis; bending about y and z, torsion about x.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexLinkSpec {
    /// Name used in errors and reports (the URDF link name).
    pub name: String,
    /// Free (unsupported) tube length L, m.
    pub length: f64,
    /// Mid-surface radius r, m.
    pub radius: f64,
    /// Wall thickness t, m.
    pub thickness: f64,
    /// Effective Young's modulus E_p at the working pressure, Pa (an input).
    pub e_p: f64,
    /// Effective shear modulus G_p at the working pressure, Pa (an input).
    pub g_p: f64,
    /// Mass per unit length μ, kg/m (wall plus anything carried along the tube).
    pub mass_per_length: f64,
    /// Rayleigh stiffness-proportional damping factor β, s (D = β K).
    pub beta: f64,
    /// Point mass at the tip (x = L), kg.
    pub tip_mass: f64,
}

impl FlexLinkSpec {
    /// A thin-walled tube whose mass per length follows from the wall density,
    /// μ = ρ 2π r t; β = 0 and no tip mass.
    pub fn tube(
        name: &str,
        length: f64,
        radius: f64,
        thickness: f64,
        e_p: f64,
        g_p: f64,
        density: f64,
    ) -> Self {
        Self {
            name: name.to_string(),
            length,
            radius,
            thickness,
            e_p,
            g_p,
            mass_per_length: section::tube_mass_per_length(radius, thickness, density),
            beta: 0.0,
            tip_mass: 0.0,
        }
    }

    /// Bending rigidity E_p I, N·m².
    pub fn ei(&self) -> f64 {
        self.e_p * section::tube_area_moment(self.radius, self.thickness)
    }

    /// Torsional rigidity G_p J, N·m².
    pub fn gj(&self) -> f64 {
        self.g_p * section::tube_polar_moment(self.radius, self.thickness)
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), FlexError> {
        let n = &self.name;
        positive(n, "length", self.length)?;
        positive(n, "radius", self.radius)?;
        positive(n, "thickness", self.thickness)?;
        positive(n, "e_p", self.e_p)?;
        positive(n, "g_p", self.g_p)?;
        positive(n, "mass_per_length", self.mass_per_length)?;
        non_negative(n, "beta", self.beta)?;
        non_negative(n, "tip_mass", self.tip_mass)?;
        Ok(())
    }
}

/// A bending axis of the section frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BendAxis {
    /// Bending about the section y axis (deflection along z).
    Y,
    /// Bending about the section z axis (deflection along y).
    #[default]
    Z,
}

/// The rapier joint that realises one virtual joint of the distributed model.
///
/// Choice (measured, `benches/flex.rs`, 7-joint arm with two n = 10 links, one
/// substep, dt = 1e-3, loaded 2-core machine): `Spherical` 0.99–1.45 wall-s
/// per sim-s, `BendingPair` 1.09–1.41 (no torsion), `Cardan` 2.7–3.7. The cost of a
/// rapier multibody substep grows like (bodies) × (DoFs)² (dense mass matrix
/// and Coriolis terms per body), so the ghost bodies of the revolute stacks
/// cost as much as the spherical joints' extra DoFs. `Spherical` is the
/// default: torsion included, fewest bodies, and its coordinate drift is
/// removed by the rest re-synchronisation in
/// [`crate::flex::FlexLink::prepare_step`] (regression test
/// `spherical_rest_resync_prevents_false_twist_under_whirl`). All kinds
/// match Euler–Bernoulli statics and f1 equally (tests/flex_validation.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VirtualJointKind {
    /// One spherical joint: two bending springs and the torsion spring. Its
    /// coordinates are integrated angular velocities, so each spring's rest
    /// value is re-synchronised before every step to `coords − log(R)`.
    #[default]
    Spherical,
    /// Three revolutes (torsion x, bending y, bending z) with two ghost bodies.
    Cardan,
    /// Two revolutes (bending y, then z) with one ghost body; torsion rigid.
    BendingPair,
    /// One revolute per virtual joint: bending in one plane only.
    Planar(BendAxis),
}

/// What to do with the first half cell [0, ℓ/2] before the first virtual joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RootStub {
    /// A body of its own, fixed to the parent by a fixed multibody joint.
    #[default]
    OwnBody,
    /// No body: the caller adds [`crate::flex::FlexLink::root_stub_mass`] to the parent.
    LeaveToCaller,
}

/// Discretisation settings of the distributed model (serde: missing keys
/// take their defaults; joint kinds as snake-case names, e.g.
/// `joint = "spherical"`, `joint = { planar = "z" }`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlexSettings {
    /// Number of cells n (virtual joints at cell midpoints: first at ℓ/2).
    pub n_segments: usize,
    /// Joint type realising each virtual joint.
    pub joint: VirtualJointKind,
    /// Handling of the root half-cell.
    pub root_stub: RootStub,
    /// Mass of each ghost body between stacked revolutes, as a fraction of
    /// the cell mass (their inertia is scaled likewise); must be > 0.
    pub ghost_mass_fraction: f64,
}

impl Default for FlexSettings {
    fn default() -> Self {
        Self {
            n_segments: 10,
            joint: VirtualJointKind::default(),
            root_stub: RootStub::default(),
            ghost_mass_fraction: 1e-4,
        }
    }
}

impl FlexSettings {
    /// Checks the settings (`link` names the link in the error).
    pub fn validate(&self, link: &str) -> Result<(), FlexError> {
        if self.n_segments == 0 || self.n_segments > 200 {
            return Err(FlexError::InvalidField {
                link: link.to_string(),
                field: "n_segments",
                value: self.n_segments as f64,
                expected: "an integer in 1..=200",
            });
        }
        positive(link, "ghost_mass_fraction", self.ghost_mass_fraction)
    }
}

/// One row of a measured PRBM table (Table 3.2): k and c at a pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessPoint {
    /// Pressure p, Pa.
    pub pressure: f64,
    /// Virtual-joint stiffness k(p), N·m/rad.
    pub stiffness: f64,
    /// Virtual-joint damping c(p), N·m·s/rad.
    pub damping: f64,
}

/// k(p), c(p) of a PRBM virtual joint, piecewise linear in p, clamped at the ends.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessTable {
    /// Rows sorted by strictly increasing pressure.
    pub points: Vec<StiffnessPoint>,
}

impl StiffnessTable {
    /// Checks the rows (`link` names the link in the error).
    pub fn validate(&self, link: &str) -> Result<(), FlexError> {
        let bad = |reason: String| FlexError::InvalidTable {
            link: link.to_string(),
            reason,
        };
        if self.points.is_empty() {
            return Err(bad("no rows; expected at least one".into()));
        }
        for (i, p) in self.points.iter().enumerate() {
            if !(p.pressure.is_finite() && p.stiffness.is_finite() && p.stiffness > 0.0) {
                return Err(bad(format!(
                    "row {i}: expected finite pressure and stiffness > 0"
                )));
            }
            if !(p.damping.is_finite() && p.damping >= 0.0) {
                return Err(bad(format!("row {i}: expected finite damping >= 0")));
            }
            if i > 0 && p.pressure <= self.points[i - 1].pressure {
                return Err(bad(format!("row {i}: pressures must increase strictly")));
            }
        }
        Ok(())
    }

    /// (k, c) at pressure `p`, linear between rows, clamped outside.
    /// Assumes a validated, non-empty table.
    pub fn at(&self, p: f64) -> (f64, f64) {
        let pts = &self.points;
        let (first, last) = (pts[0], pts[pts.len() - 1]);
        if p <= first.pressure {
            return (first.stiffness, first.damping);
        }
        if p >= last.pressure {
            return (last.stiffness, last.damping);
        }
        let i = pts.partition_point(|q| q.pressure <= p);
        let (a, b) = (pts[i - 1], pts[i]);
        let s = (p - a.pressure) / (b.pressure - a.pressure);
        (
            a.stiffness + s * (b.stiffness - a.stiffness),
            a.damping + s * (b.damping - a.damping),
        )
    }
}

/// Where the PRBM virtual joints sit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PrbmPlacement {
    /// l1 = L/3 (Sec. 2.4.1: with k = 4EI/(3L) it reproduces EB tip deflection).
    ThirdLength,
    /// l1 given in metres from the root (Table 3.4 puts the joints at the
    /// link root; the static tests used l1 = 30 mm).
    At(f64),
}

/// A link modelled as a PRBM (Fig. 2.14): two rigid bodies, one virtual joint
/// per bending axis at l1, torsion neglected (Sec. 2.4.3).
#[derive(Debug, Clone, PartialEq)]
pub struct PrbmSpec {
    /// Name used in errors and reports.
    pub name: String,
    /// Link length L, m.
    pub length: f64,
    /// Tube radius (for the segment inertia), m.
    pub radius: f64,
    /// Mass per unit length μ, kg/m.
    pub mass_per_length: f64,
    /// Point mass at the tip, kg.
    pub tip_mass: f64,
    /// Joint position.
    pub placement: PrbmPlacement,
    /// Stiffness k, N·m/rad (same for both bending axes).
    pub stiffness: f64,
    /// Damping c, N·m·s/rad.
    pub damping: f64,
    /// Collapse moment M_c, N·m: the spring moment saturates at ±M_c (Fig. 3.15).
    /// `None`: linear spring.
    pub collapse_moment: Option<f64>,
}

impl PrbmSpec {
    /// k and c from a table at `pressure` (Table 3.2 style).
    #[allow(clippy::too_many_arguments)]
    pub fn from_table(
        name: &str,
        length: f64,
        radius: f64,
        mass_per_length: f64,
        placement: PrbmPlacement,
        table: &StiffnessTable,
        pressure: f64,
        collapse_moment: Option<f64>,
    ) -> Result<Self, FlexError> {
        table.validate(name)?;
        let (stiffness, damping) = table.at(pressure);
        let spec = Self {
            name: name.to_string(),
            length,
            radius,
            mass_per_length,
            tip_mass: 0.0,
            placement,
            stiffness,
            damping,
            collapse_moment,
        };
        spec.validate()?;
        Ok(spec)
    }

    /// l1, m.
    pub fn l1(&self) -> f64 {
        match self.placement {
            PrbmPlacement::ThirdLength => self.length / 3.0,
            PrbmPlacement::At(l1) => l1,
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), FlexError> {
        let n = &self.name;
        positive(n, "length", self.length)?;
        positive(n, "radius", self.radius)?;
        positive(n, "mass_per_length", self.mass_per_length)?;
        non_negative(n, "tip_mass", self.tip_mass)?;
        positive(n, "stiffness", self.stiffness)?;
        non_negative(n, "damping", self.damping)?;
        if let Some(mc) = self.collapse_moment {
            positive(n, "collapse_moment", mc)?;
        }
        let l1 = self.l1();
        if !(l1.is_finite() && l1 > 0.0 && l1 < self.length) {
            return Err(FlexError::InvalidField {
                link: n.clone(),
                field: "placement (l1)",
                value: l1,
                expected: "0 < l1 < length",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_read_from_toml_with_defaults() {
        let s: FlexSettings = toml::from_str("n_segments = 5\njoint = \"bending_pair\"").unwrap();
        assert_eq!(s.n_segments, 5);
        assert_eq!(s.joint, VirtualJointKind::BendingPair);
        assert_eq!(s.root_stub, RootStub::OwnBody);
        let p: FlexSettings = toml::from_str("joint = { planar = \"y\" }").unwrap();
        assert_eq!(p.joint, VirtualJointKind::Planar(BendAxis::Y));
        assert!(toml::from_str::<FlexSettings>("n_segment = 5").is_err());
    }

    #[test]
    fn table_interpolates_and_clamps() {
        let t = StiffnessTable {
            points: vec![
                StiffnessPoint {
                    pressure: 10e3,
                    stiffness: 300.0,
                    damping: 0.5,
                },
                StiffnessPoint {
                    pressure: 30e3,
                    stiffness: 400.0,
                    damping: 0.4,
                },
            ],
        };
        t.validate("l").unwrap();
        assert_eq!(t.at(0.0), (300.0, 0.5));
        assert_eq!(t.at(1e6), (400.0, 0.4));
        let (k, c) = t.at(20e3);
        assert!((k - 350.0).abs() < 1e-12 && (c - 0.45).abs() < 1e-12);
    }

    #[test]
    fn table_rejects_unsorted_rows() {
        let t = StiffnessTable {
            points: vec![
                StiffnessPoint {
                    pressure: 30e3,
                    stiffness: 300.0,
                    damping: 0.5,
                },
                StiffnessPoint {
                    pressure: 10e3,
                    stiffness: 400.0,
                    damping: 0.4,
                },
            ],
        };
        assert!(matches!(
            t.validate("l"),
            Err(FlexError::InvalidTable { .. })
        ));
    }

    #[test]
    fn spec_rejects_negative_radius_naming_field() {
        let mut s = FlexLinkSpec::tube("link1", 4.0, 0.085, 0.002, 75e9, 28.8e9, 1400.0);
        s.radius = -1.0;
        let e = s.validate().unwrap_err();
        assert!(e.to_string().contains("radius") && e.to_string().contains("link1"));
    }
}
