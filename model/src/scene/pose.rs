//! Poses in scene files: URDF style `xyz` (m) + `rpy` (rad).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::check::Checker;

/// A rigid pose written as in URDF `<origin>`: translation `xyz` in metres, then
/// fixed-axis roll-pitch-yaw `rpy` in radians, `R = Rz(yaw) * Ry(pitch) * Rx(roll)`.
/// Both default to zero. In TOML: `pose = { xyz = [1.0, 0.0, 0.5], rpy = [0.0, 0.0, 1.5708] }`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// m, translation of the child frame in the parent frame.
    #[serde(default)]
    pub xyz: [f64; 3],
    /// rad, fixed-axis roll, pitch, yaw (URDF convention).
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl Pose {
    /// The identity pose.
    pub const IDENTITY: Pose = Pose {
        xyz: [0.0; 3],
        rpy: [0.0; 3],
    };

    /// A pure translation (m).
    pub fn from_xyz(xyz: [f64; 3]) -> Self {
        Pose { xyz, rpy: [0.0; 3] }
    }

    /// The pose as an isometry (parent <- child).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let [x, y, z] = self.xyz;
        let [r, p, yaw] = self.rpy;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            // nalgebra applies roll, then pitch, then yaw about fixed axes: Rz*Ry*Rx.
            UnitQuaternion::from_euler_angles(r, p, yaw),
        )
    }

    /// Check that all six numbers are finite and the position within
    /// ±[`crate::bounds::MAX_POSITION_M`].
    pub fn validate(&self, key: &str, c: &mut Checker) {
        c.position(&format!("{key}.xyz"), &self.xyz);
        c.finite_all(&format!("{key}.rpy"), &self.rpy, "rad");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn rpy_is_urdf_fixed_axis_zyx() {
        let (r, p, y) = (0.3, -0.7, 1.1);
        let pose = Pose {
            xyz: [1.0, 2.0, 3.0],
            rpy: [r, p, y],
        };
        let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), y)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
        let got = pose.to_isometry().rotation.to_rotation_matrix();
        assert!((got.matrix() - expected.matrix()).norm() < 1e-12);
        assert_eq!(
            pose.to_isometry().translation.vector,
            Vector3::new(1.0, 2.0, 3.0)
        );
    }
}
