//! `[verification]`: the verifications `popup export` requires before it
//! exports a plan of this scene (the upload gate). The nominal run is always
//! required; a scene adds the defect sets the mission must survive.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use super::check::Checker;

/// The most defect sets a scene may require.
pub const MAX_REQUIRED_SETS: usize = 64;

/// `[verification]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Verification {
    /// Defect sets that must each have a PASS report of the plan, besides the
    /// nominal run: each a defect file, or files joined by `+` as
    /// `popup verify --defects` takes them, written relative to the scene file.
    #[serde(default)]
    pub required_defects: Vec<String>,
}

impl Verification {
    /// The required sets as files resolved against `base` (the scene's folder).
    pub fn sets(&self, base: &Path) -> Vec<Vec<PathBuf>> {
        self.required_defects
            .iter()
            .map(|s| s.split('+').map(|f| base.join(f)).collect())
            .collect()
    }

    /// Every set names existing files, none empty; `base` is the scene's folder.
    pub fn validate(&self, base: &Path, c: &mut Checker) {
        if self.required_defects.len() > MAX_REQUIRED_SETS {
            c.fail(
                "verification.required_defects",
                format!("{} sets", self.required_defects.len()),
                format!("at most {MAX_REQUIRED_SETS}"),
            );
            return;
        }
        for (i, spec) in self.required_defects.iter().enumerate() {
            let key = format!("verification.required_defects[{i}]");
            for (k, f) in spec.split('+').enumerate() {
                if f.trim().is_empty() {
                    c.fail(
                        &key,
                        format!("{spec:?} (file {} empty)", k + 1),
                        "a defect file, or files joined by `+`",
                    );
                } else if !base.join(f).is_file() {
                    c.fail(
                        &key,
                        format!("{f:?}"),
                        format!(
                            "a defect file (written relative to the scene file; {} does not exist)",
                            base.join(f).display()
                        ),
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_resolve_against_the_scene_folder_and_missing_files_are_named() {
        let v = Verification {
            required_defects: vec!["a.toml+b/c.toml".into(), "".into()],
        };
        let sets = v.sets(Path::new("/s"));
        assert_eq!(
            sets[0],
            [PathBuf::from("/s/a.toml"), PathBuf::from("/s/b/c.toml")]
        );
        let mut c = Checker::new();
        v.validate(Path::new("/nonexistent-dir"), &mut c);
        let text: Vec<String> = c.issues().iter().map(|i| i.to_string()).collect();
        assert_eq!(text.len(), 3, "{text:?}");
        assert!(text[0].contains("required_defects[0]") && text[0].contains("a.toml"));
        assert!(text[2].contains("required_defects[1]") && text[2].contains("empty"));
    }
}
