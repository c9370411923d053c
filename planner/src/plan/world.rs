//! The collision world of a scene: robot links from the URDF collision geometry,
//! self-collision between non-adjacent links, the static scene bodies, the bodies
//! carried with the payload, the clearance margin; forward kinematics of every link in
//! the world frame and the displacement bounds of the dense motion check.

use nalgebra::{DVector, Isometry3};
use popup_model::kinematics::forward_kinematics;
use popup_model::robot::{read_urdf, Data, JointKind, Model};
use popup_model::scene::Scene;
use std::cell::RefCell;

use super::error::PlanError;
use popup_model::mesh::PackagePaths;

use crate::collision::{link_collision_shapes, CollisionReport, CollisionWorld, MotionReport};

/// A scene's collision world with the robot's kinematics.
pub struct SceneWorld<'m> {
    pub world: CollisionWorld,
    model: &'m Model,
    base: Isometry3<f64>,
    /// m/rad, per joint: bound on the displacement of any robot point per unit joint motion.
    pub radius: Vec<f64>,
    data: RefCell<Data>,
}

impl<'m> SceneWorld<'m> {
    /// Build the world of `scene` for `model` (its bodies = the URDF links), with the
    /// carried bodies attached at their pose relative to the payload link at `q0`.
    pub fn new(scene: &Scene, model: &'m Model, q0: &DVector<f64>) -> Result<Self, PlanError> {
        let mut world =
            CollisionWorld::from_bodies(scene.static_bodies(), scene.planner.clearance)?;
        let urdf = read_urdf(&scene.robot.urdf)?;
        let dir = scene
            .robot
            .urdf
            .parent()
            .map(|p| p.to_path_buf())
            .unwrap_or_default();
        let packages = PackagePaths::from_env(&scene.robot.package_paths);
        for link in &urdf.links {
            let Some(b) = model.body_index(&link.name) else {
                continue;
            };
            for (k, (shape, local)) in link_collision_shapes(link, &dir, &packages)?
                .into_iter()
                .enumerate()
            {
                let name = if k == 0 {
                    link.name.clone()
                } else {
                    format!("{}#{k}", link.name)
                };
                world.add_link_shape(b, &name, &shape, local)?;
            }
        }
        let parents: Vec<Option<usize>> = model.bodies().iter().map(|b| b.parent).collect();
        world.allow_adjacent(&parents);
        // Links welded together by fixed joints cannot move against each
        // other (a Panda's link7, link8 and hand): their overlap is designed.
        let rigid = rigid_groups(model);
        for a in 0..rigid.len() {
            for b in a + 1..rigid.len() {
                if rigid[a] == rigid[b] {
                    world.allow_link_pair(a, b);
                }
            }
        }
        if let Some(m) = &scene.robot.mounted_on {
            world.allow_link_body(0, m)?;
        }
        let base = scene.base_isometry();
        let mut data = Data::new(model);
        let poses = link_poses(model, &mut data, &base, q0);
        if let Some(p) = &scene.payload {
            let link = model.body_index(&p.frame).ok_or_else(|| PlanError::Scene {
                file: scene.source.display().to_string(),
                message: format!(
                    "key `payload.frame` = {:?}: expected a URDF link of {}",
                    p.frame,
                    model.name()
                ),
            })?;
            let carried: Vec<_> = scene.carried_bodies().collect();
            for body in &carried {
                world.attach_body(link, body, &poses[link])?;
            }
            if !carried.is_empty() {
                // The gripper holds the carried bodies: the payload link's rigid group
                // (links joined to it by fixed joints) may touch them.
                for other in rigid_group(model, link) {
                    if other != link {
                        world.allow_link_pair(link, other);
                    }
                }
            }
        }
        let radius = coordinate_radius_bounds(&world, model, &poses)?;
        Ok(SceneWorld {
            world,
            model,
            base,
            radius,
            data: RefCell::new(data),
        })
    }

    /// Let the links rigidly joined to `body` (the gripper) touch the static body
    /// `handle`: the world of the capture leg, which ends on the handle.
    pub fn allow_gripper_on(&mut self, body: usize, handle: &str) -> Result<(), PlanError> {
        for link in rigid_group(self.model, body) {
            self.world.allow_link_body(link, handle)?;
        }
        Ok(())
    }

    /// World pose of every body at `q`.
    pub fn poses(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let q = DVector::from_column_slice(q);
        link_poses(self.model, &mut self.data.borrow_mut(), &self.base, &q)
    }

    /// Check one configuration.
    pub fn check(&self, q: &[f64]) -> Result<CollisionReport, PlanError> {
        Ok(self.world.check(&self.poses(q))?)
    }

    /// Dense check of the straight joint-space motion `a -> b`.
    pub fn check_motion(&self, a: &[f64], b: &[f64]) -> Result<MotionReport, PlanError> {
        Ok(self
            .world
            .check_motion(|q| self.poses(q), a, b, &self.radius)?)
    }
}

/// World pose of every body of `model` at `q` (base pose `base`).
pub fn link_poses(
    model: &Model,
    data: &mut Data,
    base: &Isometry3<f64>,
    q: &DVector<f64>,
) -> Vec<Isometry3<f64>> {
    forward_kinematics(model, data, q);
    data.body_pose.iter().map(|p| base * p).collect()
}

/// m/rad (m/m) per coordinate: the bound on the displacement of any robot point
/// per unit of the coordinate. Every movable joint — mimic joints included, which
/// have no coordinate of their own — gets the serial bound r_k (in body order, so
/// that a branch's joints bound every later link, as the serial bound needs; a
/// prismatic joint's at least 1, the displacement it gives every distal point); a
/// coordinate drives joint k at |m_k| per unit (m_k = 1 unless mimic), so its bound
/// is Σ_k |m_k| r_k over the joints it drives.
fn coordinate_radius_bounds(
    world: &CollisionWorld,
    model: &Model,
    poses: &[Isometry3<f64>],
) -> Result<Vec<f64>, PlanError> {
    let movable: Vec<usize> = (0..model.nbodies())
        .filter(|&b| model.bodies()[b].joint.q_index.is_some())
        .collect();
    let r = world.serial_radius_bounds(poses, &movable)?;
    let mut out = vec![0.0; model.nq()];
    for (&b, rb) in movable.iter().zip(r) {
        let j = &model.bodies()[b].joint;
        let rb = if j.kind == JointKind::Prismatic {
            rb.max(1.0)
        } else {
            rb
        };
        if let Some(i) = j.q_index {
            out[i] += j.multiplier().abs() * rb;
        }
    }
    Ok(out)
}

/// Bodies rigidly joined to `body` through fixed joints (including itself).
fn rigid_group(model: &Model, body: usize) -> Vec<usize> {
    let bodies = model.bodies();
    let mut root = body;
    while bodies[root].joint.kind == JointKind::Fixed {
        match bodies[root].parent {
            Some(p) => root = p,
            None => break,
        }
    }
    let mut group = vec![root];
    let mut i = 0;
    while i < group.len() {
        let g = group[i];
        for (c, b) in bodies.iter().enumerate() {
            if b.parent == Some(g) && b.joint.kind == JointKind::Fixed {
                group.push(c);
            }
        }
        i += 1;
    }
    group.sort_unstable();
    group
}

/// Per body, the body its fixed joints weld it to: the first ancestor (or
/// itself) whose joint moves.
fn rigid_groups(model: &Model) -> Vec<usize> {
    let bodies = model.bodies();
    (0..bodies.len())
        .map(|mut b| {
            while bodies[b].joint.kind == popup_model::robot::JointKind::Fixed {
                match bodies[b].parent {
                    Some(p) => b = p,
                    None => break,
                }
            }
            b
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Shape;
    use popup_model::robot::{load_robot, Sidecar, SourceFiles};

    /// Sphere of 1 cm at `local` on every link; the largest displacement of a
    /// sphere centre over a step `h` of each coordinate, relative to the bound.
    fn check_bounds(model: &Model, qs: &[Vec<f64>], local: Isometry3<f64>) -> f64 {
        let mut world = CollisionWorld::new(0.01).expect("world");
        for b in 0..model.nbodies() {
            let shape = Shape::Sphere { radius: 0.01 };
            world
                .add_link_shape(b, &format!("s{b}"), &shape, local)
                .expect("shape");
        }
        let mut data = Data::new(model);
        let id = Isometry3::identity();
        let h = 1e-5;
        let mut tightest = 0.0_f64;
        for q in qs {
            let q = DVector::from_row_slice(q);
            let poses = link_poses(model, &mut data, &id, &q);
            let r = coordinate_radius_bounds(&world, model, &poses).expect("bounds");
            for i in 0..model.nq() {
                let mut q2 = q.clone();
                q2[i] += h;
                let moved = link_poses(model, &mut data, &id, &q2)
                    .iter()
                    .zip(&poses)
                    .map(|(a, b)| {
                        ((a * local).translation.vector - (b * local).translation.vector).norm()
                    })
                    .fold(0.0, f64::max);
                assert!(
                    moved <= r[i] * h * (1.0 + 1e-6),
                    "coordinate {i}: moved {moved:e} > bound {:e}",
                    r[i] * h
                );
                tightest = tightest.max(moved / (r[i] * h));
            }
        }
        tightest
    }

    /// A step of one coordinate moves no point of any link more than
    /// radius·|Δq|, mimic joints included (model/tests/fixtures/mimic_arm:
    /// a mimic distal of its master, a gripper finger mimicking the other, a
    /// mimic of a mimic, a prismatic mimic of a revolute).
    #[test]
    fn radius_bounds_cover_the_mimic_joints() {
        let p = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../model/tests/fixtures/mimic_arm.urdf"
        );
        let model = load_robot(p).expect("fixture mimic_arm");
        let qs = [vec![0.3, 0.2, 0.05, 0.02], vec![-1.0, -0.9, -0.08, 0.035]];
        let tightest = check_bounds(&model, &qs, Isometry3::translation(0.05, 0.08, 0.02));
        assert!(tightest > 0.1, "the bounds are not vacuous: {tightest}");
    }

    /// Where the bound over the independent joints alone fails: a mimic
    /// turning 3× its master (the point moves ≈ 0.5 + 3·0.3 m/rad, the
    /// master's own reach is ≈ 0.5 m), and a prismatic joint (1 m/m, its
    /// reach to the sphere 6 cm).
    #[test]
    fn radius_bounds_add_the_mimics_share_and_one_per_prismatic_metre() {
        let urdf = r#"<robot name="r">
          <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
          <joint name="j" type="revolute"><parent link="base"/><child link="l1"/>
            <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
          <joint name="m" type="revolute"><origin xyz="0.2 0 0"/><parent link="l1"/>
            <child link="l2"/><axis xyz="0 0 1"/><mimic joint="j" multiplier="3"/></joint>
          <joint name="p" type="prismatic"><origin xyz="0 0 0.1"/><parent link="l2"/>
            <child link="l3"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        </robot>"#;
        let sidecar = r#"
            [robot]
            name = "r"
            damping_beta = 0.05
            [[joint]]
            name = "j"
            rated_torque = 1.0
            peak_torque = 1.0
            gear_ratio = 1.0
            max_acceleration = 1.0
            [[joint]]
            name = "p"
            rated_torque = 1.0
            peak_torque = 1.0
            gear_ratio = 1.0
            max_acceleration = 1.0
        "#;
        let files = SourceFiles::in_memory();
        let robot = urdf_rs::read_from_string(urdf).expect("urdf");
        let sc = Sidecar::from_toml_str(sidecar, &files.sidecar).expect("sidecar");
        let model = Model::from_parts(&robot, &sc, &files).expect("model");
        let qs = [vec![0.0, 0.0], vec![0.7, 0.3]];
        let tightest = check_bounds(&model, &qs, Isometry3::translation(0.3, 0.0, 0.0));
        assert!(tightest > 0.5, "the bounds are not vacuous: {tightest}");
    }
}
