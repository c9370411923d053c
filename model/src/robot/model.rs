//! The fixed robot [`Model`]: a kinematic tree of rigid bodies plus the
//! inflatable-link sections and named frames.

use nalgebra::{DVector, Isometry3, Unit, Vector3};

use crate::spatial::SpatialInertia;

use super::error::RobotError;
use super::payload::Payload;
use super::sidecar::{InflatableEntry, JointEntry};

/// Joint types the model supports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about `axis` within `[lower, upper]`.
    Revolute,
    /// Unbounded rotation about `axis`.
    Continuous,
    /// Translation along `axis` within `[lower, upper]`.
    Prismatic,
    /// No motion.
    Fixed,
}

impl JointKind {
    /// True for revolute and continuous joints.
    pub fn is_rotational(self) -> bool {
        matches!(self, JointKind::Revolute | JointKind::Continuous)
    }
}

/// The joint connecting a body to its parent (URDF `<joint>`).
///
/// The child body frame is the joint frame moved by the joint motion:
/// `parent_T_child(q) = origin · motion(axis, q)` (URDF convention).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyJoint {
    /// URDF joint name (empty for the root body).
    pub name: String,
    /// Joint type.
    pub kind: JointKind,
    /// Pose of the joint frame in the parent body frame (URDF `<origin>`).
    pub origin: Isometry3<f64>,
    /// Unit joint axis in the joint (= child body) frame.
    pub axis: Unit<Vector3<f64>>,
    /// Index into `q` of the coordinate that moves the joint: its own for an
    /// actuated joint, its master's for a mimic joint (`None` for fixed).
    pub q_index: Option<usize>,
    /// The URDF `<mimic>` coupling, if the joint has one: its position is
    /// then `multiplier · q[q_index] + offset` and it has no coordinate of
    /// its own.
    pub mimic: Option<Mimic>,
}

impl BodyJoint {
    /// `dθ/dq[q_index]`: the mimic multiplier, 1 for an independent joint.
    #[inline]
    pub fn multiplier(&self) -> f64 {
        self.mimic.as_ref().map_or(1.0, |m| m.multiplier)
    }

    /// The joint position (rad or m) at `q`: `q[i]`, or
    /// `multiplier · q[i] + offset` for a mimic joint (`i = q_index`).
    /// `None` for a fixed joint, or if `q` is too short.
    #[inline]
    pub fn position(&self, q: &[f64]) -> Option<f64> {
        let qi = *q.get(self.q_index?)?;
        Some(match &self.mimic {
            Some(m) => m.multiplier * qi + m.offset,
            None => qi,
        })
    }
}

/// A joint coupled to another by URDF `<mimic joint="J" multiplier="m"
/// offset="o"/>`: its position is `m · q_J + o`, its velocity `m · q̇_J`, its
/// acceleration `m · q̈_J`; the generalized force it transmits adds
/// `m · (Sᵀ f)` to the master's `τ`.
///
/// A mimic of a mimic is resolved to the independent joint at the end of the
/// chain (`m = m₂ m₁`, `o = m₂ o₁ + o₂`). The joint kinds may differ (a
/// revolute master may drive a prismatic mimic: `m` is then in m/rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The actuated joint whose coordinate drives this one (the URDF
    /// `joint` attribute, or the end of the chain of mimics).
    pub master: String,
    /// `m`, non-zero (URDF default 1).
    pub multiplier: f64,
    /// `o`, rad or m (URDF default 0).
    pub offset: f64,
}

/// One rigid body (one URDF link).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// URDF link name.
    pub name: String,
    /// Parent body index (`None` for the root, body 0).
    pub parent: Option<usize>,
    /// The joint from the parent.
    pub joint: BodyJoint,
    /// Inertia of the URDF link alone, in the body frame.
    pub link_inertia: SpatialInertia,
    /// Inertia used by the algorithms: link plus attached payloads.
    pub inertia: SpatialInertia,
}

/// Actuator data from the sidecar `[[joint]]`, or from the URDF alone
/// ([`Actuator::from_urdf`]) for a joint the sidecar does not list.
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    /// N·m (N) continuous, at the joint output.
    pub rated_torque: f64,
    /// N·m (N) peak, at the joint output.
    pub peak_torque: f64,
    /// Gear ratio.
    pub gear_ratio: f64,
    /// rad/s² (m/s²); `None` where no sidecar gives it (the URDF has no
    /// acceleration limit: a scene key or flag must).
    pub max_acceleration: Option<f64>,
    /// Motor-side rotor inertia, kg·m² (the sidecar's `rotor_inertia`).
    pub rotor_inertia: f64,
}

impl Actuator {
    /// What the URDF alone says about a joint's drive: its `<limit effort>`
    /// as both the rated and the peak torque, a direct drive (gear ratio 1,
    /// no rotor inertia) and no acceleration limit.
    pub fn from_urdf(effort: f64) -> Self {
        Self {
            rated_torque: effort,
            peak_torque: effort,
            gear_ratio: 1.0,
            max_acceleration: None,
            rotor_inertia: 0.0,
        }
    }

    /// Rotor inertia reflected to the joint output, `J_r·N²`, kg·m².
    pub fn reflected_inertia(&self) -> f64 {
        self.rotor_inertia * self.gear_ratio * self.gear_ratio
    }
}

impl From<&JointEntry> for Actuator {
    fn from(j: &JointEntry) -> Self {
        Self {
            rated_torque: j.rated_torque,
            peak_torque: j.peak_torque,
            gear_ratio: j.gear_ratio,
            max_acceleration: j.max_acceleration,
            rotor_inertia: j.rotor_inertia,
        }
    }
}

/// An actuated joint (one coordinate of `q`). Mimic joints are not actuated
/// joints: they follow the coordinate of their master.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatedJoint {
    /// URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// The body the joint moves (its child link).
    pub body: usize,
    /// rad (m); `-inf` for continuous joints. The URDF `<limit lower>`,
    /// raised where a mimic joint it drives would leave its own limits
    /// (see [`crate::robot::mimic`]).
    pub lower: f64,
    /// rad (m); `+inf` for continuous joints; narrowed like `lower`.
    pub upper: f64,
    /// rad/s (m/s), URDF `<limit velocity>`, lowered to `v_mimic / |m|`
    /// where a mimic joint it drives has a lower velocity limit.
    pub velocity: f64,
    /// N·m (N), URDF `<limit effort>`.
    pub effort: f64,
    /// Sidecar actuator data.
    pub actuator: Actuator,
}

/// An inflatable link (sidecar `[[inflatable]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Inflatable {
    /// The body of the tube link.
    pub body: usize,
    /// Unit tube axis in the body frame.
    pub axis: Unit<Vector3<f64>>,
    /// Tube root in the body frame, m.
    pub root: Vector3<f64>,
    /// Indices into [`Model::sections`].
    pub sections: Vec<usize>,
    /// The sidecar data (wall, geometry, pressure).
    pub params: InflatableEntry,
}

/// A cross-section of an inflatable link where the transmitted wrench is
/// reported.
///
/// Section frame: origin at `root + offset·axis`, x-axis along the tube axis;
/// y and z complete a right-handed frame obtained by the shortest-arc
/// rotation taking the link x-axis onto `axis` (a half-turn about the link z
/// axis if `axis = −x`).
///
/// Distal of the cut: every descendant body, plus the link's own body minus
/// the tube wall between the root and the section (`proximal`, a uniform
/// hollow cylinder of the sidecar radius, thickness and density). At the
/// root section (`offset = 0`) the whole link body is distal.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Unique frame name.
    pub name: String,
    /// Index into [`Model::inflatables`].
    pub inflatable: usize,
    /// The body the section is fixed to.
    pub body: usize,
    /// m along the tube axis from the root.
    pub offset: f64,
    /// Pose of the section frame in the body frame.
    pub placement: Isometry3<f64>,
    /// Inertia (body frame) of the tube wall between root and section,
    /// which is proximal of the cut; zero at the root.
    pub proximal: SpatialInertia,
}

/// What a named frame is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameKind {
    /// The frame of a URDF link.
    Link,
    /// A section frame (index into [`Model::sections`]).
    Section(usize),
    /// Added with [`Model::add_frame`].
    User,
}

/// A named frame fixed to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Unique name.
    pub name: String,
    /// The body it is fixed to.
    pub body: usize,
    /// Pose in the body frame.
    pub placement: Isometry3<f64>,
    /// What it is.
    pub kind: FrameKind,
}

/// Index of a frame in [`Model::frames`]; look up with [`Model::frame_id`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

/// The fixed robot model.
///
/// - Bodies: one per URDF link (fixed joints kept as bodies), in topological
///   order (parents before children, depth first, children in URDF joint
///   order); body 0 is the root link, fixed to the base (world) frame.
/// - Coordinates `q`: one per actuated joint (revolute, continuous,
///   prismatic) **in URDF document order of the `<joint>` elements**;
///   [`Model::joint_names`] lists them. A `<mimic>` joint has no coordinate:
///   its body's [`BodyJoint`] carries its master's `q_index` and the
///   coupling ([`Mimic`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) damping_beta: f64,
    pub(crate) bodies: Vec<Body>,
    pub(crate) joints: Vec<ActuatedJoint>,
    pub(crate) inflatables: Vec<Inflatable>,
    pub(crate) sections: Vec<Section>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) payloads: Vec<(usize, Payload)>,
}

impl Model {
    /// Robot name (sidecar `[robot] name`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// s, Rayleigh damping factor of the links.
    pub fn damping_beta(&self) -> f64 {
        self.damping_beta
    }

    /// Number of coordinates (= actuated joints).
    #[inline]
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// Number of bodies.
    #[inline]
    pub fn nbodies(&self) -> usize {
        self.bodies.len()
    }

    /// Actuated joint names in `q` order (URDF document order).
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Actuated joints in `q` order.
    pub fn joints(&self) -> &[ActuatedJoint] {
        &self.joints
    }

    /// Bodies in topological order.
    #[inline]
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Indices of the bodies whose joint is a mimic joint, in body order.
    pub fn mimic_bodies(&self) -> Vec<usize> {
        (0..self.bodies.len())
            .filter(|&b| self.bodies[b].joint.mimic.is_some())
            .collect()
    }

    /// Inflatable links in sidecar order.
    pub fn inflatables(&self) -> &[Inflatable] {
        &self.inflatables
    }

    /// All sections: per inflatable in sidecar order, sections in sidecar
    /// order. The index is the one used by section wrench outputs.
    #[inline]
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// All named frames (links, sections, user frames).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Body index of a URDF link.
    pub fn body_index(&self, link: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == link)
    }

    /// Index into `q` of an actuated joint.
    pub fn joint_index(&self, joint: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == joint)
    }

    /// Index of a section by name.
    pub fn section_index(&self, name: &str) -> Option<usize> {
        self.sections.iter().position(|s| s.name == name)
    }

    /// Frame by name (link, section or user frame).
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name).map(FrameId)
    }

    /// Frame by name, or [`RobotError::UnknownFrame`].
    pub fn require_frame(&self, name: &str) -> Result<FrameId, RobotError> {
        self.frame_id(name).ok_or_else(|| RobotError::UnknownFrame {
            robot: self.name.clone(),
            name: name.to_string(),
        })
    }

    /// The frame with this id.
    pub fn frame(&self, id: FrameId) -> &Frame {
        &self.frames[id.0]
    }

    /// Add a named frame fixed to a link (e.g. a tool centre point).
    pub fn add_frame(
        &mut self,
        name: &str,
        link: &str,
        placement: Isometry3<f64>,
    ) -> Result<FrameId, RobotError> {
        let body = self.require_body(link)?;
        if self.frame_id(name).is_some() {
            return Err(RobotError::DuplicateName {
                file: format!("robot {}", self.name).into(),
                kind: "frame",
                name: name.to_string(),
            });
        }
        self.frames.push(Frame {
            name: name.to_string(),
            body,
            placement,
            kind: FrameKind::User,
        });
        Ok(FrameId(self.frames.len() - 1))
    }

    pub(crate) fn require_body(&self, link: &str) -> Result<usize, RobotError> {
        self.body_index(link)
            .ok_or_else(|| RobotError::UnknownFrame {
                robot: self.name.clone(),
                name: link.to_string(),
            })
    }

    /// Lower position limits in `q` order (`-inf` for continuous joints).
    pub fn lower_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.nq(), self.joints.iter().map(|j| j.lower))
    }

    /// Upper position limits in `q` order (`+inf` for continuous joints).
    pub fn upper_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.nq(), self.joints.iter().map(|j| j.upper))
    }

    /// Velocity limits in `q` order (URDF `<limit velocity>`).
    pub fn velocity_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.nq(), self.joints.iter().map(|j| j.velocity))
    }

    /// Effort limits in `q` order (URDF `<limit effort>`).
    pub fn effort_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.nq(), self.joints.iter().map(|j| j.effort))
    }

    /// `q = 0`, clamped into the joint limits.
    pub fn neutral(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.nq(),
            self.joints.iter().map(|j| 0.0_f64.clamp(j.lower, j.upper)),
        )
    }

    /// Payloads attached so far, as (body index, payload).
    pub fn payloads(&self) -> &[(usize, Payload)] {
        &self.payloads
    }
}
