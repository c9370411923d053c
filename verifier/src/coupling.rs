//! URDF mimic joints in the replay: a servo'd coupling, not a kinematic
//! constraint.
//!
//! A mimic joint's position is `m · q_J + o` of its master `J`. rapier's
//! multibody has one reduced coordinate per joint DoF and no constraint that
//! ties two DoFs together, so each mimic joint is a DoF of its own (revolute
//! or prismatic, [`SimMimic`]) held by an implicit PD — rapier's per-DoF
//! spring and damping, stable at any gain, like the drives of
//! [`crate::control`] — on the coupling of its master's **set point**:
//!
//! τ = K_p (m·q_ref,J + o − θ) + K_d (m·q̇_ref,J − θ̇)  (a force for a
//! prismatic joint).
//!
//! Why the set point and not the master's measured position: a spring
//! between two DoFs needs an off-diagonal stiffness, which rapier's per-DoF
//! implicit springs cannot express, and an explicit spring on the measured
//! master is only conditionally stable at the stiffness a linkage has (and
//! lags a step). What follows from it: the mimic does not follow its
//! master's tracking error (a real linkage would), and the coupling's work
//! comes from its own servo, not through the master's drive — the master's
//! reported torque does not include the `m · τ_mimic` a single motor would
//! supply. The reaction of the coupling torque acts on the mimic's parent
//! body, as a transmission's does.
//!
//! The coupling is stiff: the gains of a drive of
//! [`COUPLING_BANDWIDTH_FACTOR`] × `control.bandwidth_hz` on the inertia the
//! mimic joint moves rigidly (its mass for a prismatic joint), damped by
//! `control.damping_ratio`; no integral, no torque limit (a linkage has no
//! peak torque of its own). The replay's step is not reduced for this faster
//! pole: backward Euler on a critically damped PD is L-stable, it only adds
//! lag (`verifier/tests/mimic_replay.rs`, stepped at 0.02 s: within 0.2 mrad,
//! and 3 µm for a prismatic finger, of `m · q_ref + o`). The report's
//! `max_tracking_error` includes each mimic joint's distance from its coupled
//! set point, under its own name.

use crate::control::{apply_drive_couple, Gains, Setpoint};
use crate::error::VerifyError;
use crate::robot::build::dof_of;
use crate::robot::{RobotSim, SimMimic};
use crate::settings::ControlSettings;

/// The coupling servos' bandwidth over the drives' (`control.bandwidth_hz`).
pub const COUPLING_BANDWIDTH_FACTOR: f64 = 5.0;

/// The servos of the mimic joints, in [`RobotSim::mimics`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingServo {
    /// K_p, K_d per mimic joint (K_i = 0).
    pub gains: Vec<Gains>,
}

impl CouplingServo {
    /// Gains for every mimic joint of `sim`.
    pub fn new(sim: &RobotSim, s: &ControlSettings) -> Self {
        let f = COUPLING_BANDWIDTH_FACTOR;
        let gains = sim
            .mimics
            .iter()
            .map(|m| {
                let g = Gains::from_inertia(m.inertia, m.inertia, s);
                Gains {
                    kp: g.kp * f * f,
                    kd: g.kd * f,
                    ki: 0.0,
                }
            })
            .collect();
        Self { gains }
    }

    /// The set point of mimic `m`: `(m·q_ref + o, m·q̇_ref)` of its master.
    pub fn target(m: &SimMimic, sp: &Setpoint) -> (f64, f64) {
        let q = sp.q.get(m.q_index).copied().unwrap_or(0.0);
        let qd = sp.qd.get(m.q_index).copied().unwrap_or(0.0);
        (m.multiplier * q + m.offset, m.multiplier * qd)
    }

    /// Before a physics step: each mimic's spring (rest at its target),
    /// damping and velocity feed-forward couple. Idempotent, like
    /// [`crate::control::Servo::apply`].
    pub fn apply(&self, sim: &mut RobotSim, sp: &Setpoint) -> Result<(), VerifyError> {
        for (m, g) in sim.mimics.iter().zip(&self.gains) {
            let (rest, rate) = Self::target(m, sp);
            let (mb, id, a) = dof_of(&mut sim.world.multibody_joints, m.handle, || {
                format!("mimic joint `{}`", m.name)
            })?;
            mb.damping_mut()[a] = g.kd;
            if let Some(l) = mb.link_mut(id) {
                l.joint.set_spring(m.dof_axis, g.kp, rest);
            }
            let drive = (m.parent, m.child, m.axis_in_child, m.dof_axis);
            apply_drive_couple(&mut sim.world.bodies, drive, g.kd * rate);
        }
        Ok(())
    }

    /// Position of every mimic joint now (rapier's coordinate), rad (m).
    pub fn positions(sim: &RobotSim) -> Vec<f64> {
        sim.mimics
            .iter()
            .map(|m| {
                sim.world
                    .multibody_joints
                    .get(m.handle)
                    .and_then(|(mb, id)| mb.link(id))
                    .map_or(f64::NAN, |l| l.joint.coords()[m.dof_axis])
            })
            .collect()
    }
}
