//! Robot description: URDF + sidecar TOML → a fixed [`Model`], and its
//! workspace [`Data`].
//!
//! - [`sidecar`] — the sidecar schema (INTERFACES.md).
//! - [`model`] — bodies, joints, inflatable links, sections, frames.
//! - [`build`] — strict conversion ([`Model::from_parts`]).
//! - [`mimic`] — URDF `<mimic>` couplings and their rules.
//! - [`load`] — [`load_robot`] from files.
//! - [`payload`] — payloads attached to links.
//! - [`data`] — the algorithms' workspace.
//! - [`error`] — [`RobotError`].

pub mod build;
mod check;
pub mod data;
pub mod error;
pub mod load;
pub mod mimic;
pub mod model;
pub mod payload;
pub mod sidecar;
mod tube;

pub use build::{pose_from_urdf, tube_segment_inertia, SourceFiles};
pub use check::inertia_problem;
pub use data::Data;
pub use error::RobotError;
pub use load::{load_robot, read_urdf};
pub use model::{
    ActuatedJoint, Actuator, Body, BodyJoint, Frame, FrameId, FrameKind, Inflatable, JointKind,
    Mimic, Model, Section,
};
pub use payload::Payload;
pub use sidecar::{
    InflatableEntry, JointEntry, RobotSection, SectionEntry, Sidecar, StiffnessPoint,
};
