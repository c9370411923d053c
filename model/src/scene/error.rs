//! Errors of the scene loader: every one names the file, the key path and what was expected.

use std::fmt;
use std::path::PathBuf;

/// One invalid value found while validating a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    /// Key path in the TOML file, e.g. `limits.ee.v0` or `body[2].shape.radius`.
    pub key: String,
    /// The offending value as written (or a short description of it).
    pub found: String,
    /// The allowed range or form, e.g. `a finite number > 0 (m/s)`.
    pub expected: String,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "key `{}` = {}: expected {}",
            self.key, self.found, self.expected
        )
    }
}

/// Newline-separated list of issues (for the `Invalid` error message).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Issues(pub Vec<Issue>);

impl fmt::Display for Issues {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, issue) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "  {issue}")?;
        }
        Ok(())
    }
}

/// Why a scene file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read scene file: {source}")]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML, or does not match the scene schema (unknown key,
    /// missing key, wrong type, unknown enum name).
    #[error("{file}:{line}:{column}: key `{key}`: {message}")]
    Parse {
        file: PathBuf,
        /// 1-based line of the error (0 when unknown).
        line: usize,
        /// 1-based column of the error (0 when unknown).
        column: usize,
        /// Best-effort key path at the error location.
        key: String,
        /// The parser's message (says what was expected).
        message: String,
    },
    /// The file parsed but one or more values are out of range.
    #[error("{file}: {count} invalid value(s):\n{issues}", count = issues.0.len())]
    Invalid { file: PathBuf, issues: Issues },
}

impl SceneError {
    /// The issues of an `Invalid` error (empty for the other kinds).
    pub fn issues(&self) -> &[Issue] {
        match self {
            SceneError::Invalid { issues, .. } => &issues.0,
            _ => &[],
        }
    }
}
