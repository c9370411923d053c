//! Stable, compact numbers for the page: everything rounded to 1e-4 (m, rad,
//! quaternion components, ratios), so that the file is small and the same
//! inputs give the same bytes.

use nalgebra::Isometry3;

/// `x` rounded to 1e-4, without a negative zero; non-finite values become 0
/// (callers keep non-finite data out of the page).
pub fn r4(x: f64) -> f64 {
    if !x.is_finite() {
        return 0.0;
    }
    (x * 1e4).round() / 1e4 + 0.0
}

/// A pose as x, y, z (m) and the quaternion x, y, z, w (w >= 0), rounded.
pub fn pose7(p: &Isometry3<f64>) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [t.x, t.y, t.z, s * q.i, s * q.j, s * q.k, s * q.w].map(r4)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_is_stable_and_has_no_negative_zero() {
        assert_eq!(r4(0.123456), 0.1235);
        assert_eq!(r4(-0.00001).to_string(), "0");
        assert_eq!(r4(f64::NAN), 0.0);
        let q = pose7(&Isometry3::identity());
        assert_eq!(q, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
