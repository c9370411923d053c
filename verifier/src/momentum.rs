//! Linear and angular momentum of the simulated robot (free-floating base)
//! and the conservation check of the replay monitor.
//!
//! # Equations
//!
//! For every dynamic rapier body i (mass mᵢ, world centre of mass cᵢ,
//! rotation Rᵢ, central inertia Iᵢ in the body frame, COM velocity vᵢ,
//! angular velocity ωᵢ):
//!
//! - P = Σ mᵢ vᵢ
//! - L_O = Σ (cᵢ × mᵢ vᵢ + Rᵢ Iᵢ Rᵢᵀ ωᵢ) + Σⱼ hⱼ q̇ⱼ aⱼ (about the world origin O)
//!
//! The last sum is optional extra generalized momentum ([`RotorMomentum`]):
//! a rotor j of inertia J_r geared N:1 on joint j spins at N q̇ⱼ about the
//! joint axis aⱼ (world); its own angular momentum is hⱼ q̇ⱼ aⱼ with
//! hⱼ = J_r N (the term J_r ωₚ of the carrier's rate is neglected, J_r ≪ Iₚ).
//! rapier's per-DoF `armature` adds J_r N² to the diagonal of the mass matrix
//! with no body behind it; the root rows of the mass matrix (the total
//! momentum) do not see it, so the rapier model conserves the bodies'
//! momentum of the formula above *without* the rotor sum, while a real arm
//! conserves it *with* the sum. Pass `&[]` to check the simulation; pass the
//! rotors to get the physical momentum, which then differs from the
//! simulated one by at most Σⱼ hⱼ |q̇ⱼ| ([`rotor_bound`]).
//!
//! vᵢ and ωᵢ of multibody links are read as Jᵢ(q) q̇ (the link's body
//! Jacobian at the configuration after the step, times the generalized
//! velocities after the step), not from the rigid bodies: rapier writes the
//! links' rigid-body velocities at the *start* of each step (of each
//! substep), so after `step()` they belong to the previous state while the
//! positions and COMs are new. Other dynamic bodies use their own velocities.
//!
//! Conservation with external impulses (the base thrusters): with
//! Jₚ = Σ F Δt and J_L = Σ (τ + c × F) Δt (c the COM the force acts at),
//! the residuals r_P = P − P₀ − Jₚ and r_L = L_O − L_O₀ − J_L vanish for an
//! exact integrator. The angular residual is reported about the system's
//! COM c_G, r_G = r_L − c_G × r_P, which is independent of the origin
//! (moving O by d changes r_L by −d × r_P).
//!
//! Relative drifts: |r_P| / S_P and |r_G| / S_L with the largest part sums
//! seen so far, S_P = Σ mᵢ |vᵢ| and S_L = Σ (|(cᵢ − c_G) × mᵢ vᵢ| + |Rᵢ Iᵢ Rᵢᵀ ωᵢ|)
//! (N·s and N·m·s, each with its own unit).

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::dynamics::{MultibodyJointHandle, RigidBody, RigidBodyHandle};

use crate::robot::kin::to_na;
use crate::robot::RobotSim;

/// The documented step-dependent bound, 1/s: with the thrusters off (or
/// booked) and no other external wrench, the relative drifts of
/// [`MomentumMonitor::check`] stay below `DRIFT_PER_STEP · dt` on the
/// reference motion of `tests/momentum_conservation.rs` (the space arm, 0.1 rad
/// on every joint in 1 s, flexible links of 4 cells): measured 1.6·dt … 2.1·dt
/// at dt = 2 ms … 1 ms. rapier's step is semi-implicit Euler in generalized
/// coordinates with the bias (Coriolis, centripetal, gyroscopic) terms taken
/// at the start of the step, so the root rows of M(q)·q̇ (the total
/// momentum) change by O(dt²) per step, O(dt) over a run; the constant grows
/// with the speed of the motion and the run's length (a run's own value is
/// what the monitor reports, not this bound).
pub const DRIFT_PER_STEP: f64 = 5.0;

/// Extra angular momentum h·q̇ about a joint's axis (a geared rotor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorMomentum {
    /// The joint (an actuated revolute of [`RobotSim::joints`]).
    pub joint: MultibodyJointHandle,
    /// h = J_rotor · N, kg·m² (rotor inertia times gear ratio).
    pub h: f64,
}

/// Momentum of the whole simulated system now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Momentum {
    /// P, kg·m/s.
    pub linear: Vector3<f64>,
    /// L about the world origin, kg·m²/s.
    pub angular: Vector3<f64>,
    /// Total mass, kg.
    pub mass: f64,
    /// System COM c_G, m.
    pub com: Vector3<f64>,
    /// S_P = Σ mᵢ |vᵢ|, kg·m/s.
    pub linear_scale: f64,
    /// S_L = Σ |(cᵢ − c_G) × mᵢ vᵢ| + |Rᵢ Iᵢ Rᵢᵀ ωᵢ|, kg·m²/s.
    pub angular_scale: f64,
}

/// World COM velocity and angular velocity of a body, consistent with the
/// state after the last step (see the module doc).
fn velocity(sim: &RobotSim, h: RigidBodyHandle, b: &RigidBody) -> (Vector3<f64>, Vector3<f64>) {
    let mbj = &sim.world.multibody_joints;
    if let Some(link) = mbj.rigid_body_link(h) {
        if let Some(mb) = mbj.get_multibody(link.multibody) {
            let j = mb.body_jacobian(link.id);
            let qd = mb.generalized_velocity();
            if j.ncols() == qd.len() {
                let v = j * qd;
                return (
                    Vector3::new(v[0], v[1], v[2]),
                    Vector3::new(v[3], v[4], v[5]),
                );
            }
        }
    }
    (to_na(b.linvel()), to_na(b.angvel()))
}

/// World inertia Rᵢ Iᵢ Rᵢᵀ about the body's COM.
fn world_inertia(b: &RigidBody) -> Matrix3<f64> {
    let mp = &b.mass_properties().local_mprops;
    let r = b.position().rotation * mp.principal_inertia_local_frame;
    let r =
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z))
            .to_rotation_matrix()
            .into_inner();
    r * Matrix3::from_diagonal(&to_na(mp.principal_inertia())) * r.transpose()
}

/// Locked-joint mass properties of everything that floats (bus, arm, payload):
/// total mass, kg, and inertia about the system COM in world axes, kg·m²
/// (Huygens–Steiner over the dynamic bodies: Σ Rᵢ Iᵢ Rᵢᵀ + mᵢ[rᵢ]ₓᵀ[rᵢ]ₓ, rᵢ = cᵢ − c).
pub fn composite_inertia(sim: &RobotSim) -> (f64, Matrix3<f64>) {
    let mut parts = Vec::new();
    for (_, b) in sim.world.bodies.iter() {
        if b.is_dynamic() {
            parts.push((b.mass(), to_na(b.center_of_mass()), world_inertia(b)));
        }
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass <= 0.0 {
        return (0.0, Matrix3::zeros());
    }
    let com = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / mass;
    let mut i = Matrix3::zeros();
    for (m, c, ic) in parts {
        let r = c - com;
        i += ic + m * (Matrix3::identity() * r.norm_squared() - r * r.transpose());
    }
    (mass, i)
}

/// P, L_O (module doc) of every dynamic body, plus the rotors' h·q̇·a.
pub fn momentum(sim: &RobotSim, rotors: &[RotorMomentum]) -> Momentum {
    let mut parts = Vec::new();
    for (h, b) in sim.world.bodies.iter() {
        if !b.is_dynamic() {
            continue;
        }
        let (v, w) = velocity(sim, h, b);
        let lw = world_inertia(b) * w;
        parts.push((b.mass(), to_na(b.center_of_mass()), v, lw));
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let com = if mass > 0.0 {
        parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / mass
    } else {
        Vector3::zeros()
    };
    let mut m = Momentum {
        linear: Vector3::zeros(),
        angular: Vector3::zeros(),
        mass,
        com,
        linear_scale: 0.0,
        angular_scale: 0.0,
    };
    for (mi, c, v, lw) in parts {
        let p = v * mi;
        m.linear += p;
        m.angular += c.cross(&p) + lw;
        m.linear_scale += p.norm();
        m.angular_scale += (c - com).cross(&p).norm() + lw.norm();
    }
    for r in rotors {
        if let Some((a, qd)) = joint_axis_rate(sim, r.joint) {
            m.angular += a * (r.h * qd);
        }
    }
    m
}

/// World axis and rate q̇ of an actuated joint.
fn joint_axis_rate(sim: &RobotSim, joint: MultibodyJointHandle) -> Option<(Vector3<f64>, f64)> {
    let j = sim.joints.iter().find(|j| j.handle == joint)?;
    let (mb, id) = sim.world.multibody_joints.get(joint)?;
    let qd = mb.joint_velocity(mb.link(id)?)[0];
    let a = sim.world.bodies[j.child].position().rotation * j.axis_in_child;
    Some((to_na(a), qd))
}

/// Σ hⱼ |q̇ⱼ|: the largest difference the rotors make to |L| now.
pub fn rotor_bound(sim: &RobotSim, rotors: &[RotorMomentum]) -> f64 {
    rotors
        .iter()
        .filter_map(|r| joint_axis_rate(sim, r.joint).map(|(_, qd)| r.h * qd.abs()))
        .sum()
}

/// The conservation check of a run: the reference momentum, the booked
/// external impulses and the largest part sums seen.
#[derive(Debug, Clone, Default)]
pub struct MomentumMonitor {
    reference: Option<(Vector3<f64>, Vector3<f64>)>,
    /// Jₚ = Σ F Δt, N·s.
    pub impulse: Vector3<f64>,
    /// J_L = Σ (τ + c × F) Δt about the world origin, N·m·s.
    pub angular_impulse: Vector3<f64>,
    scale: (f64, f64),
}

/// Relative drifts of one check.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drift {
    /// |r_P| / S_P.
    pub linear: f64,
    /// |r_G| / S_L.
    pub angular: f64,
    /// |r_P|, kg·m/s, and |r_G|, kg·m²/s.
    pub linear_abs: f64,
    pub angular_abs: f64,
    /// Whether the part sums are large enough to judge (S_P > 1e-6).
    pub meaningful: bool,
}

impl MomentumMonitor {
    /// Books an external force `f` acting at `c` with a couple `tau` over `dt`.
    pub fn book(&mut self, f: Vector3<f64>, c: Vector3<f64>, tau: Vector3<f64>, dt: f64) {
        self.impulse += f * dt;
        self.angular_impulse += (tau + c.cross(&f)) * dt;
    }

    /// Forgets the booked impulses (and the reference), e.g. after a pre-roll.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Compares `m` with the reference (the first call sets it).
    pub fn check(&mut self, m: &Momentum) -> Drift {
        let (p0, l0) = *self
            .reference
            .get_or_insert((m.linear - self.impulse, m.angular - self.angular_impulse));
        self.scale.0 = self.scale.0.max(m.linear_scale);
        self.scale.1 = self.scale.1.max(m.angular_scale);
        let rp = m.linear - p0 - self.impulse;
        let rl = m.angular - l0 - self.angular_impulse;
        let rg = rl - m.com.cross(&rp);
        Drift {
            linear: rp.norm() / self.scale.0.max(1e-9),
            angular: rg.norm() / self.scale.1.max(1e-9),
            linear_abs: rp.norm(),
            angular_abs: rg.norm(),
            meaningful: self.scale.0 > 1e-6,
        }
    }
}
