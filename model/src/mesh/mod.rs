//! Meshes of URDF geometry: where a `filename` points ([`uri`]: plain and
//! `file://` paths, `package://` URIs the way ROS tools resolve them) and
//! what it holds ([`load`]: STL, COLLADA and OBJ triangles, by the
//! mesh-loader crate).
//!
//! - [`uri`] — [`PackagePaths`], [`resolve_mesh`].
//! - [`load`] — [`TriMesh`], [`load_mesh`].
//! - [`error`] — [`MeshError`].

pub mod error;
pub mod load;
pub mod uri;

pub use error::MeshError;
pub use load::{load_mesh, TriMesh};
pub use uri::{resolve_mesh, PackagePaths};
