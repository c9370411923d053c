//! Cartesian path: straight lines in position, slerp in orientation, through a
//! list of waypoint poses (Sec. 4.2–4.3: the thesis moves the EE on a
//! rectilinear path from start to target).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::error::PathError;

/// A piecewise Cartesian path through waypoint poses (base frame).
///
/// Each segment is a straight line in position and a slerp (rotation about a
/// fixed base-frame axis at constant rate) in orientation, both linear in the
/// same local parameter, so inside a segment the path is uniform in arc length
/// *and* in angle. Over the whole path the parameter `s ∈ [0, 1]` is uniform in
/// the weighted length `ℓ_i = √(d_i² + (ρ·φ_i)²)` of the segments, with `d_i` the
/// segment length (m), `φ_i` its rotation angle (rad) and `ρ` the
/// `rotation_length` (m/rad) that converts angle to length (so pure rotations
/// have a length too).
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianPath {
    waypoints: Vec<Isometry3<f64>>,
    /// Base-frame rotation vector of each segment, `log(R_{i+1} R_iᵀ)`.
    rotations: Vec<Vector3<f64>>,
    /// Path parameter of each waypoint (first 0, last 1).
    fractions: Vec<f64>,
    rotation_length: f64,
    weighted_length: f64,
}

impl CartesianPath {
    /// Default `rotation_length` ρ, m/rad: one radian counts as one metre.
    pub const DEFAULT_ROTATION_LENGTH: f64 = 1.0;

    /// Path through `waypoints` (at least two, consecutive ones distinct).
    ///
    /// `rotation_length` ρ > 0 (m/rad) weights rotation against translation in
    /// the path parameter (see the type docs).
    pub fn through(waypoints: &[Isometry3<f64>], rotation_length: f64) -> Result<Self, PathError> {
        if !(rotation_length.is_finite() && rotation_length > 0.0) {
            return Err(PathError::InvalidArgument {
                name: "rotation_length",
                value: rotation_length,
                expected: "a finite length per radian > 0 (m/rad)",
            });
        }
        if waypoints.len() < 2 {
            return Err(PathError::TooFewWaypoints {
                found: waypoints.len(),
            });
        }
        for w in waypoints {
            let finite = w.translation.vector.iter().all(|x| x.is_finite())
                && w.rotation.coords.iter().all(|x| x.is_finite());
            if !finite {
                return Err(PathError::NonFinite {
                    what: "waypoint pose",
                });
            }
        }
        let mut rotations = Vec::with_capacity(waypoints.len() - 1);
        let mut lengths = Vec::with_capacity(waypoints.len() - 1);
        for (i, pair) in waypoints.windows(2).enumerate() {
            let d = (pair[1].translation.vector - pair[0].translation.vector).norm();
            let rv = (pair[1].rotation * pair[0].rotation.inverse()).scaled_axis();
            let l = d.hypot(rotation_length * rv.norm());
            if l <= 1e-12 {
                return Err(PathError::CoincidentWaypoints { index: i });
            }
            rotations.push(rv);
            lengths.push(l);
        }
        let total: f64 = lengths.iter().sum();
        let mut fractions = Vec::with_capacity(waypoints.len());
        let mut acc = 0.0;
        fractions.push(0.0);
        for l in &lengths {
            acc += l;
            fractions.push(acc / total);
        }
        // exact end, whatever the rounding
        if let Some(last) = fractions.last_mut() {
            *last = 1.0;
        }
        Ok(CartesianPath {
            waypoints: waypoints.to_vec(),
            rotations,
            fractions,
            rotation_length,
            weighted_length: total,
        })
    }

    /// Single straight segment from `start` to `end` with the default ρ.
    pub fn line(start: &Isometry3<f64>, end: &Isometry3<f64>) -> Result<Self, PathError> {
        Self::through(&[*start, *end], Self::DEFAULT_ROTATION_LENGTH)
    }

    /// The waypoints.
    pub fn waypoints(&self) -> &[Isometry3<f64>] {
        &self.waypoints
    }

    /// Path parameter of each waypoint (`[0, …, 1]`).
    pub fn waypoint_fractions(&self) -> &[f64] {
        &self.fractions
    }

    /// Number of segments (waypoints − 1).
    pub fn segment_count(&self) -> usize {
        self.rotations.len()
    }

    /// ρ, m/rad.
    pub fn rotation_length(&self) -> f64 {
        self.rotation_length
    }

    /// Total weighted length Σ √(d_i² + (ρφ_i)²), m.
    pub fn weighted_length(&self) -> f64 {
        self.weighted_length
    }

    /// Straight-line length of segment `i`, m. Panics if `i >= segment_count()`
    /// (an index from this path, not user data).
    pub fn segment_length(&self, i: usize) -> f64 {
        (self.waypoints[i + 1].translation.vector - self.waypoints[i].translation.vector).norm()
    }

    /// Rotation angle of segment `i`, rad. Panics if `i >= segment_count()`.
    pub fn segment_angle(&self, i: usize) -> f64 {
        self.rotations[i].norm()
    }

    /// Total position length Σ d_i, m.
    pub fn position_length(&self) -> f64 {
        (0..self.segment_count())
            .map(|i| self.segment_length(i))
            .sum()
    }

    /// Total rotation angle Σ φ_i, rad.
    pub fn total_angle(&self) -> f64 {
        self.rotations.iter().map(|r| r.norm()).sum()
    }

    /// Segment index and local parameter `u ∈ [0, 1]` of path parameter `s`
    /// (clamped to `[0, 1]`).
    pub fn locate(&self, s: f64) -> (usize, f64) {
        let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) };
        let n = self.segment_count();
        // last segment whose start fraction is <= s
        let i = self.fractions[1..n].partition_point(|&f| f <= s);
        let (a, b) = (self.fractions[i], self.fractions[i + 1]);
        (i, ((s - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// Pose at path parameter `s ∈ [0, 1]` (clamped).
    pub fn pose(&self, s: f64) -> Isometry3<f64> {
        let (i, u) = self.locate(s);
        let (a, b) = (&self.waypoints[i], &self.waypoints[i + 1]);
        let p = a.translation.vector + (b.translation.vector - a.translation.vector) * u;
        let r = UnitQuaternion::from_scaled_axis(self.rotations[i] * u) * a.rotation;
        Isometry3::from_parts(Translation3::from(p), r)
    }

    /// Dense path parameters for stepping: every waypoint fraction, and inside
    /// segment `i` a uniform grid fine enough that each step moves at most
    /// `max_length` (m) and turns at most `max_angle` (rad).
    pub fn step_fractions(&self, max_length: f64, max_angle: f64) -> Vec<f64> {
        let mut out = vec![0.0];
        for i in 0..self.segment_count() {
            let by_len = self.segment_length(i) / max_length;
            let by_ang = self.segment_angle(i) / max_angle;
            let steps = by_len.max(by_ang).ceil().max(1.0) as usize;
            let (a, b) = (self.fractions[i], self.fractions[i + 1]);
            for k in 1..steps {
                out.push(a + (b - a) * k as f64 / steps as f64);
            }
            out.push(b);
        }
        out
    }
}

/// Base-frame twist (displacement) `[Δp; Δφ]` taking pose `from` to pose `to`:
/// `Δp = p_to − p_from`, `Δφ = log(R_to R_fromᵀ)` (rotation vector).
pub fn displacement(from: &Isometry3<f64>, to: &Isometry3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        to.translation.vector - from.translation.vector,
        (to.rotation * from.rotation.inverse()).scaled_axis(),
    )
}
