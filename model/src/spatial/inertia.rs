//! Rigid-body spatial inertia (Featherstone 2008, Eq. 2.63).

use nalgebra::{Isometry3, Matrix3, Matrix6, Vector3, Vector6};

use super::cross::{angular, linear, skew, spatial};

/// Spatial inertia of a rigid body expressed in some frame F.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in F, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in F's axes, kg·m².
    pub inertia_com: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl SpatialInertia {
    /// The inertia of nothing.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }

    /// Inertia from mass, centre of mass and rotational inertia about it.
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia_com,
        }
    }

    /// Rotational inertia about F's origin (parallel-axis theorem).
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        let c = skew(&self.com);
        self.inertia_com + self.mass * c * c.transpose()
    }

    /// Momentum `I v` of the body moving with spatial velocity `v`
    /// (a force-type vector): `[I_c ω + c × f ; m (v − c × ω)]`.
    #[inline]
    pub fn apply(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let w = angular(v);
        let f = self.mass * (linear(v) - self.com.cross(&w));
        spatial(&(self.inertia_com * w + self.com.cross(&f)), &f)
    }

    /// The 6×6 matrix `[I_c + m c× c×ᵀ, m c×; m c×ᵀ, m 1]`.
    pub fn matrix(&self) -> Matrix6<f64> {
        let c = skew(&self.com);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&self.inertia_origin());
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(self.mass * c));
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(self.mass * c.transpose()));
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.mass * Matrix3::identity()));
        m
    }

    /// The same inertia expressed in frame A, where `pose` is the pose of
    /// F in A (maps F coordinates to A coordinates).
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix().into_inner();
        Self {
            mass: self.mass,
            com: (pose * nalgebra::Point3::from(self.com)).coords,
            inertia_com: r * self.inertia_com * r.transpose(),
        }
    }

    /// The inertia of two bodies rigidly joined, both expressed in F.
    pub fn combined(&self, other: &SpatialInertia) -> Self {
        let mass = self.mass + other.mass;
        let about_origin = self.inertia_origin() + other.inertia_origin();
        let com = if mass > 0.0 {
            (self.mass * self.com + other.mass * other.com) / mass
        } else {
            Vector3::zeros()
        };
        let c = skew(&com);
        Self {
            mass,
            com,
            inertia_com: about_origin - mass * c * c.transpose(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn body() -> SpatialInertia {
        SpatialInertia::new(
            2.5,
            Vector3::new(0.1, -0.3, 0.25),
            Matrix3::new(0.05, 0.003, -0.002, 0.003, 0.06, 0.001, -0.002, 0.001, 0.04),
        )
    }

    #[test]
    fn apply_matches_matrix() {
        let v = Vector6::new(0.3, -1.2, 0.7, 2.0, 0.1, -0.4);
        let i = body();
        assert!((i.apply(&v) - i.matrix() * v).norm() < 1e-13);
    }

    #[test]
    fn transformed_matches_plucker_congruence() {
        let pose = Isometry3::from_parts(
            Translation3::new(0.3, -0.2, 1.1),
            UnitQuaternion::from_euler_angles(0.4, -0.7, 1.3),
        );
        // I_A = ᴬX_F* I_F ᶠX_A = (ᶠX_A)ᵀ I_F ᶠX_A, with ᶠX_A built from the pose of F in A.
        let x = crate::spatial::SpatialTransform::from_pose(&pose).matrix();
        let expect = x.transpose() * body().matrix() * x;
        assert!((body().transformed(&pose).matrix() - expect).norm() < 1e-12);
    }

    #[test]
    fn combined_adds_matrices() {
        let a = body();
        let b = SpatialInertia::new(
            0.7,
            Vector3::new(-0.4, 0.2, 0.9),
            Matrix3::identity() * 0.01,
        );
        let c = a.combined(&b);
        assert!((c.matrix() - a.matrix() - b.matrix()).norm() < 1e-13);
    }
}
