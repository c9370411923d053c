//! The one place where nalgebra (workspace) types meet parry's glam-based types.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};

/// nalgebra isometry -> parry pose.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    let t = iso.translation.vector;
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// parry vector -> nalgebra point.
pub fn to_point(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

/// nalgebra vector -> parry vector.
pub fn to_vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn pose_conversion_maps_points_like_the_isometry() {
        let iso = Isometry3::from_parts(
            Translation3::new(0.3, -1.2, 2.0),
            UnitQuaternion::from_euler_angles(0.4, -0.9, 2.1),
        );
        let p = Point3::new(0.7, 0.1, -0.5);
        let expected = iso * p;
        let got = to_point(to_pose(&iso).transform_point(to_vector(&p.coords)));
        assert!((got - expected).norm() < 1e-12);
    }
}
