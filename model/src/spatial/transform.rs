//! Plücker coordinate transforms (Featherstone 2008, Sec. 2.8 and Table 2.5).

use nalgebra::{Isometry3, Matrix3, Matrix6, Vector3, Vector6};

use super::cross::{angular, linear, skew, spatial};

/// The Plücker transform `ᴮX_A` from frame A coordinates to frame B
/// coordinates: `X = [E 0; -E r× E]` (Featherstone Eq. 2.24).
///
/// `rot` is `E` (rotates A-coordinates into B-coordinates) and `trans` is `r`,
/// the position of B's origin expressed in A.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialTransform {
    /// `E`: rotation from A coordinates to B coordinates.
    pub rot: Matrix3<f64>,
    /// `r`: origin of B expressed in A coordinates.
    pub trans: Vector3<f64>,
}

impl Default for SpatialTransform {
    fn default() -> Self {
        Self::identity()
    }
}

impl SpatialTransform {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }

    /// `ᴮX_A` from the pose of B in A (`pose` maps B coordinates to A
    /// coordinates, as URDF origins and nalgebra isometries do).
    #[inline]
    pub fn from_pose(pose: &Isometry3<f64>) -> Self {
        Self {
            rot: pose.rotation.to_rotation_matrix().into_inner().transpose(),
            trans: pose.translation.vector,
        }
    }

    /// Motion vector from A to B coordinates: `[E ω; E (v − r × ω)]`.
    #[inline]
    pub fn apply_motion(&self, m: &Vector6<f64>) -> Vector6<f64> {
        let w = angular(m);
        let v = linear(m);
        spatial(&(self.rot * w), &(self.rot * (v - self.trans.cross(&w))))
    }

    /// Motion vector from B back to A coordinates: `X⁻¹ m`.
    #[inline]
    pub fn inverse_apply_motion(&self, m: &Vector6<f64>) -> Vector6<f64> {
        let w = self.rot.transpose() * angular(m);
        let v = self.rot.transpose() * linear(m);
        spatial(&w, &(v + self.trans.cross(&w)))
    }

    /// Force vector from A to B coordinates: `X* f = [E (n − r × f); E f]`.
    #[inline]
    pub fn apply_force(&self, f: &Vector6<f64>) -> Vector6<f64> {
        let n = angular(f);
        let fl = linear(f);
        spatial(&(self.rot * (n - self.trans.cross(&fl))), &(self.rot * fl))
    }

    /// Force vector from B back to A coordinates: `Xᵀ f`.
    #[inline]
    pub fn transpose_apply_force(&self, f: &Vector6<f64>) -> Vector6<f64> {
        let n = self.rot.transpose() * angular(f);
        let fl = self.rot.transpose() * linear(f);
        spatial(&(n + self.trans.cross(&fl)), &fl)
    }

    /// Composition `ᶜX_A = self · other` where `self = ᶜX_B`, `other = ᴮX_A`.
    #[inline]
    pub fn compose(&self, other: &SpatialTransform) -> SpatialTransform {
        SpatialTransform {
            rot: self.rot * other.rot,
            trans: other.trans + other.rot.transpose() * self.trans,
        }
    }

    /// The 6×6 motion transform matrix `[E 0; -E r× E]`.
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(-self.rot * skew(&self.trans)));
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn sample() -> (Isometry3<f64>, Isometry3<f64>) {
        let a = Isometry3::from_parts(
            Translation3::new(0.3, -0.2, 1.1),
            UnitQuaternion::from_euler_angles(0.4, -0.7, 1.3),
        );
        let b = Isometry3::from_parts(
            Translation3::new(-0.5, 0.9, 0.2),
            UnitQuaternion::from_euler_angles(-1.1, 0.2, 0.6),
        );
        (a, b)
    }

    #[test]
    fn matrix_forms_agree_with_applications() {
        let (a, _) = sample();
        let x = SpatialTransform::from_pose(&a);
        let m = Vector6::new(0.3, -1.2, 0.7, 2.0, 0.1, -0.4);
        let xm = x.matrix();
        assert!((x.apply_motion(&m) - xm * m).norm() < 1e-13);
        assert!((x.transpose_apply_force(&m) - xm.transpose() * m).norm() < 1e-13);
        let inv = xm.try_inverse().expect("invertible");
        assert!((x.inverse_apply_motion(&m) - inv * m).norm() < 1e-13);
        assert!((x.apply_force(&m) - inv.transpose() * m).norm() < 1e-13);
    }

    #[test]
    fn composition_matches_pose_product() {
        let (a, b) = sample();
        // a: pose of B in A, b: pose of C in B.
        let xba = SpatialTransform::from_pose(&a);
        let xcb = SpatialTransform::from_pose(&b);
        let xca = SpatialTransform::from_pose(&(a * b));
        let c = xcb.compose(&xba);
        assert!((c.matrix() - xca.matrix()).norm() < 1e-13);
    }

    #[test]
    fn point_velocity_transforms_like_rigid_body() {
        // A body rotating about A's origin with ω; the velocity of B's origin
        // point is ω × r, which B sees rotated by E.
        let (a, _) = sample();
        let x = SpatialTransform::from_pose(&a);
        let w = Vector3::new(0.2, -0.5, 0.9);
        let m = spatial(&w, &Vector3::zeros());
        let mb = x.apply_motion(&m);
        let expect = x.rot * w.cross(&a.translation.vector);
        assert!((linear(&mb) - expect).norm() < 1e-13);
    }
}
