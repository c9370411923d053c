//! Range checks that collect [`Issue`]s with key paths.

use super::error::Issue;
use crate::bounds::MAX_POSITION_M;

/// Collects validation issues; each check names the key and the expected range.
#[derive(Debug, Default)]
pub struct Checker {
    pub(crate) issues: Vec<Issue>,
}

impl Checker {
    /// A new, empty checker.
    pub fn new() -> Self {
        Self::default()
    }

    /// Issues found so far.
    pub fn issues(&self) -> &[Issue] {
        &self.issues
    }

    /// Record an issue.
    pub fn fail(&mut self, key: &str, found: impl ToString, expected: impl ToString) {
        self.issues.push(Issue {
            key: key.to_string(),
            found: found.to_string(),
            expected: expected.to_string(),
        });
    }

    /// `v` must be finite.
    pub fn finite(&mut self, key: &str, v: f64, unit: &str) -> bool {
        if v.is_finite() {
            true
        } else {
            self.fail(key, v, format!("a finite number{}", unit_suffix(unit)));
            false
        }
    }

    /// Every component finite.
    pub fn finite_all(&mut self, key: &str, v: &[f64], unit: &str) -> bool {
        if v.iter().all(|x| x.is_finite()) {
            true
        } else {
            self.fail(
                key,
                format!("{v:?}"),
                format!("finite numbers{}", unit_suffix(unit)),
            );
            false
        }
    }

    /// `v > 0` and finite.
    pub fn positive(&mut self, key: &str, v: f64, unit: &str) -> bool {
        if v.is_finite() && v > 0.0 {
            true
        } else {
            self.fail(key, v, format!("a finite number > 0{}", unit_suffix(unit)));
            false
        }
    }

    /// `v > 0`, finite and within `[lo, hi]` (a physically meaningful range):
    /// a non-positive value is reported as by [`Self::positive`].
    pub fn positive_within(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> bool {
        self.positive(key, v, unit) && self.within(key, v, lo, hi, unit)
    }

    /// `v >= 0` and finite.
    pub fn non_negative(&mut self, key: &str, v: f64, unit: &str) -> bool {
        if v.is_finite() && v >= 0.0 {
            true
        } else {
            self.fail(key, v, format!("a finite number >= 0{}", unit_suffix(unit)));
            false
        }
    }

    /// `lo <= v <= hi` and finite.
    pub fn within(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> bool {
        if v.is_finite() && v >= lo && v <= hi {
            true
        } else {
            self.fail(
                key,
                bound(v),
                format!(
                    "a finite number in [{}, {}]{}",
                    bound(lo),
                    bound(hi),
                    unit_suffix(unit)
                ),
            );
            false
        }
    }

    /// `lo < v <= hi` and finite.
    pub fn within_open_low(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> bool {
        if v.is_finite() && v > lo && v <= hi {
            true
        } else {
            self.fail(
                key,
                bound(v),
                format!(
                    "a finite number in ({}, {}]{}",
                    bound(lo),
                    bound(hi),
                    unit_suffix(unit)
                ),
            );
            false
        }
    }

    /// `v >= lo` and finite.
    pub fn at_least(&mut self, key: &str, v: f64, lo: f64, unit: &str) -> bool {
        if v.is_finite() && v >= lo {
            true
        } else {
            self.fail(
                key,
                v,
                format!("a finite number >= {lo}{}", unit_suffix(unit)),
            );
            false
        }
    }

    /// A position: every component finite and within ±[`MAX_POSITION_M`].
    pub fn position(&mut self, key: &str, v: &[f64]) -> bool {
        if v.iter().all(|x| x.is_finite() && x.abs() <= MAX_POSITION_M) {
            true
        } else {
            self.fail(
                key,
                format!("{v:?}"),
                format!(
                    "finite coordinates in [-{}, {}] (m)",
                    bound(MAX_POSITION_M),
                    bound(MAX_POSITION_M)
                ),
            );
            false
        }
    }

    /// Non-empty identifier-like name.
    pub fn name(&mut self, key: &str, v: &str) -> bool {
        if !v.trim().is_empty() {
            true
        } else {
            self.fail(key, format!("{v:?}"), "a non-empty name");
            false
        }
    }
}

/// A range bound or value as written: `1e-9` and `1e6` rather than their
/// decimals.
fn bound(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}
