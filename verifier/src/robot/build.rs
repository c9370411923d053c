//! The robot builder: a rapier multibody from the robot description, the
//! plan's conditions, the defects and the settings.
//!
//! - Rigid links joined by fixed joints are merged into one rapier body
//!   (combined mass properties), except where an inflatable link starts.
//! - Revolute/continuous (prismatic) joints become revolute (prismatic)
//!   multibody joints driven by the servo loops of [`crate::control`]. A
//!   URDF `<mimic>` joint becomes a multibody joint of its own
//!   ([`SimMimic`]) held on `m · q_ref + o` of its master's set point by a
//!   stiff servo ([`crate::coupling`]): a servo'd coupling, not a kinematic
//!   constraint.
//! - Each inflatable link becomes a flexible chain ([`attach_flexible_link`],
//!   E_p and G_p of Eqs. (2.18)–(2.19) at the replay pressure, β from the
//!   sidecar) or a PRBM ([`attach_prbm_link`], k(p), c(p) of the sidecar's
//!   `stiffness_table`, saturating at M_c of the plan's formulation). The
//!   rigid links after a tube hang from its tip body by a fixed multibody joint.
//! - The plan's payload is added to the mass of its link's rapier body.
//! - Fixed base (a fixed rapier body), or a free-floating spacecraft: the
//!   root is a dynamic body carrying the base link plus the bus.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use popup_model::beam::{self, moduli, Formulation};
use popup_model::planfile::PlanFile;
use popup_model::robot::{JointKind, Model};
use popup_model::scene::{BodyRole, Bus, Scene};
use popup_model::spatial::SpatialInertia;
use rapier3d_f64::dynamics::{
    GenericJointBuilder, JointAxesMask, Multibody, MultibodyJointHandle, MultibodyJointSet,
    RigidBodyBuilder, RigidBodyHandle,
};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::pipeline::PhysicsWorld;

use super::kin::{self, to_pose};
use crate::defects::Defects;
use crate::error::VerifyError;
use crate::flex::{
    attach_flexible_link, attach_prbm_link, Attachment, FlexLink, FlexLinkSpec, FlexSettings,
    LinkLimits, PrbmPlacement, PrbmSpec, RootStub, StiffnessPoint, StiffnessTable,
};
use crate::settings::{FlexModel, VerifySettings};

/// A flexible link of the built robot.
#[derive(Debug, Clone)]
pub struct SimLink {
    /// URDF link name.
    pub name: String,
    /// Model body index.
    pub body: usize,
    /// The rapier chain.
    pub flex: FlexLink,
    /// Root (section) frame in the parent body.
    pub root_in_parent: Pose,
    /// Free length as simulated (length defects applied), m.
    pub length: f64,
    /// Replay pressure, Pa.
    pub pressure: f64,
    /// M_w and M_c of the plan's formulation at the replay pressure, N·m.
    pub limits: LinkLimits,
    /// M_w / safety factor, N·m.
    pub allowed_moment: f64,
}

/// Index of a revolute joint's free DoF (angular x of its joint frame) in
/// rapier's 6-DoF joint layout.
pub const REVOLUTE_DOF: usize = 3;
/// Index of a prismatic joint's free DoF (linear x of its joint frame).
pub const PRISMATIC_DOF: usize = 0;

/// An actuated joint of the built robot and its servo data.
#[derive(Debug, Clone)]
pub struct SimJoint {
    pub name: String,
    /// Index into q.
    pub q_index: usize,
    pub handle: MultibodyJointHandle,
    pub parent: RigidBodyHandle,
    pub child: RigidBodyHandle,
    /// Joint axis in the child body frame.
    pub axis_in_child: Vector,
    /// Its free DoF in rapier's 6-DoF layout: [`REVOLUTE_DOF`] or
    /// [`PRISMATIC_DOF`] (then q is m, the servo's "torque" a force, N).
    pub dof_axis: usize,
    /// The drive's inertia, kg·m², on which the servo gains are sized: the
    /// rotor reflected to the output ([`SimJoint::armature`]) — the loop
    /// closes on the motor side, and the links and payload beyond are its
    /// load. A sidecar without `rotor_inertia` gets the bodies the joint
    /// moves rigidly at the start pose, up to the first flexible link
    /// ([`kin::rigid_inertia`]).
    pub inertia: f64,
    /// Everything the joint moves, rigid (payload included), about its axis
    /// at the start pose, kg·m²: the load of the loop at low frequency.
    pub load_inertia: f64,
    /// Reflected rotor inertia `J_r·N²` (sidecar `rotor_inertia`,
    /// `gear_ratio`), kg·m²: rapier's per-DoF armature of the joint.
    pub armature: f64,
    /// Peak torque (sidecar), N·m.
    pub peak_torque: f64,
    /// Defects: viscous, Coulomb friction, encoder offset.
    pub viscous: f64,
    pub coulomb: f64,
    pub encoder_offset: f64,
}

/// A mimic joint of the built robot: a revolute multibody DoF of its own,
/// servoed on `multiplier · q_ref[q_index] + offset` of its master's set
/// point ([`crate::coupling::CouplingServo`]).
#[derive(Debug, Clone)]
pub struct SimMimic {
    /// URDF joint name.
    pub name: String,
    /// Index into q of the master (the end of a chain of mimics).
    pub q_index: usize,
    /// `m`, `o` of the resolved coupling.
    pub multiplier: f64,
    pub offset: f64,
    pub handle: MultibodyJointHandle,
    pub parent: RigidBodyHandle,
    pub child: RigidBodyHandle,
    /// Joint axis in the child body frame.
    pub axis_in_child: Vector,
    /// Its free DoF in rapier's 6-DoF layout: [`REVOLUTE_DOF`] or
    /// [`PRISMATIC_DOF`] (then q is m, the servo's "torque" a force, N).
    pub dof_axis: usize,
    /// What the coupling moves rigidly about its axis at the start pose, up
    /// to the first flexible link, kg·m² ([`kin::rigid_inertia_about`]): the
    /// inertia its servo gains are sized on.
    pub inertia: f64,
}

/// The built robot.
pub struct RobotSim {
    pub world: PhysicsWorld,
    pub links: Vec<SimLink>,
    /// One per coordinate of q.
    pub joints: Vec<SimJoint>,
    /// The mimic joints (no coordinate of their own).
    pub mimics: Vec<SimMimic>,
    /// Per model body: its rapier body and the link frame in that body.
    pub body_of: Vec<(RigidBodyHandle, Pose)>,
    /// The multibody root (base).
    pub base: RigidBodyHandle,
    /// Free-floating base.
    pub free_base: bool,
    /// The floating bus (mass properties and station keeping), when `free_base`.
    pub bus: Option<Bus>,
    /// Planned base pose in the world.
    pub base_pose: Isometry3<f64>,
    /// Link model used.
    pub flex_model: FlexModel,
    /// EE frame name, its model body and its placement in that body's link frame.
    pub ee_frame: String,
    pub ee_body: usize,
    pub ee_placement: Isometry3<f64>,
    /// Joint origins with the defects applied (for the defect-aware rigid FK).
    pub origins: Vec<Isometry3<f64>>,
    /// Bodies of the scene the base is mounted on (excluded from the base's
    /// collision checks).
    pub mounted_on: Option<String>,
}

fn plan_err(plan: &PlanFile, message: String) -> VerifyError {
    VerifyError::Plan {
        plan: plan.name.clone(),
        message,
    }
}

fn robot_err(model: &Model, message: String) -> VerifyError {
    VerifyError::Robot {
        robot: model.name().to_string(),
        message,
    }
}

/// The multibody of joint `handle`, its link id there and the index of its
/// first DoF in the multibody's DoF vectors; an error naming `what` if the
/// handle does not resolve (never DoF 0 of some other joint).
pub(crate) fn dof_of(
    mbj: &mut MultibodyJointSet,
    handle: MultibodyJointHandle,
    what: impl Fn() -> String,
) -> Result<(&mut Multibody, usize, usize), VerifyError> {
    let Some((mb, id)) = mbj.get_mut(handle) else {
        return Err(VerifyError::Multibody { what: what() });
    };
    match mb.link(id).map(|l| l.assembly_id()) {
        Some(a) => Ok((mb, id, a)),
        None => Err(VerifyError::Multibody { what: what() }),
    }
}

/// Rotation taking x onto `axis` (shortest arc; half-turn about z for −x),
/// the section-frame convention of the model.
pub fn section_rotation(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// Every joint and link a defect names is the robot's: misalignments name a
/// joint with a parent, length errors a link, friction and encoder offsets an
/// actuated joint. Needs only the model, so a campaign checks its spec before
/// it plans.
pub fn check_defect_names(model: &Model, defects: &Defects) -> Result<(), VerifyError> {
    for (i, m) in defects.misalignment.iter().enumerate() {
        if !model
            .bodies()
            .iter()
            .any(|b| b.joint.name == m.joint && b.parent.is_some())
        {
            return Err(defects.unknown(&format!("misalignment[{i}].joint"), &m.joint, "joint"));
        }
    }
    for (i, l) in defects.length_error.iter().enumerate() {
        if model.body_index(&l.link).is_none() {
            return Err(defects.unknown(&format!("length_error[{i}].link"), &l.link, "link"));
        }
    }
    let actuated = [
        (
            "friction",
            defects
                .friction
                .iter()
                .map(|f| &f.joint)
                .collect::<Vec<_>>(),
        ),
        (
            "encoder_offset",
            defects.encoder_offset.iter().map(|e| &e.joint).collect(),
        ),
    ];
    for (key, joints) in actuated {
        for (i, j) in joints.iter().enumerate() {
            if model.joint_index(j).is_none() {
                return Err(defects.unknown(&format!("{key}[{i}].joint"), j, "actuated joint"));
            }
        }
    }
    Ok(())
}

/// Joint origins with misalignment and length defects applied.
pub fn defect_origins(
    model: &Model,
    defects: &Defects,
) -> Result<Vec<Isometry3<f64>>, VerifyError> {
    let mut origins = kin::nominal_origins(model);
    for (i, m) in defects.misalignment.iter().enumerate() {
        let b = model
            .bodies()
            .iter()
            .position(|b| b.joint.name == m.joint && b.parent.is_some())
            .ok_or_else(|| {
                defects.unknown(&format!("misalignment[{i}].joint"), &m.joint, "joint")
            })?;
        let axis = Unit::new_normalize(Vector3::new(m.axis[0], m.axis[1], m.axis[2]));
        origins[b] *= UnitQuaternion::from_axis_angle(&axis, m.angle_deg.to_radians());
    }
    for (i, l) in defects.length_error.iter().enumerate() {
        let b = model
            .body_index(&l.link)
            .ok_or_else(|| defects.unknown(&format!("length_error[{i}].link"), &l.link, "link"))?;
        let inflatable = model.inflatables().iter().find(|f| f.body == b);
        for (c, origin) in origins.iter_mut().enumerate() {
            if model.bodies()[c].parent != Some(b) {
                continue;
            }
            let t = origin.translation.vector;
            let shift = match inflatable {
                Some(f) => {
                    let len = f.params.free_length;
                    let dl = l.scale.map_or(0.0, |s| (s - 1.0) * len) + l.delta.unwrap_or(0.0);
                    f.axis.into_inner() * dl
                }
                None => {
                    let n = t.norm();
                    if n < 1e-12 {
                        Vector3::zeros()
                    } else {
                        let dl = l.scale.map_or(0.0, |s| (s - 1.0) * n) + l.delta.unwrap_or(0.0);
                        t / n * dl
                    }
                }
            };
            origin.translation = Translation3::from(t + shift);
        }
    }
    Ok(origins)
}

/// Simulated free length of inflatable body `b` (length defects applied).
fn sim_length(model: &Model, defects: &Defects, b: usize, len: f64) -> f64 {
    let name = &model.bodies()[b].name;
    defects
        .length_error
        .iter()
        .filter(|l| &l.link == name)
        .fold(len, |acc, l| {
            acc + l.scale.map_or(0.0, |s| (s - 1.0) * len) + l.delta.unwrap_or(0.0)
        })
}

/// Spacecraft bus mass properties in the robot base frame: the scene's mass, COM and
/// inertia (with the settings' overrides, [`crate::base_control::resolve_bus`]).
fn bus_mass(bus: &Bus, base_pose: &Isometry3<f64>) -> MassProperties {
    let in_base = base_pose.inverse() * bus.pose;
    let r = in_base.rotation.to_rotation_matrix();
    let si = SpatialInertia::new(
        bus.mass,
        (in_base * nalgebra::Point3::from(bus.com)).coords,
        r.matrix() * bus.inertia * r.matrix().transpose(),
    );
    kin::mass_properties(&si)
}

/// Whether the base floats: the setting, else a scene bus the robot is mounted on.
pub fn base_is_free(scene: Option<&Scene>, s: &VerifySettings) -> bool {
    s.base.free.unwrap_or_else(|| {
        scene.is_some_and(|sc| {
            sc.robot.mounted_on.as_deref().is_some_and(|m| {
                sc.bodies
                    .iter()
                    .any(|b| b.name == m && b.role == BodyRole::SpacecraftBus)
            })
        })
    })
}

/// Resolve `Auto`.
pub fn resolve_flex_model(model: &Model, s: &VerifySettings) -> FlexModel {
    match s.flex_model {
        FlexModel::Auto => {
            let all = !model.inflatables().is_empty()
                && model
                    .inflatables()
                    .iter()
                    .all(|f| !f.params.stiffness_table.is_empty());
            if all {
                FlexModel::Prbm
            } else {
                FlexModel::Distributed
            }
        }
        m => m,
    }
}

/// The EE frame: its name, model body and placement in that body.
/// The settings' `ee_frame`, else the plan's, else the scene's, else the
/// robot's default (`ee`, or the chain's tip).
pub fn ee_frame(
    model: &Model,
    plan: &PlanFile,
    scene: Option<&Scene>,
    s: &VerifySettings,
) -> Result<(String, usize, Isometry3<f64>), VerifyError> {
    let name = match s
        .ee_frame
        .clone()
        .or_else(|| plan.ee_frame.clone())
        .or_else(|| scene.and_then(|sc| sc.robot.ee_frame.clone()))
    {
        Some(n) => n,
        None => {
            let id = popup_model::robot::default_ee_frame(model)
                .map_err(|e| robot_err(model, e.to_string()))?;
            model.frame(id).name.clone()
        }
    };
    let id = model.frame_id(&name).ok_or_else(|| {
        robot_err(
            model,
            format!("EE frame `{name}` is not a frame of the robot"),
        )
    })?;
    let f = model.frame(id);
    Ok((name, f.body, f.placement))
}

fn revolute_joint(frame1: Pose, axis: &Vector3<f64>) -> rapier3d_f64::dynamics::GenericJoint {
    let ra = to_pose(&Isometry3::from_parts(
        Translation3::identity(),
        section_rotation(axis),
    ));
    GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(frame1 * ra)
        .local_frame2(ra)
        .build()
}

/// A prismatic multibody joint along `axis` (child frame), its free DoF the
/// joint frame's x (`PRISMATIC_DOF`).
fn prismatic_joint(frame1: Pose, axis: &Vector3<f64>) -> rapier3d_f64::dynamics::GenericJoint {
    let ra = to_pose(&Isometry3::from_parts(
        Translation3::identity(),
        section_rotation(axis),
    ));
    GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
        .local_frame1(frame1 * ra)
        .local_frame2(ra)
        .build()
}

fn fixed_joint(frame1: Pose) -> rapier3d_f64::dynamics::GenericJoint {
    GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
        .local_frame1(frame1)
        .local_frame2(Pose::IDENTITY)
        .build()
}

/// Builds the robot at the plan's first sample.
pub fn build_robot(
    model: &Model,
    plan: &PlanFile,
    scene: Option<&Scene>,
    defects: &Defects,
    s: &VerifySettings,
) -> Result<RobotSim, VerifyError> {
    s.validate()?;
    let c = &plan.conditions;
    if plan.joint_names.len() != model.nq()
        || plan
            .joint_names
            .iter()
            .zip(model.joint_names())
            .any(|(a, b)| a != b)
    {
        return Err(plan_err(
            plan,
            format!(
                "joint_names {:?} differ from the robot's {:?}",
                plan.joint_names,
                model.joint_names()
            ),
        ));
    }
    let first = plan
        .samples
        .first()
        .ok_or_else(|| plan_err(plan, "no samples".into()))?;
    for (i, smp) in plan.samples.iter().enumerate() {
        if smp.q.len() != model.nq() || smp.qd.len() != model.nq() {
            return Err(plan_err(
                plan,
                format!(
                    "samples[{i}]: q/qd have {}/{} values, expected {}",
                    smp.q.len(),
                    smp.qd.len(),
                    model.nq()
                ),
            ));
        }
        if i > 0 && smp.t <= plan.samples[i - 1].t {
            return Err(plan_err(
                plan,
                format!("samples[{i}].t: times must increase strictly"),
            ));
        }
    }
    let formulation = Formulation::from_name(&c.formulation).ok_or_else(|| {
        plan_err(
            plan,
            format!(
                "conditions.formulation `{}` is not a known formulation",
                c.formulation
            ),
        )
    })?;
    let sf = if c.safety_factor.is_finite() && c.safety_factor > 0.0 {
        c.safety_factor
    } else {
        return Err(plan_err(
            plan,
            format!("conditions.safety_factor {} must be > 0", c.safety_factor),
        ));
    };
    let flex_model = resolve_flex_model(model, s);
    let base_pose = Isometry3::from_parts(
        Translation3::new(c.base_xyz[0], c.base_xyz[1], c.base_xyz[2]),
        UnitQuaternion::from_euler_angles(c.base_rpy[0], c.base_rpy[1], c.base_rpy[2]),
    );
    let bus = crate::base_control::resolve_bus(scene, &base_pose, s)?;
    let free_base = bus.is_some();
    let origins = defect_origins(model, defects)?;

    // Payload (with defects) as extra inertia on its link.
    let mut extra = vec![SpatialInertia::zero(); model.nbodies()];
    if let Some(p) = &c.payload {
        let b = model
            .body_index(&p.link)
            .ok_or_else(|| plan_err(plan, format!("payload link `{}` is not a link", p.link)))?;
        let mass = p.mass * defects.payload_mass_scale + defects.payload_mass_delta;
        if !(mass.is_finite() && mass >= 0.0) {
            return Err(plan_err(
                plan,
                format!("payload mass with defects is {mass} kg, expected >= 0"),
            ));
        }
        let scale = if p.mass > 0.0 { mass / p.mass } else { 1.0 };
        let [ixx, iyy, izz, ixy, ixz, iyz] = p.inertia;
        let inertia = nalgebra::Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz) * scale;
        let o = defects.payload_com_offset;
        let com = Vector3::new(p.com[0] + o[0], p.com[1] + o[1], p.com[2] + o[2]);
        extra[b] = SpatialInertia::new(mass, com, inertia);
    }

    let q0 = &first.q;
    let poses = kin::link_poses(model, &origins, q0, &base_pose);

    let mut world = PhysicsWorld::new();
    let g = base_pose.rotation * Vector3::new(c.gravity[0], c.gravity[1], c.gravity[2]);
    world.gravity = Vector::new(g.x, g.y, g.z);
    world.integration_parameters.dt = s.dt;
    world.integration_parameters.num_solver_iterations = s.substeps;

    let inflatable_of = |b: usize| model.inflatables().iter().position(|f| f.body == b);
    let mut mass: Vec<(RigidBodyHandle, MassProperties)> = Vec::new();
    let add_mass = |h: RigidBodyHandle,
                    mp: MassProperties,
                    mass: &mut Vec<(RigidBodyHandle, MassProperties)>| {
        if let Some(e) = mass.iter_mut().find(|e| e.0 == h) {
            e.1 += mp;
        } else {
            mass.push((h, mp));
        }
    };
    let dynamic = |pose: Pose| {
        RigidBodyBuilder::dynamic()
            .pose(pose)
            .can_sleep(false)
            .angular_damping(0.0)
            .linear_damping(0.0)
    };

    let base = if free_base {
        world.bodies.insert(dynamic(to_pose(&poses[0])))
    } else {
        world
            .bodies
            .insert(RigidBodyBuilder::fixed().pose(to_pose(&poses[0])))
    };
    if free_base {
        if let Some(b) = &bus {
            add_mass(base, bus_mass(b, &base_pose), &mut mass);
        }
    }
    let mut body_of: Vec<(RigidBodyHandle, Pose)> = Vec::with_capacity(model.nbodies());
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut mimics = Vec::new();
    let flexible: Vec<bool> = (0..model.nbodies())
        .map(|b| inflatable_of(b).is_some())
        .collect();
    let inertias = kin::rigid_inertia(model, &origins, q0, &extra, &flexible);
    let loads = kin::rigid_inertia(model, &origins, q0, &extra, &vec![false; model.nbodies()]);
    let mut motor_q = Vec::new();

    for (i, b) in model.bodies().iter().enumerate() {
        let mut si = b.link_inertia.combined(&extra[i]);
        if i == 0 {
            body_of.push((base, Pose::IDENTITY));
            add_mass(base, kin::mass_properties(&si), &mut mass);
            continue;
        }
        let p = match b.parent {
            Some(p) if p < i => p,
            _ => {
                return Err(robot_err(
                    model,
                    format!("body `{}`: parent must precede it", b.name),
                ))
            }
        };
        let (ph, p_in_body) = body_of[p];
        let frame1 = p_in_body * to_pose(&origins[i]);
        if let Some(fi) = inflatable_of(i) {
            if b.joint.kind != JointKind::Fixed {
                return Err(robot_err(
                    model,
                    format!(
                        "inflatable link `{}` must hang from its housing by a fixed joint",
                        b.name
                    ),
                ));
            }
            let inf = &model.inflatables()[fi];
            let nominal_p = c
                .pressures
                .iter()
                .find(|lp| lp.link == b.name)
                .map_or(inf.params.nominal_pressure, |lp| lp.pressure);
            let pressure = nominal_p * defects.pressure_scale;
            let length = sim_length(model, defects, i, inf.params.free_length);
            if length.is_nan() || length <= 0.0 {
                return Err(robot_err(
                    model,
                    format!("link `{}`: length with defects {length} m", b.name),
                ));
            }
            let mut tube = inf
                .tube()
                .map_err(|e| robot_err(model, format!("link `{}`: {e}", b.name)))?;
            tube.length = length;
            let m_w = beam::wrinkling_moment(formulation, &tube, pressure);
            let m_c = beam::collapse_moment(formulation, &tube, pressure);
            let link_t_section = Isometry3::from_parts(
                Translation3::from(inf.root),
                section_rotation(&inf.axis.into_inner()),
            );
            let root_in_parent = frame1 * to_pose(&link_t_section);
            let at = Attachment {
                parent: ph,
                root_in_parent,
            };
            let flex = match flex_model {
                FlexModel::Prbm => {
                    let table = StiffnessTable {
                        points: inf
                            .params
                            .stiffness_table
                            .iter()
                            .map(|r| StiffnessPoint {
                                pressure: r.pressure,
                                stiffness: r.stiffness * defects.stiffness_scale,
                                damping: r.damping * defects.stiffness_scale,
                            })
                            .collect(),
                    };
                    let placement = match s.prbm_hinge {
                        Some(l1) => PrbmPlacement::At(l1),
                        None => PrbmPlacement::ThirdLength,
                    };
                    let mu = popup_model::beam::section::mass_per_length(&tube);
                    let spec = PrbmSpec::from_table(
                        &b.name,
                        length,
                        tube.radius,
                        mu,
                        placement,
                        &table,
                        pressure,
                        (m_c.is_finite() && m_c > 0.0).then_some(m_c),
                    )?;
                    attach_prbm_link(
                        &mut world.bodies,
                        &mut world.multibody_joints,
                        at,
                        &spec,
                        RootStub::LeaveToCaller,
                    )?
                }
                _ => {
                    let e_p =
                        moduli::equivalent_young_modulus(&tube, pressure) * defects.stiffness_scale;
                    let g_p = moduli::equivalent_shear_modulus(&tube, pressure, 1.0)
                        * defects.stiffness_scale;
                    let mut spec = FlexLinkSpec::tube(
                        &b.name,
                        length,
                        tube.radius,
                        tube.thickness,
                        e_p,
                        g_p,
                        tube.wall.density,
                    );
                    spec.beta = model.damping_beta();
                    let fs = FlexSettings {
                        n_segments: s.n_segments,
                        joint: s.virtual_joint,
                        root_stub: RootStub::LeaveToCaller,
                        ..FlexSettings::default()
                    };
                    attach_flexible_link(
                        &mut world.bodies,
                        &mut world.multibody_joints,
                        at,
                        &spec,
                        &fs,
                    )?
                }
            };
            add_mass(ph, flex.root_stub_mass, &mut mass);
            // Payloads on the tube link itself ride at its tip body.
            si = extra[i];
            let tip = flex.tip_body();
            let link_in_tip = flex.tip_in_body
                * Pose::from_translation(Vector::new(-length, 0.0, 0.0))
                * to_pose(&link_t_section.inverse());
            if si.mass > 0.0 {
                add_mass(
                    tip,
                    kin::mass_properties(&si).transform_by(&link_in_tip),
                    &mut mass,
                );
            }
            body_of.push((tip, link_in_tip));
            links.push(SimLink {
                name: b.name.clone(),
                body: i,
                flex,
                root_in_parent,
                length,
                pressure,
                limits: LinkLimits {
                    wrinkling: m_w,
                    collapse: m_c,
                },
                allowed_moment: m_w / sf,
            });
            continue;
        }
        match b.joint.kind {
            JointKind::Fixed if inflatable_of(p).is_none() => {
                add_mass(
                    ph,
                    kin::mass_properties(&si).transform_by(&frame1),
                    &mut mass,
                );
                body_of.push((ph, frame1));
            }
            JointKind::Fixed => {
                let h = world.bodies.insert(dynamic(to_pose(&poses[i])));
                world
                    .multibody_joints
                    .insert(ph, h, fixed_joint(frame1), true)
                    .ok_or_else(|| {
                        robot_err(model, format!("rapier refused joint `{}`", b.joint.name))
                    })?;
                add_mass(h, kin::mass_properties(&si), &mut mass);
                body_of.push((h, Pose::IDENTITY));
            }
            kind @ (JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic) => {
                let h = world.bodies.insert(dynamic(to_pose(&poses[i])));
                let axis = b.joint.axis.into_inner();
                let prismatic = kind == JointKind::Prismatic;
                let (joint, dof_axis) = if prismatic {
                    (prismatic_joint(frame1, &axis), PRISMATIC_DOF)
                } else {
                    (revolute_joint(frame1, &axis), REVOLUTE_DOF)
                };
                let jh = world
                    .multibody_joints
                    .insert(ph, h, joint, true)
                    .ok_or_else(|| {
                        robot_err(model, format!("rapier refused joint `{}`", b.joint.name))
                    })?;
                add_mass(h, kin::mass_properties(&si), &mut mass);
                body_of.push((h, Pose::IDENTITY));
                let qi = b.joint.q_index.ok_or_else(|| {
                    robot_err(model, format!("joint `{}` has no q index", b.joint.name))
                })?;
                if let Some(mimic) = &b.joint.mimic {
                    let inertia =
                        kin::rigid_inertia_about(model, &origins, q0, &extra, &flexible, &[i])[0];
                    mimics.push(SimMimic {
                        name: b.joint.name.clone(),
                        q_index: qi,
                        multiplier: mimic.multiplier,
                        offset: mimic.offset,
                        handle: jh,
                        parent: ph,
                        child: h,
                        axis_in_child: kin::to_vec(&axis),
                        dof_axis,
                        inertia: inertia.max(1e-6),
                    });
                    motor_q.push((jh, b.joint.position(q0).unwrap_or(0.0)));
                    continue;
                }
                let aj = &model.joints()[qi];
                let fr = |name: &str| {
                    defects
                        .friction
                        .iter()
                        .filter(|f| f.joint == name)
                        .fold((0.0, 0.0), |a, f| (a.0 + f.viscous, a.1 + f.coulomb))
                };
                joints.push(SimJoint {
                    name: aj.name.clone(),
                    q_index: qi,
                    handle: jh,
                    parent: ph,
                    child: h,
                    axis_in_child: kin::to_vec(&axis),
                    dof_axis,
                    inertia: if aj.actuator.reflected_inertia() > 0.0 {
                        aj.actuator.reflected_inertia()
                    } else {
                        inertias[qi].max(1e-6)
                    },
                    armature: aj.actuator.reflected_inertia(),
                    load_inertia: loads[qi] + aj.actuator.reflected_inertia(),
                    peak_torque: aj.actuator.peak_torque,
                    viscous: fr(&aj.name).0,
                    coulomb: fr(&aj.name).1,
                    encoder_offset: defects
                        .encoder_offset
                        .iter()
                        .filter(|e| e.joint == aj.name)
                        .map(|e| e.offset)
                        .sum(),
                });
                motor_q.push((jh, q0[qi]));
            }
        }
    }
    check_defect_names(model, defects)?;
    for (h, mp) in mass {
        let mp = if mp.mass() > 0.0 {
            mp
        } else {
            MassProperties::new(Vector::ZERO, 1e-6, Vector::splat(1e-9))
        };
        world.bodies[h].set_additional_mass_properties(mp, true);
    }
    // Joint coordinates at the first sample, then poses from the multibody.
    for (jh, q) in &motor_q {
        if let Some((mb, id)) = world.multibody_joints.get_mut(*jh) {
            if let Some(l) = mb.link_mut(id) {
                l.joint.apply_displacement(&[*q]);
            }
        }
    }
    if let Some((jh, _)) = motor_q.first() {
        if let Some((mb, _)) = world.multibody_joints.get_mut(*jh) {
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, true);
        }
    }
    let (ee_name, ee_body, ee_placement) = ee_frame(model, plan, scene, s)?;
    let mut sim = RobotSim {
        world,
        links,
        joints,
        mimics,
        body_of,
        base,
        free_base,
        bus,
        base_pose,
        flex_model,
        ee_frame: ee_name,
        ee_body,
        ee_placement,
        origins,
        mounted_on: scene.and_then(|sc| sc.robot.mounted_on.clone()),
    };
    sim.reset_dof_parameters()?;
    Ok(sim)
}

/// The dynamic state of a [`RobotSim`]'s world (bodies, multibodies,
/// islands), to take a step again ([`RobotSim::restore`]).
pub struct Snapshot {
    bodies: rapier3d_f64::dynamics::RigidBodySet,
    multibody_joints: rapier3d_f64::dynamics::MultibodyJointSet,
    islands: rapier3d_f64::dynamics::IslandManager,
}

impl RobotSim {
    /// A copy of the world's state before a step.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            bodies: self.world.bodies.clone(),
            multibody_joints: self.world.multibody_joints.clone(),
            islands: self.world.islands.clone(),
        }
    }

    /// Back to a [`RobotSim::snapshot`].
    pub fn restore(&mut self, s: &Snapshot) {
        self.world.bodies.clone_from(&s.bodies);
        self.world.multibody_joints.clone_from(&s.multibody_joints);
        self.world.islands.clone_from(&s.islands);
    }

    /// (Re)writes link springs and damping, zeroes rapier's default damping
    /// on the free root and the motor joints (the servo writes its own).
    pub fn reset_dof_parameters(&mut self) -> Result<(), VerifyError> {
        let mbj = &mut self.world.multibody_joints;
        if let Some(j) = self.joints.first() {
            if let Some((mb, _)) = mbj.get_mut(j.handle) {
                let root_dofs = mb.root().joint.ndofs();
                for d in 0..root_dofs {
                    mb.damping_mut()[d] = 0.0;
                }
            }
        }
        for j in &self.joints {
            let (mb, _, a) = dof_of(mbj, j.handle, || format!("joint `{}`", j.name))?;
            mb.damping_mut()[a] = 0.0;
            mb.armature_mut()[a] = j.armature;
        }
        for m in &self.mimics {
            let (mb, _, a) = dof_of(mbj, m.handle, || format!("mimic joint `{}`", m.name))?;
            mb.damping_mut()[a] = 0.0;
        }
        for l in &self.links {
            l.flex.apply_parameters(mbj)?;
        }
        Ok(())
    }

    /// Sets every link spring DoF's damping to max(c, β·k) (`None`: back to
    /// the links' own laws). Used by the pre-roll.
    pub fn set_min_link_damping(&mut self, beta: Option<f64>) -> Result<(), VerifyError> {
        let mbj = &mut self.world.multibody_joints;
        for l in &self.links {
            l.flex.apply_parameters(mbj)?;
            let Some(beta) = beta else { continue };
            for st in &l.flex.stations {
                for el in &st.elements {
                    let (mb, _, a) = dof_of(mbj, el.handle, || {
                        format!("a spring element of link `{}`", l.name)
                    })?;
                    for d in &el.dofs {
                        let c = &mut mb.damping_mut()[a + d.local_dof];
                        *c = c.max(beta * d.law.stiffness);
                    }
                }
            }
        }
        Ok(())
    }

    /// World pose of model body `b`'s link frame.
    pub fn link_pose(&self, b: usize) -> Pose {
        let (h, p) = self.body_of[b];
        *self.world.bodies[h].position() * p
    }

    /// World pose of the EE frame.
    pub fn ee_pose(&self) -> Pose {
        self.link_pose(self.ee_body) * to_pose(&self.ee_placement)
    }

    /// Joint coordinates q (rapier coordinate of each revolute) and rates.
    pub fn joint_state(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.joints.len();
        let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
        for j in &self.joints {
            if let Some((mb, id)) = self.world.multibody_joints.get(j.handle) {
                if let Some(l) = mb.link(id) {
                    q[j.q_index] = l.joint.coords()[j.dof_axis];
                    qd[j.q_index] = mb.joint_velocity(l)[0];
                }
            }
        }
        (q, qd)
    }

    /// Natural modes of the whole multibody now (`flex::modal`): virtual-joint
    /// springs, servo springs as last set, the current configuration.
    pub fn modes(&self) -> Option<Vec<crate::flex::modal::Mode>> {
        let j = self.joints.first()?.handle;
        let flex: std::collections::HashSet<RigidBodyHandle> = self
            .links
            .iter()
            .flat_map(|l| l.flex.stations.iter())
            .flat_map(|s| s.elements.iter().map(|e| e.body))
            .collect();
        crate::flex::modal::modes(&self.world.bodies, &self.world.multibody_joints, j, &|b| {
            flex.contains(&b)
        })
    }

    /// Tip deflection of each link: distance of the tip from where a rigid
    /// tube on the same root frame would put it, m.
    pub fn deflections(&self) -> Vec<f64> {
        self.links
            .iter()
            .map(|l| {
                let root = *self.world.bodies[l.flex.parent].position() * l.root_in_parent;
                let rigid = root.transform_point(Vector::new(l.length, 0.0, 0.0));
                let tip = l
                    .flex
                    .tip_pose(&self.world.bodies)
                    .map_or(rigid, |p| p.translation);
                (tip - rigid).length()
            })
            .collect()
    }

    /// The rotation of the base body relative to its planned pose.
    pub fn base_rotation(&self) -> Rotation {
        self.world.bodies[self.base].position().rotation
    }
}
