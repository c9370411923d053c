//! Errors finding or reading a mesh.

use std::path::PathBuf;

/// A mesh that cannot be found or read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// A `package://` URI whose package is in none of the searched places.
    #[error("mesh `{uri}`: package `{package}` not found; looked in {}; expected it under a --package-path or scene `robot.package_paths` entry, a ROS_PACKAGE_PATH root, an AMENT_PREFIX_PATH prefix (<prefix>/share/{package}), or a folder above the URDF with a package.xml named {package}", searched.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    PackageNotFound {
        uri: String,
        package: String,
        searched: Vec<PathBuf>,
    },
    /// A URI scheme other than a path, `file://` or `package://`.
    #[error("mesh `{uri}`: expected a path relative to the URDF, file:// or package:// URI")]
    Scheme { uri: String },
    /// A format none of the loaders reads.
    #[error("mesh {}: expected an .stl, .dae or .obj file", file.display())]
    Format { file: PathBuf },
    /// The file cannot be read or parsed.
    #[error("mesh {}: {message}", file.display())]
    Read { file: PathBuf, message: String },
    /// No triangle, or a vertex that is not finite.
    #[error("mesh {}: {what}; expected a closed surface of finite triangles", file.display())]
    Invalid { file: PathBuf, what: String },
}
