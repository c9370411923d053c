//! What can stop an API call before it has an answer. A plan that cannot be
//! made is [`ApiError::Infeasible`] with the binding constraint, where it
//! binds and what would make it feasible; everything else is bad input
//! (a file, a key, an argument) or an error of the crate below, kept as its
//! source.

use std::path::PathBuf;
use thiserror::Error;

/// An error of a `popup_api` call.
#[derive(Debug, Error)]
pub enum ApiError {
    /// An argument is out of range (`key` as the Python keyword; the CLI shows
    /// it as `--key`).
    #[error("{key} {value}: expected {expected}")]
    Argument {
        key: &'static str,
        value: String,
        expected: String,
    },
    /// A result is not a finite number: the inputs are beyond the range the models cover.
    #[error("`{key}` is not a finite number: the inputs are out of the range the models cover (check the magnitudes of the inputs)")]
    NotFinite { key: String },
    /// A scene, robot, path or settings file cannot be used.
    #[error("{}: {message}", file.display())]
    Input { file: PathBuf, message: String },
    /// No trajectory satisfies the limits (or no plan that the flexible model accepts).
    #[error("{}: {reason}", input.display())]
    Infeasible { input: PathBuf, reason: String },
    /// The plan's input files changed since planning (refused unless forced).
    #[error("{}: input files changed since planning: {}; re-plan, or pass --force to verify anyway", plan.display(), changed.join(", "))]
    ChangedInputs { plan: PathBuf, changed: Vec<String> },
    /// A step of the planner failed (`context` says which and on what).
    #[error("{context}: {source}")]
    Planner {
        context: String,
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The verifier refused its input.
    #[error("{context}: {source}")]
    Verifier {
        context: String,
        #[source]
        source: Box<popup_verifier::error::VerifyError>,
    },
    /// A campaign cannot be set up.
    #[error("{context}: {source}")]
    Campaign {
        context: String,
        #[source]
        source: Box<popup_verifier::campaign::CampaignError>,
    },
    /// A file cannot be read or written.
    #[error("{}: {source}", file.display())]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl ApiError {
    /// A planner-side error in `context`.
    pub fn planner(
        context: impl Into<String>,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        ApiError::Planner {
            context: context.into(),
            source: Box::new(source),
        }
    }

    /// A verifier error in `context`.
    pub fn verifier(
        context: impl Into<String>,
        source: popup_verifier::error::VerifyError,
    ) -> Self {
        ApiError::Verifier {
            context: context.into(),
            source: Box::new(source),
        }
    }

    /// An out-of-range argument.
    pub fn argument(key: &'static str, value: impl ToString, expected: impl Into<String>) -> Self {
        ApiError::Argument {
            key,
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// The text of the error with its causes that it does not already show.
    pub fn full_text(&self) -> String {
        let mut line = String::new();
        let mut cause: Option<&dyn std::error::Error> = Some(self);
        while let Some(c) = cause {
            let text = c.to_string();
            if !line.contains(&text) {
                if !line.is_empty() {
                    line.push_str(": ");
                }
                line.push_str(&text);
            }
            cause = c.source();
        }
        line
    }
}
