//! `[[body]]`: static bodies and obstacles of the scene.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::bus::StationKeeping;
use super::check::Checker;
use super::pose::Pose;
use crate::bounds::{MAX_SHAPE_EXTENT_M, MIN_SHAPE_EXTENT_M};

/// What a body is (used by goals, reports and plots; all are collision bodies).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyRole {
    /// A spacecraft bus (the chaser the arm is mounted on).
    SpacecraftBus,
    /// A solar array wing.
    SolarArray,
    /// The debris body to capture.
    Debris,
    /// A grasp handle; its frame z-axis is the outward approach normal.
    Handle,
    /// A lab table or other fixture.
    Fixture,
    /// Any other obstacle.
    Obstacle,
}

/// Geometry of a body, in the body frame. Axes follow URDF: cylinders and capsules
/// along the local z-axis, centred at the origin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// Box with full edge lengths `size` (m), centred.
    Box { size: [f64; 3] },
    /// Cylinder of `radius` and total `length` (m) along z.
    Cylinder { radius: f64, length: f64 },
    /// Sphere of `radius` (m).
    Sphere { radius: f64 },
    /// Capsule: a cylinder of `radius` with `length` (m) between the two hemisphere
    /// centres, along z.
    Capsule { radius: f64, length: f64 },
    /// Convex hull of the vertices of an OBJ file (written relative to the scene file,
    /// resolved on load), scaled per axis by `scale` (-).
    Mesh {
        obj: PathBuf,
        #[serde(default = "unit_scale")]
        scale: [f64; 3],
    },
}

fn unit_scale() -> [f64; 3] {
    [1.0; 3]
}

impl ShapeSpec {
    /// m, the smallest extent of the shape through its interior (its thinnest
    /// dimension); None for meshes (known only once the OBJ is read).
    pub fn thickness(&self) -> Option<f64> {
        match self {
            ShapeSpec::Box { size } => Some(size.iter().copied().fold(f64::INFINITY, f64::min)),
            ShapeSpec::Cylinder { radius, length } => Some((2.0 * radius).min(*length)),
            ShapeSpec::Sphere { radius } | ShapeSpec::Capsule { radius, .. } => Some(2.0 * radius),
            ShapeSpec::Mesh { .. } => None,
        }
    }

    pub(crate) fn validate(&self, key: &str, c: &mut Checker) {
        match self {
            ShapeSpec::Box { size } => {
                for (i, s) in size.iter().enumerate() {
                    extent(c, &format!("{key}.size[{i}]"), *s);
                }
            }
            ShapeSpec::Cylinder { radius, length } | ShapeSpec::Capsule { radius, length } => {
                extent(c, &format!("{key}.radius"), *radius);
                if matches!(self, ShapeSpec::Cylinder { .. }) {
                    extent(c, &format!("{key}.length"), *length);
                } else if *length != 0.0 {
                    // A capsule of length 0 is a sphere.
                    extent(c, &format!("{key}.length"), *length);
                }
            }
            ShapeSpec::Sphere { radius } => {
                extent(c, &format!("{key}.radius"), *radius);
            }
            ShapeSpec::Mesh { obj, scale } => {
                for (i, s) in scale.iter().enumerate() {
                    c.positive_within(&format!("{key}.scale[{i}]"), *s, 1e-6, 1e6, "-");
                }
                if obj.extension().and_then(|e| e.to_str()) != Some("obj") {
                    c.fail(
                        &format!("{key}.obj"),
                        format!("{obj:?}"),
                        "a path ending in `.obj`",
                    );
                } else if !obj.is_file() {
                    c.fail(
                        &format!("{key}.obj"),
                        format!("{obj:?}"),
                        "an existing OBJ file (relative to the scene file)",
                    );
                }
            }
        }
    }
}

/// A shape's edge, radius or length: in [[`MIN_SHAPE_EXTENT_M`],
/// [`MAX_SHAPE_EXTENT_M`]] (thinner shapes are degenerate for the collision
/// queries, larger ones are no lab or orbit object).
fn extent(c: &mut Checker, key: &str, v: f64) {
    c.positive_within(key, v, MIN_SHAPE_EXTENT_M, MAX_SHAPE_EXTENT_M, "m");
}

/// One `[[body]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// What it is.
    pub role: BodyRole,
    /// Pose of the body frame in the world frame.
    #[serde(default)]
    pub pose: Pose,
    /// Geometry in the body frame.
    pub shape: ShapeSpec,
    /// kg, mass of a `spacecraft_bus` (required on the bus the robot is mounted on; see
    /// [`super::bus`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// m, centre of mass of a `spacecraft_bus` in the body frame (default the origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com: Option<[f64; 3]>,
    /// kg*m^2, inertia of a `spacecraft_bus` about its COM in body axes,
    /// `[ixx, iyy, izz, ixy, ixz, iyz]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<[f64; 6]>,
    /// `[body.station_keeping]` of a `spacecraft_bus`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station_keeping: Option<StationKeeping>,
}
