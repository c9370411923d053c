//! `[payload]`: a rigid mass carried by the end effector.

use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use super::check::Checker;

/// From which phase of the task the payload is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PayloadPhase {
    /// Held during the whole planned motion (lab mass on the EE, grasped debris).
    #[default]
    Start,
    /// Held only after the goal grasp is reached (not during the planned approach).
    Grasp,
}

/// `[payload]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// kg, > 0.
    pub mass: f64,
    /// m, centre of mass in the `frame` frame.
    #[serde(default)]
    pub com: [f64; 3],
    /// kg*m^2, inertia about the COM in `frame` axes: `[ixx, iyy, izz, ixy, ixz, iyz]`
    /// (URDF order). Must be positive semi-definite and obey the triangle inequality.
    #[serde(default)]
    pub inertia: [f64; 6],
    /// URDF frame (link) the payload is rigidly attached to.
    #[serde(default = "default_frame")]
    pub frame: String,
    /// From which phase the payload is held.
    #[serde(default)]
    pub held_from: PayloadPhase,
    /// Scene bodies (by name) carried with the payload: they move with `frame` (at their
    /// relative pose at the start of the plan) and leave the static collision world.
    #[serde(default)]
    pub carried_bodies: Vec<String>,
}

fn default_frame() -> String {
    "ee".to_string()
}

/// Relative tolerance of the inertia physicality checks.
const INERTIA_TOL: f64 = 1e-9;

impl Payload {
    /// The inertia tensor about the COM.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
    }

    pub(crate) fn validate(&self, c: &mut Checker) {
        c.positive_within(
            "payload.mass",
            self.mass,
            0.0,
            crate::bounds::MAX_PAYLOAD_KG,
            "kg",
        );
        c.position("payload.com", &self.com);
        c.name("payload.frame", &self.frame);
        if c.finite_all("payload.inertia", &self.inertia, "kg*m^2") {
            if let Err(why) = check_inertia(&self.inertia_matrix()) {
                c.fail(
                    "payload.inertia",
                    format!("{:?} ({why})", self.inertia),
                    "a physical inertia [ixx, iyy, izz, ixy, ixz, iyz]: principal moments >= 0 \
                     with each <= the sum of the other two",
                );
            }
        }
        for (i, b) in self.carried_bodies.iter().enumerate() {
            c.name(&format!("payload.carried_bodies[{i}]"), b);
        }
    }
}

/// Is `m` a physical rigid-body inertia? Principal moments non-negative and obeying the
/// triangle inequality I_k <= I_i + I_j.
pub fn check_inertia(m: &Matrix3<f64>) -> Result<(), String> {
    let scale = m.diagonal().abs().max().max(f64::MIN_POSITIVE);
    let eig = SymmetricEigen::new(*m).eigenvalues;
    let tol = INERTIA_TOL * scale;
    if eig.iter().any(|&l| l < -tol) {
        return Err(format!(
            "principal moments {:?} include a negative one",
            eig.as_slice()
        ));
    }
    for k in 0..3 {
        let others = eig[(k + 1) % 3] + eig[(k + 2) % 3];
        if eig[k] > others + tol {
            return Err(format!(
                "principal moment {} exceeds the sum of the other two {}",
                eig[k], others
            ));
        }
    }
    Ok(())
}

/// kg*m^2, `[ixx, iyy, izz, 0, 0, 0]` of a solid box of mass `m` and edges `size` (m).
pub fn solid_box_inertia(m: f64, size: [f64; 3]) -> [f64; 6] {
    let [a, b, c] = size;
    [
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
        0.0,
        0.0,
        0.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_inertia_is_physical_and_rod_limit_passes() {
        let i = solid_box_inertia(1000.0, [1.5, 1.5, 1.5]);
        assert!((i[0] - 375.0).abs() < 1e-9);
        let m = Matrix3::from_diagonal(&nalgebra::Vector3::new(i[0], i[1], i[2]));
        assert!(check_inertia(&m).is_ok());
        // a thin rod along x: (0, I, I) is the degenerate but physical limit
        let rod = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.0, 1.0, 1.0));
        assert!(check_inertia(&rod).is_ok());
    }

    #[test]
    fn triangle_violation_and_negative_moment_fail() {
        let bad = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 3.0));
        assert!(check_inertia(&bad).is_err());
        let neg = Matrix3::from_diagonal(&nalgebra::Vector3::new(-0.1, 1.0, 1.0));
        assert!(check_inertia(&neg).is_err());
    }
}
