//! Pinhole camera visibility (thesis Sec. 4.3.2).
//!
//! A point p = [X, Y, Z] in the camera frame (z = optical axis, orthogonal
//! to the sensor) projects onto the sensor plane at p' = [fX/Z, fY/Z, f].
//! It is visible when the projection falls inside the sensor, i.e.
//! |X/Z| ≤ tan(fov_x/2) and |Y/Z| ≤ tan(fov_y/2) with Z > 0, and it is
//! within the detection range |p| ≤ max_range. The focal length cancels:
//! only the fields of view matter.

use nalgebra::Vector3;

/// A pinhole camera's field of view and range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pinhole {
    /// Full horizontal field of view (about camera y), rad, in (0, π).
    pub fov_x: f64,
    /// Full vertical field of view (about camera x), rad, in (0, π).
    pub fov_y: f64,
    /// Farthest detection distance, m.
    pub max_range: f64,
}

impl Pinhole {
    /// From a scene's `task.goal.camera`.
    pub fn from_view(v: &crate::scene::CameraView) -> Self {
        Self {
            fov_x: v.fov_x,
            fov_y: v.fov_y,
            max_range: v.max_range,
        }
    }

    /// Angular margin of a point `p` (camera frame, m) inside the field of
    /// view, rad: min(fov_x/2 − |atan(X/Z)|, fov_y/2 − |atan(Y/Z)|).
    /// Negative outside the field of view; −∞ behind the camera (Z ≤ 0) or
    /// for a non-finite point. Range is not part of it ([`Self::in_range`]).
    pub fn angular_margin(&self, p: &Vector3<f64>) -> f64 {
        let [mx, my] = self.axis_margins(p);
        mx.min(my)
    }

    /// The two terms of [`Self::angular_margin`], rad: [fov_x/2 − |atan(X/Z)|,
    /// fov_y/2 − |atan(Y/Z)|] (horizontal, vertical); both −∞ behind the
    /// camera (Z ≤ 0) or for a non-finite point. Tells which edge binds.
    pub fn axis_margins(&self, p: &Vector3<f64>) -> [f64; 2] {
        if !(p.iter().all(|c| c.is_finite()) && p.z > 0.0) {
            return [f64::NEG_INFINITY; 2];
        }
        let ax = p.x.abs().atan2(p.z);
        let ay = p.y.abs().atan2(p.z);
        [0.5 * self.fov_x - ax, 0.5 * self.fov_y - ay]
    }

    /// Whether `p` is within the detection range (|p| ≤ max_range).
    pub fn in_range(&self, p: &Vector3<f64>) -> bool {
        p.norm() <= self.max_range
    }

    /// Visible with at least `margin` rad to the edge of the field of view,
    /// and within range.
    pub fn sees(&self, p: &Vector3<f64>, margin: f64) -> bool {
        self.in_range(p) && self.angular_margin(p) >= margin
    }

    /// Smallest angular margin over several points (e.g. a body's corners).
    pub fn worst_margin<'a>(&self, pts: impl IntoIterator<Item = &'a Vector3<f64>>) -> f64 {
        pts.into_iter()
            .map(|p| self.angular_margin(p))
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Pinhole {
        Pinhole {
            fov_x: 60f64.to_radians(),
            fov_y: 45f64.to_radians(),
            max_range: 3.0,
        }
    }

    #[test]
    fn on_axis_point_has_half_the_smaller_fov_as_margin() {
        let m = cam().angular_margin(&Vector3::new(0.0, 0.0, 1.0));
        assert!((m - 22.5f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn projection_on_the_sensor_edge_has_zero_margin() {
        // X/Z = tan(30 deg): exactly on the horizontal sensor edge.
        let z = 2.0;
        let p = Vector3::new(z * 30f64.to_radians().tan(), 0.0, z);
        assert!(cam().angular_margin(&p).abs() < 1e-12);
        let outside = Vector3::new(p.x * 1.01, 0.0, z);
        assert!(cam().angular_margin(&outside) < 0.0);
        assert!(!cam().sees(&outside, 0.0));
    }

    #[test]
    fn behind_the_camera_and_out_of_range_are_not_seen() {
        assert_eq!(
            cam().angular_margin(&Vector3::new(0.0, 0.0, -1.0)),
            f64::NEG_INFINITY
        );
        assert!(!cam().sees(&Vector3::new(0.0, 0.0, 3.5), 0.0));
        assert!(cam().sees(&Vector3::new(0.0, 0.0, 2.9), 0.1));
        assert!(cam().angular_margin(&Vector3::new(f64::NAN, 0.0, 1.0)) == f64::NEG_INFINITY);
    }

    #[test]
    fn worst_margin_takes_the_corner_nearest_the_edge() {
        let pts = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.0, 0.3, 1.0)];
        let m = cam().worst_margin(pts.iter());
        assert!((m - (22.5f64.to_radians() - 0.3f64.atan())).abs() < 1e-12);
    }
}
