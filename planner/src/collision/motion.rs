//! Motion check between two configurations: the straight joint-space segment is
//! sampled densely enough that nothing can pass through the thinnest body unseen.
//!
//! Bound: for a joint-space step Δq, no point of any link moves more than
//! `D = Σ_j r_j |Δq_j|`, where `r_j` (m/rad; 1 for a prismatic joint) bounds the distance
//! of every point distal of joint j from its axis. Two robot points then approach each
//! other by at most 2D, a robot point and a static body by at most D. From a checked
//! configuration at signed distance d, the next check is placed where
//! `2D = max(d − clearance, t_min / 2)`, with t_min the smallest shape thickness: either
//! the step is certified free by the distance itself, or it moves no point more than half
//! the thinnest body, so a crossing lands at least one check inside it.

use nalgebra::Isometry3;

use super::world::{ClosestPair, CollisionError, CollisionReport, CollisionWorld};

/// Result of a motion check.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionReport {
    /// No checked configuration is within the clearance.
    pub free: bool,
    /// m, smallest signed distance over the checked configurations.
    pub min_distance: f64,
    /// The closest pair at that configuration.
    pub closest: Option<ClosestPair>,
    /// Segment parameter s ∈ [0, 1] of the first configuration in collision.
    pub first_collision: Option<f64>,
    /// Number of configurations checked.
    pub checks: usize,
}

/// Why a motion check cannot run.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    #[error(transparent)]
    Collision(#[from] CollisionError),
    #[error("motion check: q_from has {from} values, q_to {to}, radius bounds {radii}: expected equal lengths")]
    Dimension {
        from: usize,
        to: usize,
        radii: usize,
    },
    #[error("motion check: radius bound {index} = {value}: expected a finite number >= 0 (m/rad)")]
    BadRadius { index: usize, value: f64 },
    #[error("motion check: configuration value {index} = {value} is not finite")]
    BadConfiguration { index: usize, value: f64 },
}

/// m, bound on the displacement of any link point for the joint step `qb − qa`.
pub fn displacement_bound(radius: &[f64], qa: &[f64], qb: &[f64]) -> f64 {
    radius
        .iter()
        .zip(qa.iter().zip(qb))
        .map(|(r, (a, b))| r * (b - a).abs())
        .sum()
}

impl CollisionWorld {
    /// Check the straight joint-space motion `qa -> qb`. `fk(q)` returns the world pose of
    /// every link (indexed as in [`CollisionWorld::add_link_shape`]); `radius[j]` bounds
    /// the point displacement per unit of joint j (see the module doc). Stops at the
    /// first configuration in collision.
    pub fn check_motion<F>(
        &self,
        mut fk: F,
        qa: &[f64],
        qb: &[f64],
        radius: &[f64],
    ) -> Result<MotionReport, MotionError>
    where
        F: FnMut(&[f64]) -> Vec<Isometry3<f64>>,
    {
        if qa.len() != qb.len() || qa.len() != radius.len() {
            return Err(MotionError::Dimension {
                from: qa.len(),
                to: qb.len(),
                radii: radius.len(),
            });
        }
        for (index, &value) in radius.iter().enumerate() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(MotionError::BadRadius { index, value });
            }
        }
        for (index, &value) in qa.iter().chain(qb).enumerate() {
            if !value.is_finite() {
                return Err(MotionError::BadConfiguration { index, value });
            }
        }
        let total = displacement_bound(radius, qa, qb);
        let half_thin = self.min_thickness() / 2.0;
        let mut q = qa.to_vec();
        let mut s = 0.0_f64;
        let mut report = MotionReport {
            free: true,
            min_distance: f64::INFINITY,
            closest: None,
            first_collision: None,
            checks: 0,
        };
        loop {
            for (k, qk) in q.iter_mut().enumerate() {
                *qk = qa[k] + s * (qb[k] - qa[k]);
            }
            let r: CollisionReport = self.check(&fk(&q))?;
            report.checks += 1;
            if r.min_distance < report.min_distance {
                report.min_distance = r.min_distance;
                report.closest = r.closest.clone();
            }
            if r.in_collision {
                report.free = false;
                report.first_collision = Some(s);
                return Ok(report);
            }
            if s >= 1.0 {
                return Ok(report);
            }
            let allowed = (r.min_distance - self.clearance()).max(half_thin);
            let ds = if total > 0.0 {
                allowed / (2.0 * total)
            } else {
                1.0
            };
            // guard against a zero step (allowed is > 0 unless t_min is 0, impossible)
            s = (s + ds.max(1e-9)).min(1.0);
        }
    }
}
