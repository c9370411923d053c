//! A 7-joint arm-like test chain with two flexible links (benchmarks, tests):
//! fixed base, rigid motor bodies and revolute motor joints between the
//! links. It is a fixture for cost and accuracy measurements, not a robot
//! model (the robot builder assembles real robots from URDF + sidecar).

use rapier3d_f64::dynamics::{
    GenericJointBuilder, JointAxesMask, JointAxis, MultibodyJointHandle, RigidBodyBuilder,
    RigidBodyHandle,
};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::pipeline::PhysicsWorld;

use super::build::{attach_flexible_link, Attachment};
use super::error::FlexError;
use super::link::FlexLink;
use super::spec::{FlexLinkSpec, FlexSettings};

/// Motor joint axes of the fixture, in the motor frames (z, y | y, x | y, z, x).
const MOTOR_AXES: [Vector; 7] = [
    Vector::Z,
    Vector::Y,
    Vector::Y,
    Vector::X,
    Vector::Y,
    Vector::Z,
    Vector::X,
];

/// The arm fixture: world, its two flexible links and the motor joints.
pub struct ArmFixture {
    /// The rapier world (gravity −9.81 z).
    pub world: PhysicsWorld,
    /// The two flexible links, proximal first.
    pub links: Vec<FlexLink>,
    /// The seven motor joints, proximal first.
    pub motors: Vec<MultibodyJointHandle>,
}

fn motor_mass(mass: f64) -> MassProperties {
    let r = 0.06;
    let i = 0.5 * mass * r * r;
    MassProperties::new(Vector::ZERO, mass, Vector::new(i, i, i))
}

fn motor_body(world: &mut PhysicsWorld, pose: Pose, mass: f64) -> RigidBodyHandle {
    world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(pose)
            .additional_mass_properties(motor_mass(mass))
            .can_sleep(false),
    )
}

fn motor_joint(
    world: &mut PhysicsWorld,
    parent: RigidBodyHandle,
    child: RigidBodyHandle,
    frame_in_parent: Pose,
    axis: Vector,
) -> Result<MultibodyJointHandle, FlexError> {
    let ra = Pose::from_rotation(Rotation::from_rotation_arc(Vector::X, axis));
    let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(frame_in_parent * ra)
        .local_frame2(ra)
        .motor_position(JointAxis::AngX, 0.0, 400.0, 40.0)
        .build();
    world
        .multibody_joints
        .insert(parent, child, joint, true)
        .ok_or(FlexError::JointRejected {
            link: "arm fixture".into(),
            joint: 0,
        })
}

impl ArmFixture {
    /// Base → J1 → M1 → J2 → M2 → link1 → J3 → M3 → J4 → M4 → link2 → J5 →
    /// M5 → J6 → M6 → J7 → M7, links along +x, motors of `motor_mass_kg` kg.
    pub fn new(
        link: &FlexLinkSpec,
        settings: &FlexSettings,
        motor_mass_kg: f64,
        dt: f64,
        substeps: usize,
    ) -> Result<Self, FlexError> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = dt;
        world.integration_parameters.num_solver_iterations = substeps;
        let base = world.bodies.insert(RigidBodyBuilder::fixed());
        let step = Pose::from_translation(Vector::new(0.1, 0.0, 0.0));
        let mut motors = Vec::new();
        let mut links = Vec::new();
        let mut parent = base;
        let mut parent_pose = Pose::IDENTITY;
        let mut frame = Pose::IDENTITY;
        for (j, axis) in MOTOR_AXES.iter().enumerate() {
            let pose = parent_pose * frame;
            let m = motor_body(&mut world, pose, motor_mass_kg);
            motors.push(motor_joint(&mut world, parent, m, frame, *axis)?);
            parent = m;
            parent_pose = pose;
            frame = step;
            if j == 1 || j == 3 {
                let mut spec = link.clone();
                spec.name = format!("link{}", links.len() + 1);
                let fl = attach_flexible_link(
                    &mut world.bodies,
                    &mut world.multibody_joints,
                    Attachment {
                        parent,
                        root_in_parent: step,
                    },
                    &spec,
                    settings,
                )?;
                if fl.root_body.is_none() {
                    world.bodies[parent].set_additional_mass_properties(
                        motor_mass(motor_mass_kg) + fl.root_stub_mass,
                        true,
                    );
                }
                parent = fl.tip_body();
                parent_pose = *world.bodies[parent].position();
                frame = fl.tip_in_body * step;
                links.push(fl);
            }
        }
        Ok(Self {
            world,
            links,
            motors,
        })
    }

    /// Sets the motor targets to q_j(t) = a sin(2π f t + j) and steps once.
    pub fn step(&mut self, t: f64, amplitude: f64, freq: f64) -> Result<(), FlexError> {
        for (j, h) in self.motors.iter().enumerate() {
            let target = amplitude * (2.0 * std::f64::consts::PI * freq * t + j as f64).sin();
            if let Some((mb, id)) = self.world.multibody_joints.get_mut(*h) {
                if let Some(l) = mb.link_mut(id) {
                    l.joint
                        .data
                        .set_motor_position(JointAxis::AngX, target, 400.0, 40.0);
                }
            }
        }
        for l in &self.links {
            l.prepare_step(&mut self.world.multibody_joints)?;
        }
        self.world.step();
        Ok(())
    }
}
