//! The flexible model a campaign's samples run, and its validation.
//!
//! A campaign runs many samples of one plan; at `popup verify`'s default of
//! 10 cells per inflatable link a debris-capture sample costs ~5 s of CPU.
//! [`Fidelity::Reduced`] runs every sample on a reduced-order model instead:
//! the same distributed (lumped) model with [`REDUCED_CELLS`] cells per link,
//! whose static joint moments are exact and whose tip deflection under a tip
//! load is 1/(4n²) = 2.8 % short (n = 10: 0.25 %). Such a model is only a
//! claim with its validation: every [`VALIDATE_EVERY`]-th sample (indices
//! 0, k, 2k, …, so a shard validates its own share and a merge gives the
//! single run's file) is run again at the campaign's settings (the full
//! model), and [`validation`] compares the figures the verdict rests on: the
//! largest moment ratio, the EE error, the capture's position error, and the
//! verdict. The campaign is validated when every figure is within
//! [`VALIDATION_TOLERANCE`] (1 %) of the full model's value (or of 1 % of its
//! limit, for a value smaller than that) and every verdict agrees.
//!
//! Both runs have their own step-doubling check: the reduced model's
//! numerical error is bounded the same way the full model's is.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::summary::{SampleRecord, SampleVerdict, METRICS};
use crate::report::Report;
use crate::settings::{FlexModel, VerifySettings};

/// Cells per inflatable link of the reduced-order model.
pub const REDUCED_CELLS: usize = 3;
/// One sample in this many (indices 0, k, 2k, …) is also run on the full model.
pub const VALIDATE_EVERY: usize = 100;
/// Admissible deviation of the reduced model's figures, relative.
pub const VALIDATION_TOLERANCE: f64 = 0.01;

/// Which flexible model the samples run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fidelity {
    /// The campaign's settings as given (default 10 cells per link).
    Full,
    /// [`REDUCED_CELLS`] cells per link, validated on every
    /// [`VALIDATE_EVERY`]-th sample against the settings as given.
    #[default]
    Reduced,
}

/// The model a campaign's samples ran (`campaign.json` → `campaign.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignModel {
    /// What ran: `reduced` only where it differs from the full model (a
    /// distributed model with more than [`REDUCED_CELLS`] cells).
    pub fidelity: Fidelity,
    /// Cells per inflatable link of the samples' runs (`null`: the PRBM, no cells).
    pub cells: Option<usize>,
    /// Cells of the full model the validation runs.
    pub full_cells: Option<usize>,
    /// Every `validate_every`-th sample is validated (0: none).
    pub validate_every: usize,
}

impl Default for CampaignModel {
    /// What campaigns before the reduced model ran (a file without the key).
    fn default() -> Self {
        Self {
            fidelity: Fidelity::Full,
            cells: None,
            full_cells: None,
            validate_every: 0,
        }
    }
}

impl CampaignModel {
    /// The model asked for, given the campaign's settings and the flexible
    /// model they resolve to on the robot (`resolved`: `Prbm` or `Distributed`).
    pub fn choose(asked: Fidelity, settings: &VerifySettings, resolved: FlexModel) -> Self {
        let cells = (resolved == FlexModel::Distributed).then_some(settings.n_segments);
        let reduces = cells.is_some_and(|n| n > REDUCED_CELLS);
        if asked == Fidelity::Reduced && reduces {
            Self {
                fidelity: Fidelity::Reduced,
                cells: Some(REDUCED_CELLS),
                full_cells: cells,
                validate_every: VALIDATE_EVERY,
            }
        } else {
            Self {
                fidelity: Fidelity::Full,
                cells,
                full_cells: cells,
                validate_every: 0,
            }
        }
    }

    /// The settings of every sample's run.
    pub fn sample_settings(&self, full: &VerifySettings) -> VerifySettings {
        let mut s = full.clone();
        if self.fidelity == Fidelity::Reduced {
            if let Some(n) = self.cells {
                s.n_segments = n;
            }
        }
        s
    }

    /// Whether sample `index` is also run on the full model.
    pub fn validates(&self, index: usize) -> bool {
        self.fidelity == Fidelity::Reduced
            && self.validate_every > 0
            && index.is_multiple_of(self.validate_every)
    }
}

/// A validated sample's figures on the full model, with the floors of their
/// comparison (1 % of each figure's limit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullModelCheck {
    pub verdict: SampleVerdict,
    /// Figure name → value on the full model (the names of [`FIGURES`]).
    pub figures: BTreeMap<String, f64>,
    /// Figure name → the value below which the deviation is taken relative
    /// to it instead (1 % of the figure's limit).
    pub floors: BTreeMap<String, f64>,
}

/// The figures compared, by their `SampleMargins` names.
pub const FIGURES: [&str; 3] = ["max_moment_ratio", "max_ee_error", "capture_position_error"];

/// The record's value of figure `name` (the getter of [`METRICS`]).
fn figure(r: &SampleRecord, name: &str) -> Option<f64> {
    METRICS
        .iter()
        .find(|(n, _, _)| *n == name)
        .and_then(|(_, get, _)| get(&r.margins))
}

impl FullModelCheck {
    /// From the full model's record of the sample and its report (the limits).
    pub fn new(full: &SampleRecord, report: &Report) -> Self {
        let mut figures = BTreeMap::new();
        let mut floors = BTreeMap::new();
        let capture_tol = report.capture.as_ref().map(|c| c.tolerance_position);
        for name in FIGURES {
            let limit = match name {
                "max_moment_ratio" => Some(1.0),
                "max_ee_error" => Some(report.ee_tolerance),
                _ => capture_tol,
            };
            if let (Some(v), Some(l)) = (figure(full, name), limit) {
                if v.is_finite() && l.is_finite() {
                    figures.insert(name.to_string(), v);
                    floors.insert(name.to_string(), 0.01 * l.abs());
                }
            }
        }
        Self {
            verdict: full.verdict,
            figures,
            floors,
        }
    }
}

impl FullModelCheck {
    /// The full model's run was refused by the verifier (its record's verdict: `error`).
    pub fn refused(full: &SampleRecord) -> Self {
        Self {
            verdict: full.verdict,
            figures: BTreeMap::new(),
            floors: BTreeMap::new(),
        }
    }
}

/// The largest deviation of one figure over the validated samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deviation {
    /// |reduced − full| / max(|full|, floor).
    pub deviation: f64,
    pub index: usize,
    pub reduced: f64,
    pub full: f64,
}

/// `campaign.json` → `model_validation`: the reduced model against the full one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelValidation {
    /// The validated samples' indices.
    pub samples: Vec<usize>,
    pub tolerance: f64,
    /// Figure name → its largest deviation.
    pub worst: BTreeMap<String, Deviation>,
    /// Samples whose verdict differs between the models.
    pub verdicts_differ: Vec<usize>,
    /// Figures a model has and the other lacks (`index: name`).
    pub missing: Vec<String>,
    /// Every deviation within `tolerance`, every verdict the same, nothing missing.
    pub passed: bool,
}

impl ModelValidation {
    /// Why the validation failed (`None`: it passed): the verdicts that differ,
    /// the figures missing, and each figure beyond the tolerance with its sample.
    pub fn why_not(&self) -> Option<String> {
        if self.passed {
            return None;
        }
        let mut why = Vec::new();
        if !self.verdicts_differ.is_empty() {
            why.push(format!(
                "verdicts differ on sample(s) {:?}",
                self.verdicts_differ
            ));
        }
        if !self.missing.is_empty() {
            why.push(format!("figures missing: {}", self.missing.join(", ")));
        }
        for (k, d) in self
            .worst
            .iter()
            .filter(|(_, d)| d.deviation > self.tolerance)
        {
            why.push(format!(
                "{k} {:.2} % (sample {}) beyond {:.0} %",
                100.0 * d.deviation,
                d.index,
                100.0 * self.tolerance
            ));
        }
        Some(why.join("; "))
    }
}

/// The validation of the records that carry a full-model run (`None`: none do).
pub fn validation(records: &[SampleRecord]) -> Option<ModelValidation> {
    let checked: Vec<(&SampleRecord, &FullModelCheck)> = records
        .iter()
        .filter_map(|r| r.full_model.as_ref().map(|f| (r, f)))
        .collect();
    if checked.is_empty() {
        return None;
    }
    let mut worst: BTreeMap<String, Deviation> = BTreeMap::new();
    let mut verdicts_differ = Vec::new();
    let mut missing = Vec::new();
    for (r, f) in &checked {
        if r.verdict != f.verdict {
            verdicts_differ.push(r.index);
        }
        for name in FIGURES {
            match (figure(r, name), f.figures.get(name)) {
                (Some(red), Some(&full)) => {
                    let floor = f.floors.get(name).copied().unwrap_or(0.0);
                    let scale = full.abs().max(floor).max(f64::MIN_POSITIVE);
                    let d = (red - full).abs() / scale;
                    let d = if d.is_finite() { d } else { f64::INFINITY };
                    if worst.get(name).is_none_or(|w| d > w.deviation) {
                        worst.insert(
                            name.to_string(),
                            Deviation {
                                deviation: d,
                                index: r.index,
                                reduced: red,
                                full,
                            },
                        );
                    }
                }
                (None, None) => {}
                _ => missing.push(format!("{}: {name}", r.index)),
            }
        }
    }
    let passed = verdicts_differ.is_empty()
        && missing.is_empty()
        && worst.values().all(|w| w.deviation <= VALIDATION_TOLERANCE);
    Some(ModelValidation {
        samples: checked.iter().map(|(r, _)| r.index).collect(),
        tolerance: VALIDATION_TOLERANCE,
        worst,
        verdicts_differ,
        missing,
        passed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::summary::SampleMargins;

    fn record(index: usize, ratio: f64, verdict: SampleVerdict) -> SampleRecord {
        let mut r = SampleRecord::error(index, 1, String::new());
        r.error = None;
        r.verdict = verdict;
        r.margins = SampleMargins {
            max_moment_ratio: Some(ratio),
            ..SampleMargins::default()
        };
        r
    }

    fn full(ratio: f64, verdict: SampleVerdict) -> FullModelCheck {
        FullModelCheck {
            verdict,
            figures: [("max_moment_ratio".to_string(), ratio)].into(),
            floors: [("max_moment_ratio".to_string(), 0.01)].into(),
        }
    }

    #[test]
    fn reduced_only_where_it_has_fewer_cells() {
        let s = VerifySettings::default();
        let m = CampaignModel::choose(Fidelity::Reduced, &s, FlexModel::Distributed);
        assert_eq!(m.fidelity, Fidelity::Reduced);
        assert_eq!((m.cells, m.full_cells), (Some(REDUCED_CELLS), Some(10)));
        assert_eq!(m.sample_settings(&s).n_segments, REDUCED_CELLS);
        assert!(m.validates(0) && m.validates(200) && !m.validates(150));
        // The PRBM has no cells to reduce; two cells are already fewer.
        let p = CampaignModel::choose(Fidelity::Reduced, &s, FlexModel::Prbm);
        assert_eq!((p.fidelity, p.cells), (Fidelity::Full, None));
        let two = VerifySettings {
            n_segments: 2,
            ..VerifySettings::default()
        };
        let t = CampaignModel::choose(Fidelity::Reduced, &two, FlexModel::Distributed);
        assert_eq!((t.fidelity, t.cells), (Fidelity::Full, Some(2)));
        assert!(!t.validates(0));
        assert_eq!(
            CampaignModel::choose(Fidelity::Full, &s, FlexModel::Distributed).cells,
            Some(10)
        );
    }

    #[test]
    fn deviation_is_relative_with_a_floor_and_fails_above_one_percent() {
        use SampleVerdict::Pass;
        // 0.5 % relative: passes.
        let mut a = record(0, 0.201, Pass);
        a.full_model = Some(full(0.2, Pass));
        // A tiny ratio: |Δ| = 5e-5 against the floor 0.01 → 0.5 %, passes
        // (relative to the value itself it would be 50 %).
        let mut b = record(100, 0.00015, Pass);
        b.full_model = Some(full(0.0001, Pass));
        let v = validation(&[a.clone(), b.clone()]).expect("two validated");
        assert_eq!(v.samples, vec![0, 100]);
        let w = &v.worst["max_moment_ratio"];
        assert_eq!(w.index, 0);
        assert!((w.deviation - 0.005).abs() < 1e-12, "{}", w.deviation);
        assert!(v.passed);
        // 2 % relative: fails.
        let mut c = record(200, 0.204, Pass);
        c.full_model = Some(full(0.2, Pass));
        let v = validation(&[a.clone(), c]).expect("validated");
        assert!(!v.passed);
        assert_eq!(v.worst["max_moment_ratio"].index, 200);
        // A verdict that differs fails whatever the figures.
        let mut d = record(300, 0.2, SampleVerdict::Fail);
        d.full_model = Some(full(0.2, Pass));
        let v = validation(&[d]).expect("validated");
        assert_eq!(v.verdicts_differ, vec![300]);
        assert!(!v.passed);
        // No record with a full run: no validation.
        assert!(validation(&[record(1, 0.2, Pass)]).is_none());
    }
}
