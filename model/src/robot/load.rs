//! Loading a robot from files.

use std::path::{Path, PathBuf};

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
/// file stem) into a [`Model`]. Without a sidecar the robot is rigid (no
/// inflatable links) and its joints drive with what the URDF says
/// ([`super::Actuator::from_urdf`]); see [`has_sidecar`].
pub fn load_robot(urdf_path: impl AsRef<Path>) -> Result<Model, RobotError> {
    let urdf_path = urdf_path.as_ref();
    if urdf_path.file_stem().is_none() {
        return Err(RobotError::BadUrdfPath {
            file: urdf_path.to_path_buf(),
        });
    }
    let urdf = read_urdf(urdf_path)?;
    let Some(sidecar_path) = has_sidecar(urdf_path) else {
        return Model::from_parts(
            &urdf,
            &Sidecar::rigid(&urdf.name),
            &SourceFiles {
                urdf: urdf_path.to_path_buf(),
                sidecar: PathBuf::from("<no sidecar>"),
            },
        );
    };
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

/// The sidecar file of `urdf_path` (same directory and stem, `.toml`), if
/// there is one.
pub fn has_sidecar(urdf_path: &Path) -> Option<PathBuf> {
    let p = urdf_path.with_extension("toml");
    p.exists().then_some(p)
}
