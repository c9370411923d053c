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

    /// The half-planes of stage k.
    pub fn half(&self, k: usize) -> &[HalfPlane] {
        &self.half[self.list[k].half.clone()]
    }

    /// The cones of stage k.
    pub fn cones(&self, k: usize) -> &[StageCone] {
        &self.cones[self.list[k].cones.clone()]
    }
}
