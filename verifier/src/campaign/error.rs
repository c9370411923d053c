//! Errors of a campaign (bad input: exit 2 in the CLI).

use std::path::PathBuf;

use thiserror::Error;

use crate::error::VerifyError;

/// What can stop a campaign, a shard or a merge.
#[derive(Debug, Error)]
pub enum CampaignError {
    /// A defects spec cannot be read or parsed.
    #[error("{}: {message}", file.display())]
    SpecParse { file: PathBuf, message: String },
    /// A defects spec value is invalid.
    #[error("{}: `{key}` = {value}: expected {expected}", file.display())]
    Spec {
        file: PathBuf,
        key: String,
        value: String,
        expected: String,
    },
    /// A drawn sample is not a valid defect file (should not happen: the
    /// spec's distributions are checked against the same ranges).
    #[error("sample {index} (seed {seed}): {source}")]
    Sample {
        index: usize,
        seed: u64,
        source: VerifyError,
    },
    /// Something to hash or write cannot be serialised.
    #[error("cannot serialise {what}: {message}")]
    Serialize { what: String, message: String },
    /// `--shard` is malformed.
    #[error("--shard `{value}`: expected {expected}")]
    Shard {
        value: String,
        expected: &'static str,
    },
    /// A campaign.json cannot be read or parsed.
    #[error("{}: {message}", file.display())]
    SummaryParse { file: PathBuf, message: String },
    /// Shards of different campaigns.
    #[error(
        "{}: `{field}` differs from {}'s; the shards are not of the same campaign",
        file.display(),
        first.display()
    )]
    MergeMismatch {
        file: PathBuf,
        first: PathBuf,
        field: String,
    },
    /// The shards do not cover every sample index exactly once.
    #[error("the shards do not cover samples 0..{n} exactly once: {problem}")]
    MergeCoverage { n: usize, problem: String },
    /// A sample record does not belong to the campaign (edited file).
    #[error("{}: sample {index}: {message}", file.display())]
    MergeRecord {
        file: PathBuf,
        index: usize,
        message: String,
    },
    /// A shard's content does not hash to its `content_sha256` (edited file).
    #[error(
        "{}: the shard was edited after it was written: `content_sha256` records {recorded}, the content hashes to {found}; re-run the shard",
        file.display()
    )]
    MergeEdited {
        file: PathBuf,
        recorded: String,
        found: String,
    },
    /// A shard's `shard` does not describe its records.
    #[error("{}: `shard` = {shard}: {message}", file.display())]
    MergeShard {
        file: PathBuf,
        shard: String,
        message: String,
    },
    /// Nothing to merge.
    #[error("nothing to merge: give at least one shard directory")]
    MergeEmpty,
    /// An output cannot be produced.
    #[error("{}: {message}", file.display())]
    Write { file: PathBuf, message: String },
    /// The verifier refused the campaign's inputs.
    #[error(transparent)]
    Verify(#[from] VerifyError),
}
