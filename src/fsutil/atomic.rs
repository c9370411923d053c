//! One output file, written so that a failed or killed run never leaves a
//! half-written file under its name, and that the kind of what is already
//! at the path is respected.
//!
//! | the path is | popup |
//! |---|---|
//! | `-` | writes to standard output ([`write_output`]) |
//! | absent, or a regular file | writes `.NAME.tmp-PID-N` beside it, then renames |
//! | a symlink to a regular file | does the same beside the file it points to (the link stays) |
//! | a device, FIFO or socket (`/dev/null`, a named pipe), or anything under `/dev` or `/proc` (`/dev/stdout` redirected to a file) | writes into it in place |
//! | a directory | refuses, naming it |

use super::stale::{self, Kind};
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where a write to `path` goes.
#[derive(Debug, PartialEq, Eq)]
pub enum Target {
    /// A regular file (existing or not): temporary sibling + rename.
    File(PathBuf),
    /// Something that is not a regular file: written in place.
    InPlace(PathBuf),
}

/// What `path` is, following symlinks; an error for a directory.
pub fn target(path: &Path) -> Result<Target> {
    let Ok(meta) = std::fs::metadata(path) else {
        // Absent (or a dangling link, which is replaced as a file).
        return Ok(Target::File(path.to_path_buf()));
    };
    if meta.is_dir() {
        bail!("{} is a directory, not a file to write", path.display());
    }
    // /dev/stdout is a link to /proc/self/fd/1: when standard output is a
    // redirected file, it is still that stream (appended to, not replaced).
    if !meta.is_file() || path.starts_with("/dev") || path.starts_with("/proc") {
        return Ok(Target::InPlace(path.to_path_buf()));
    }
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        let real = std::fs::canonicalize(path)
            .with_context(|| format!("cannot resolve the link {}", path.display()))?;
        return Ok(Target::File(real));
    }
    Ok(Target::File(path.to_path_buf()))
}

/// Check, before any work, that `path` can take an output file: not a
/// directory, and its folder creatable.
pub fn check_writable(path: &Path) -> Result<()> {
    if path == Path::new("-") {
        return Ok(());
    }
    target(path).map(|_| ())
}

/// Whether `path` is standard output (`-`) or not a regular file (a device,
/// a FIFO): then a command's own messages go to standard error.
pub fn is_stream(path: &Path) -> bool {
    path == Path::new("-") || matches!(target(path), Ok(Target::InPlace(_)))
}

/// Write `bytes` to `path`, or to standard output if `path` is `-`.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<()> {
    if path == Path::new("-") {
        return super::stdio::data(bytes).context("cannot write to standard output");
    }
    write_atomic(path, bytes)
}

/// Write `bytes` to `path` atomically (temporary sibling file + rename), or
/// in place where `path` is not a regular file (see the module's table).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let file = match target(path)? {
        Target::InPlace(p) => {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .open(&p)
                .with_context(|| format!("cannot open {}", p.display()))?;
            return f
                .write_all(bytes)
                .with_context(|| format!("cannot write {}", p.display()));
        }
        Target::File(f) => f,
    };
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create directory {}", dir.display()))?;
    let name = file
        .file_name()
        .with_context(|| format!("{} is not a file path", path.display()))?;
    stale::clean(&file);
    let tmp = dir.join(stale::sibling(name, Kind::Tmp));
    let result = (|| -> Result<()> {
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
        std::fs::rename(&tmp, &file)
            .with_context(|| format!("cannot move {} to {}", tmp.display(), file.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fsutil::scratch::{dir as scratch, names};

    #[test]
    fn writes_and_replaces_without_leftovers() {
        let dir = scratch("replace");
        let file = dir.join("out.txt");
        write_atomic(&file, b"first").unwrap();
        write_atomic(&file, b"second").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"second");
        assert_eq!(names(&dir), vec!["out.txt"], "temporary files left behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_symlink_to_a_file_stays_a_symlink() {
        let dir = scratch("link");
        std::fs::write(dir.join("real.json"), b"old").unwrap();
        std::os::unix::fs::symlink(dir.join("real.json"), dir.join("link.json")).unwrap();
        write_atomic(&dir.join("link.json"), b"new").unwrap();
        assert!(std::fs::symlink_metadata(dir.join("link.json"))
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(dir.join("real.json")).unwrap(), b"new");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_device_is_written_in_place_never_renamed_over() {
        // /dev/null stands for /dev/stdout, a FIFO, a tty: not a regular file.
        assert_eq!(
            target(Path::new("/dev/null")).unwrap(),
            Target::InPlace("/dev/null".into())
        );
        write_atomic(Path::new("/dev/null"), b"gone").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    }

    #[test]
    fn a_directory_is_refused_by_name() {
        let dir = scratch("dir");
        let e = write_atomic(&dir, b"x").unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_dead_runs_temporary_file_is_removed() {
        let dir = scratch("stale");
        std::fs::write(dir.join(".out.txt.tmp-4194305"), b"partial").unwrap();
        write_atomic(&dir.join("out.txt"), b"whole").unwrap();
        assert_eq!(names(&dir), vec!["out.txt"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
