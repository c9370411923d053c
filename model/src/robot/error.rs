//! Errors of reading and converting a robot description.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong turning a URDF + sidecar into a [`Model`](super::Model).
///
/// Every variant names the file (`file`), the element or key, and what was
/// expected. In-memory conversions use the labels of
/// [`SourceFiles::in_memory`](super::SourceFiles::in_memory).
#[derive(Debug, Error)]
pub enum RobotError {
    /// A file could not be read.
    #[error("{}: cannot read file: {source}", file.display())]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The URDF next to which the sidecar is looked up has no file stem.
    #[error("{}: expected a URDF path with a file name, to find the sidecar `<stem>.toml` beside it", file.display())]
    BadUrdfPath { file: PathBuf },
    /// The URDF is not well-formed XML / URDF.
    #[error("{}: invalid URDF: {message}", file.display())]
    UrdfParse { file: PathBuf, message: String },
    /// The sidecar TOML does not match the schema.
    #[error("{}: invalid sidecar TOML: {source}", file.display())]
    SidecarParse {
        file: PathBuf,
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A joint type the model does not support (floating, planar, spherical).
    #[error("{}: joint `{joint}` has type `{found}`; expected revolute, continuous, prismatic or fixed", file.display())]
    UnsupportedJointType {
        file: PathBuf,
        joint: String,
        found: String,
    },
    /// A `<mimic>` names a joint the URDF does not have.
    #[error("{}: joint `{joint}` <mimic joint=\"{master}\">: expected the name of a joint of the URDF", file.display())]
    MimicUnknownJoint {
        file: PathBuf,
        joint: String,
        master: String,
    },
    /// A `<mimic>` (or its chain of mimics) ends at a fixed joint.
    #[error("{}: joint `{joint}` mimics `{master}`, a fixed joint; expected a revolute, continuous or prismatic master", file.display())]
    MimicNotActuated {
        file: PathBuf,
        joint: String,
        master: String,
    },
    /// A fixed joint with a `<mimic>` element.
    #[error("{}: joint `{joint}` is fixed and has a <mimic>; expected <mimic> only on revolute, continuous or prismatic joints", file.display())]
    MimicOnFixed { file: PathBuf, joint: String },
    /// Mimic joints that mimic each other in a loop.
    #[error("{}: joint `{joint}`: the <mimic> chain {} loops; expected it to end at an independent joint", file.display(), chain.join(" -> "))]
    MimicCycle {
        file: PathBuf,
        joint: String,
        /// The joints followed, from `joint` to the first repeated one.
        chain: Vec<String>,
    },
    /// A zero multiplier (or a chain of mimics composing to a zero or
    /// non-finite coupling).
    #[error("{}: joint `{joint}` <mimic multiplier> = {value} (composed along its chain of mimics); expected a finite, non-zero coupling", file.display())]
    MimicMultiplier {
        file: PathBuf,
        joint: String,
        value: f64,
    },
    /// A mimic joint's position limits leave its master no range.
    #[error("{}: joint `{joint}` mimics `{master}`: its <limit> needs {master} in [{lower}, {upper}], which does not overlap {master}'s own limits; expected overlapping ranges", file.display())]
    MimicLimits {
        file: PathBuf,
        joint: String,
        master: String,
        lower: f64,
        upper: f64,
    },
    /// The sidecar gives actuator data for a mimic joint.
    #[error("{}: `[[joint]] name = \"{joint}\"` is a mimic joint of `{master}` in the URDF; expected no entry (it is driven through `{master}`'s)", file.display())]
    MimicEntry {
        file: PathBuf,
        joint: String,
        master: String,
    },
    /// A joint refers to a link that does not exist.
    #[error("{}: joint `{joint}` names {role} link `{link}`, which is not a <link> of the URDF", file.display())]
    MissingLink {
        file: PathBuf,
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        link: String,
    },
    /// Two links, two joints or two frames share a name.
    #[error("{}: duplicate {kind} name `{name}`; expected unique names", file.display())]
    DuplicateName {
        file: PathBuf,
        /// `"link"`, `"joint"` or `"frame"`.
        kind: &'static str,
        name: String,
    },
    /// A link is the child of more than one joint.
    #[error("{}: link `{link}` is the child of joints `{first}` and `{second}`; expected a tree (one parent per link)", file.display())]
    MultipleParents {
        file: PathBuf,
        link: String,
        first: String,
        second: String,
    },
    /// More than one link has no parent joint.
    #[error("{}: links {roots:?} have no parent joint; expected exactly one root link", file.display())]
    MultipleRoots { file: PathBuf, roots: Vec<String> },
    /// The URDF has no link at all.
    #[error("{}: the URDF has no <link>; expected at least one", file.display())]
    NoLinks { file: PathBuf },
    /// The joints form a cycle (links not reachable from the root).
    #[error("{}: link `{link}` lies on a kinematic cycle (not reachable from the root link); expected a tree", file.display())]
    Cycle { file: PathBuf, link: String },
    /// A joint limit is missing, non-positive or inconsistent.
    #[error("{}: joint `{joint}` <limit {field}=\"{value}\">: expected {expected}", file.display())]
    InvalidLimit {
        file: PathBuf,
        joint: String,
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A joint axis is zero.
    #[error("{}: joint `{joint}` <axis xyz=\"{x} {y} {z}\">: expected a non-zero vector", file.display())]
    InvalidAxis {
        file: PathBuf,
        joint: String,
        x: f64,
        y: f64,
        z: f64,
    },
    /// A collision or visual shape that is degenerate or out of range.
    #[error("{}: {element} {field} = {value}: expected {expected}", file.display())]
    InvalidGeometry {
        file: PathBuf,
        /// E.g. `link "link1" <collision>`.
        element: String,
        field: String,
        value: f64,
        expected: &'static str,
    },
    /// A link's inertial is not physical.
    #[error("{}: link `{link}` <inertial>: {reason}", file.display())]
    InvalidInertia {
        file: PathBuf,
        link: String,
        reason: String,
    },
    /// A NaN or infinite number where a finite one is required.
    #[error("{}: {element} `{field}` is {value}; expected a finite number", file.display())]
    NonFinite {
        file: PathBuf,
        /// The element, e.g. `joint "j1" <origin>` or `inflatable "link1"`.
        element: String,
        field: String,
        value: f64,
    },
    /// The sidecar names a link the URDF does not have.
    #[error("{}: `{key}` names link `{link}`, which the URDF does not have", file.display())]
    UnknownLink {
        file: PathBuf,
        key: &'static str,
        link: String,
    },
    /// The sidecar names a joint the URDF does not have.
    #[error("{}: `[[joint]] name = \"{joint}\"` names a joint the URDF does not have", file.display())]
    UnknownJoint { file: PathBuf, joint: String },
    /// The sidecar gives actuator data for a fixed joint.
    #[error("{}: `[[joint]] name = \"{joint}\"` is a fixed joint in the URDF; expected only actuated (revolute, continuous, prismatic) joints", file.display())]
    NotActuated { file: PathBuf, joint: String },
    /// The sidecar has the same entry twice.
    #[error("{}: `{key}` entry `{name}` appears twice; expected one", file.display())]
    DuplicateEntry {
        file: PathBuf,
        key: &'static str,
        name: String,
    },
    /// A sidecar value is out of its allowed range.
    #[error("{}: `{key}` = {}: expected {expected}", file.display(), crate::bounds::shown(*value))]
    InvalidValue {
        file: PathBuf,
        key: String,
        value: f64,
        expected: &'static str,
    },
    /// A frame name not in the model.
    #[error(
        "robot `{robot}`: no frame named `{name}`; expected a link, section or added frame name"
    )]
    UnknownFrame { robot: String, name: String },
    /// No frame `ee`, and the chain has several tips to choose from.
    #[error(
        "robot `{robot}`: no frame named `ee` and the chain has {} tips ({candidates:?}); expected an EE frame chosen by name (scene `robot.ee_frame`, or `--ee-frame`)", candidates.len()
    )]
    AmbiguousEe {
        robot: String,
        candidates: Vec<String>,
    },
    /// A payload that is not physical.
    #[error("robot `{robot}`: payload on link `{link}`: {reason}")]
    InvalidPayload {
        robot: String,
        link: String,
        reason: String,
    },
}
