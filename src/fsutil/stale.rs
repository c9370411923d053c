//! Names of temporary siblings, and the cleaning of those a killed run left.
//!
//! A file or folder `NAME` is first written as `.NAME.tmp-PID-N` beside it;
//! a folder being replaced is moved aside as `.NAME.old-PID-N` for the
//! moment of the swap. A run killed in between (SIGKILL, power) leaves
//! them; the next run that writes `NAME` removes those whose process is no
//! longer alive, and puts back into `NAME` what an `.old` one still holds.

use std::ffi::OsStr;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// What a temporary sibling is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Being written, renamed to `NAME` when complete.
    Tmp,
    /// The previous `NAME`, moved aside during a swap.
    Old,
}

impl Kind {
    fn tag(self) -> &'static str {
        match self {
            Kind::Tmp => "tmp",
            Kind::Old => "old",
        }
    }
}

/// A fresh sibling name for `name`: `.NAME.tmp-PID-N` (unique in this process).
pub fn sibling(name: &OsStr, kind: Kind) -> String {
    format!(
        ".{}.{}-{}-{}",
        name.to_string_lossy(),
        kind.tag(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

/// The process id in a sibling name of `name` (`.NAME.tmp-PID` or
/// `.NAME.tmp-PID-N`, as older and newer popups wrote them), with its kind.
pub fn parse(entry: &str, name: &str) -> Option<(Kind, u32)> {
    let rest = entry
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix('.')?;
    let (kind, rest) = if let Some(r) = rest.strip_prefix("tmp-") {
        (Kind::Tmp, r)
    } else {
        (Kind::Old, rest.strip_prefix("old-")?)
    };
    let pid = rest.split('-').next()?;
    if rest.split('-').count() > 2 || !rest.split('-').all(|p| p.parse::<u64>().is_ok()) {
        return None;
    }
    Some((kind, pid.parse().ok()?))
}

/// Whether process `pid` is alive; `None` where this cannot be told
/// (no `/proc`), and then nothing is cleaned.
fn alive(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return None;
    }
    Some(pid == std::process::id() || proc.join(pid.to_string()).exists())
}

/// Remove the leftovers of dead runs that wrote `target` (a file or folder).
/// Best effort: a leftover that cannot be removed stays, and is not an error
/// of this run.
pub fn clean(target: &Path) {
    let (Some(dir), Some(name)) = (target.parent(), target.file_name()) else {
        return;
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let name = name.to_string_lossy();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name();
        let Some((kind, pid)) = parse(&file.to_string_lossy(), &name) else {
            continue;
        };
        if alive(pid) != Some(false) {
            continue;
        }
        let path = e.path();
        if kind == Kind::Old && path.is_dir() && target.is_dir() {
            restore(&path, target);
        }
        let _ = if path.is_dir() && !path.is_symlink() {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
    }
}

/// Move back into `target` the entries of the moved-aside `old` it lacks.
pub fn restore(old: &Path, target: &Path) {
    let Ok(entries) = std::fs::read_dir(old) else {
        return;
    };
    for e in entries.flatten() {
        let to = target.join(e.file_name());
        if std::fs::symlink_metadata(&to).is_err() {
            let _ = std::fs::rename(e.path(), to);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_old_and_new_sibling_names() {
        assert_eq!(
            parse(".plan.json.tmp-123", "plan.json"),
            Some((Kind::Tmp, 123))
        );
        assert_eq!(parse(".out.old-7-2", "out"), Some((Kind::Old, 7)));
        assert_eq!(parse(".plan.json.tmp-x", "plan.json"), None);
        assert_eq!(parse(".plan.json.tmp-1-2-3", "plan.json"), None);
        assert_eq!(parse(".other.tmp-1", "plan.json"), None);
        assert_eq!(parse("plan.json", "plan.json"), None);
        let s = sibling(OsStr::new("a.csv"), Kind::Tmp);
        assert_eq!(parse(&s, "a.csv"), Some((Kind::Tmp, std::process::id())));
    }

    #[test]
    fn cleans_the_leftovers_of_dead_processes_only() {
        let dir = std::env::temp_dir().join(format!("popup-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        // PID 2^22 + 1 is above Linux's pid_max: never alive.
        let dead = 4_194_305u32;
        let ours = std::process::id();
        std::fs::write(dir.join(format!(".x.csv.tmp-{dead}")), b"partial").unwrap();
        std::fs::write(dir.join(format!(".x.csv.tmp-{ours}-9")), b"in use").unwrap();
        std::fs::write(dir.join(".y.csv.tmp-1"), b"another file's").unwrap();
        clean(&dir.join("x.csv"));
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            vec![format!(".x.csv.tmp-{ours}-9"), ".y.csv.tmp-1".into()]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
