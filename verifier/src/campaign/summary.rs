//! `campaign.json` (schema version [`CAMPAIGN_SCHEMA_VERSION`]): what was run
//! ([`CampaignHeader`]), one [`SampleRecord`] per sample, and the summary
//! computed from the records alone ([`CampaignSummary::build`]), so a merge
//! of shards rebuilds exactly the file a single run writes. No wall-clock
//! time and no file paths: the bytes depend only on the inputs and the seed.
//!
//! Non-finite numbers (an unstable run) are written as `null`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::fidelity::{validation, CampaignModel, FullModelCheck, ModelValidation};
use super::run::CampaignStart;
use super::sample::{sample_seed, Sample};
use super::shard::Shard;
use super::spec::CampaignSpec;
use crate::capture::CaptureMode;
use crate::report::{Report, ViolationKind};
use crate::settings::VerifySettings;

/// Schema version of [`CampaignSummary`].
pub const CAMPAIGN_SCHEMA_VERSION: u32 = 1;

/// z of the two-sided 95 % interval, Φ⁻¹(0.975).
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval of a binomial proportion (Wilson 1927): with
/// p̂ = k/n,
///
/// ```text
/// (p̂ + z²/(2n) ± z·√(p̂(1 − p̂)/n + z²/(4n²))) / (1 + z²/n)
/// ```
///
/// clamped to [0, 1]; [0, 1] for n = 0. Unlike the normal approximation it
/// stays inside [0, 1] and is not degenerate at k = 0 or k = n (the usual
/// case of a campaign where every sample passes).
pub fn wilson_interval(k: usize, n: usize, z: f64) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let center = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    [(center - half).max(0.0), (center + half).min(1.0)]
}

/// Verdict of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleVerdict {
    Pass,
    Fail,
    /// The verifier refused the sample (bad input).
    Error,
}

/// One violation episode of a sample (the report's, numbers `null` if not finite).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViolationBrief {
    pub kind: ViolationKind,
    pub at: String,
    /// s
    pub t_worst: Option<f64>,
    pub value: Option<f64>,
    pub limit: Option<f64>,
}

/// The key margins of a sample (the report's margins; `null` when absent or
/// not finite).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleMargins {
    /// Largest bending / M_w, -.
    pub max_moment_ratio: Option<f64>,
    /// Largest bending / M_c, -.
    pub max_collapse_ratio: Option<f64>,
    /// Largest EE error vs the plan, m.
    pub max_ee_error: Option<f64>,
    /// Terminal capture: EE position error to the grasp pose, m.
    pub capture_position_error: Option<f64>,
    /// Smallest clearance robot ↔ scene, m.
    pub min_clearance: Option<f64>,
    /// Largest |τ| / peak torque, -.
    pub max_torque_ratio: Option<f64>,
    /// Largest link tip deflection, m.
    pub max_deflection: Option<f64>,
    /// Free base: largest position (m) and attitude (rad) drift.
    pub max_base_drift: Option<f64>,
    pub max_base_attitude_drift: Option<f64>,
}

/// Whether a margin is worst at its maximum or its minimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Worse {
    Higher,
    Lower,
}

/// A margin of [`SampleMargins`]: name, accessor, which way is worse.
pub type Metric = (&'static str, fn(&SampleMargins) -> Option<f64>, Worse);

/// Every margin the summary ranks.
pub const METRICS: [Metric; 9] = [
    ("max_moment_ratio", |m| m.max_moment_ratio, Worse::Higher),
    (
        "max_collapse_ratio",
        |m| m.max_collapse_ratio,
        Worse::Higher,
    ),
    ("max_ee_error", |m| m.max_ee_error, Worse::Higher),
    (
        "capture_position_error",
        |m| m.capture_position_error,
        Worse::Higher,
    ),
    ("min_clearance", |m| m.min_clearance, Worse::Lower),
    ("max_torque_ratio", |m| m.max_torque_ratio, Worse::Higher),
    ("max_deflection", |m| m.max_deflection, Worse::Higher),
    ("max_base_drift", |m| m.max_base_drift, Worse::Higher),
    (
        "max_base_attitude_drift",
        |m| m.max_base_attitude_drift,
        Worse::Higher,
    ),
];

/// One sample's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleRecord {
    pub index: usize,
    /// The sample's seed ([`sample_seed`]).
    pub seed: u64,
    /// Drawn value of every random key of the spec.
    pub drawn: BTreeMap<String, f64>,
    pub verdict: SampleVerdict,
    pub violations: Vec<ViolationBrief>,
    pub margins: SampleMargins,
    /// Terminal capture: whether it grasped (`null`: no capture ran).
    pub grasped: Option<bool>,
    /// The EE-error tolerance used, m.
    pub ee_tolerance: Option<f64>,
    /// Monitored simulated time, s.
    pub simulated_time: Option<f64>,
    /// The verifier's error (verdict `error`).
    pub error: Option<String>,
    /// A validated sample of a reduced-model campaign: its figures on the
    /// full model ([`super::fidelity`]). Absent on every other sample.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub full_model: Option<FullModelCheck>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl SampleRecord {
    /// From a sample and its report.
    pub fn from_report(sample: &Sample, r: &Report) -> Self {
        let m = &r.margins;
        let value = |x: &Option<crate::report::Margin>| x.as_ref().and_then(|x| finite(x.value));
        Self {
            index: sample.index,
            seed: sample.seed,
            drawn: sample.drawn.clone(),
            verdict: if r.passed() {
                SampleVerdict::Pass
            } else {
                SampleVerdict::Fail
            },
            violations: r
                .violations
                .iter()
                .map(|v| ViolationBrief {
                    kind: v.kind,
                    at: v.at.clone(),
                    t_worst: finite(v.t_worst),
                    value: finite(v.value),
                    limit: finite(v.limit),
                })
                .collect(),
            margins: SampleMargins {
                max_moment_ratio: value(&m.max_moment_ratio),
                max_collapse_ratio: value(&m.max_collapse_ratio),
                max_ee_error: value(&m.max_ee_error),
                capture_position_error: r.capture.as_ref().and_then(|c| finite(c.position_error)),
                min_clearance: value(&m.min_clearance),
                max_torque_ratio: value(&m.max_torque_ratio),
                max_deflection: value(&m.max_deflection),
                max_base_drift: value(&m.max_base_drift),
                max_base_attitude_drift: value(&m.max_base_attitude_drift),
            },
            grasped: r.capture.as_ref().map(|c| c.grasped),
            ee_tolerance: finite(r.ee_tolerance),
            simulated_time: finite(r.simulated_time),
            error: None,
            full_model: None,
        }
    }

    /// A sample the verifier refused.
    pub fn error_of(sample: &Sample, message: String) -> Self {
        let mut r = Self::error(sample.index, 0, message);
        r.seed = sample.seed;
        r.drawn = sample.drawn.clone();
        r
    }

    /// A sample that could not even be drawn.
    pub fn error(index: usize, campaign_seed: u64, message: String) -> Self {
        Self {
            index,
            seed: sample_seed(campaign_seed, index),
            drawn: BTreeMap::new(),
            verdict: SampleVerdict::Error,
            violations: Vec::new(),
            margins: SampleMargins::default(),
            grasped: None,
            ee_tolerance: None,
            simulated_time: None,
            error: Some(message),
            full_model: None,
        }
    }

    /// The violation kinds of the sample, each once, in kind order.
    pub fn kinds(&self) -> Vec<ViolationKind> {
        let mut k: Vec<ViolationKind> = self.violations.iter().map(|v| v.kind).collect();
        k.sort();
        k.dedup();
        k
    }
}

/// What a campaign is: shards merge only when these agree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignHeader {
    /// Scene name and the SHA-256 of its file (as recorded in the plan).
    pub scene: String,
    pub scene_sha256: Option<String>,
    /// The planned scene's plan: name, and SHA-256 of its content
    /// ([`super::plan_sha256`], independent of where it was written).
    pub plan_name: String,
    pub plan_sha256: String,
    /// Where each sample starts.
    pub from: CampaignStart,
    /// The terminal capture asked for.
    pub capture_mode: CaptureMode,
    /// Campaign seed and number of samples N (indices 0..N).
    pub seed: u64,
    pub n_samples: usize,
    pub spec: CampaignSpec,
    /// The verifier settings: the full model's (the samples' own differ by
    /// `model`'s cells when it is reduced).
    pub settings: VerifySettings,
    /// The flexible model the samples ran ([`super::fidelity`]; files from
    /// before the reduced model: `full`).
    #[serde(default)]
    pub model: CampaignModel,
}

/// The worst value of a margin over the samples, and the sample that produced it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorstSample {
    pub value: f64,
    pub index: usize,
    pub seed: u64,
    pub verdict: SampleVerdict,
}

/// `campaign.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSummary {
    pub schema_version: u32,
    pub generator: String,
    pub campaign: CampaignHeader,
    /// `null` for a whole campaign (a single run or a merge).
    pub shard: Option<Shard>,
    /// Samples in this file, and how they went.
    pub evaluated: usize,
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    /// passed / evaluated (`null` if nothing was evaluated).
    pub pass_rate: Option<f64>,
    /// 95 % Wilson score interval of the pass rate ([`wilson_interval`]).
    pub pass_rate_ci95: [f64; 2],
    /// Failing samples by violation kind (a sample counts once per kind).
    pub failures_by_kind: BTreeMap<ViolationKind, usize>,
    /// Samples whose terminal capture grasped (`null`: no capture ran).
    pub grasped: Option<usize>,
    /// Worst value of each margin of [`METRICS`] and its sample (ties: the
    /// lowest index).
    pub worst: BTreeMap<String, WorstSample>,
    /// Every sample, by index.
    pub samples: Vec<SampleRecord>,
    /// The reduced model against the full one on the validated samples
    /// (absent when the samples ran the full model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_validation: Option<ModelValidation>,
    /// SHA-256 of this file's JSON without this key ([`CampaignSummary::content_hash`]):
    /// `popup campaign merge` refuses a shard whose content does not hash to it
    /// (an edited shard index or verdict). Absent in older files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub content_sha256: Option<String>,
}

impl CampaignSummary {
    /// The summary of `samples` (sorted here by index).
    pub fn build(
        campaign: CampaignHeader,
        shard: Option<Shard>,
        mut samples: Vec<SampleRecord>,
    ) -> Self {
        samples.sort_by_key(|s| s.index);
        let count = |v: SampleVerdict| samples.iter().filter(|s| s.verdict == v).count();
        let (passed, failed, errors) = (
            count(SampleVerdict::Pass),
            count(SampleVerdict::Fail),
            count(SampleVerdict::Error),
        );
        let n = samples.len();
        let mut failures_by_kind = BTreeMap::new();
        for s in samples.iter().filter(|s| s.verdict == SampleVerdict::Fail) {
            for k in s.kinds() {
                *failures_by_kind.entry(k).or_insert(0) += 1;
            }
        }
        let with_capture: Vec<bool> = samples.iter().filter_map(|s| s.grasped).collect();
        let grasped =
            (!with_capture.is_empty()).then(|| with_capture.iter().filter(|g| **g).count());
        let mut worst = BTreeMap::new();
        for (name, get, dir) in METRICS {
            let mut best: Option<(f64, &SampleRecord)> = None;
            for s in &samples {
                if let Some(v) = get(&s.margins) {
                    let better = match (best, dir) {
                        (None, _) => true,
                        (Some((b, _)), Worse::Higher) => v > b,
                        (Some((b, _)), Worse::Lower) => v < b,
                    };
                    if better {
                        best = Some((v, s));
                    }
                }
            }
            if let Some((value, s)) = best {
                worst.insert(
                    name.to_string(),
                    WorstSample {
                        value,
                        index: s.index,
                        seed: s.seed,
                        verdict: s.verdict,
                    },
                );
            }
        }
        let mut summary = Self {
            schema_version: CAMPAIGN_SCHEMA_VERSION,
            generator: format!("popup-verifier {}", env!("CARGO_PKG_VERSION")),
            campaign,
            shard,
            evaluated: n,
            passed,
            failed,
            errors,
            pass_rate: (n > 0).then(|| passed as f64 / n as f64),
            pass_rate_ci95: wilson_interval(passed, n, Z95),
            failures_by_kind,
            grasped,
            worst,
            model_validation: validation(&samples),
            samples,
            content_sha256: None,
        };
        summary.content_sha256 = Some(summary.content_hash());
        summary
    }

    /// SHA-256 (lower-case hex) of [`CampaignSummary::to_json`] with
    /// `content_sha256` left out: covers the header, the shard, the counts
    /// and every record.
    pub fn content_hash(&self) -> String {
        let mut unstamped = self.clone();
        unstamped.content_sha256 = None;
        popup_model::planfile::hash::sha256_hex(unstamped.to_json().as_bytes())
    }

    /// The file's bytes (pretty JSON and a final newline).
    ///
    /// Infallible: every map of a summary is keyed by strings and serde_json
    /// writes non-finite numbers as `null`, so serialisation has no error
    /// case (tested with non-finite values below); the `expect` names the
    /// invariant should a field ever break it.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self)
            .expect("a CampaignSummary serialises: string-keyed maps, numbers only");
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_hand_computed_values() {
        // k = 8, n = 10, z = 1.959964: p̂ = 0.8, z² = 3.841459, z²/n = 0.3841459,
        // centre = (0.8 + 0.1920730)/1.3841459 = 0.7167402,
        // half = 1.959964 · √(0.016 + 0.0096036)/1.3841459 = 0.2265777
        // → [0.4901625, 0.9433179].
        let [lo, hi] = wilson_interval(8, 10, Z95);
        assert!((lo - 0.490_162_5).abs() < 2e-7, "{lo}");
        assert!((hi - 0.943_317_9).abs() < 2e-7, "{hi}");
        // All pass, n = 1000: [1 − z²/(n + z²), 1] = [0.996173, 1].
        let [lo, hi] = wilson_interval(1000, 1000, Z95);
        assert!((lo - 1000.0 / (1000.0 + Z95 * Z95)).abs() < 1e-12, "{lo}");
        assert_eq!(hi, 1.0);
        assert!((lo - 0.996_173).abs() < 1e-6);
        // None pass: [0, z²/(n + z²)].
        let [lo, hi] = wilson_interval(0, 10, Z95);
        assert_eq!(lo, 0.0);
        assert!((hi - Z95 * Z95 / (10.0 + Z95 * Z95)).abs() < 1e-12);
        assert_eq!(wilson_interval(0, 0, Z95), [0.0, 1.0]);
    }

    fn header() -> CampaignHeader {
        CampaignHeader {
            scene: "s".into(),
            scene_sha256: None,
            plan_name: "p".into(),
            plan_sha256: "00".into(),
            from: CampaignStart::Handover,
            capture_mode: CaptureMode::VisualServo,
            seed: 1,
            n_samples: 3,
            spec: CampaignSpec::default(),
            settings: VerifySettings::default(),
            model: CampaignModel::default(),
        }
    }

    fn record(index: usize, ratio: f64, clearance: f64, fail: bool) -> SampleRecord {
        let mut r = SampleRecord::error(index, 1, String::new());
        r.error = None;
        r.verdict = if fail {
            SampleVerdict::Fail
        } else {
            SampleVerdict::Pass
        };
        if fail {
            for kind in [
                ViolationKind::Wrinkling,
                ViolationKind::Wrinkling,
                ViolationKind::EeError,
            ] {
                r.violations.push(ViolationBrief {
                    kind,
                    at: "link1".into(),
                    t_worst: Some(1.0),
                    value: Some(f64::NAN).and_then(finite),
                    limit: Some(1.0),
                });
            }
        }
        r.margins.max_moment_ratio = Some(ratio);
        r.margins.min_clearance = Some(clearance);
        r
    }

    /// The invariant `to_json` relies on: non-finite numbers anywhere in a
    /// summary serialise (as null), nothing makes serde_json fail.
    #[test]
    fn to_json_has_no_error_case_even_with_non_finite_values() {
        let mut r = record(0, f64::NAN, f64::INFINITY, true);
        r.margins.max_moment_ratio = Some(f64::NEG_INFINITY);
        let s = CampaignSummary::build(header(), None, vec![r]);
        assert!(serde_json::to_string_pretty(&s).is_ok());
        assert!(s.to_json().ends_with("}\n"));
    }

    #[test]
    fn summary_counts_ranks_and_round_trips() {
        let s = CampaignSummary::build(
            header(),
            None,
            vec![
                record(2, 0.5, 0.3, false),
                record(0, 1.2, 0.1, true),
                record(1, 1.2, 0.05, false),
            ],
        );
        assert_eq!(
            s.samples.iter().map(|r| r.index).collect::<Vec<_>>(),
            [0, 1, 2]
        );
        assert_eq!((s.evaluated, s.passed, s.failed, s.errors), (3, 2, 1, 0));
        assert_eq!(s.pass_rate, Some(2.0 / 3.0));
        assert_eq!(s.failures_by_kind[&ViolationKind::Wrinkling], 1);
        assert_eq!(s.failures_by_kind[&ViolationKind::EeError], 1);
        // Tie on the ratio: the lower index wins; clearance: the smallest.
        assert_eq!(s.worst["max_moment_ratio"].index, 0);
        assert_eq!(s.worst["min_clearance"].index, 1);
        assert_eq!(s.worst["min_clearance"].value, 0.05);
        assert!(!s.worst.contains_key("max_ee_error"));
        let text = s.to_json();
        let back: CampaignSummary = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.to_json(), text);
    }
}
