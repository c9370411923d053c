//! Loading a robot from files.

use std::path::Path;

use super::build::SourceFiles;
use super::error::RobotError;
use super::model::Model;
use super::sidecar::Sidecar;

/// Parse a URDF file with urdf-rs, naming the file in errors.
pub fn read_urdf(file: &Path) -> Result<urdf_rs::Robot, RobotError> {
    let text = std::fs::read_to_string(file).map_err(|source| RobotError::Io {
        file: file.to_path_buf(),
        source,
    })?;
    urdf_rs::read_from_string(&text).map_err(|e| RobotError::UrdfParse {
        file: file.to_path_buf(),
        message: e.to_string(),
    })
}

/// Load `robot.urdf` and its sidecar `robot.toml` (same directory, same
/// file stem) into a [`Model`].
pub fn load_robot(urdf_path: impl AsRef<Path>) -> Result<Model, RobotError> {
    let urdf_path = urdf_path.as_ref();
    if urdf_path.file_stem().is_none() {
        return Err(RobotError::BadUrdfPath {
            file: urdf_path.to_path_buf(),
        });
    }
    let sidecar_path = urdf_path.with_extension("toml");
    let urdf = read_urdf(urdf_path)?;
    if !sidecar_path.is_file() {
        return Err(RobotError::SidecarNotFound {
            file: sidecar_path,
            urdf: urdf_path.to_path_buf(),
        });
    }
    let sidecar = Sidecar::from_file(&sidecar_path)?;
    Model::from_parts(
        &urdf,
        &sidecar,
        &SourceFiles {
            urdf: urdf_path.to_path_buf(),
            sidecar: sidecar_path,
        },
    )
}
