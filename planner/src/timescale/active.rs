//! The rows of the convex program near binding at a profile, and the check
//! of the others at its answer (constraint generation).
//!
//! The program is first solved with only the linear rows and stage cones
//! whose slack at reachability's profile is within [`NEAR`] (relative), and
//! the implied bounds b_k ≤ max K_k of reachability's controllable sets
//! (valid for every feasible profile, so they change nothing, and they keep
//! the smaller program bounded). That program is a relaxation: if its answer
//! satisfies every dropped row (within [`TOL`] relative, Clarabel's own
//! feasibility tolerance), it is the answer of the whole program. Else the
//! violated rows, and those near binding at the answer, are added and it is
//! solved again.
use super::stage::{HalfPlane, StageCone};
use super::stages::Stages;

/// Rows with a relative slack up to this at the profile are kept.
pub(crate) const NEAR: f64 = 0.01;
/// The same where the answer is the profile itself (reachability's profile
/// shown the greatest, the linear objective). On the space arm with
/// wrinkling cones (N = 1000): 1958 stage cones at 0.01, 1514 at 1e-3, 1081
/// at 1e-4, one program each (the solve ~20 % faster than at 1e-3, paired
/// runs); at 1e-5 the answer violates a dropped row and a second program
/// runs (1026 cones), slower than one at 1e-4.
pub(crate) const NEAR_GREATEST: f64 = 0.0001;
/// A dropped row violated by more than this (relative) at the answer is added.
pub(crate) const TOL: f64 = 1e-8;

/// Which linear rows and cones of the stages the program holds (indexed as
/// the rows are stored in [`Stages`]).
#[derive(Debug, Clone)]
pub(crate) struct Selection {
    pub half: Vec<bool>,
    pub cones: Vec<bool>,
    /// The relative slack below which rows are kept.
    near: f64,
}

/// Relative slack of a half-plane at (u, x): ≥ 0 where it holds.
fn row_slack(h: &HalfPlane, u: f64, x: f64) -> f64 {
    let scale = h.r.abs() + (h.au * u).abs() + (h.ax * x).abs();
    -h.slack_violation(u, x) / scale.max(1e-300)
}

/// Relative slack of a cone at (u, x): ≥ 0 where it holds.
fn cone_slack(c: &StageCone, u: f64, x: f64) -> f64 {
    let v = (c.ga * u + c.gb * x + c.gc).norm();
    let scale = c.bound.abs() + (c.ga * u).norm() + (c.gb * x).norm() + c.gc.norm();
    (c.bound - v) / scale.max(1e-300)
}

/// (u_k, x_k) of stage k of profile b.
fn point(stages: &Stages, b: &[f64], k: usize) -> (f64, f64) {
    let d = stages[k].delta;
    ((b[k + 1] - b[k]) / (2.0 * d), b[k])
}

impl Selection {
    /// The rows of the stages below the last whose relative slack at the
    /// profile `b` is at most `near` ([`NEAR`] or [`NEAR_GREATEST`]).
    pub fn near(stages: &Stages, b: &[f64], near: f64) -> Self {
        let mut sel = Self {
            half: vec![false; stages.last().map_or(0, |s| s.half.end)],
            cones: vec![false; stages.last().map_or(0, |s| s.cones.end)],
            near,
        };
        sel.add(stages, b, near);
        sel
    }

    /// Add the rows with a relative slack below `slack` at `b`; how many.
    fn add(&mut self, stages: &Stages, b: &[f64], slack: f64) -> usize {
        let n = stages.len() - 1;
        let mut added = 0;
        for k in 0..n {
            let (u, x) = point(stages, b, k);
            let st = &stages[k];
            for (i, h) in stages.half(k).iter().enumerate() {
                let j = st.half.start + i;
                if !self.half[j] && row_slack(h, u, x) <= slack {
                    self.half[j] = true;
                    added += 1;
                }
            }
            for (i, c) in stages.cones(k).iter().enumerate() {
                let j = st.cones.start + i;
                if !self.cones[j] && c.dim > 0 && cone_slack(c, u, x) <= slack {
                    self.cones[j] = true;
                    added += 1;
                }
            }
        }
        added
    }

    /// If a dropped row is violated beyond [`TOL`] at `b`, add every
    /// dropped row near binding there (slack ≤ `near`) and return how
    /// many; else 0 (the answer holds for the whole program).
    pub fn add_violated(&mut self, stages: &Stages, b: &[f64]) -> usize {
        let n = stages.len() - 1;
        let violated = (0..n).any(|k| {
            let (u, x) = point(stages, b, k);
            let st = &stages[k];
            let rows = stages
                .half(k)
                .iter()
                .enumerate()
                .any(|(i, h)| !self.half[st.half.start + i] && row_slack(h, u, x) < -TOL);
            rows || stages.cones(k).iter().enumerate().any(|(i, c)| {
                !self.cones[st.cones.start + i] && c.dim > 0 && cone_slack(c, u, x) < -TOL
            })
        });
        if violated {
            self.add(stages, b, self.near)
        } else {
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::timescale::form::{LinearRow, PointRows};

    #[test]
    fn rows_far_from_binding_are_dropped_and_come_back_when_violated() {
        // One stage (Δ = 0.5, so u = b_1 − b_0) with u ≤ 1 and u ≤ 10.
        let row = |hi: f64, item: u32| LinearRow {
            ca: 1.0,
            cb: 0.0,
            c: 0.0,
            lo: f64::NEG_INFINITY,
            hi,
            source: 0,
            item,
        };
        let own = PointRows {
            linear: vec![row(1.0, 0), row(10.0, 1)],
            ..Default::default()
        };
        let mut stages = Stages::default();
        stages.push(0.0, 0.5, &own, None);
        stages.push(0.5, 0.0, &PointRows::default(), None);
        // At b = (0, 1): u = 1, the first row binds, the second has slack 0.8.
        let mut sel = Selection::near(&stages, &[0.0, 1.0], NEAR);
        assert_eq!(sel.half, vec![true, false]);
        assert_eq!(sel.add_violated(&stages, &[0.0, 5.0]), 0);
        // At b = (0, 11) the dropped row is violated and added.
        assert_eq!(sel.add_violated(&stages, &[0.0, 11.0]), 1);
        assert_eq!(sel.half, vec![true, true]);
    }
}
