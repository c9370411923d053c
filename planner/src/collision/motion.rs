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
    #[error("serial radius bounds: joint_child = {joint_child:?} with {links} link poses: expected strictly increasing link indices < {links}")]
    Chain {
        joint_child: Vec<usize>,
        links: usize,
    },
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
    /// m, radius of a ball about the frame origin of link `link` holding all its shapes
    /// (0 for a link without shapes).
    pub fn link_extent(&self, link: usize) -> f64 {
        self.link_shapes()
            .iter()
            .filter(|l| l.link == link)
            .map(|l| {
                let placed = l.local * l.geometry.offset;
                let bs = l.geometry.shape.compute_local_bounding_sphere();
                let c = placed * nalgebra::Point3::new(bs.center.x, bs.center.y, bs.center.z);
                c.coords.norm() + bs.radius
            })
            .fold(0.0, f64::max)
    }

    /// Per-joint displacement bounds r_j (m/rad) for a serial chain of revolute joints,
    /// from the link poses at any one configuration (the distances used are fixed by the
    /// rigid links). `joint_child[j]` is the index of the link whose frame is that of
    /// joint j (its origin lies on the axis, as a URDF child link frame), strictly
    /// increasing along the chain. Links are in chain order: link i is moved by every
    /// joint j with `joint_child[j] <= i` and rides rigidly on the child of the last such
    /// joint g(i). Then for a point p of link i and joint j <= g(i),
    /// `|p − c_j| <= Σ_{k=j}^{g(i)−1} |c_{k+1} − c_k| + |o_i − c_{g(i)}| + extent_i`,
    /// with c_k the joint origins, o_i the link origin and extent_i its [`Self::link_extent`].
    pub fn serial_radius_bounds(
        &self,
        link_poses: &[Isometry3<f64>],
        joint_child: &[usize],
    ) -> Result<Vec<f64>, MotionError> {
        let n_links = link_poses.len();
        let ok =
            joint_child.windows(2).all(|w| w[0] < w[1]) && joint_child.iter().all(|&c| c < n_links);
        if !ok {
            return Err(MotionError::Chain {
                joint_child: joint_child.to_vec(),
                links: n_links,
            });
        }
        let origin = |i: usize| link_poses[i].translation.vector;
        let c: Vec<_> = joint_child.iter().map(|&i| origin(i)).collect();
        // hop[k] = |c_{k+1} - c_k|
        let hop: Vec<f64> = c.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        let mut r = vec![0.0_f64; joint_child.len()];
        for i in 0..n_links {
            let Some(g) = joint_child.iter().rposition(|&cj| cj <= i) else {
                continue; // a link before the first joint does not move
            };
            let tail = (origin(i) - c[g]).norm() + self.link_extent(i);
            for (j, rj) in r.iter_mut().enumerate().take(g + 1) {
                let reach = hop[j..g].iter().sum::<f64>() + tail;
                *rj = f64::max(*rj, reach);
            }
        }
        Ok(r)
    }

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
