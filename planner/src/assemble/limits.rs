//! The limits a robot trajectory is planned under, and the constraint set
//! they become.

use popup_model::beam::{self, Formulation};
use popup_model::planfile::PlanSection;
use popup_model::robot::Model;
use serde::Serialize;

use crate::timescale::{
    BaseReaction, Constraint, EeAcceleration, EeSpeed, JointAcceleration, JointTorque,
    JointVelocity, PseudoJerk, TorqueRating, Wrinkling,
};

/// The arm's reaction on the spacecraft bus that station keeping can hold
/// ([`crate::timescale::constraints::base_reaction`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaseReactionLimit {
    /// Name of the bus body.
    pub bus: String,
    /// m, the bus COM in the robot base frame; the torque is taken about it.
    pub com: [f64; 3],
    /// N, allowed ‖F‖: min(thruster authority, fraction · m ω² · position tolerance).
    pub max_force: f64,
    /// N·m, allowed ‖T‖ about the COM: min(thruster authority,
    /// fraction · I_min ω² · attitude tolerance).
    pub max_torque: f64,
    /// Whether the drift tolerance (true) or the thruster authority (false) sets each.
    pub force_by_drift: bool,
    pub torque_by_drift: bool,
}

/// Wrinkling limit of every configured section: M_w(p)/safety_factor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WrinklingLimit {
    pub formulation: Formulation,
    /// ≥ 1.
    pub safety_factor: f64,
    /// Pa, one per inflatable link of the model (order of `Model::inflatables`).
    pub pressures: Vec<f64>,
}

impl BaseReactionLimit {
    /// What would make `constraint` (`base_force` or `base_torque`) feasible; None for
    /// another constraint.
    pub fn advice(&self, constraint: &str) -> Option<String> {
        let (what, value, unit, by_drift, drift_keys, authority) = match constraint {
            "base_force" => (
                "force",
                self.max_force,
                "N",
                self.force_by_drift,
                "station_keeping.position_tolerance, station_keeping.bandwidth or the bus mass",
                "station_keeping.thruster_force",
            ),
            "base_torque" => (
                "torque about its COM",
                self.max_torque,
                "N*m",
                self.torque_by_drift,
                "station_keeping.attitude_tolerance, station_keeping.bandwidth or the bus \
                 inertia",
                "station_keeping.thruster_torque",
            ),
            _ => return None,
        };
        let (set_by, raise) = if by_drift {
            (
                format!(
                    "the drift tolerance ({} x the PD stiffness x the tolerance)",
                    crate::timescale::constraints::base_reaction::STATION_KEEPING_FRACTION
                ),
                drift_keys,
            )
        } else {
            ("the thruster authority".to_string(), authority)
        };
        Some(format!(
            "the station keeping of bus `{}` cannot hold the arm's reaction {what} even at \
             rest: it allows {value:.4} {unit}, set by {set_by}; raise {raise} of body `{}`, \
             or lower the static reaction (gravity, payload)",
            self.bus, self.bus
        ))
    }
}

/// Limits of a robot trajectory; `None` = not limited.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotLimits {
    /// rad/s (m/s), one per joint.
    pub joint_velocity: Vec<f64>,
    /// rad/s² (m/s²), one per joint.
    pub joint_acceleration: Vec<f64>,
    /// Motor torque (from the sidecar), rated or peak.
    pub torque: Option<TorqueRating>,
    /// EE linear speed v0 (m/s), linear acceleration a0 (m/s²), angular speed
    /// ω0 (rad/s), angular acceleration α0 (rad/s²).
    pub ee_v0: Option<f64>,
    pub ee_a0: Option<f64>,
    pub ee_omega0: Option<f64>,
    pub ee_alpha0: Option<f64>,
    /// Pseudo-jerk |s̈_{k+1} − s̈_k| ≤ j·Δs (convex program only).
    pub pseudo_jerk: Option<f64>,
    pub wrinkling: Option<WrinklingLimit>,
    /// The reaction on a station-kept spacecraft bus (None: a fixed base).
    pub base: Option<BaseReactionLimit>,
}

impl RobotLimits {
    /// The dynamic limits scaled by σ (0 < σ ≤ 1): joint and EE
    /// accelerations, pseudo-jerk and the allowed wrinkling moment M_w/SF
    /// (SF/σ) times σ; velocities and torques as they are. Every inertial
    /// load of a time scaling bound by these is at most σ times the
    /// original's: what the flexible check of `popup plan` uses to take the
    /// excitation of the bending modes down.
    pub fn scaled(&self, sigma: f64) -> Self {
        let mut l = self.clone();
        if sigma == 1.0 || sigma.is_nan() || sigma <= 0.0 {
            return l;
        }
        l.joint_acceleration.iter_mut().for_each(|a| *a *= sigma);
        l.ee_a0 = l.ee_a0.map(|a| a * sigma);
        l.ee_alpha0 = l.ee_alpha0.map(|a| a * sigma);
        l.pseudo_jerk = l.pseudo_jerk.map(|j| j * sigma);
        if let Some(w) = l.wrinkling.as_mut() {
            w.safety_factor /= sigma;
        }
        l
    }

    /// The robot's own limits: URDF joint velocities, sidecar accelerations and
    /// rated torques; no EE, jerk or wrinkling limits. A joint without a
    /// sidecar acceleration gets NaN: the caller must supply one
    /// ([`RobotLimits::missing_accelerations`]).
    /// The joints of `model` whose acceleration limit is still unknown (NaN).
    pub fn missing_accelerations<'a>(&self, model: &'a Model) -> Vec<&'a str> {
        missing_accelerations(model, &self.joint_acceleration)
    }

    pub fn of_model(model: &Model) -> Self {
        Self {
            joint_velocity: model.joints().iter().map(|j| j.velocity).collect(),
            joint_acceleration: model
                .joints()
                .iter()
                .map(|j| j.actuator.max_acceleration.unwrap_or(f64::NAN))
                .collect(),
            torque: Some(TorqueRating::Rated),
            ee_v0: None,
            ee_a0: None,
            ee_omega0: None,
            ee_alpha0: None,
            pseudo_jerk: None,
            wrinkling: None,
            base: None,
        }
    }

    /// Wrinkling at the model's nominal pressures with formulation `f`.
    pub fn with_nominal_wrinkling(
        mut self,
        model: &Model,
        f: Formulation,
        safety_factor: f64,
    ) -> Self {
        self.wrinkling = Some(WrinklingLimit {
            formulation: f,
            safety_factor,
            pressures: model
                .inflatables()
                .iter()
                .map(|i| i.params.nominal_pressure)
                .collect(),
        });
        self
    }
}

/// The sections of `model` with their moments under `limit` (empty without one).
pub fn section_limits(
    model: &Model,
    limit: Option<&WrinklingLimit>,
) -> Result<Vec<PlanSection>, beam::BeamError> {
    let Some(w) = limit else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for s in model.sections() {
        let infl = &model.inflatables()[s.inflatable];
        let tube = infl.tube()?;
        let p = w.pressures.get(s.inflatable).copied().unwrap_or(f64::NAN);
        let mw = beam::wrinkling_moment(w.formulation, &tube, p);
        out.push(PlanSection {
            name: s.name.clone(),
            link: model.bodies()[infl.body].name.clone(),
            wrinkling_moment: mw,
            collapse_moment: beam::collapse_moment(w.formulation, &tube, p),
            allowed_moment: mw / w.safety_factor,
        });
    }
    Ok(out)
}

/// The constraint set of `limits` (the sections from [`section_limits`]).
pub fn constraints(
    model: &Model,
    limits: &RobotLimits,
    sections: &[PlanSection],
) -> Vec<Box<dyn Constraint>> {
    let mut c: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(limits.joint_velocity.clone())),
        Box::new(JointAcceleration::new(limits.joint_acceleration.clone())),
    ];
    if let Some(rating) = limits.torque {
        let joints = model.joints();
        c.push(Box::new(match rating {
            TorqueRating::Rated => {
                JointTorque::rated(joints.iter().map(|j| j.actuator.rated_torque).collect())
            }
            TorqueRating::Peak => {
                JointTorque::peak(joints.iter().map(|j| j.actuator.peak_torque).collect())
            }
        }));
    }
    if limits.ee_v0.is_some() || limits.ee_omega0.is_some() {
        c.push(Box::new(EeSpeed {
            linear: limits.ee_v0,
            angular: limits.ee_omega0,
        }));
    }
    if limits.ee_a0.is_some() || limits.ee_alpha0.is_some() {
        c.push(Box::new(EeAcceleration {
            linear: limits.ee_a0,
            angular: limits.ee_alpha0,
        }));
    }
    if let Some(b) = &limits.base {
        c.push(Box::new(BaseReaction::force(b.max_force)));
        c.push(Box::new(BaseReaction::torque(
            nalgebra::Vector3::from(b.com),
            b.max_torque,
        )));
    }
    if let Some(j) = limits.pseudo_jerk {
        c.push(Box::new(PseudoJerk { j }));
    }
    if !sections.is_empty() {
        c.push(Box::new(Wrinkling::new(
            sections.iter().map(|s| s.allowed_moment).collect(),
        )));
    }
    c
}

/// The joints of `model` whose acceleration limit in `acc` (joint order) is
/// unknown: NaN, as [`RobotLimits::of_model`] leaves a joint without a
/// sidecar `max_acceleration`.
pub fn missing_accelerations<'a>(model: &'a Model, acc: &[f64]) -> Vec<&'a str> {
    model
        .joints()
        .iter()
        .zip(acc)
        .filter(|(_, a)| a.is_nan())
        .map(|(j, _)| j.name.as_str())
        .collect()
}
