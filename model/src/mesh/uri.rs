//! Where a URDF mesh `filename` points.
//!
//! `package://PKG/REST` is resolved the way ROS tools do, in this order:
//! 1. each explicit package path (`--package-path`, scene
//!    `robot.package_paths`): the folder `PKG` itself, or a folder holding
//!    `PKG` (directly or up to three levels down, as ROS 1 crawls
//!    `ROS_PACKAGE_PATH`);
//! 2. each root of `ROS_PACKAGE_PATH` (ROS 1), likewise;
//! 3. each prefix of `AMENT_PREFIX_PATH` (ROS 2): `<prefix>/share/PKG`;
//! 4. the folders above the URDF: one whose `package.xml` names `PKG` (or
//!    that is called `PKG`) — a description package used where it lies.
//!
//! A folder is package `PKG` when it is named `PKG` (as ament's
//! `share/PKG`) or its `package.xml` says `<name>PKG</name>`.

use std::path::{Path, PathBuf};

use super::error::MeshError;

/// The places `package://` URIs are looked up in, before the environment's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PackagePaths {
    /// Explicit package paths, searched first.
    pub explicit: Vec<PathBuf>,
    /// `ROS_PACKAGE_PATH` roots.
    pub ros_package_path: Vec<PathBuf>,
    /// `AMENT_PREFIX_PATH` prefixes.
    pub ament_prefix_path: Vec<PathBuf>,
}

impl PackagePaths {
    /// `explicit` and the process environment's `ROS_PACKAGE_PATH` and
    /// `AMENT_PREFIX_PATH` (path lists in the platform's separator).
    pub fn from_env(explicit: &[PathBuf]) -> Self {
        let list = |var: &str| -> Vec<PathBuf> {
            std::env::var_os(var)
                .map(|v| {
                    std::env::split_paths(&v)
                        .filter(|p| !p.as_os_str().is_empty())
                        .collect()
                })
                .unwrap_or_default()
        };
        Self {
            explicit: explicit.to_vec(),
            ros_package_path: list("ROS_PACKAGE_PATH"),
            ament_prefix_path: list("AMENT_PREFIX_PATH"),
        }
    }
}

/// How deep below a ROS_PACKAGE_PATH root a package is looked for.
const CRAWL_DEPTH: usize = 3;

/// The file a URDF mesh `filename` names, for a URDF in `urdf_dir`.
pub fn resolve_mesh(
    filename: &str,
    urdf_dir: &Path,
    paths: &PackagePaths,
) -> Result<PathBuf, MeshError> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
        let mut searched = Vec::new();
        let found = find_package(package, urdf_dir, paths, &mut searched).ok_or_else(|| {
            MeshError::PackageNotFound {
                uri: filename.to_string(),
                package: package.to_string(),
                searched,
            }
        })?;
        return Ok(found.join(inner));
    }
    if let Some(p) = filename.strip_prefix("file://") {
        let p = Path::new(p);
        return Ok(if p.is_absolute() {
            p.to_path_buf()
        } else {
            urdf_dir.join(p)
        });
    }
    if filename.contains("://") {
        return Err(MeshError::Scheme {
            uri: filename.to_string(),
        });
    }
    Ok(urdf_dir.join(filename))
}

fn find_package(
    package: &str,
    urdf_dir: &Path,
    paths: &PackagePaths,
    searched: &mut Vec<PathBuf>,
) -> Option<PathBuf> {
    for root in paths.explicit.iter().chain(&paths.ros_package_path) {
        searched.push(root.clone());
        if is_package(root, package) {
            return Some(root.clone());
        }
        if let Some(p) = crawl(root, package, CRAWL_DEPTH) {
            return Some(p);
        }
    }
    for prefix in &paths.ament_prefix_path {
        let p = prefix.join("share").join(package);
        searched.push(p.clone());
        if p.is_dir() {
            return Some(p);
        }
    }
    let mut dir = Some(urdf_dir);
    while let Some(d) = dir {
        if is_package(d, package) {
            return Some(d.to_path_buf());
        }
        dir = d.parent();
    }
    searched.push(urdf_dir.join("(and the folders above)"));
    None
}

/// `dir` is package `name`: named so, or its package.xml says so.
fn is_package(dir: &Path, name: &str) -> bool {
    if !dir.is_dir() {
        return false;
    }
    dir.file_name().and_then(|n| n.to_str()) == Some(name)
        || std::fs::read_to_string(dir.join("package.xml"))
            .ok()
            .is_some_and(|xml| package_name(&xml) == Some(name))
}

/// The `<name>` of a package.xml.
fn package_name(xml: &str) -> Option<&str> {
    let start = xml.find("<name>")? + "<name>".len();
    let end = xml[start..].find("</name>")? + start;
    Some(xml[start..end].trim())
}

/// A folder below `root` (at most `depth` levels, sorted, so the first
/// match is the same on every machine) that is package `name`.
fn crawl(root: &Path, name: &str, depth: usize) -> Option<PathBuf> {
    if depth == 0 {
        return None;
    }
    let mut children: Vec<PathBuf> = std::fs::read_dir(root)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    children.sort();
    children
        .iter()
        .find(|c| is_package(c, name))
        .cloned()
        .or_else(|| children.iter().find_map(|c| crawl(c, name, depth - 1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree() -> PathBuf {
        let d = std::env::temp_dir().join(format!("popup-mesh-uri-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("ws/src/arm_description/urdf")).unwrap();
        std::fs::create_dir_all(d.join("prefix/share/gripper")).unwrap();
        std::fs::create_dir_all(d.join("repo/robots/x/urdf")).unwrap();
        std::fs::write(
            d.join("repo/package.xml"),
            "<package><name>my-robots</name></package>",
        )
        .unwrap();
        d
    }

    #[test]
    fn package_uris_resolve_by_explicit_path_ament_prefix_and_the_urdfs_folders() {
        let d = tree();
        let urdf_dir = d.join("repo/robots/x/urdf");
        let paths = PackagePaths {
            explicit: vec![d.join("ws")],
            ros_package_path: vec![],
            ament_prefix_path: vec![d.join("prefix")],
        };
        let r = |f: &str| resolve_mesh(f, &urdf_dir, &paths);
        // Crawled below an explicit path (ws/src/arm_description).
        assert_eq!(
            r("package://arm_description/meshes/a.stl").unwrap(),
            d.join("ws/src/arm_description/meshes/a.stl")
        );
        // ROS 2 prefix: <prefix>/share/<pkg>.
        assert_eq!(
            r("package://gripper/m.dae").unwrap(),
            d.join("prefix/share/gripper/m.dae")
        );
        // A folder above the URDF whose package.xml names the package.
        assert_eq!(
            r("package://my-robots/robots/x/meshes/b.stl").unwrap(),
            d.join("repo/robots/x/meshes/b.stl")
        );
        // Plain and file:// paths are the URDF's.
        assert_eq!(r("m/c.obj").unwrap(), urdf_dir.join("m/c.obj"));
        assert_eq!(r("file:///abs/c.obj").unwrap(), PathBuf::from("/abs/c.obj"));
        // Unknown package: the message says where it looked.
        let e = r("package://nowhere/x.stl").unwrap_err().to_string();
        assert!(
            e.contains("nowhere") && e.contains("ws") && e.contains("share"),
            "{e}"
        );
        assert!(matches!(r("http://x/y.stl"), Err(MeshError::Scheme { .. })));
        std::fs::remove_dir_all(&d).ok();
    }
}
