//! The stages of a problem with their rows stored back to back (three
//! allocations for the whole problem instead of two per stage).
use std::ops::Deref;

use super::form::PointRows;
use super::stage::{build_stage, HalfPlane, Stage, StageCone};

/// Stages; `stages[k]` derefs to stage k, [`Stages::half`] and
/// [`Stages::cones`] give its rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Stages {
    list: Vec<Stage>,
    half: Vec<HalfPlane>,
    cones: Vec<StageCone>,
}

impl Deref for Stages {
    type Target = [Stage];
    fn deref(&self) -> &[Stage] {
        &self.list
    }
}

impl Stages {
    /// Room for `stages` stages of `half` half-planes and `cones` cones each.
    pub fn with_capacity(stages: usize, half: usize, cones: usize) -> Self {
        Self {
            list: Vec::with_capacity(stages),
            half: Vec::with_capacity(stages * half),
            cones: Vec::with_capacity(stages * cones),
        }
    }

    /// Append the stage at `s` from the rows of its point and (interpolation)
    /// of the next point.
    pub fn push(&mut self, s: f64, delta: f64, own: &PointRows, next: Option<&PointRows>) {
        let st = build_stage(s, delta, own, next, &mut self.half, &mut self.cones);
        self.list.push(st);
    }

    /// Append a copy of `st` (its rows in `from`) keeping only the half-planes
    /// `keep` says, with `x_hi_binds`.
    pub fn push_kept(&mut self, from: &Stages, k: usize, keep: Option<&[bool]>, x_hi_binds: bool) {
        let st = &from.list[k];
        let h0 = self.half.len();
        match keep {
            Some(keep) => self.half.extend(
                from.half(k)
                    .iter()
                    .zip(keep)
                    .filter(|(_, &kp)| kp)
                    .map(|(h, _)| *h),
            ),
            None => self.half.extend_from_slice(from.half(k)),
        }
        let c0 = self.cones.len();
        self.cones.extend_from_slice(from.cones(k));
        self.list.push(Stage {
            half: h0..self.half.len(),
            cones: c0..self.cones.len(),
            x_hi_binds,
            ..st.clone()
        });
    }

    /// Append the stages of `other` after these (one copy of their rows:
    /// fewer, larger allocations than keeping them apart, which glibc's
    /// malloc serves faster).
    pub fn append(&mut self, other: Stages) {
        let (h0, c0) = (self.half.len(), self.cones.len());
        self.half.extend_from_slice(&other.half);
        self.cones.extend_from_slice(&other.cones);
        self.list.extend(other.list.into_iter().map(|st| Stage {
            half: st.half.start + h0..st.half.end + h0,
            cones: st.cones.start + c0..st.cones.end + c0,
            ..st
        }));
    }

    /// The half-planes of stage k.
    pub fn half(&self, k: usize) -> &[HalfPlane] {
        &self.half[self.list[k].half.clone()]
    }

    /// The cones of stage k.
    pub fn cones(&self, k: usize) -> &[StageCone] {
        &self.cones[self.list[k].cones.clone()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::timescale::form::{ConeRow, LinearRow};
    use nalgebra::Vector3;

    fn point(v: f64) -> PointRows {
        let mut rows = PointRows::default();
        rows.linear.push(LinearRow {
            ca: 1.0,
            cb: v,
            c: 0.0,
            lo: -1.0,
            hi: 1.0,
            source: 0,
            item: 0,
        });
        rows.cones.push(ConeRow {
            ga: Vector3::new(1.0, 0.0, 0.0),
            gb: Vector3::new(v, 0.0, 0.0),
            gc: Vector3::zeros(),
            dim: 1,
            bound: 1.0,
            source: 1,
            item: 0,
        });
        rows
    }

    #[test]
    fn appended_stages_read_as_one_with_rows_counted_across_them() {
        let pts: Vec<PointRows> = (0..6).map(|i| point(i as f64)).collect();
        let build = |ks: std::ops::Range<usize>| {
            let mut st = Stages::default();
            for k in ks {
                st.push(k as f64, 1.0, &pts[k], pts.get(k + 1));
            }
            st
        };
        let whole = build(0..6);
        let mut joined = build(0..2);
        joined.append(build(2..5));
        joined.append(build(5..6));
        assert_eq!(joined.len(), whole.len());
        for k in 0..whole.len() {
            assert_eq!(joined[k], whole[k], "stage {k}");
            assert_eq!(joined.half(k), whole.half(k), "stage {k}");
            assert_eq!(joined.cones(k), whole.cones(k), "stage {k}");
        }
    }
}
