//! Strict conversion of a parsed URDF + sidecar into a [`Model`].

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::bounds::{MAX_POSITION_M, MAX_SHAPE_EXTENT_M, MIN_SHAPE_EXTENT_M};
use crate::spatial::SpatialInertia;

use super::check::{finite, inertia_problem};
use super::error::RobotError;
use super::mimic;
use super::model::{
    ActuatedJoint, Actuator, Body, BodyJoint, Frame, FrameKind, Inflatable, JointKind, Mimic,
    Model, Section,
};
use super::sidecar::{Sidecar, MAX_TORQUE, MIN_TORQUE};

/// The file names used in error messages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceFiles {
    /// The URDF file.
    pub urdf: PathBuf,
    /// The sidecar TOML file.
    pub sidecar: PathBuf,
}

impl SourceFiles {
    /// Labels for descriptions that do not come from files.
    pub fn in_memory() -> Self {
        Self {
            urdf: PathBuf::from("<in-memory URDF>"),
            sidecar: PathBuf::from("<in-memory sidecar>"),
        }
    }
}

/// URDF `<origin xyz rpy>` as an isometry (rpy: fixed-axis roll about x,
/// then pitch about y, then yaw about z; `R = Rz(y) Ry(p) Rx(r)`).
pub fn pose_from_urdf(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(pose.xyz[0], pose.xyz[1], pose.xyz[2]),
        UnitQuaternion::from_euler_angles(pose.rpy[0], pose.rpy[1], pose.rpy[2]),
    )
}

/// Every number of an `<origin>` finite, and its position within
/// ±[`MAX_POSITION_M`] (a joint origin at 9.2e18 m made the Cartesian path
/// ask for 4 GiB of steps).
fn check_pose(file: &Path, element: &str, pose: &urdf_rs::Pose) -> Result<(), RobotError> {
    for (i, v) in pose.xyz.iter().enumerate() {
        finite(file, element, &format!("xyz[{i}]"), *v)?;
        if v.abs() > MAX_POSITION_M {
            return Err(RobotError::InvalidGeometry {
                file: file.to_path_buf(),
                element: element.to_string(),
                field: format!("xyz[{i}]"),
                value: *v,
                expected: "a coordinate in [-1e3, 1e3] m",
            });
        }
    }
    for (i, v) in pose.rpy.iter().enumerate() {
        finite(file, element, &format!("rpy[{i}]"), *v)?;
    }
    Ok(())
}

/// Every `<collision>` and `<visual>` of `link`: origins finite and within
/// ±[`MAX_POSITION_M`], box edges, radii and lengths within
/// [[`MIN_SHAPE_EXTENT_M`], [`MAX_SHAPE_EXTENT_M`]] and mesh scales within
/// [1e-6, 1e6], so that no degenerate shape reaches the collision queries
/// (parry's EPA panicked on them).
fn check_geometry(file: &Path, link: &urdf_rs::Link) -> Result<(), RobotError> {
    let shapes = link
        .collision
        .iter()
        .map(|c| ("collision", &c.origin, &c.geometry))
        .chain(
            link.visual
                .iter()
                .map(|v| ("visual", &v.origin, &v.geometry)),
        );
    for (what, origin, geometry) in shapes {
        let element = format!("link \"{}\" <{what}>", link.name);
        check_pose(file, &format!("{element} <origin>"), origin)?;
        let bad = |field: String, value: f64, expected: &'static str| RobotError::InvalidGeometry {
            file: file.to_path_buf(),
            element: element.clone(),
            field,
            value,
            expected,
        };
        let extent = "a finite size in [1e-4, 1e3] m";
        let mut dims: Vec<(String, f64)> = Vec::new();
        match geometry {
            urdf_rs::Geometry::Box { size } => {
                for (i, v) in size.iter().enumerate() {
                    dims.push((format!("<box size>[{i}]"), *v));
                }
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                dims.push(("<cylinder radius>".into(), *radius));
                dims.push(("<cylinder length>".into(), *length));
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                dims.push(("<capsule radius>".into(), *radius));
                if *length != 0.0 {
                    dims.push(("<capsule length>".into(), *length));
                }
            }
            urdf_rs::Geometry::Sphere { radius } => dims.push(("<sphere radius>".into(), *radius)),
            urdf_rs::Geometry::Mesh { scale, .. } => {
                for (i, v) in scale.iter().flat_map(|s| s.iter()).enumerate() {
                    if !(v.is_finite() && (1e-6..=1e6).contains(&v.abs())) {
                        return Err(bad(
                            format!("<mesh scale>[{i}]"),
                            *v,
                            "a finite scale with magnitude in [1e-6, 1e6]",
                        ));
                    }
                }
            }
        }
        for (field, v) in dims {
            if !(v.is_finite() && (MIN_SHAPE_EXTENT_M..=MAX_SHAPE_EXTENT_M).contains(&v)) {
                return Err(bad(field, v, extent));
            }
        }
    }
    Ok(())
}

fn link_inertia(file: &Path, link: &urdf_rs::Link) -> Result<SpatialInertia, RobotError> {
    let el = format!("link \"{}\" <inertial>", link.name);
    let inl = &link.inertial;
    check_pose(file, &format!("{el} <origin>"), &inl.origin)?;
    finite(file, &el, "mass", inl.mass.value)?;
    let i = &inl.inertia;
    for (f, v) in [
        ("ixx", i.ixx),
        ("ixy", i.ixy),
        ("ixz", i.ixz),
        ("iyy", i.iyy),
        ("iyz", i.iyz),
        ("izz", i.izz),
    ] {
        finite(file, &format!("{el} <inertia>"), f, v)?;
    }
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    if let Some(reason) = inertia_problem(inl.mass.value, &tensor) {
        return Err(RobotError::InvalidInertia {
            file: file.to_path_buf(),
            link: link.name.clone(),
            reason,
        });
    }
    let local = SpatialInertia::new(inl.mass.value, Vector3::zeros(), tensor);
    Ok(local.transformed(&pose_from_urdf(&inl.origin)))
}

struct JointLimits {
    lower: f64,
    upper: f64,
    velocity: f64,
    effort: f64,
}

fn joint_limits(
    file: &Path,
    j: &urdf_rs::Joint,
    kind: JointKind,
) -> Result<JointLimits, RobotError> {
    let el = format!("joint \"{}\" <limit>", j.name);
    let bad = |field: &'static str, value: f64, expected: &'static str| RobotError::InvalidLimit {
        file: file.to_path_buf(),
        joint: j.name.clone(),
        field,
        value,
        expected,
    };
    let l = &j.limit;
    for (field, v) in [("effort", l.effort), ("velocity", l.velocity)] {
        if v.is_nan() {
            finite(file, &el, field, v)?;
        }
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(
                field,
                v,
                "a finite value > 0 (a <limit> with effort and velocity is required for actuated joints)",
            ));
        }
    }
    let (lower, upper) = if kind == JointKind::Continuous {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        for (field, v) in [("lower", l.lower), ("upper", l.upper)] {
            if v.is_nan() {
                finite(file, &el, field, v)?;
            }
            if !v.is_finite() {
                return Err(bad(field, v, "a finite position limit"));
            }
        }
        if l.lower >= l.upper {
            return Err(bad("upper", l.upper, "upper > lower"));
        }
        (l.lower, l.upper)
    };
    Ok(JointLimits {
        lower,
        upper,
        velocity: l.velocity,
        effort: l.effort,
    })
}

fn joint_kind(file: &Path, j: &urdf_rs::Joint) -> Result<JointKind, RobotError> {
    use urdf_rs::JointType as T;
    let kind = match j.joint_type {
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        T::Fixed => JointKind::Fixed,
        ref other => {
            let found = match other {
                T::Floating => "floating",
                T::Planar => "planar",
                T::Spherical => "spherical",
                _ => "unknown",
            };
            return Err(RobotError::UnsupportedJointType {
                file: file.to_path_buf(),
                joint: j.name.clone(),
                found: found.to_string(),
            });
        }
    };
    Ok(kind)
}

/// Rotation taking the x-axis onto `axis` by the shortest arc (a half turn
/// about z for `axis = −x`).
pub(crate) fn x_onto(axis: &Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// Inertia of a uniform hollow cylinder (tube wall) of mid-surface radius
/// `r`, wall `t`, density `rho` and length `len`, in a frame with origin at
/// one end and x along the axis: mass `ρ·2πrt·len`, axial moment
/// `m (r² + t²/4)`, transverse `m ((r² + t²/4)/2 + len²/12)` about the COM.
pub fn tube_segment_inertia(r: f64, t: f64, rho: f64, len: f64) -> SpatialInertia {
    let m = rho * 2.0 * std::f64::consts::PI * r * t * len;
    let rr = r * r + t * t / 4.0;
    let transverse = m * (rr / 2.0 + len * len / 12.0);
    SpatialInertia::new(
        m,
        Vector3::new(len / 2.0, 0.0, 0.0),
        Matrix3::from_diagonal(&Vector3::new(m * rr, transverse, transverse)),
    )
}

impl Model {
    /// Convert a parsed URDF and sidecar; `files` labels the error messages.
    ///
    /// Strict: see [`RobotError`] for every rejected input.
    pub fn from_parts(
        urdf: &urdf_rs::Robot,
        sidecar: &Sidecar,
        files: &SourceFiles,
    ) -> Result<Model, RobotError> {
        let uf = files.urdf.as_path();
        let sf = files.sidecar.as_path();
        sidecar.validate(sf)?;
        if urdf.links.is_empty() {
            return Err(RobotError::NoLinks {
                file: uf.to_path_buf(),
            });
        }
        // Links.
        let mut link_index: HashMap<&str, usize> = HashMap::new();
        let mut inertias = Vec::with_capacity(urdf.links.len());
        for (i, l) in urdf.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(RobotError::DuplicateName {
                    file: uf.to_path_buf(),
                    kind: "link",
                    name: l.name.clone(),
                });
            }
            inertias.push(link_inertia(uf, l)?);
            check_geometry(uf, l)?;
        }
        // Joints.
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        let mut kinds = Vec::with_capacity(urdf.joints.len());
        for (ji, j) in urdf.joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), ji).is_some() {
                return Err(RobotError::DuplicateName {
                    file: uf.to_path_buf(),
                    kind: "joint",
                    name: j.name.clone(),
                });
            }
            let kind = joint_kind(uf, j)?;
            let el = format!("joint \"{}\"", j.name);
            check_pose(uf, &format!("{el} <origin>"), &j.origin)?;
            for (i, v) in j.axis.xyz.iter().enumerate() {
                finite(uf, &format!("{el} <axis>"), &format!("xyz[{i}]"), *v)?;
            }
            for (role, name) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !link_index.contains_key(name.as_str()) {
                    return Err(RobotError::MissingLink {
                        file: uf.to_path_buf(),
                        joint: j.name.clone(),
                        role,
                        link: name.clone(),
                    });
                }
            }
            let child = link_index[j.child.link.as_str()];
            if let Some(first) = parent_joint[child] {
                return Err(RobotError::MultipleParents {
                    file: uf.to_path_buf(),
                    link: j.child.link.clone(),
                    first: urdf.joints[first].name.clone(),
                    second: j.name.clone(),
                });
            }
            parent_joint[child] = Some(ji);
            kinds.push(kind);
        }
        // Root.
        let roots: Vec<usize> = (0..urdf.links.len())
            .filter(|&i| parent_joint[i].is_none())
            .collect();
        if roots.len() > 1 {
            return Err(RobotError::MultipleRoots {
                file: uf.to_path_buf(),
                roots: roots.iter().map(|&i| urdf.links[i].name.clone()).collect(),
            });
        }
        let Some(&root) = roots.first() else {
            return Err(RobotError::Cycle {
                file: uf.to_path_buf(),
                link: urdf.links[0].name.clone(),
            });
        };
        // Mimic couplings, then the actuated (independent) joints in URDF
        // order; a mimic joint is moved by its master's coordinate.
        let couplings = mimic::resolve(uf, &urdf.joints, &kinds, &joint_names)?;
        let mut q_index: Vec<Option<usize>> = vec![None; urdf.joints.len()];
        let mut nq = 0;
        for (ji, kind) in kinds.iter().enumerate() {
            if *kind != JointKind::Fixed && couplings[ji].is_none() {
                q_index[ji] = Some(nq);
                nq += 1;
            }
        }
        let drive: Vec<Option<usize>> = (0..urdf.joints.len())
            .map(|ji| match couplings[ji] {
                Some(c) => q_index[c.master],
                None => q_index[ji],
            })
            .collect();
        // Depth-first topological order from the root.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
        for j in &urdf.joints {
            children[link_index[j.parent.link.as_str()]].push(link_index[j.child.link.as_str()]);
        }
        let mut order = Vec::with_capacity(urdf.links.len());
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            order.push(l);
            for &c in children[l].iter().rev() {
                stack.push(c);
            }
        }
        if order.len() < urdf.links.len() {
            let mut seen = vec![false; urdf.links.len()];
            for &l in &order {
                seen[l] = true;
            }
            let first = (0..urdf.links.len()).find(|&l| !seen[l]).unwrap_or(0);
            return Err(RobotError::Cycle {
                file: uf.to_path_buf(),
                link: urdf.links[first].name.clone(),
            });
        }
        let mut body_of_link = vec![0usize; urdf.links.len()];
        for (b, &l) in order.iter().enumerate() {
            body_of_link[l] = b;
        }
        // Bodies.
        let mut bodies = Vec::with_capacity(order.len());
        let mut joints: Vec<Option<ActuatedJoint>> = vec![None; nq];
        for &l in &order {
            let link = &urdf.links[l];
            let (parent, joint) = match parent_joint[l] {
                None => (
                    None,
                    BodyJoint {
                        name: String::new(),
                        kind: JointKind::Fixed,
                        origin: Isometry3::identity(),
                        axis: Vector3::x_axis(),
                        q_index: None,
                        mimic: None,
                    },
                ),
                Some(ji) => {
                    let j = &urdf.joints[ji];
                    let kind = kinds[ji];
                    let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
                    let axis = if kind == JointKind::Fixed {
                        Unit::try_new(a, 1e-12).unwrap_or_else(Vector3::x_axis)
                    } else {
                        Unit::try_new(a, 1e-12).ok_or_else(|| RobotError::InvalidAxis {
                            file: uf.to_path_buf(),
                            joint: j.name.clone(),
                            x: a.x,
                            y: a.y,
                            z: a.z,
                        })?
                    };
                    if let Some(qi) = q_index[ji] {
                        let lim = joint_limits(uf, j, kind)?;
                        joints[qi] = Some(ActuatedJoint {
                            name: j.name.clone(),
                            kind,
                            body: body_of_link[l],
                            lower: lim.lower,
                            upper: lim.upper,
                            velocity: lim.velocity,
                            effort: lim.effort,
                            // The sidecar's entry replaces it below.
                            actuator: Actuator::from_urdf(lim.effort),
                        });
                    }
                    (
                        Some(body_of_link[link_index[j.parent.link.as_str()]]),
                        BodyJoint {
                            name: j.name.clone(),
                            kind,
                            origin: pose_from_urdf(&j.origin),
                            axis,
                            q_index: drive[ji],
                            mimic: couplings[ji].map(|c| Mimic {
                                master: urdf.joints[c.master].name.clone(),
                                multiplier: c.multiplier,
                                offset: c.offset,
                            }),
                        },
                    )
                }
            };
            bodies.push(Body {
                name: link.name.clone(),
                parent,
                joint,
                link_inertia: inertias[l],
                inertia: inertias[l],
            });
        }
        // `joints` is fully populated: every actuated joint's child is a body.
        let mut joints: Vec<ActuatedJoint> = joints.into_iter().flatten().collect();
        debug_assert_eq!(joints.len(), nq);
        for (ji, c) in couplings.iter().enumerate() {
            if let (Some(c), Some(qi)) = (c, drive[ji]) {
                mimic::narrow_master_limits(uf, &urdf.joints[ji], kinds[ji], c, &mut joints[qi])?;
            }
        }
        // Sidecar joints.
        let mut seen_entry = vec![false; nq];
        for e in &sidecar.joints {
            let Some(&ji) = joint_names.get(e.name.as_str()) else {
                return Err(RobotError::UnknownJoint {
                    file: sf.to_path_buf(),
                    joint: e.name.clone(),
                });
            };
            if let Some(c) = couplings[ji] {
                return Err(RobotError::MimicEntry {
                    file: sf.to_path_buf(),
                    joint: e.name.clone(),
                    master: urdf.joints[c.master].name.clone(),
                });
            }
            let Some(qi) = q_index[ji] else {
                return Err(RobotError::NotActuated {
                    file: sf.to_path_buf(),
                    joint: e.name.clone(),
                });
            };
            if seen_entry[qi] {
                return Err(RobotError::DuplicateEntry {
                    file: sf.to_path_buf(),
                    key: "joint",
                    name: e.name.clone(),
                });
            }
            seen_entry[qi] = true;
            joints[qi].actuator = Actuator::from(e);
        }
        // A joint without an entry drives with its URDF effort: the same
        // bounds as a sidecar torque.
        for (j, _) in joints.iter().zip(&seen_entry).filter(|(_, s)| !**s) {
            if !(MIN_TORQUE..=MAX_TORQUE).contains(&j.effort) {
                return Err(RobotError::InvalidLimit {
                    file: uf.to_path_buf(),
                    joint: j.name.clone(),
                    field: "effort",
                    value: j.effort,
                    expected: "1e-3 ..= 1e7 N*m (N): without a sidecar [[joint]] entry the effort is the joint's torque limit",
                });
            }
        }
        // Frames: links first.
        let mut frames: Vec<Frame> = bodies
            .iter()
            .enumerate()
            .map(|(b, body)| Frame {
                name: body.name.clone(),
                body: b,
                placement: Isometry3::identity(),
                kind: FrameKind::Link,
            })
            .collect();
        // Inflatables and sections.
        let mut inflatables: Vec<Inflatable> = Vec::new();
        let mut sections: Vec<Section> = Vec::new();
        for e in &sidecar.inflatables {
            let Some(&l) = link_index.get(e.link.as_str()) else {
                return Err(RobotError::UnknownLink {
                    file: sf.to_path_buf(),
                    key: "inflatable.link",
                    link: e.link.clone(),
                });
            };
            let body = body_of_link[l];
            if inflatables.iter().any(|i| i.body == body) {
                return Err(RobotError::DuplicateEntry {
                    file: sf.to_path_buf(),
                    key: "inflatable",
                    name: e.link.clone(),
                });
            }
            // validate() checked |axis| = 1 ± 1e-6.
            let axis = Unit::new_normalize(Vector3::from(e.axis));
            let root = Vector3::from(e.root);
            let rot = x_onto(&axis);
            let mut ids = Vec::new();
            for s in e.sections_or_default() {
                if frames.iter().any(|f| f.name == s.name) {
                    return Err(RobotError::DuplicateName {
                        file: sf.to_path_buf(),
                        kind: "frame",
                        name: s.name.clone(),
                    });
                }
                let placement = Isometry3::from_parts(
                    Translation3::from(root + s.offset * axis.into_inner()),
                    rot,
                );
                let proximal = tube_segment_inertia(e.radius, e.thickness, e.density, s.offset)
                    .transformed(&Isometry3::from_parts(Translation3::from(root), rot));
                if proximal.mass > inertias[l].mass * (1.0 + 1e-12) {
                    return Err(RobotError::InvalidValue {
                        file: sf.to_path_buf(),
                        key: format!("inflatable.{}.section.{}.offset", e.link, s.name),
                        value: s.offset,
                        expected: "an offset whose proximal tube wall mass (2π·radius·thickness·density·offset) does not exceed the URDF link mass",
                    });
                }
                ids.push(sections.len());
                frames.push(Frame {
                    name: s.name.clone(),
                    body,
                    placement,
                    kind: FrameKind::Section(sections.len()),
                });
                sections.push(Section {
                    name: s.name.clone(),
                    inflatable: inflatables.len(),
                    body,
                    offset: s.offset,
                    placement,
                    proximal,
                });
            }
            inflatables.push(Inflatable {
                body,
                axis,
                root,
                sections: ids,
                params: e.clone(),
            });
        }
        Ok(Model {
            name: sidecar.robot.name.clone(),
            damping_beta: sidecar.robot.damping_beta,
            bodies,
            joints,
            inflatables,
            sections,
            frames,
            payloads: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x_onto_maps_x_to_the_axis() {
        for a in [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.3, -0.4, 0.5),
        ] {
            let axis = Unit::new_normalize(a);
            let r = x_onto(&axis);
            assert!((r * Vector3::x() - axis.into_inner()).norm() < 1e-12);
        }
        // Axis z: section y stays in the link's x-y plane (shortest arc about -y).
        let r = x_onto(&Vector3::z_axis());
        assert!((r * Vector3::y() - Vector3::y()).norm() < 1e-12);
    }

    #[test]
    fn inertial_rpy_rotates_the_tensor_into_the_link_frame() {
        let robot = urdf_rs::read_from_string(
            r#"<robot name="r"><link name="a"><inertial>
                <origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
                <mass value="2"/>
                <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="2.5"/>
              </inertial></link></robot>"#,
        )
        .expect("parses");
        let i = link_inertia(Path::new("r.urdf"), &robot.links[0]).expect("valid");
        assert_eq!(i.mass, 2.0);
        assert!((i.com - Vector3::new(0.1, 0.2, 0.3)).norm() < 1e-15);
        // A quarter turn about z swaps the x and y principal moments.
        let expect = Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 2.5));
        assert!((i.inertia_com - expect).norm() < 1e-12);
    }

    #[test]
    fn tube_segment_mass_and_moments() {
        let i = tube_segment_inertia(0.1, 0.002, 1000.0, 0.5);
        let m = 1000.0 * 2.0 * std::f64::consts::PI * 0.1 * 0.002 * 0.5;
        assert!((i.mass - m).abs() < 1e-12);
        // Hollow cylinder, ro = 0.101, ri = 0.099: axial m (ro² + ri²)/2.
        let axial = m * (0.101_f64.powi(2) + 0.099_f64.powi(2)) / 2.0;
        assert!((i.inertia_com[(0, 0)] - axial).abs() < 1e-15);
        assert!((i.inertia_com[(1, 1)] - (axial / 2.0 + m * 0.25 / 12.0)).abs() < 1e-15);
        assert_eq!(i.com, Vector3::new(0.25, 0.0, 0.0));
    }
}
