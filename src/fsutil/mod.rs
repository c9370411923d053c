//! What popup writes, and how, so that output cannot hurt.
//!
//! | concept | file |
//! |---|---|
//! | one file, atomically, to a path of any kind (`-` is stdout) | [`atomic`] |
//! | a command's folder of outputs, committed as a whole | [`output_set`] |
//! | leftovers of killed runs (`.NAME.tmp-PID`), cleaned | [`stale`] |
//! | printing that ends quietly on a closed pipe | [`stdio`] |
//! | control characters of the input escaped in messages | [`escape`] |

pub mod atomic;
pub mod escape;
pub mod output_set;
pub mod stale;
#[macro_use]
pub mod stdio;

pub use atomic::{write_atomic, write_output};
pub use escape::escaped;
pub use output_set::OutputSet;

/// Scratch folders for the tests of this module.
#[cfg(test)]
pub(crate) mod scratch {
    use std::path::{Path, PathBuf};

    /// A fresh empty folder for one test.
    pub fn dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("popup-fsutil-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// The names in `dir`, sorted.
    pub fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}
