//! SHA-256 of a plan's input files, and the relative paths stored with them.

use sha2::{Digest, Sha256};
use std::path::{Component, Path, PathBuf};

use super::{HashedFile, PlanFile};

/// SHA-256 of `bytes` as lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// `p` with `.` dropped and each `..` cancelling the component before it
/// (lexically, no symlink resolution; a leading `..` of a relative path stays).
/// A plan's inputs are recorded lexically ([`relative_path`]) and resolved so
/// ([`super::PlanFile::resolve`]): a plan meant for a folder that does not
/// exist yet still finds them.
pub fn lexical(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::ParentDir => {
                let last = out.components().next_back();
                match last {
                    Some(Component::Normal(_)) => {
                        out.pop();
                    }
                    Some(Component::RootDir) | Some(Component::Prefix(_)) => {}
                    _ => out.push(".."),
                }
            }
            Component::CurDir => {}
            other => out.push(other.as_os_str()),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

/// `target` relative to directory `base` (both made absolute against the
/// current directory first), with forward slashes.
pub fn relative_path(base: &Path, target: &Path) -> String {
    let abs = |p: &Path| -> PathBuf {
        let p = if p.is_absolute() {
            p.to_path_buf()
        } else {
            std::env::current_dir().unwrap_or_default().join(p)
        };
        // Lexical normalisation (no symlink resolution).
        let mut out = PathBuf::new();
        for c in p.components() {
            match c {
                Component::ParentDir => {
                    out.pop();
                }
                Component::CurDir => {}
                other => out.push(other.as_os_str()),
            }
        }
        out
    };
    let (b, t) = (abs(base), abs(target));
    let bc: Vec<_> = b.components().collect();
    let tc: Vec<_> = t.components().collect();
    let common = bc.iter().zip(&tc).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = Vec::new();
    for _ in common..bc.len() {
        parts.push("..".into());
    }
    for c in &tc[common..] {
        parts.push(c.as_os_str().to_string_lossy().into_owned());
    }
    parts.join("/")
}

/// Hash `file` and record its path relative to the directory `plan_dir`.
pub fn hashed_file(plan_dir: &Path, file: &Path) -> std::io::Result<HashedFile> {
    let bytes = std::fs::read(file)?;
    Ok(HashedFile {
        path: relative_path(plan_dir, file),
        sha256: sha256_hex(&bytes),
    })
}

/// An input whose file changed (or vanished) since the plan was made.
#[derive(Debug, Clone, PartialEq)]
pub struct HashMismatch {
    pub path: PathBuf,
    pub expected: String,
    /// `None` if the file cannot be read.
    pub found: Option<String>,
}

/// Check every recorded input of the plan at `plan_file` against the files now.
pub fn check_inputs(plan_file: &Path, plan: &PlanFile) -> Vec<HashMismatch> {
    let i = &plan.inputs;
    [
        Some(&i.urdf),
        i.sidecar.as_ref(),
        i.scene.as_ref(),
        i.path.as_ref(),
    ]
    .into_iter()
    .flatten()
    .filter_map(|h| {
        let path = PlanFile::resolve(plan_file, h);
        let found = std::fs::read(&path).ok().map(|b| sha256_hex(&b));
        (found.as_deref() != Some(h.sha256.as_str())).then(|| HashMismatch {
            path,
            expected: h.sha256.clone(),
            found,
        })
    })
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_of_abc_is_the_standard_vector() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    /// Regression: a plan meant for a folder that does not exist yet (a
    /// campaign's staged plan, a Python plan not saved) resolved its inputs
    /// through that folder's `..` and found nothing.
    #[test]
    fn inputs_resolve_lexically_through_missing_folders() {
        assert_eq!(
            lexical(Path::new("/tmp/missing/plan/../../../work/u.urdf")),
            PathBuf::from("/work/u.urdf")
        );
        assert_eq!(
            lexical(Path::new("out/x/../../scenes/s.toml")),
            PathBuf::from("scenes/s.toml")
        );
        assert_eq!(
            lexical(Path::new("../../a/./b")),
            PathBuf::from("../../a/b")
        );
        assert_eq!(lexical(Path::new("/../a")), PathBuf::from("/a"));
        assert_eq!(lexical(Path::new("a/..")), PathBuf::from("."));
    }

    #[test]
    fn relative_paths() {
        assert_eq!(
            relative_path(Path::new("/a/outputs/x"), Path::new("/a/scenes/s.toml")),
            "../../scenes/s.toml"
        );
        assert_eq!(relative_path(Path::new("/a"), Path::new("/a/b/c")), "b/c");
        assert_eq!(
            relative_path(Path::new("/a/./b/../c"), Path::new("/a/c/d")),
            "d"
        );
    }
}
