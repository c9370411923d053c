//! Builders: attach a flexible link as a multibody chain after a rigid parent.

use std::f64::consts::FRAC_PI_2;

use rapier3d_f64::dynamics::{
    GenericJoint, GenericJointBuilder, JointAxesMask, MultibodyJointSet, RigidBodyBuilder,
    RigidBodyHandle, RigidBodySet,
};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;

use super::error::FlexError;
use super::link::{
    FlexLink, JointCoords, JointElement, SectionAxis, SpringDof, SpringLaw, Station,
};
use super::section;
use super::spec::{BendAxis, FlexLinkSpec, FlexSettings, PrbmSpec, RootStub, VirtualJointKind};

/// Where a flexible link is attached: the parent body and the root (section)
/// frame in the parent's local frame (x along the tube).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    /// The rigid parent body (a motor housing, the base, ...).
    pub parent: RigidBodyHandle,
    /// Root frame of the tube in the parent's frame.
    pub root_in_parent: Pose,
}

/// Rapier joint layout of one virtual joint.
#[derive(Debug, Clone, PartialEq)]
enum Layout {
    Spherical,
    Revolutes(Vec<SectionAxis>),
}

/// One rigid cell after a virtual joint: starts at `x`, `len` long.
struct Cell {
    x: f64,
    len: f64,
}

/// What the generic chain builder needs.
struct ChainPlan<'a> {
    name: &'a str,
    length: f64,
    radius: f64,
    mass_per_length: f64,
    tip_mass: f64,
    stub_len: f64,
    cells: Vec<Cell>,
    layout: Layout,
    /// Spring law per section axis [x, y, z].
    laws: [SpringLaw; 3],
    root_stub: RootStub,
    ghost_mass_fraction: f64,
}

/// Mass properties of a tube piece [0, len] along x with an optional point
/// mass at its end (thin tube: I_xx = m r², I_yy = I_zz = m (r²/2 + len²/12)).
fn tube_piece_mass(mu: f64, len: f64, radius: f64, end_mass: f64) -> MassProperties {
    let m = mu * len;
    let r2 = radius * radius;
    let tube = MassProperties::new(
        Vector::new(0.5 * len, 0.0, 0.0),
        m,
        Vector::new(
            m * r2,
            m * (0.5 * r2 + len * len / 12.0),
            m * (0.5 * r2 + len * len / 12.0),
        ),
    );
    if end_mass > 0.0 {
        tube + MassProperties::new(Vector::new(len, 0.0, 0.0), end_mass, Vector::ZERO)
    } else {
        tube
    }
}

/// Rotation taking the joint's x axis onto `axis` of the section frame.
fn axis_rotation(axis: SectionAxis) -> Rotation {
    match axis {
        SectionAxis::X => Rotation::IDENTITY,
        SectionAxis::Y => Rotation::from_rotation_z(FRAC_PI_2),
        SectionAxis::Z => Rotation::from_rotation_y(-FRAC_PI_2),
    }
}

fn revolute(frame_in_parent: Pose, axis: SectionAxis) -> GenericJoint {
    let ra = Pose::from_rotation(axis_rotation(axis));
    GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(frame_in_parent * ra)
        .local_frame2(ra)
        .build()
}

fn spherical(frame_in_parent: Pose) -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::LOCKED_SPHERICAL_AXES)
        .local_frame1(frame_in_parent)
        .local_frame2(Pose::IDENTITY)
        .build()
}

fn fixed(frame_in_parent: Pose) -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
        .local_frame1(frame_in_parent)
        .local_frame2(Pose::IDENTITY)
        .build()
}

fn translation_x(x: f64) -> Pose {
    Pose::from_translation(Vector::new(x, 0.0, 0.0))
}

fn build_chain(
    bodies: &mut RigidBodySet,
    mbj: &mut MultibodyJointSet,
    at: Attachment,
    plan: ChainPlan<'_>,
) -> Result<FlexLink, FlexError> {
    let parent_pose = *bodies
        .get(at.parent)
        .ok_or_else(|| FlexError::MissingParent {
            link: plan.name.to_string(),
            parent: format!("{:?}", at.parent),
        })?
        .position();
    let root_world = parent_pose * at.root_in_parent;
    let rejected = |joint: usize| FlexError::JointRejected {
        link: plan.name.to_string(),
        joint,
    };
    let make_body = |bodies: &mut RigidBodySet, x: f64, mp: MassProperties| {
        bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(root_world * translation_x(x))
                .additional_mass_properties(mp)
                .can_sleep(false),
        )
    };

    let stub_mass = tube_piece_mass(plan.mass_per_length, plan.stub_len, plan.radius, 0.0);
    // The body the first virtual joint hangs on, and the joint frame in it.
    let (root_body, mut prev, mut prev_frame) = match plan.root_stub {
        RootStub::OwnBody => {
            let b = make_body(bodies, 0.0, stub_mass);
            mbj.insert(at.parent, b, fixed(at.root_in_parent), true)
                .ok_or_else(|| rejected(0))?;
            (Some(b), b, translation_x(plan.stub_len))
        }
        RootStub::LeaveToCaller => (
            None,
            at.parent,
            at.root_in_parent * translation_x(plan.stub_len),
        ),
    };

    let ncells = plan.cells.len();
    let mut segments = Vec::with_capacity(ncells);
    let mut stations = Vec::with_capacity(ncells);
    for (ci, cell) in plan.cells.iter().enumerate() {
        let end_mass = if ci + 1 == ncells { plan.tip_mass } else { 0.0 };
        let mp = tube_piece_mass(plan.mass_per_length, cell.len, plan.radius, end_mass);
        let mut elements = Vec::new();
        match &plan.layout {
            Layout::Spherical => {
                let b = make_body(bodies, cell.x, mp);
                let h = mbj
                    .insert(prev, b, spherical(prev_frame), true)
                    .ok_or_else(|| rejected(ci))?;
                let dofs = [SectionAxis::X, SectionAxis::Y, SectionAxis::Z]
                    .iter()
                    .enumerate()
                    .map(|(i, &axis)| SpringDof {
                        local_dof: i,
                        spatial: 3 + i,
                        axis,
                        law: plan.laws[axis.index()],
                    })
                    .collect();
                elements.push(JointElement {
                    handle: h,
                    body: b,
                    coords: JointCoords::Spherical,
                    dofs,
                });
                prev = b;
            }
            Layout::Revolutes(axes) => {
                let ghost = MassProperties::new(
                    Vector::ZERO,
                    mp.mass() * plan.ghost_mass_fraction,
                    mp.principal_inertia() * plan.ghost_mass_fraction,
                );
                for (ai, &axis) in axes.iter().enumerate() {
                    let last = ai + 1 == axes.len();
                    let b = make_body(bodies, cell.x, if last { mp } else { ghost });
                    let h = mbj
                        .insert(prev, b, revolute(prev_frame, axis), true)
                        .ok_or_else(|| rejected(ci))?;
                    elements.push(JointElement {
                        handle: h,
                        body: b,
                        coords: JointCoords::Revolute,
                        dofs: vec![SpringDof {
                            local_dof: 0,
                            spatial: 3,
                            axis,
                            law: plan.laws[axis.index()],
                        }],
                    });
                    prev = b;
                    prev_frame = Pose::IDENTITY;
                }
            }
        }
        segments.push(prev);
        stations.push(Station {
            x: cell.x,
            elements,
        });
        prev_frame = translation_x(cell.len);
    }
    let link = FlexLink {
        name: plan.name.to_string(),
        length: plan.length,
        parent: at.parent,
        root_body,
        root_stub_mass: stub_mass.transform_by(&at.root_in_parent),
        segments,
        stations,
        tip_in_body: prev_frame,
    };
    link.apply_parameters(mbj)?;
    Ok(link)
}

/// Attaches the distributed model of `spec` after `at.parent`: n cells of
/// ℓ = L/n, virtual joints at the cell midpoints (first at ℓ/2 from the root,
/// n − 1 full cells, last cell ℓ/2 long), bending springs k = E_p I/ℓ about y
/// and z, torsion spring G_p J/ℓ, damping c = β k on every spring DoF.
///
/// Returns the link; its springs and damping are already written
/// ([`FlexLink::apply_parameters`] again if the multibody's DoF layout changes).
pub fn attach_flexible_link(
    bodies: &mut RigidBodySet,
    mbj: &mut MultibodyJointSet,
    at: Attachment,
    spec: &FlexLinkSpec,
    settings: &FlexSettings,
) -> Result<FlexLink, FlexError> {
    spec.validate()?;
    settings.validate(&spec.name)?;
    let n = settings.n_segments;
    let ell = spec.length / n as f64;
    let cells = (0..n)
        .map(|i| Cell {
            x: 0.5 * ell + i as f64 * ell,
            len: if i + 1 == n { 0.5 * ell } else { ell },
        })
        .collect();
    let kb = section::lumped_bending_stiffness(spec.ei(), ell);
    let kt = section::lumped_torsion_stiffness(spec.gj(), ell);
    let law = |k: f64| SpringLaw {
        stiffness: k,
        damping: section::proportional_damping(spec.beta, k),
        saturation: None,
    };
    let layout = match settings.joint {
        VirtualJointKind::Spherical => Layout::Spherical,
        VirtualJointKind::Cardan => {
            Layout::Revolutes(vec![SectionAxis::X, SectionAxis::Y, SectionAxis::Z])
        }
        VirtualJointKind::BendingPair => Layout::Revolutes(vec![SectionAxis::Y, SectionAxis::Z]),
        VirtualJointKind::Planar(BendAxis::Y) => Layout::Revolutes(vec![SectionAxis::Y]),
        VirtualJointKind::Planar(BendAxis::Z) => Layout::Revolutes(vec![SectionAxis::Z]),
    };
    build_chain(
        bodies,
        mbj,
        at,
        ChainPlan {
            name: &spec.name,
            length: spec.length,
            radius: spec.radius,
            mass_per_length: spec.mass_per_length,
            tip_mass: spec.tip_mass,
            stub_len: 0.5 * ell,
            cells,
            layout,
            laws: [law(kt), law(kb), law(kb)],
            root_stub: settings.root_stub,
            ghost_mass_fraction: settings.ghost_mass_fraction,
        },
    )
}

/// Attaches the PRBM of `spec` after `at.parent` (Fig. 2.14): a rigid piece
/// [0, l1], two revolute virtual joints at l1 (bending y then z, one ghost
/// body between), a rigid piece [l1, L]; torsion neglected. With a collapse
/// moment the spring law is M = k·clamp(δ, ±M_c/k) (Fig. 3.15), realised by
/// moving the spring rest angle in [`FlexLink::prepare_step`].
pub fn attach_prbm_link(
    bodies: &mut RigidBodySet,
    mbj: &mut MultibodyJointSet,
    at: Attachment,
    spec: &PrbmSpec,
    root_stub: RootStub,
) -> Result<FlexLink, FlexError> {
    spec.validate()?;
    let l1 = spec.l1();
    let law = SpringLaw {
        stiffness: spec.stiffness,
        damping: spec.damping,
        saturation: spec.collapse_moment,
    };
    build_chain(
        bodies,
        mbj,
        at,
        ChainPlan {
            name: &spec.name,
            length: spec.length,
            radius: spec.radius,
            mass_per_length: spec.mass_per_length,
            tip_mass: spec.tip_mass,
            stub_len: l1,
            cells: vec![Cell {
                x: l1,
                len: spec.length - l1,
            }],
            layout: Layout::Revolutes(vec![SectionAxis::Y, SectionAxis::Z]),
            laws: [law, law, law],
            root_stub,
            ghost_mass_fraction: 1e-4,
        },
    )
}
