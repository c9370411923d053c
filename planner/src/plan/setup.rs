//! The robot of a scene as the planner needs it: the model with the payload held from
//! the start attached, gravity in the base frame, the limits (joint, torque, EE,
//! pseudo-jerk, wrinkling) and the joint position bounds after the scene's overrides.

use nalgebra::{DVector, Isometry3, Point3, Vector3};
use popup_model::beam::Formulation;
use popup_model::dynamics::composite_inertia;
use popup_model::robot::{load_robot, Data, FrameId, Model, Payload};
use popup_model::scene::{Bus, FormulationName, PayloadPhase, Scene, TorqueRating as SceneRating};
use popup_model::spatial::SpatialInertia;

use super::error::PlanError;
use crate::assemble::limits::missing_accelerations;
use crate::assemble::{BaseReactionLimit, RobotLimits, WrinklingLimit};
use crate::timescale::constraints::base_reaction::station_keeping_allowance;
use crate::timescale::TorqueRating;

/// A scene's robot, ready to plan.
pub struct RobotSetup {
    /// The model; a payload held from the start is attached.
    pub model: Model,
    /// The EE frame of the task and of the EE limits.
    pub ee: FrameId,
    /// m/s², gravity in the robot base frame (the scene's world gravity rotated by the
    /// inverse base orientation).
    pub gravity: Vector3<f64>,
    /// Limits of the time scaling.
    pub limits: RobotLimits,
    /// Joint position bounds (URDF, then the scene's overrides), rad.
    pub lower: DVector<f64>,
    pub upper: DVector<f64>,
    /// The start configuration, rad.
    pub q0: DVector<f64>,
}

/// The beam formulation of a scene formulation name (same names, Sec. 2.2).
pub fn formulation(name: FormulationName) -> Formulation {
    match name {
        FormulationName::Stein => Formulation::Stein,
        FormulationName::Wielgosz => Formulation::Wielgosz,
        FormulationName::Brazier => Formulation::Brazier,
        FormulationName::Wood => Formulation::Wood,
        FormulationName::Baruch => Formulation::Baruch,
        FormulationName::WoodBaruch => Formulation::WoodBaruch,
        FormulationName::Zender => Formulation::Zender,
        FormulationName::Nasa => Formulation::Nasa,
        FormulationName::Veldman => Formulation::Veldman,
    }
}

fn scene_err(scene: &Scene, message: String) -> PlanError {
    PlanError::Scene {
        file: scene.source.display().to_string(),
        message,
    }
}

/// The reaction the station keeping of `bus` can hold, with the bus COM in the robot
/// base frame (`base`: the robot base pose in the world). The drift allowance uses
/// what the verifier's controller moves (`popup_verifier::base_control`): the composite
/// of the bus and the locked arm `arm` (its spatial inertia in the robot base frame,
/// payload included; [`popup_model::dynamics::composite_inertia`] at the start
/// configuration).
pub fn base_reaction_limit(
    bus: &Bus,
    base: &Isometry3<f64>,
    arm: &SpatialInertia,
) -> BaseReactionLimit {
    let sk = &bus.station_keeping;
    let bus_in_base = SpatialInertia::new(bus.mass, bus.com, bus.inertia)
        .transformed(&(base.inverse() * bus.pose));
    let composite = bus_in_base.combined(arm);
    let min_inertia = composite.inertia_com.symmetric_eigenvalues().min().max(0.0);
    let ((max_force, force_by_drift), (max_torque, torque_by_drift)) = station_keeping_allowance(
        composite.mass,
        min_inertia,
        sk.omega(),
        sk.thruster_force,
        sk.thruster_torque,
        sk.position_tolerance,
        sk.attitude_tolerance,
    );
    let c = base.inverse_transform_point(&Point3::from(bus.com_world()));
    BaseReactionLimit {
        bus: bus.name.clone(),
        com: [c.x, c.y, c.z],
        max_force,
        max_torque,
        force_by_drift,
        torque_by_drift,
    }
}

impl RobotSetup {
    /// Load the scene's robot and resolve its limits.
    pub fn new(scene: &Scene) -> Result<Self, PlanError> {
        let mut model = load_robot(&scene.robot.urdf)?;
        let ee = popup_model::robot::ee_frame_or_default(&model, scene.robot.ee_frame.as_deref())?;
        if let Some(p) = &scene.payload {
            if p.held_from == PayloadPhase::Start {
                let payload = Payload {
                    mass: p.mass,
                    com: Vector3::from(p.com),
                    inertia: p.inertia_matrix(),
                };
                model.attach_payload(&p.frame, &payload)?;
            }
        }
        let n = model.nq();
        if scene.task.q0.len() != n {
            return Err(scene_err(
                scene,
                format!(
                    "key `task.q0` has {} values: expected one per actuated joint of {} ({:?})",
                    scene.task.q0.len(),
                    model.name(),
                    model.joint_names()
                ),
            ));
        }
        let base = scene.base_isometry();
        let gravity = base.rotation.inverse() * Vector3::from(scene.environment.gravity);

        let l = &scene.limits;
        let mut lower = model.lower_limits();
        let mut upper = model.upper_limits();
        let mut vel: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| j.velocity * l.joint.velocity_scale)
            .collect();
        // NaN marks a joint without an acceleration limit (no sidecar value,
        // no `limits.joint.acceleration`) until an override gives one.
        let mut acc: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| {
                l.joint
                    .acceleration
                    .or(j.actuator.max_acceleration)
                    .map_or(f64::NAN, |a| a * l.joint.acceleration_scale)
            })
            .collect();
        for (i, o) in l.joint.overrides.iter().enumerate() {
            let j = model.joint_index(&o.name).ok_or_else(|| {
                scene_err(
                    scene,
                    format!(
                        "key `limits.joint.override[{i}].name` = {:?}: expected an actuated joint of {} ({:?})",
                        o.name,
                        model.name(),
                        model.joint_names()
                    ),
                )
            })?;
            if let Some(v) = o.lower {
                lower[j] = v;
            }
            if let Some(v) = o.upper {
                upper[j] = v;
            }
            if let Some(v) = o.velocity {
                vel[j] = v;
            }
            if let Some(v) = o.acceleration {
                acc[j] = v;
            }
        }
        let unlimited = missing_accelerations(&model, &acc);
        if !unlimited.is_empty() {
            return Err(scene_err(
                scene,
                format!(
                    "joint(s) {unlimited:?} of {} have no acceleration limit (a URDF gives none, and no \
                     sidecar max_acceleration is given for them); expected `limits.joint.acceleration` \
                     = rad/s^2 for every joint, or `[[limits.joint.override]]` with `acceleration` per joint",
                    model.name(),
                ),
            ));
        }
        if l.torque.scale != 1.0 {
            return Err(PlanError::Unsupported {
                what: "limits.torque.scale".into(),
                message: format!(
                    "{} < 1 is not supported yet by the torque constraint (it bounds |tau| by the \
                     sidecar torque itself); use 1.0",
                    l.torque.scale
                ),
            });
        }
        let q0 = DVector::from_column_slice(&scene.task.q0);
        for j in 0..n {
            if !(lower[j] <= q0[j] && q0[j] <= upper[j]) {
                return Err(scene_err(
                    scene,
                    format!(
                        "key `task.q0[{j}]` = {} rad ({}): expected within the joint limits [{}, {}] rad",
                        q0[j],
                        model.joints()[j].name,
                        lower[j],
                        upper[j]
                    ),
                ));
            }
        }
        let pressures: Vec<f64> = match (&scene.inflation, model.inflatables().is_empty()) {
            (_, true) => Vec::new(),
            (Some(inf), false) => model
                .inflatables()
                .iter()
                .map(|i| inf.pressure_of(&model.bodies()[i.body].name))
                .collect(),
            (None, false) => {
                return Err(scene_err(
                    scene,
                    format!(
                        "key `inflation`: missing; expected `[inflation]` with `pressure` (Pa) for the \
                         inflatable links {:?} of {}",
                        model
                            .inflatables()
                            .iter()
                            .map(|i| model.bodies()[i.body].name.as_str())
                            .collect::<Vec<_>>(),
                        model.name()
                    ),
                ))
            }
        };
        let limits = RobotLimits {
            joint_velocity: vel,
            joint_acceleration: acc,
            torque: Some(match l.torque.rating {
                SceneRating::Rated => TorqueRating::Rated,
                SceneRating::Peak => TorqueRating::Peak,
            }),
            ee_v0: l.ee.v0,
            ee_a0: l.ee.a0,
            ee_omega0: l.ee.omega0,
            ee_alpha0: l.ee.alpha0,
            pseudo_jerk: l.pseudo_jerk,
            wrinkling: (!pressures.is_empty()).then(|| WrinklingLimit {
                formulation: formulation(scene.wrinkling.formulation),
                safety_factor: scene.wrinkling.safety_factor,
                pressures,
            }),
            base: scene.bus().map(|bus| {
                let arm = composite_inertia(&model, &mut Data::new(&model), &q0);
                base_reaction_limit(&bus, &base, &arm)
            }),
        };
        Ok(RobotSetup {
            model,
            ee,
            gravity,
            limits,
            lower,
            upper,
            q0,
        })
    }
}
