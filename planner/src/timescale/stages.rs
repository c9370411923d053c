//! The stages of a problem with their rows stored back to back, in as many
//! parts as the problem was prepared in (two allocations per part instead
//! of two per stage; parts joined without copying their rows).
use std::ops::Deref;

use super::form::PointRows;
use super::stage::{build_stage, HalfPlane, Stage, StageCone};

/// Stages; `stages[k]` derefs to stage k, [`Stages::half`] and
/// [`Stages::cones`] give its rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Stages {
    list: Vec<Stage>,
    parts: Vec<Rows>,
}

/// The rows of consecutive stages; `h0`, `c0`: the index of the first in
/// all parts (what a stage's ranges count from).
#[derive(Debug, Clone, Default, PartialEq)]
struct Rows {
    h0: usize,
    c0: usize,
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
            parts: vec![Rows {
                half: Vec::with_capacity(stages * half),
                cones: Vec::with_capacity(stages * cones),
                ..Rows::default()
            }],
        }
    }

    /// The last part (a first one if there is none), and its index.
    fn last_part(&mut self) -> (&mut Rows, u32) {
        if self.parts.is_empty() {
            self.parts.push(Rows::default());
        }
        let p = self.parts.len() - 1;
        (&mut self.parts[p], p as u32)
    }

    /// Append the stage at `s` from the rows of its point and (interpolation)
    /// of the next point.
    pub fn push(&mut self, s: f64, delta: f64, own: &PointRows, next: Option<&PointRows>) {
        let (rows, part) = self.last_part();
        let st = build_stage(s, delta, own, next, &mut rows.half, &mut rows.cones);
        let (h0, c0) = (rows.h0, rows.c0);
        self.list.push(Stage {
            half: st.half.start + h0..st.half.end + h0,
            cones: st.cones.start + c0..st.cones.end + c0,
            part,
            ..st
        });
    }

    /// Append a copy of `st` (its rows in `from`) keeping only the half-planes
    /// `keep` says, with `x_hi_binds`.
    pub fn push_kept(&mut self, from: &Stages, k: usize, keep: Option<&[bool]>, x_hi_binds: bool) {
        let st = &from.list[k];
        let (rows, part) = self.last_part();
        let h0 = rows.h0 + rows.half.len();
        match keep {
            Some(keep) => rows.half.extend(
                from.half(k)
                    .iter()
                    .zip(keep)
                    .filter(|(_, &kp)| kp)
                    .map(|(h, _)| *h),
            ),
            None => rows.half.extend_from_slice(from.half(k)),
        }
        let c0 = rows.c0 + rows.cones.len();
        rows.cones.extend_from_slice(from.cones(k));
        let (h1, c1) = (rows.h0 + rows.half.len(), rows.c0 + rows.cones.len());
        self.list.push(Stage {
            half: h0..h1,
            cones: c0..c1,
            part,
            x_hi_binds,
            ..st.clone()
        });
    }

    /// Append the stages of `other` after these; its parts become parts of
    /// these (their rows are not copied).
    pub fn append(&mut self, other: Stages) {
        let (h0, c0) = self
            .parts
            .last()
            .map_or((0, 0), |r| (r.h0 + r.half.len(), r.c0 + r.cones.len()));
        let p0 = self.parts.len() as u32;
        self.parts.extend(other.parts.into_iter().map(|r| Rows {
            h0: r.h0 + h0,
            c0: r.c0 + c0,
            ..r
        }));
        self.list.extend(other.list.into_iter().map(|st| Stage {
            half: st.half.start + h0..st.half.end + h0,
            cones: st.cones.start + c0..st.cones.end + c0,
            part: st.part + p0,
            ..st
        }));
    }

    /// The half-planes of stage k.
    #[inline]
    pub fn half(&self, k: usize) -> &[HalfPlane] {
        let st = &self.list[k];
        let r = &self.parts[st.part as usize];
        &r.half[st.half.start - r.h0..st.half.end - r.h0]
    }

    /// The cones of stage k.
    #[inline]
    pub fn cones(&self, k: usize) -> &[StageCone] {
        let st = &self.list[k];
        let r = &self.parts[st.part as usize];
        &r.cones[st.cones.start - r.c0..st.cones.end - r.c0]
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
            // The same stage but for the part that holds its rows.
            let part = joined[k].part;
            assert_eq!(
                joined[k],
                Stage {
                    part,
                    ..whole[k].clone()
                },
                "stage {k}"
            );
            assert_eq!(joined[k].half, whole[k].half, "stage {k}");
            assert_eq!(joined.half(k), whole.half(k), "stage {k}");
            assert_eq!(joined.cones(k), whole.cones(k), "stage {k}");
        }
    }
}
