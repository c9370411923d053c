//! Shards: `--shard i/n` runs the deterministic slice of a campaign with
//! sample indices k ≡ i − 1 (mod n), i.e. i − 1, i − 1 + n, i − 1 + 2n, …
//! (**i is 1-based**, 1 ≤ i ≤ n: Slurm's `$SLURM_ARRAY_TASK_ID` with
//! `--array=1-n`; a Kubernetes indexed job passes
//! `$((JOB_COMPLETION_INDEX + 1))`). Round robin keeps the shards balanced.
//! [`merge`] rebuilds the whole campaign's summary from the shards' records:
//! byte-identical to a single run.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::error::CampaignError;
use super::sample::sample_seed;
use super::summary::{CampaignSummary, SampleRecord, SampleVerdict};

/// Shard `index` of `count` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// Parses `i/n` (1 ≤ i ≤ n).
    pub fn parse(text: &str) -> Result<Self, CampaignError> {
        let bad = |expected| CampaignError::Shard {
            value: text.to_string(),
            expected,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("`i/n`, e.g. `2/8`"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("`i/n` with integers i and n"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("`i/n` with integers i and n"))?;
        if n == 0 {
            return Err(bad("n >= 1"));
        }
        if i == 0 || i > n {
            return Err(bad("1 <= i <= n (shards are numbered from 1)"));
        }
        Ok(Self { index: i, count: n })
    }

    /// The sample indices of this shard among `0..n_samples`, ascending.
    pub fn indices(&self, n_samples: usize) -> Vec<usize> {
        (self.index - 1..n_samples).step_by(self.count).collect()
    }
}

/// Compact list of indices: `3, 5-9, 12` (at most 20 items, then `…`).
pub fn index_list(ix: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < ix.len() {
        let mut j = i;
        while j + 1 < ix.len() && ix[j + 1] == ix[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}-{}", ix[i], ix[j])
        } else {
            ix[i].to_string()
        });
        i = j + 1;
    }
    if parts.len() > 20 {
        let more = parts.len() - 20;
        parts.truncate(20);
        parts.push(format!("… ({more} more ranges)"));
    }
    parts.join(", ")
}

/// Whether a record's verdict agrees with the rest of it: `pass` without
/// violations, `fail` with some, `error` with the verifier's message and none.
pub fn record_consistency(r: &SampleRecord) -> Result<(), String> {
    let n = r.violations.len();
    match r.verdict {
        SampleVerdict::Pass if n > 0 => Err(format!(
            "verdict `pass` with {n} violation(s): a sample passes exactly when it has none"
        )),
        SampleVerdict::Fail if n == 0 => {
            Err("verdict `fail` without violations: a sample fails exactly when it has some".into())
        }
        SampleVerdict::Error if r.error.is_none() => {
            Err("verdict `error` without the verifier's error message".into())
        }
        SampleVerdict::Pass | SampleVerdict::Fail if r.error.is_some() => Err(format!(
            "verdict `{}` with a verifier error (expected `error`)",
            if r.verdict == SampleVerdict::Pass {
                "pass"
            } else {
                "fail"
            }
        )),
        _ => Ok(()),
    }
}

/// The integrity of one shard file: its content hash (if it has one: older
/// files do not), its `shard` against its records' indices, and every
/// record's verdict against its violations.
pub fn check_shard(file: &Path, s: &CampaignSummary) -> Result<(), CampaignError> {
    if let Some(recorded) = &s.content_sha256 {
        let found = s.content_hash();
        if &found != recorded {
            return Err(CampaignError::MergeEdited {
                file: file.to_path_buf(),
                recorded: recorded.clone(),
                found,
            });
        }
    }
    if let Some(sh) = s.shard {
        let bad = |message: String| CampaignError::MergeShard {
            file: file.to_path_buf(),
            shard: format!("{{ index = {}, count = {} }}", sh.index, sh.count),
            message,
        };
        if sh.count == 0 || sh.index == 0 || sh.index > sh.count {
            return Err(bad("expected 1 <= index <= count".into()));
        }
        if let Some(r) = s
            .samples
            .iter()
            .find(|r| r.index % sh.count != sh.index - 1)
        {
            return Err(bad(format!(
                "sample {} is not of this shard (shard {sh} holds the indices i with i mod {} = {})",
                r.index,
                sh.count,
                sh.index - 1
            )));
        }
    }
    for r in &s.samples {
        record_consistency(r).map_err(|message| CampaignError::MergeRecord {
            file: file.to_path_buf(),
            index: r.index,
            message,
        })?;
    }
    Ok(())
}

/// Merges shard summaries (each with the file it came from): each must pass
/// [`check_shard`], they must be of the same campaign
/// ([`super::summary::CampaignHeader`], schema and generator) and together
/// cover every index 0..N exactly once.
pub fn merge(shards: Vec<(PathBuf, CampaignSummary)>) -> Result<CampaignSummary, CampaignError> {
    let Some((first_file, first)) = shards.first() else {
        return Err(CampaignError::MergeEmpty);
    };
    for (file, s) in &shards {
        check_shard(file, s)?;
    }
    let (first_file, header) = (first_file.clone(), first.campaign.clone());
    let header_json = serde_json::to_value(&header).unwrap_or_default();
    for (file, s) in &shards {
        let mismatch = |field: String| CampaignError::MergeMismatch {
            file: file.clone(),
            first: first_file.clone(),
            field,
        };
        if s.schema_version != first.schema_version {
            return Err(mismatch("schema_version".into()));
        }
        if s.generator != first.generator {
            return Err(mismatch("generator".into()));
        }
        if s.campaign != header {
            let this = serde_json::to_value(&s.campaign).unwrap_or_default();
            let field = match (&this, &header_json) {
                (serde_json::Value::Object(a), serde_json::Value::Object(b)) => a
                    .iter()
                    .find(|(k, v)| b.get(*k) != Some(*v))
                    .map_or("campaign".to_string(), |(k, _)| format!("campaign.{k}")),
                _ => "campaign".into(),
            };
            return Err(mismatch(field));
        }
    }
    let n = header.n_samples;
    let mut seen: BTreeMap<usize, usize> = BTreeMap::new();
    let mut records: Vec<SampleRecord> = Vec::with_capacity(n);
    let mut out_of_range = Vec::new();
    for (file, s) in shards {
        for r in s.samples {
            if r.index >= n {
                out_of_range.push(r.index);
                continue;
            }
            if r.seed != sample_seed(header.seed, r.index) {
                return Err(CampaignError::MergeRecord {
                    file,
                    index: r.index,
                    message: format!(
                        "seed {} is not the campaign's seed for this index ({})",
                        r.seed,
                        sample_seed(header.seed, r.index)
                    ),
                });
            }
            *seen.entry(r.index).or_insert(0) += 1;
            records.push(r);
        }
    }
    let missing: Vec<usize> = (0..n).filter(|i| !seen.contains_key(i)).collect();
    let duplicate: Vec<usize> = seen
        .iter()
        .filter(|(_, c)| **c > 1)
        .map(|(i, _)| *i)
        .collect();
    if !missing.is_empty() || !duplicate.is_empty() || !out_of_range.is_empty() {
        let mut problem = Vec::new();
        if !missing.is_empty() {
            problem.push(format!(
                "missing {} sample(s): {}",
                missing.len(),
                index_list(&missing)
            ));
        }
        if !duplicate.is_empty() {
            problem.push(format!(
                "duplicate sample(s): {} (a shard given twice?)",
                index_list(&duplicate)
            ));
        }
        if !out_of_range.is_empty() {
            out_of_range.sort_unstable();
            problem.push(format!("index(es) beyond N: {}", index_list(&out_of_range)));
        }
        return Err(CampaignError::MergeCoverage {
            n,
            problem: problem.join("; "),
        });
    }
    Ok(CampaignSummary::build(header, None, records))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        assert_eq!(Shard::parse("2/8").unwrap(), Shard { index: 2, count: 8 });
        for bad in ["0/3", "4/3", "1/0", "a/3", "3", "1/-2", ""] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.contains(&format!("`{bad}`")), "{e}");
        }
    }

    #[test]
    fn shards_cover_every_index_exactly_once() {
        for n_samples in [0, 1, 7, 10, 11] {
            for count in 1..=4 {
                let mut all: Vec<usize> = (1..=count)
                    .flat_map(|i| Shard { index: i, count }.indices(n_samples))
                    .collect();
                all.sort_unstable();
                assert_eq!(all, (0..n_samples).collect::<Vec<_>>());
            }
        }
        assert_eq!(Shard { index: 2, count: 3 }.indices(10), [1, 4, 7]);
        // More shards than samples: the last ones are empty.
        assert!(Shard { index: 5, count: 5 }.indices(3).is_empty());
    }

    fn summary(seed: u64, shard: Option<Shard>, indices: &[usize]) -> CampaignSummary {
        use crate::campaign::summary::CampaignHeader;
        let header = CampaignHeader {
            scene: "s".into(),
            scene_sha256: None,
            plan_name: "p".into(),
            plan_sha256: "00".into(),
            from: crate::campaign::CampaignStart::Handover,
            capture_mode: crate::capture::CaptureMode::VisualServo,
            seed,
            n_samples: 6,
            spec: Default::default(),
            settings: Default::default(),
            model: Default::default(),
        };
        let records = indices
            .iter()
            .map(|&i| {
                let mut r = SampleRecord::error(i, seed, String::new());
                r.error = None;
                r.verdict = if i % 2 == 0 {
                    SampleVerdict::Pass
                } else {
                    r.violations.push(crate::campaign::summary::ViolationBrief {
                        kind: crate::report::ViolationKind::Wrinkling,
                        at: "link1".into(),
                        t_worst: Some(1.0),
                        value: Some(1.2),
                        limit: Some(1.0),
                    });
                    SampleVerdict::Fail
                };
                // A value that needs all 17 digits to round-trip.
                r.margins.max_moment_ratio = Some(0.1 + i as f64 / 3.0);
                r.drawn
                    .insert("pressure_scale".into(), 1.0 / (3.0 + i as f64));
                r
            })
            .collect();
        CampaignSummary::build(header, shard, records)
    }

    fn reparse(s: &CampaignSummary) -> CampaignSummary {
        serde_json::from_str(&s.to_json()).unwrap()
    }

    #[test]
    fn merged_shards_give_the_single_run_bytes() {
        let whole = summary(3, None, &[0, 1, 2, 3, 4, 5]);
        let parts: Vec<(PathBuf, CampaignSummary)> = (1..=3)
            .map(|i| {
                let sh = Shard { index: i, count: 3 };
                let s = summary(3, Some(sh), &sh.indices(6));
                (PathBuf::from(format!("s{i}")), reparse(&s))
            })
            .collect();
        let merged = merge(parts.clone()).unwrap();
        assert_eq!(merged.to_json(), whole.to_json());
        // A missing shard is named by its indices.
        let e = merge(vec![parts[0].clone(), parts[2].clone()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing 2 sample(s): 1, 4"), "{e}");
        // A shard of another campaign is refused, naming the field.
        let other = summary(4, Some(Shard { index: 2, count: 3 }), &[1, 4]);
        let e = merge(vec![
            parts[0].clone(),
            ("o".into(), other),
            parts[2].clone(),
        ])
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("o: `campaign.seed` differs from s1's"), "{e}");
        // An edited record (seed not of its index) is refused: by the
        // content hash, and with the hash recomputed, by the seed check.
        let mut bad = parts.clone();
        bad[1].1.samples[0].seed ^= 1;
        let e = merge(bad.clone()).unwrap_err().to_string();
        assert!(e.starts_with("s2: the shard was edited"), "{e}");
        bad[1].1.content_sha256 = Some(bad[1].1.content_hash());
        let e = merge(bad).unwrap_err().to_string();
        assert!(e.contains("sample 1") && e.contains("seed"), "{e}");
    }

    /// Issue 13: a shard whose `shard.index` was edited, or a sample verdict
    /// edited from pass to fail, merged without complaint.
    #[test]
    fn merge_refuses_an_edited_shard_index_or_verdict() {
        let parts: Vec<(PathBuf, CampaignSummary)> = (1..=3)
            .map(|i| {
                let sh = Shard { index: i, count: 3 };
                (
                    PathBuf::from(format!("s{i}")),
                    reparse(&summary(3, Some(sh), &sh.indices(6))),
                )
            })
            .collect();
        assert!(parts.iter().all(|(_, s)| s.content_sha256.is_some()));
        merge(parts.clone()).unwrap();

        // shard.index 2 -> 1: the hash no longer matches, naming the file.
        let mut bad = parts.clone();
        bad[1].1.shard = Some(Shard { index: 1, count: 3 });
        let e = merge(bad.clone()).unwrap_err().to_string();
        assert!(
            e.starts_with("s2: the shard was edited after it was written"),
            "{e}"
        );
        // ... and with the hash recomputed, its records are not of shard 1/3.
        bad[1].1.content_sha256 = Some(bad[1].1.content_hash());
        let e = merge(bad).unwrap_err().to_string();
        assert!(
            e.starts_with("s2: `shard`") && e.contains("sample 1 is not of this shard"),
            "{e}"
        );

        // Sample 0 (a pass) edited to fail.
        let mut bad = parts.clone();
        assert_eq!(bad[0].1.samples[0].verdict, SampleVerdict::Pass);
        bad[0].1.samples[0].verdict = SampleVerdict::Fail;
        let e = merge(bad.clone()).unwrap_err().to_string();
        assert!(e.starts_with("s1: the shard was edited"), "{e}");
        // ... with the hash recomputed: the verdict disagrees with its violations.
        bad[0].1.content_sha256 = Some(bad[0].1.content_hash());
        let e = merge(bad.clone()).unwrap_err().to_string();
        assert!(
            e.starts_with("s1: sample 0: verdict `fail` without violations"),
            "{e}"
        );
        // ... and without a hash at all (an older file): the same.
        bad[0].1.content_sha256 = None;
        let e = merge(bad).unwrap_err().to_string();
        assert!(e.starts_with("s1: sample 0: verdict `fail`"), "{e}");

        // A fail edited to pass (its violations kept).
        let mut bad = parts;
        bad[1].1.samples[0].verdict = SampleVerdict::Pass;
        bad[1].1.content_sha256 = None;
        let e = merge(bad).unwrap_err().to_string();
        assert!(
            e.starts_with("s2: sample 1: verdict `pass` with 1 violation(s)"),
            "{e}"
        );
    }

    #[test]
    fn index_lists_compress_ranges() {
        assert_eq!(index_list(&[1, 2, 3, 5, 7, 8]), "1-3, 5, 7-8");
        assert_eq!(index_list(&[]), "");
    }
}
