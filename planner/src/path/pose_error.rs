//! End-effector pose error: position (Eq. 4.12) and quaternion orientation
//! error (Eq. 4.14).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

/// Orientation error from unit quaternions, Eq. (4.14):
/// `e_O = Δε = η_e ε_d − η_d ε_e − S(ε_d) ε_e`, with `Q = (η, ε)`.
///
/// This is the vector part of `Q_d ⊗ Q_e⁻¹`, i.e. `sin(θ/2)·n` for the rotation
/// (angle θ about axis n, in the **base frame**) that takes the actual
/// orientation to the desired one. Since `Q` and `−Q` are the same rotation,
/// the actual quaternion is taken in the hemisphere of the desired one
/// (`Q_d·Q_e ≥ 0`), so the error always points along the shorter rotation.
pub fn quaternion_error(
    desired: &UnitQuaternion<f64>,
    actual: &UnitQuaternion<f64>,
) -> Vector3<f64> {
    let qd = desired.quaternion();
    let mut qe = *actual.quaternion();
    if qd.coords.dot(&qe.coords) < 0.0 {
        qe = -qe;
    }
    let (eta_d, eps_d) = (qd.scalar(), qd.vector().into_owned());
    let (eta_e, eps_e) = (qe.scalar(), qe.vector().into_owned());
    eps_d * eta_e - eps_e * eta_d - eps_d.cross(&eps_e)
}

/// Rotation angle θ ∈ [0, π] between two orientations (the angle of `Q_d ⊗ Q_e⁻¹`).
pub fn rotation_angle(desired: &UnitQuaternion<f64>, actual: &UnitQuaternion<f64>) -> f64 {
    (desired * actual.inverse()).angle()
}

/// Error of an actual EE pose with respect to a desired one, both in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseError {
    /// `e_P = p_d − p_e`, Eq. (4.12), m.
    pub position: Vector3<f64>,
    /// `e_O = Δε`, Eq. (4.14) (= sin(θ/2)·n).
    pub orientation: Vector3<f64>,
    /// Rotation angle θ between the two orientations, rad.
    pub angle: f64,
}

impl PoseError {
    /// Error of `actual` with respect to `desired`.
    pub fn between(desired: &Isometry3<f64>, actual: &Isometry3<f64>) -> Self {
        PoseError {
            position: desired.translation.vector - actual.translation.vector,
            orientation: quaternion_error(&desired.rotation, &actual.rotation),
            angle: rotation_angle(&desired.rotation, &actual.rotation),
        }
    }

    /// Position error norm ‖e_P‖, m.
    pub fn distance(&self) -> f64 {
        self.position.norm()
    }

    /// Orientation error as a rotation-vector estimate `2·Δε` (≈ θ·n, exact to
    /// first order), the angular feedback used by the differential IK.
    pub fn rotation_feedback(&self) -> Vector3<f64> {
        self.orientation * 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_error_is_sin_half_angle_about_axis() {
        let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
        let base = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
        let theta = 0.7;
        let desired = UnitQuaternion::from_scaled_axis(axis * theta) * base;
        let e = quaternion_error(&desired, &base);
        assert!((e - axis * (theta / 2.0).sin()).norm() < 1e-12, "{e}");
        assert!((rotation_angle(&desired, &base) - theta).abs() < 1e-12);
    }

    #[test]
    fn quaternion_error_ignores_quaternion_sign() {
        let a = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let b = UnitQuaternion::from_euler_angles(0.15, 0.1, 0.35);
        let neg_b = UnitQuaternion::new_unchecked(-b.into_inner());
        let e1 = quaternion_error(&a, &b);
        let e2 = quaternion_error(&a, &neg_b);
        assert!((e1 - e2).norm() < 1e-14);
        assert!(quaternion_error(&a, &a).norm() < 1e-15);
    }

    #[test]
    fn pose_error_position_is_desired_minus_actual() {
        let d = Isometry3::translation(1.0, 2.0, 3.0);
        let a = Isometry3::translation(0.5, 2.5, 3.0);
        let e = PoseError::between(&d, &a);
        assert_eq!(e.position, Vector3::new(0.5, -0.5, 0.0));
        assert!((e.distance() - 0.5f64.hypot(0.5)).abs() < 1e-15);
        assert_eq!(e.angle, 0.0);
    }
}
