//! A command's folder of outputs, committed as a whole.
//!
//! Files are written into a private staging folder `.DIR.tmp-PID-N` beside
//! `DIR`; [`OutputSet::commit`] then renames it to `DIR`. So a failed or
//! killed run leaves either the previous set or the new one under `DIR`,
//! never a mix or a part (a campaign folder with 13 of its 22 files and no
//! `campaign.json`). Dropping an uncommitted set removes its staging folder.
//!
//! | `DIR` before | commit |
//! |---|---|
//! | absent, or empty | one rename |
//! | a set popup wrote (it holds [`MARKER`]) | the old set is moved aside, the new one renamed in, and entries only the old one had (another run's nested set, e.g. `verify/` in a plan folder) are moved back |
//! | a folder of the user's (no marker) | each new entry is renamed in, one by one; nothing else there is touched |

use super::stale::{self, Kind};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The file that marks a folder as a set written by popup.
pub const MARKER: &str = ".popup-output";

/// A folder of outputs being written; see the module documentation.
#[derive(Debug)]
pub struct OutputSet {
    dir: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutputSet {
    /// Start a set for `dir`: refuses a `dir` that exists and is not a folder
    /// (before any work is done), removes dead runs' leftovers, creates the
    /// staging folder.
    pub fn begin(dir: &Path) -> Result<Self> {
        // `-o .` or `-o ..`: the folder by its real name.
        let named;
        let dir = if dir.file_name().is_none() {
            named = std::fs::canonicalize(dir)
                .with_context(|| format!("cannot resolve the output folder {}", dir.display()))?;
            named.as_path()
        } else {
            dir
        };
        if let Ok(m) = std::fs::metadata(dir) {
            if !m.is_dir() {
                bail!(
                    "{} exists and is not a directory: cannot write the output folder there",
                    dir.display()
                );
            }
        }
        let name = dir
            .file_name()
            .with_context(|| format!("{}: not a folder to write into", dir.display()))?;
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create directory {}", parent.display()))?;
        stale::clean(dir);
        let staging = parent.join(stale::sibling(name, Kind::Tmp));
        std::fs::create_dir(&staging)
            .with_context(|| format!("cannot create directory {}", staging.display()))?;
        std::fs::write(
            staging.join(MARKER),
            b"written by popup; replaced as a whole\n",
        )
        .with_context(|| format!("cannot write in {}", staging.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// The folder to write the set's files into (the staging folder).
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Move the complete set to its folder; returns that folder.
    pub fn commit(mut self) -> Result<PathBuf> {
        let dir = self.dir.clone();
        let fail =
            |what: &str, e: std::io::Error| anyhow::anyhow!("cannot {what} {}: {e}", dir.display());
        let empty = |d: &Path| std::fs::read_dir(d).map(|mut e| e.next().is_none());
        match empty(&dir) {
            Err(_) => std::fs::rename(&self.staging, &dir).map_err(|e| fail("write", e))?,
            Ok(true) => {
                // rename(2) replaces an empty directory.
                std::fs::rename(&self.staging, &dir).map_err(|e| fail("write", e))?
            }
            Ok(false) if dir.join(MARKER).is_file() => {
                let name = dir.file_name().unwrap_or_default();
                let old = self.staging.with_file_name(stale::sibling(name, Kind::Old));
                std::fs::rename(&dir, &old).map_err(|e| fail("move aside", e))?;
                if let Err(e) = std::fs::rename(&self.staging, &dir) {
                    let _ = std::fs::rename(&old, &dir);
                    return Err(fail("write", e));
                }
                stale::restore(&old, &dir);
                let _ = std::fs::remove_dir_all(&old);
            }
            Ok(false) => {
                for e in std::fs::read_dir(&self.staging).map_err(|e| fail("read", e))? {
                    let e = e.map_err(|e| fail("read", e))?;
                    if e.file_name() == MARKER {
                        continue;
                    }
                    let to = dir.join(e.file_name());
                    if to.is_dir() && !to.is_symlink() {
                        if !to.join(MARKER).is_file() {
                            bail!(
                                "{} is a folder popup did not write: not replaced by this run's {}",
                                to.display(),
                                e.file_name().to_string_lossy()
                            );
                        }
                        std::fs::remove_dir_all(&to)
                            .with_context(|| format!("cannot replace {}", to.display()))?;
                    }
                    std::fs::rename(e.path(), &to)
                        .with_context(|| format!("cannot write {}", to.display()))?;
                }
                let _ = std::fs::remove_dir_all(&self.staging);
            }
        }
        self.committed = true;
        Ok(dir)
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fsutil::scratch::{dir as scratch, names};

    #[test]
    fn nothing_appears_until_commit_and_nothing_stays_on_failure() {
        let root = scratch("fail");
        let out = root.join("out");
        {
            let set = OutputSet::begin(&out).unwrap();
            std::fs::write(set.path().join("a.json"), b"1").unwrap();
            assert!(!out.exists(), "visible before commit");
        } // dropped: the run failed
        assert!(names(&root).is_empty(), "{:?}", names(&root));
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_new_set_replaces_the_old_and_keeps_nested_sets() {
        let root = scratch("swap");
        let out = root.join("out");
        let set = OutputSet::begin(&out).unwrap();
        std::fs::write(set.path().join("a.json"), b"1").unwrap();
        std::fs::write(set.path().join("gone.svg"), b"1").unwrap();
        set.commit().unwrap();
        let nested = OutputSet::begin(&out.join("verify")).unwrap();
        std::fs::write(nested.path().join("report.json"), b"r").unwrap();
        nested.commit().unwrap();
        let set = OutputSet::begin(&out).unwrap();
        std::fs::write(set.path().join("a.json"), b"2").unwrap();
        set.commit().unwrap();
        assert_eq!(std::fs::read(out.join("a.json")).unwrap(), b"2");
        assert!(out.join("verify/report.json").is_file());
        assert_eq!(names(&root), vec!["out"]);
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_users_folder_gets_the_files_and_keeps_its_own() {
        let root = scratch("user");
        std::fs::write(root.join("notes.txt"), b"mine").unwrap();
        let set = OutputSet::begin(&root).unwrap();
        std::fs::write(set.path().join("plan.json"), b"p").unwrap();
        set.commit().unwrap();
        assert_eq!(std::fs::read(root.join("notes.txt")).unwrap(), b"mine");
        assert_eq!(std::fs::read(root.join("plan.json")).unwrap(), b"p");
        assert!(
            !root.join(MARKER).exists(),
            "a user's folder is not claimed"
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_file_where_the_folder_goes_is_refused_before_work() {
        let root = scratch("file");
        std::fs::write(root.join("out"), b"x").unwrap();
        let e = OutputSet::begin(&root.join("out")).unwrap_err().to_string();
        assert!(e.contains("not a directory"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
