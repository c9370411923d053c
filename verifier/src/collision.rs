//! Clearance between the robot and the scene bodies (parry distance queries).
//!
//! Subset checked (documented in the README): the URDF `<collision>` boxes,
//! cylinders, capsules and spheres of the rigid links, each inflatable link
//! as a chain of capsules of the tube radius through its root, segment
//! origins and tip (so the deflected shape is seen), against the scene's
//! static bodies (box, cylinder, sphere, capsule; meshes are skipped and
//! listed). Not checked: self-collision, the base group against the body the
//! robot is mounted on, bodies carried by the payload.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use popup_model::robot::{pose_from_urdf, Model};
use popup_model::scene::{Scene, ShapeSpec};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::parry::bounding_volume::BoundingSphere;
use rapier3d_f64::parry::query;
use rapier3d_f64::parry::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};

use crate::error::VerifyError;
use crate::robot::kin::to_pose;
use crate::robot::RobotSim;

/// A shape fixed to a robot body: model body index, pose in the link frame.
struct RobotShape {
    body: usize,
    in_link: Pose,
    shape: SharedShape,
    /// The shape's bounding sphere in its own frame.
    sphere: BoundingSphere,
}

/// A static scene body.
struct SceneShape {
    name: String,
    pose: Pose,
    shape: SharedShape,
    mounted: bool,
    /// The shape's bounding sphere in the world frame.
    sphere: BoundingSphere,
}

/// The closest robot–scene pair at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Distance, m (0 when touching or penetrating).
    pub distance: f64,
    /// `robot part ↔ scene body`.
    pub pair: String,
}

/// Collision geometry of the robot and the scene.
pub struct CollisionModel {
    robot: Vec<RobotShape>,
    scene: Vec<SceneShape>,
    /// Scene bodies not checked (meshes).
    pub skipped: Vec<String>,
}

/// z-axis cylinder (URDF) as parry's y-axis cylinder: rotate y → z.
fn z_cylinder_pose() -> Pose {
    to_pose(&Isometry3::from_parts(
        nalgebra::Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    ))
}

fn scene_shape(s: &ShapeSpec) -> Option<(SharedShape, Pose)> {
    Some(match s {
        ShapeSpec::Box { size } => (
            SharedShape::new(Cuboid::new(Vector::new(size[0], size[1], size[2]) * 0.5)),
            Pose::IDENTITY,
        ),
        ShapeSpec::Cylinder { radius, length } => (
            SharedShape::new(Cylinder::new(0.5 * length, *radius)),
            z_cylinder_pose(),
        ),
        ShapeSpec::Sphere { radius } => (SharedShape::new(Ball::new(*radius)), Pose::IDENTITY),
        ShapeSpec::Capsule { radius, length } => (
            SharedShape::new(Capsule::new_z(0.5 * length, *radius)),
            Pose::IDENTITY,
        ),
        ShapeSpec::Mesh { .. } => return None,
    })
}

impl CollisionModel {
    /// From the URDF collision elements and the scene's static bodies.
    /// A shape with a size that is not finite and positive is an error naming
    /// its part (parry's EPA panics on degenerate geometry).
    pub fn new(
        model: &Model,
        urdf: Option<&urdf_rs::Robot>,
        scene: Option<&Scene>,
    ) -> Result<Self, VerifyError> {
        let mut robot = Vec::new();
        if let Some(u) = urdf {
            for link in &u.links {
                let Some(b) = model.body_index(&link.name) else {
                    continue;
                };
                if model.inflatables().iter().any(|f| f.body == b) {
                    continue;
                }
                for (i, c) in link.collision.iter().enumerate() {
                    check_sizes(
                        &format!("link `{}` <collision> {i}", link.name),
                        &urdf_sizes(&c.geometry),
                    )?;
                    let o = to_pose(&pose_from_urdf(&c.origin));
                    let (shape, local) = match &c.geometry {
                        urdf_rs::Geometry::Box { size } => (
                            SharedShape::new(Cuboid::new(
                                Vector::new(size[0], size[1], size[2]) * 0.5,
                            )),
                            Pose::IDENTITY,
                        ),
                        urdf_rs::Geometry::Cylinder { radius, length } => (
                            SharedShape::new(Cylinder::new(0.5 * length, *radius)),
                            z_cylinder_pose(),
                        ),
                        urdf_rs::Geometry::Capsule { radius, length } => (
                            SharedShape::new(Capsule::new_z(0.5 * length, *radius)),
                            Pose::IDENTITY,
                        ),
                        urdf_rs::Geometry::Sphere { radius } => {
                            (SharedShape::new(Ball::new(*radius)), Pose::IDENTITY)
                        }
                        urdf_rs::Geometry::Mesh { .. } => continue,
                    };
                    robot.push(RobotShape {
                        body: b,
                        in_link: o * local,
                        sphere: shape.compute_local_bounding_sphere(),
                        shape,
                    });
                }
            }
        }
        let mut scene_shapes = Vec::new();
        let mut skipped = Vec::new();
        if let Some(sc) = scene {
            for b in sc.static_bodies() {
                check_sizes(&format!("scene body `{}`", b.name), &scene_sizes(&b.shape))?;
                match scene_shape(&b.shape) {
                    Some((shape, local)) => {
                        let pose = to_pose(&b.pose.to_isometry()) * local;
                        scene_shapes.push(SceneShape {
                            name: b.name.clone(),
                            sphere: shape.compute_bounding_sphere(&pose),
                            pose,
                            shape,
                            mounted: sc.robot.mounted_on.as_deref() == Some(b.name.as_str()),
                        })
                    }
                    None => skipped.push(b.name.clone()),
                }
            }
        }
        Ok(Self {
            robot,
            scene: scene_shapes,
            skipped,
        })
    }

    /// Whether anything is checked.
    pub fn is_empty(&self) -> bool {
        self.scene.is_empty()
    }

    /// The smallest distance between the robot and the scene now.
    /// `world_from_sim`: the scene's world frame from the simulation frame
    /// (the simulation runs in the scene's world frame: identity).
    /// `skip`: a scene body left out (the grasped handle during the capture).
    pub fn clearance(
        &self,
        sim: &RobotSim,
        model: &Model,
        skip: Option<&str>,
    ) -> Result<Option<Clearance>, VerifyError> {
        if self.scene.is_empty() {
            return Ok(None);
        }
        // Every pair in a fixed order; GJK only where the pair's bounding
        // spheres could be closer than the best pair so far (or than the
        // nearest centres: each shape's centre is inside it, so the centres'
        // distance bounds the pair's from above). A pair skipped so has a
        // distance above the minimum, so the result is the one a full scan gives.
        let mut pairs: Vec<Candidate> = Vec::new();
        for (ri, rs) in self.robot.iter().enumerate() {
            let on_base = sim.body_of[rs.body].0 == sim.base;
            let pose = sim.link_pose(rs.body) * rs.in_link;
            let sphere = rs.sphere.transform_by(&pose);
            for (si, s) in self.scene.iter().enumerate() {
                if (s.mounted && on_base) || skip == Some(s.name.as_str()) {
                    continue;
                }
                pairs.push(Candidate::new(
                    Part::Rigid(ri, pose),
                    &sphere,
                    si,
                    &s.sphere,
                ));
            }
        }
        for (li, l) in sim.links.iter().enumerate() {
            let bodies = &sim.world.bodies;
            let root = *bodies[l.flex.parent].position() * l.root_in_parent;
            let mut pts = vec![root.translation];
            pts.extend(
                l.flex
                    .segments
                    .iter()
                    .map(|h| bodies[*h].position().translation),
            );
            if let Some(t) = l.flex.tip_pose(bodies) {
                pts.push(t.translation);
            }
            let r = sim_radius(model, l.body);
            for w in pts.windows(2) {
                let cap = Capsule::new(w[0], w[1], r);
                let sphere =
                    BoundingSphere::new(0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]).length() + r);
                for (si, s) in self.scene.iter().enumerate() {
                    if skip == Some(s.name.as_str()) {
                        continue;
                    }
                    pairs.push(Candidate::new(Part::Cell(li, cap), &sphere, si, &s.sphere));
                }
            }
        }
        let ceiling = pairs.iter().map(|c| c.upper).fold(f64::INFINITY, f64::min);
        let mut best: Option<(f64, usize)> = None;
        for (k, c) in pairs.iter().enumerate() {
            let bound = best.map_or(ceiling, |(d, _)| d.min(ceiling));
            if c.lower > bound {
                continue;
            }
            let s = &self.scene[c.scene];
            let (name, d) = match &c.part {
                Part::Rigid(ri, pose) => {
                    let rs = &self.robot[*ri];
                    let a = model.bodies()[rs.body].name.as_str();
                    let d = signed_distance(pose, rs.shape.as_ref(), &s.pose, s.shape.as_ref());
                    (a, d)
                }
                Part::Cell(li, cap) => {
                    let a = sim.links[*li].name.as_str();
                    (
                        a,
                        signed_distance(&Pose::IDENTITY, cap, &s.pose, s.shape.as_ref()),
                    )
                }
            };
            let d = d.ok_or_else(|| unmeasurable(name, &s.name))?;
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, k));
            }
        }
        Ok(best.map(|(distance, k)| {
            let c = &pairs[k];
            let a = match &c.part {
                Part::Rigid(ri, _) => model.bodies()[self.robot[*ri].body].name.as_str(),
                Part::Cell(li, _) => sim.links[*li].name.as_str(),
            };
            Clearance {
                distance,
                pair: format!("{a} <-> {}", self.scene[c.scene].name),
            }
        }))
    }
}

/// The robot side of a pair: a rigid link's shape at its pose, or a cell of
/// an inflatable link as a capsule between its joints.
enum Part {
    Rigid(usize, Pose),
    Cell(usize, Capsule),
}

/// A robot–scene pair with bounds of its distance from bounding spheres.
struct Candidate {
    part: Part,
    scene: usize,
    /// Gap of the bounding spheres (≤ the distance).
    lower: f64,
    /// Distance of the centres (≥ the distance: each centre is inside its shape).
    upper: f64,
}

impl Candidate {
    fn new(part: Part, a: &BoundingSphere, scene: usize, b: &BoundingSphere) -> Self {
        let centres = (a.center() - b.center()).length();
        Self {
            part,
            scene,
            lower: centres - a.radius() - b.radius(),
            upper: centres,
        }
    }
}

fn unmeasurable(a: &str, b: &str) -> VerifyError {
    VerifyError::Geometry {
        part: format!("{a} <-> {b}"),
        message: "parry cannot measure the distance of this pair of shapes".into(),
    }
}

/// The sizes (m) of a URDF geometry; none for a mesh (not checked).
fn urdf_sizes(g: &urdf_rs::Geometry) -> Vec<(&'static str, f64)> {
    match g {
        urdf_rs::Geometry::Box { size } => {
            vec![
                ("size[0]", size[0]),
                ("size[1]", size[1]),
                ("size[2]", size[2]),
            ]
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            vec![("radius", *radius), ("length", *length)]
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            vec![("radius", *radius), (CAPSULE_LENGTH, *length)]
        }
        urdf_rs::Geometry::Sphere { radius } => vec![("radius", *radius)],
        urdf_rs::Geometry::Mesh { .. } => Vec::new(),
    }
}

/// The sizes (m) of a scene shape; none for a mesh (not checked).
fn scene_sizes(s: &ShapeSpec) -> Vec<(&'static str, f64)> {
    match s {
        ShapeSpec::Box { size } => {
            vec![
                ("size[0]", size[0]),
                ("size[1]", size[1]),
                ("size[2]", size[2]),
            ]
        }
        ShapeSpec::Cylinder { radius, length } => vec![("radius", *radius), ("length", *length)],
        ShapeSpec::Capsule { radius, length } => {
            vec![("radius", *radius), (CAPSULE_LENGTH, *length)]
        }
        ShapeSpec::Sphere { radius } => vec![("radius", *radius)],
        ShapeSpec::Mesh { .. } => Vec::new(),
    }
}

/// A capsule's length, which may be 0 (a ball).
const CAPSULE_LENGTH: &str = "length (capsule)";

/// Every size finite and positive (a capsule's length may be 0: a ball).
fn check_sizes(part: &str, sizes: &[(&str, f64)]) -> Result<(), VerifyError> {
    for (key, v) in sizes {
        let ok = v.is_finite() && (*v > 0.0 || (*key == CAPSULE_LENGTH && *v == 0.0));
        if !ok || *v > 1e6 {
            return Err(VerifyError::Geometry {
                part: part.to_string(),
                message: format!("`{key}` = {v}: expected a finite size in (0, 1e6] m"),
            });
        }
    }
    Ok(())
}

/// m, the separation of two shapes, negative by the penetration depth when they
/// overlap (parry's `distance` is 0 for every overlap, so an arm driven into a body
/// would read as touching, within a zero clearance tolerance); `None` for a pair parry
/// cannot query.
pub fn signed_distance(
    pos1: &Pose,
    g1: &dyn rapier3d_f64::parry::shape::Shape,
    pos2: &Pose,
    g2: &dyn rapier3d_f64::parry::shape::Shape,
) -> Option<f64> {
    let d = query::distance(pos1, g1, pos2, g2).ok()?.distance;
    if d > 0.0 {
        return Some(d);
    }
    match query::contact(pos1, g1, pos2, g2, 0.0) {
        Ok(Some(c)) => Some(c.dist.min(0.0)),
        _ => Some(0.0),
    }
}

fn sim_radius(model: &Model, body: usize) -> f64 {
    model
        .inflatables()
        .iter()
        .find(|f| f.body == body)
        .map_or(0.05, |f| f.params.radius)
}

#[cfg(test)]
mod signed_distance_tests {
    use super::*;

    /// Regression (capture_array PASS with link2 inside the array wing): an overlap
    /// reads as minus its depth, not as 0.
    #[test]
    fn overlap_is_negative_by_its_depth() {
        let a = Cuboid::new(Vector::new(1.0, 1.0, 1.0));
        let b = Ball::new(0.5);
        let apart = Pose::from_translation(Vector::new(2.0, 0.0, 0.0));
        let inside = Pose::from_translation(Vector::new(1.3, 0.0, 0.0));
        let d = signed_distance(&Pose::IDENTITY, &a, &apart, &b).expect("supported");
        assert!((d - 0.5).abs() < 1e-9, "{d}");
        let d = signed_distance(&Pose::IDENTITY, &a, &inside, &b).expect("supported");
        assert!((d + 0.2).abs() < 1e-6, "{d}");
    }

    /// The pruning of [`CollisionModel::clearance`] relies on the bounding-sphere
    /// gap never exceeding a pair's signed distance and the centres' distance
    /// never falling below it: checked on the shipped shape kinds, apart and
    /// overlapping, turned.
    #[test]
    fn sphere_bounds_bracket_the_signed_distance() {
        let shapes: Vec<SharedShape> = vec![
            SharedShape::new(Cuboid::new(Vector::new(0.4, 0.1, 0.7))),
            SharedShape::new(Cylinder::new(0.6, 0.2)),
            SharedShape::new(Capsule::new_z(0.5, 0.1)),
            SharedShape::new(Ball::new(0.3)),
        ];
        let turn = |k: f64| {
            to_pose(&Isometry3::new(
                Vector3::new(0.37 * k, -0.2 * k, 0.11 * k),
                Vector3::new(0.3 * k, 0.7, -0.4 * k),
            ))
        };
        let mut checked = 0;
        for (i, a) in shapes.iter().enumerate() {
            for (j, b) in shapes.iter().enumerate() {
                for k in 0..8 {
                    let pa = turn(i as f64 + 0.5);
                    let pb = turn(j as f64 - 1.5)
                        * Pose::from_translation(Vector::new(0.25 * k as f64, 0.0, 0.0));
                    let c = Candidate::new(
                        Part::Cell(0, Capsule::new_z(0.0, 0.0)),
                        &a.compute_bounding_sphere(&pa),
                        0,
                        &b.compute_bounding_sphere(&pb),
                    );
                    let d = signed_distance(&pa, a.as_ref(), &pb, b.as_ref()).expect("supported");
                    assert!(c.lower <= d + 1e-12, "{i}-{j} k {k}: gap {} > {d}", c.lower);
                    assert!(
                        d <= c.upper + 1e-12,
                        "{i}-{j} k {k}: {d} > centres {}",
                        c.upper
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 128);
    }
}
