//! Spatial cross products (Featherstone 2008, Eqs. 2.31–2.32).

use nalgebra::{Matrix3, Vector3, Vector6};

/// Skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Angular (first) part of a spatial vector.
#[inline]
pub fn angular(s: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(s[0], s[1], s[2])
}

/// Linear (second) part of a spatial vector.
#[inline]
pub fn linear(s: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(s[3], s[4], s[5])
}

/// Spatial vector `[angular; linear]`.
#[inline]
pub fn spatial(angular: &Vector3<f64>, linear: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        angular.x, angular.y, angular.z, linear.x, linear.y, linear.z,
    )
}

/// Motion cross product `v ×m m` (Featherstone Eq. 2.31):
/// `[ω × mω ; ω × mv + v × mω]`.
#[inline]
pub fn cross_motion(v: &Vector6<f64>, m: &Vector6<f64>) -> Vector6<f64> {
    let (w, vl) = (angular(v), linear(v));
    let (mw, mv) = (angular(m), linear(m));
    spatial(&w.cross(&mw), &(w.cross(&mv) + vl.cross(&mw)))
}

/// Force cross product `v ×* f = -(v ×m)ᵀ f` (Featherstone Eq. 2.32):
/// `[ω × n + v × f ; ω × f]`.
#[inline]
pub fn cross_force(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, vl) = (angular(v), linear(v));
    let (n, fl) = (angular(f), linear(f));
    spatial(&(w.cross(&n) + vl.cross(&fl)), &w.cross(&fl))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    fn crm(v: &Vector6<f64>) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let w = skew(&angular(v));
        let l = skew(&linear(v));
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&l);
        m
    }

    #[test]
    fn force_cross_is_minus_transpose_of_motion_cross() {
        let v = Vector6::new(0.3, -1.2, 0.7, 2.0, 0.1, -0.4);
        let f = Vector6::new(-0.5, 0.9, 1.1, 0.2, -2.2, 0.8);
        let m = Vector6::new(1.5, 0.4, -0.3, -0.9, 0.6, 0.25);
        assert!((cross_motion(&v, &m) - crm(&v) * m).norm() < 1e-14);
        assert!((cross_force(&v, &f) + crm(&v).transpose() * f).norm() < 1e-14);
    }
}
