//! Robot description: URDF + sidecar TOML → a fixed [`Model`], and its
//! workspace [`Data`].
//!
//! - [`sidecar`] — the sidecar schema (urdf/SIDECAR.md).
//! - [`model`] — bodies, joints, inflatable links, sections, frames.
//! - [`build`] — strict conversion ([`Model::from_parts`]).
//! - [`mimic`] — URDF `<mimic>` couplings and their rules.
//! - [`load`] — [`load_robot`] from files.
//! - [`payload`] — payloads attached to links.
//! - [`template`] — [`sidecar_template`]: a commented sidecar for a URDF.
//! - [`data`] — the algorithms' workspace.
//! - [`ee`] — [`default_ee_frame`]: `ee`, or the chain's tip.
//! - [`error`] — [`RobotError`].

pub mod build;
mod check;
pub mod data;
pub mod ee;
pub mod error;
pub mod load;
mod lumped;
pub mod mimic;
pub mod model;
pub mod payload;
pub mod sidecar;
pub mod template;
mod tube;

pub use build::{pose_from_urdf, tube_segment_inertia, SourceFiles};
pub use check::inertia_problem;
pub use data::Data;
pub use ee::{default_ee_frame, ee_frame_or_default};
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
pub use template::sidecar_template;
