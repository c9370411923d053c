//! Joint servo loops and the reference they follow.
//!
//! Each joint follows the plan's (q, q̇) through a PID with velocity
//! feedforward; no planner torque is used:
//!
//! τ = K_p (q_ref − q_meas) + K_i ∫(q_ref − q_meas) dt + K_d (q̇_ref − q̇),
//! saturated at the sidecar's peak torque, with q_meas = q + encoder offset.
//!
//! The drive: the loop closes on the motor side, so its gains are sized on
//! the drive's own inertia — the rotor reflected to the output, J_r·N²
//! (sidecar `rotor_inertia`, `gear_ratio`; rapier's per-DoF armature) — and
//! the links and payload it moves are its load, not part of its tuning (a
//! sidecar without `rotor_inertia`: the bodies the joint moves rigidly, up to
//! the first flexible link):
//! K_p = J ω², K_d = 2 ζ J ω, K_i = K_p / T_i, ω = 2π·bandwidth.
//!
//! Realisation in rapier: K_p and K_d are the joint's implicit spring and
//! per-DoF damping (rest = q_ref − offset + K_i∫e/K_p), so the loop is stable
//! at any gain; K_d q̇_ref and the friction defect are explicit torque
//! couples on the two bodies. The peak torque holds at every step: when the
//! loop asks for more at the step's start, or its torque at the end of the
//! step would exceed the peak ([`Servo::over_limit`]; the replay then takes
//! the step again from a snapshot), the joint gets the constant peak torque
//! for that step (spring and damper off, the integral frozen). The torque
//! reported is the torque simulated.
//!
//! Mimic joints follow their masters' setpoints through their own stiff
//! servos ([`crate::coupling`]).
//!
//! After the plan's last sample a [`TerminalController`] gives the setpoints
//! (default [`HoldFinal`]: hold the final q for the settle time).

use popup_model::planfile::PlanFile;
use rapier3d_f64::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d_f64::math::Vector;

use crate::coupling::CouplingServo;
use crate::error::VerifyError;
use crate::robot::build::{dof_of, PRISMATIC_DOF};
use crate::robot::RobotSim;
use crate::settings::ControlSettings;

/// A joint setpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Setpoint {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
}

/// The plan's joint trajectory, cubic Hermite between samples (q and q̇).
#[derive(Debug, Clone)]
pub struct Reference {
    t: Vec<f64>,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
}

impl Reference {
    /// From a plan (samples already checked by the builder).
    pub fn from_plan(plan: &PlanFile) -> Self {
        Self {
            t: plan.samples.iter().map(|s| s.t).collect(),
            q: plan.samples.iter().map(|s| s.q.clone()).collect(),
            qd: plan.samples.iter().map(|s| s.qd.clone()).collect(),
        }
    }

    /// Time of the last sample, s.
    pub fn end(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// Time of the first sample, s.
    pub fn start(&self) -> f64 {
        self.t.first().copied().unwrap_or(0.0)
    }

    /// Setpoint at `t` (clamped to the sample range).
    pub fn at(&self, t: f64) -> Setpoint {
        let n = self.t.len();
        if n == 1 || t <= self.t[0] {
            return Setpoint {
                q: self.q[0].clone(),
                qd: if n == 1 {
                    vec![0.0; self.q[0].len()]
                } else {
                    self.qd[0].clone()
                },
            };
        }
        if t >= self.t[n - 1] {
            return Setpoint {
                q: self.q[n - 1].clone(),
                qd: self.qd[n - 1].clone(),
            };
        }
        let i = self.t.partition_point(|&x| x <= t) - 1;
        let h = self.t[i + 1] - self.t[i];
        let s = (t - self.t[i]) / h;
        let (h00, h10, h01, h11) = (
            2.0 * s.powi(3) - 3.0 * s * s + 1.0,
            s.powi(3) - 2.0 * s * s + s,
            -2.0 * s.powi(3) + 3.0 * s * s,
            s.powi(3) - s * s,
        );
        let (d00, d10, d01, d11) = (
            (6.0 * s * s - 6.0 * s) / h,
            3.0 * s * s - 4.0 * s + 1.0,
            (-6.0 * s * s + 6.0 * s) / h,
            3.0 * s * s - 2.0 * s,
        );
        let (q0, q1, v0, v1) = (&self.q[i], &self.q[i + 1], &self.qd[i], &self.qd[i + 1]);
        let q = (0..q0.len())
            .map(|j| h00 * q0[j] + h10 * h * v0[j] + h01 * q1[j] + h11 * h * v1[j])
            .collect();
        let qd = (0..q0.len())
            .map(|j| d00 * q0[j] + d10 * v0[j] + d01 * q1[j] + d11 * v1[j])
            .collect();
        Setpoint { q, qd }
    }
}

/// What the terminal controller sees.
pub struct TerminalState<'a> {
    /// Plan clock, s.
    pub t: f64,
    /// Time since the plan's end, s.
    pub since_end: f64,
    /// Measured joint positions and rates.
    pub q: &'a [f64],
    pub qd: &'a [f64],
    /// EE pose in the world (translation, quaternion [x, y, z, w]).
    pub ee_position: [f64; 3],
    pub ee_quaternion: [f64; 4],
    /// EE linear (m/s) and angular (rad/s) velocity in the world.
    pub ee_velocity: [f64; 3],
    pub ee_angular_velocity: [f64; 3],
    /// Robot base pose in the world (moves with a free-floating spacecraft).
    pub base_position: [f64; 3],
    pub base_quaternion: [f64; 4],
    /// Time step, s.
    pub dt: f64,
    /// The simulated robot (for sensors mounted on it, e.g. the EE camera).
    pub sim: &'a RobotSim,
}

/// A controller that takes over at the plan's end (e.g. visual servoing).
pub trait TerminalController: Send {
    /// Short name for the report.
    fn name(&self) -> &str;
    /// A copy in its current state (the convergence check runs the same
    /// replay at two steps).
    fn boxed_clone(&self) -> Box<dyn TerminalController>;
    /// How long it runs after the plan's end, s.
    fn duration(&self) -> f64;
    /// Joint setpoint.
    fn setpoint(&mut self, state: &TerminalState<'_>) -> Setpoint;
    /// True when the controller is done (e.g. grasped): the run ends early.
    fn finished(&self) -> bool {
        false
    }
    /// True when the controller closes the loop on the actual EE (visual
    /// servoing): the EE error vs the plan is then a margin, not a violation.
    fn corrects_ee(&self) -> bool {
        false
    }
    /// The scene body the controller grasps (left out of the clearance check
    /// after the plan's end).
    fn target_body(&self) -> Option<&str> {
        None
    }
    /// World position of the capture target (`target_distance` in the time series).
    fn target_position(&self) -> Option<[f64; 3]> {
        None
    }
    /// What to put in the report's `capture` entry.
    fn report(&self) -> Option<crate::report::CaptureReport> {
        None
    }
}

/// Holds the plan's final setpoint (q̇ = 0) for `duration` seconds.
#[derive(Debug, Clone)]
pub struct HoldFinal {
    pub q: Vec<f64>,
    pub duration: f64,
}

impl TerminalController for HoldFinal {
    fn name(&self) -> &str {
        "hold_final"
    }
    fn boxed_clone(&self) -> Box<dyn TerminalController> {
        Box::new(self.clone())
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn setpoint(&mut self, _state: &TerminalState<'_>) -> Setpoint {
        Setpoint {
            q: self.q.clone(),
            qd: vec![0.0; self.q.len()],
        }
    }
}

/// Adds the explicit generalized force `value` of a joint drive between its
/// `(parent, child, axis in child, DoF axis)`: a torque couple about the axis
/// (revolute), or a force pair along it at the child frame's origin
/// (prismatic, [`PRISMATIC_DOF`]): one point for both bodies, so the pair has
/// no net force or moment on the system.
pub(crate) fn apply_drive_couple(
    bodies: &mut RigidBodySet,
    (parent, child, axis_in_child, dof_axis): (RigidBodyHandle, RigidBodyHandle, Vector, usize),
    value: f64,
) {
    let pose = *bodies[child].position();
    let axis_w = pose.rotation * axis_in_child;
    if dof_axis == PRISMATIC_DOF {
        let p = pose.translation;
        bodies[child].add_force_at_point(axis_w * value, p, true);
        bodies[parent].add_force_at_point(-axis_w * value, p, true);
    } else {
        bodies[child].add_torque(axis_w * value, true);
        bodies[parent].add_torque(-axis_w * value, true);
    }
}

/// Gains of one joint loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub kp: f64,
    pub kd: f64,
    pub ki: f64,
}

impl Gains {
    /// K_p = J ω², K_d = 2 ζ J ω, K_i = K_p / T_i (0 without integral), J
    /// the drive's inertia ([`crate::robot::SimJoint::inertia`]).
    ///
    /// The integral acts no faster than a tenth of the loop's rigid-body
    /// crossover with its whole load: T_i ≥ 10/ω_L, ω_L = √(K_p / J_load)
    /// (the collocated PD alone is passive, hence stable with any flexible
    /// load; an integral faster than that crossover destabilises it).
    pub fn from_inertia(inertia: f64, load: f64, s: &ControlSettings) -> Self {
        let w = 2.0 * std::f64::consts::PI * s.bandwidth_hz;
        let kp = inertia * w * w;
        let w_load = (kp / load.max(inertia)).sqrt();
        let ti = s.integral_time.max(10.0 / w_load);
        Self {
            kp,
            kd: 2.0 * s.damping_ratio * inertia * w,
            ki: if s.integral_time > 0.0 { kp / ti } else { 0.0 },
        }
    }
}

/// The servo state of all joints.
#[derive(Debug, Clone)]
pub struct Servo {
    pub gains: Vec<Gains>,
    integral: Vec<f64>,
    /// The integral after the step being taken (committed by [`Servo::record`]).
    integral_next: Vec<f64>,
    /// Saturated in the step being taken: the sign of the peak torque applied.
    saturated: Vec<Option<f64>>,
    /// Torque applied in the last step, N·m (joint order of q).
    pub torque: Vec<f64>,
    /// Explicit torque of the last step (for the post-step torque estimate).
    explicit: Vec<f64>,
    rest: Vec<f64>,
    /// The mimic joints' servos (on their masters' set points).
    pub coupling: CouplingServo,
}

impl Servo {
    pub fn new(sim: &RobotSim, s: &ControlSettings) -> Self {
        let n = sim.joints.len();
        let mut gains = vec![
            Gains {
                kp: 0.0,
                kd: 0.0,
                ki: 0.0
            };
            n
        ];
        for j in &sim.joints {
            gains[j.q_index] = Gains::from_inertia(j.inertia, j.load_inertia, s);
        }
        Self {
            gains,
            integral: vec![0.0; n],
            integral_next: vec![0.0; n],
            saturated: vec![None; n],
            torque: vec![0.0; n],
            explicit: vec![0.0; n],
            rest: vec![0.0; n],
            coupling: CouplingServo::new(sim, s),
        }
    }

    /// Whether joint `i` was saturated in the last step.
    pub fn is_saturated(&self, i: usize) -> bool {
        self.saturated[i].is_some()
    }

    /// The closed-loop poles of the drives, rad/s: ω = 2π·bandwidth on each
    /// drive's own inertia (critically damped at ζ = 1).
    pub fn pole(s: &ControlSettings) -> f64 {
        2.0 * std::f64::consts::PI * s.bandwidth_hz
    }

    /// Before a physics step: writes springs/damping and torque couples.
    /// `force[i]`: joint `i` saturated at `force[i]`·peak for this step
    /// whatever its loop asks (set when the unsaturated step would exceed
    /// the peak torque, see [`Servo::over_limit`]). Idempotent: calling it
    /// again from the same state (after restoring a snapshot) gives the same
    /// step; the integral advances only in [`Servo::record`].
    pub fn apply(
        &mut self,
        sim: &mut RobotSim,
        sp: &Setpoint,
        q: &[f64],
        qd: &[f64],
        dt: f64,
        force: &[Option<f64>],
    ) -> Result<(), VerifyError> {
        for j in &sim.joints {
            let i = j.q_index;
            let g = self.gains[i];
            let e = sp.q[i] - (q[i] + j.encoder_offset);
            let fric = -j.viscous * qd[i] - j.coulomb * (qd[i] / 1e-3).tanh();
            let tau_pid = g.kp * e + g.ki * self.integral[i] + g.kd * (sp.qd[i] - qd[i]);
            let sat = force
                .get(i)
                .copied()
                .flatten()
                .or_else(|| (tau_pid.abs() > j.peak_torque).then_some(1f64.copysign(tau_pid)));
            self.saturated[i] = sat;
            let (k, c, rest, explicit) = if let Some(sign) = sat {
                // The integral is frozen while saturated (anti-windup).
                self.integral_next[i] = self.integral[i];
                (0.0, 0.0, q[i], j.peak_torque * sign + fric)
            } else {
                self.integral_next[i] = self.integral[i] + e * dt;
                let rest = sp.q[i] - j.encoder_offset
                    + if g.kp > 0.0 {
                        g.ki * self.integral_next[i] / g.kp
                    } else {
                        0.0
                    };
                (g.kp, g.kd, rest, g.kd * sp.qd[i] + fric)
            };
            self.explicit[i] = explicit;
            self.rest[i] = rest;
            // A joint whose handle does not resolve is an error, never a
            // joint left unservoed.
            let (mb, id, a) = dof_of(&mut sim.world.multibody_joints, j.handle, || {
                format!("joint `{}`", j.name)
            })?;
            mb.damping_mut()[a] = c;
            if let Some(l) = mb.link_mut(id) {
                l.joint.set_spring(j.dof_axis, k, rest);
            }
            let drive = (j.parent, j.child, j.axis_in_child, j.dof_axis);
            apply_drive_couple(&mut sim.world.bodies, drive, explicit);
        }
        self.coupling.apply(sim, sp)
    }

    /// The joints whose loop torque after the step (implicit part at the new
    /// state) exceeds their peak, with the sign to saturate them at. The
    /// replay then takes the step again from its snapshot with these joints
    /// saturated, so the torque simulated (and reported) never exceeds it.
    pub fn over_limit(&self, sim: &RobotSim, q: &[f64], qd: &[f64]) -> Vec<(usize, f64)> {
        let mut out = Vec::new();
        for j in &sim.joints {
            let i = j.q_index;
            if self.saturated[i].is_some() {
                continue;
            }
            let t = self.loop_torque(i, q[i], qd[i]);
            if t.abs() > j.peak_torque * (1.0 + 1e-9) {
                out.push((i, 1f64.copysign(t)));
            }
        }
        out
    }

    /// Loop torque of unsaturated joint `i` at the state after the step, N·m.
    fn loop_torque(&self, i: usize, q: f64, qd: f64) -> f64 {
        let g = self.gains[i];
        g.kp * (self.rest[i] - q) - g.kd * qd + self.explicit[i]
    }

    /// After a physics step: the torque the loop applied (implicit part
    /// evaluated at the new state), and the integral advanced.
    pub fn record(&mut self, sim: &RobotSim, q: &[f64], qd: &[f64]) {
        for j in &sim.joints {
            let i = j.q_index;
            let fric = -j.viscous * qd[i] - j.coulomb * (qd[i] / 1e-3).tanh();
            self.torque[i] = if self.saturated[i].is_some() {
                self.explicit[i] - fric
            } else {
                self.loop_torque(i, q[i], qd[i]) - fric
            };
            self.integral[i] = self.integral_next[i];
        }
    }
}
