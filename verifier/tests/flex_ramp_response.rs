//! Closed-form check of the flexible link's dynamic root moment under a ramp
//! of the base's angular acceleration (issue 11, DESIGN.md "When the arm is
//! flexible and the base floats").
//!
//! One bending mode (ω, ζ → 0) obeys M̈_f + ω²M_f = ω²M_r(t). A rigid moment
//! ramping linearly from 0 to M over T (from rest, then held) peaks at
//! M·(1 + |sin(ωT/2)|/(ωT/2)); the amplification is exactly 1 when T is a
//! multiple of the mode period. A cantilever rotated about its root has
//! M_r ∝ root angular acceleration, so a constant-jerk ramp of α from 0 to
//! α_max over T, then held, is such a rigid-moment ramp.
//!
//! Model: the space-arm tube (r = 85 mm, t = 2 mm, L = 4 m, E = 75 GPa,
//! ρ = 1400 kg/m³; 6.0 kg) with a 100 kg tip mass, n = 10 planar virtual
//! joints (bending about z, the plane of the rotation), β = 1e-5 s. The tip
//! mass makes the first mode (≈ 1.84 Hz) carry almost all of the root moment
//! (the second in-plane mode is ≈ 35× higher and responds quasi-statically to
//! ramps of ≥ 0.25 first-mode periods), so the single-mode formula is the
//! model's own prediction, not a fit.
//!
//! Drive: the link's root stub is fixed to a hub on a revolute joint (about
//! world z) to the fixed ground. The hub has I_hub = 1e7 kg·m² (≈ 6000× the
//! link's 1.6e3 kg·m² about the axis) and is driven by the torque
//! τ(t) = (I_hub + I_link)·α(t): a prescribed angular acceleration, exact to
//! O(I_link/I_hub) ≈ 2e-4 (the link's dynamic reaction on the hub). This
//! needs no new verifier API and leaves no doubt about the drive: a kinematic
//! root body only moves the multibody's fixed root pose (no inertial load on
//! the chain), and a kinematic multibody joint is removed from rapier's
//! solve (whether a change of its prescribed velocity reaches the flexible
//! DoFs' inertia was not checked); a stiff implicit drive spring would add a
//! servo mode of its own.
//!
//! Readout: the verifier's own — [`LoadMonitor`] over [`FlexLink::loads`]
//! (k·δ + c·q̇ per virtual joint, root extrapolated linearly from the first
//! two stations). The reference moment M is the rigid one: α_max·Σ over the
//! bodies distal of each station of (m_i x_i (x_i − x_s) + I_zz,i), extrapolated
//! to x = 0 with the same two-station rule (so numerator and denominator are
//! the same functional of station moments). The quasi-static mean of the
//! simulated moment after the ramp is checked against it separately.
//!
//! Step: h = 1e-4 s, one substep. rapier's implicit spring integration damps
//! a mode by ζ_num ≈ ωh/2 = 5.8e-4 at ω = 11.6 rad/s and shifts its frequency
//! by −(ωh)²/3 ≈ −4e-7; the overshoot decays by ≈ ζ_num·ω·t_peak ≈ 0.2 % of
//! itself before its first peak for the shortest ramp (≈ 0.1 % of A;
//! measured: halving h raises A by 0.04 %). The physical damping β = 1e-5 s
//! adds ζ = βω/2 = 6e-5.

use std::f64::consts::PI;

use popup_verifier::flex::modal;
use popup_verifier::flex::{
    attach_flexible_link, Attachment, BendAxis, FlexLink, FlexLinkSpec, FlexSettings, LinkLimits,
    LoadMonitor, StationLoad, VirtualJointKind,
};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::*;

const L: f64 = 4.0;
const TIP_MASS: f64 = 100.0;
const BETA: f64 = 1e-5;
const N: usize = 10;
const I_HUB: f64 = 1e7;
/// Final angular acceleration, rad/s². Small so that the spin rate stays
/// ≪ ω (centrifugal stiffening ∝ Ω² is then negligible); the response is
/// linear in it otherwise.
const ALPHA: f64 = 0.02;

fn spec() -> FlexLinkSpec {
    let mut s = FlexLinkSpec::tube("tube", L, 0.085, 0.002, 75e9, 75e9 / 2.6, 1400.0);
    s.tip_mass = TIP_MASS;
    s.beta = BETA;
    s
}

struct Rig {
    world: PhysicsWorld,
    link: FlexLink,
    hub: RigidBodyHandle,
    /// The link's moment of inertia about the hub axis (world z through 0).
    i_link: f64,
}

/// World-frame I_zz of a body about its centre of mass.
fn izz(rb: &RigidBody) -> f64 {
    let mp = &rb.mass_properties().local_mprops;
    let rot = rb.position().rotation * mp.principal_inertia_local_frame;
    let el = rot.inverse() * Vector::Z;
    (rot * (mp.principal_inertia() * el)).dot(Vector::Z)
}

fn rig(h: f64) -> Rig {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = h;
    world.integration_parameters.num_solver_iterations = 1;
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    let hub = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                1.0,
                Vector::new(1.0, 1.0, I_HUB),
            ))
            .can_sleep(false),
    );
    let hub_joint = world
        .multibody_joints
        .insert(ground, hub, RevoluteJointBuilder::new(Vector::Z), true)
        .expect("hub joint");
    let settings = FlexSettings {
        joint: VirtualJointKind::Planar(BendAxis::Z),
        n_segments: N,
        ..FlexSettings::default()
    };
    let link = attach_flexible_link(
        &mut world.bodies,
        &mut world.multibody_joints,
        Attachment {
            parent: hub,
            root_in_parent: Pose::IDENTITY,
        },
        &spec(),
        &settings,
    )
    .expect("build");
    // No damping on the hub DoF (rapier's default is 0.1 N·m·s/rad).
    {
        let (mb, id) = world.multibody_joints.get_mut(hub_joint).unwrap();
        let a = mb.link(id).unwrap().assembly_id();
        mb.damping_mut()[a] = 0.0;
    }
    let mut r = Rig {
        world,
        link,
        hub,
        i_link: 0.0,
    };
    // One unloaded step: rapier computes the mass properties in the first step.
    r.step(0.0);
    r.i_link = r
        .link_bodies()
        .map(|b| {
            let rb = &r.world.bodies[b];
            let c = rb.center_of_mass();
            rb.mass() * (c.x * c.x + c.y * c.y) + izz(rb)
        })
        .sum();
    r
}

impl Rig {
    fn link_bodies(&self) -> impl Iterator<Item = RigidBodyHandle> + '_ {
        self.link
            .root_body
            .into_iter()
            .chain(self.link.segments.iter().copied())
    }

    fn step(&mut self, alpha: f64) {
        let tau = (I_HUB + self.i_link) * alpha;
        let b = &mut self.world.bodies[self.hub];
        b.reset_torques(true);
        b.add_torque(Vector::Z * tau, true);
        self.link
            .prepare_step(&mut self.world.multibody_joints)
            .expect("prepare");
        self.world.step();
    }

    fn loads(&self) -> Vec<StationLoad> {
        self.link
            .loads(&self.world.multibody_joints)
            .expect("loads")
    }

    /// First bending mode of the built multibody (hub + link), rad/s, and
    /// the next higher mode's frequency ratio to it.
    fn omega(&self) -> (f64, f64) {
        let h = self.link.stations[0].elements[0].handle;
        let modes = modal::modes(&self.world.bodies, &self.world.multibody_joints, h, &|b| {
            b != self.hub
        })
        .expect("modes");
        let first = modal::first_bending(&modes, 1e-3).expect("bending mode");
        let second = modes
            .iter()
            .filter(|m| m.frequency > first.frequency * 1.01)
            .map(|m| m.frequency)
            .next()
            .unwrap_or(f64::NAN);
        (2.0 * PI * first.frequency, second / first.frequency)
    }

    /// Rigid-body bending moment about z at each station per unit angular
    /// acceleration: Σ over distal bodies of m x_c (x_c − x_s) + I_zz.
    fn rigid_station_moments(&self) -> Vec<StationLoad> {
        self.link
            .stations
            .iter()
            .enumerate()
            .map(|(si, st)| {
                let m: f64 = self.link.segments[si..]
                    .iter()
                    .map(|&b| {
                        let rb = &self.world.bodies[b];
                        let c = rb.center_of_mass();
                        rb.mass() * c.x * (c.x - st.x) + izz(rb)
                    })
                    .sum();
                StationLoad {
                    x: st.x,
                    moment: [0.0, 0.0, m],
                    deflection: [0.0; 3],
                }
            })
            .collect()
    }
}

/// Root moment by the monitor's two-station extrapolation (bending magnitude).
fn root_moment(loads: &[StationLoad]) -> f64 {
    let (a, b) = (&loads[0], &loads[1]);
    let s = a.x / (b.x - a.x);
    let my = a.moment[1] + s * (a.moment[1] - b.moment[1]);
    let mz = a.moment[2] + s * (a.moment[2] - b.moment[2]);
    my.hypot(mz)
}

/// Peak dynamic amplification of a ramp of duration T for an undamped mode ω.
fn ramp_amplification(omega: f64, t_ramp: f64) -> f64 {
    let x = 0.5 * omega * t_ramp;
    1.0 + x.sin().abs() / x
}

/// Time of the first peak after the ramp: the held response is
/// M·(1 − 2 cos(ω(t − T/2)) sin(ωT/2)/(ωT)), largest where
/// cos(ω(t − T/2)) = −sign(sin(ωT/2)).
fn ramp_peak_time(omega: f64, t_ramp: f64) -> f64 {
    let phase0 = if (0.5 * omega * t_ramp).sin() > 0.0 {
        PI
    } else {
        0.0
    };
    let mut j = 0.0;
    loop {
        let t = 0.5 * t_ramp + (phase0 + 2.0 * PI * j) / omega;
        if t >= t_ramp {
            return t;
        }
        j += 1.0;
    }
}

struct Run {
    /// Mode period, s.
    period: f64,
    /// Predicted amplification.
    predicted: f64,
    /// Simulated peak root moment / rigid M.
    simulated: f64,
    /// Quasi-static mean of the root moment after the ramp / rigid M.
    mean_ratio: f64,
    /// Where the monitor found the peak, m.
    peak_x: f64,
    /// When, and when predicted, s.
    peak_time: f64,
    predicted_peak_time: f64,
}

/// Ramp α from 0 to [`ALPHA`] over `periods` first-mode periods, hold for
/// 2.5 periods more, and read the peak as the verifier's monitor does.
fn run(periods: f64, h: f64) -> Run {
    let mut r = rig(h);
    let (omega, _) = r.omega();
    let period = 2.0 * PI / omega;
    let t_ramp = periods * period;
    let m_rigid = ALPHA * root_moment(&r.rigid_station_moments());
    let mut mon = LoadMonitor::default();
    let li = mon
        .add_link(
            "tube",
            LinkLimits {
                wrinkling: 1.0,
                collapse: 1.0,
            },
        )
        .unwrap();
    let t_end = t_ramp + 2.5 * period;
    let steps = (t_end / h).ceil() as usize;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..steps {
        // α at the step's midpoint (the torque is constant over the step).
        let tm = (i as f64 + 0.5) * h;
        r.step(ALPHA * (tm / t_ramp).min(1.0));
        let t = (i + 1) as f64 * h;
        let loads = r.loads();
        mon.record(li, t, &loads);
        if t > t_ramp + 0.5 * period {
            let m = root_moment(&loads);
            lo = lo.min(m);
            hi = hi.max(m);
        }
    }
    let p = mon.peak(li).unwrap();
    Run {
        period,
        predicted: ramp_amplification(omega, t_ramp),
        simulated: p.moment / m_rigid,
        mean_ratio: 0.5 * (lo + hi) / m_rigid,
        peak_x: p.x,
        peak_time: p.time,
        predicted_peak_time: ramp_peak_time(omega, t_ramp),
    }
}

const H: f64 = 1e-4;

/// The modal first frequency of the hub + link multibody matches the
/// cantilever-with-tip-mass closed form, and the next mode is far above it.
#[test]
fn modal_first_mode_matches_tip_mass_cantilever() {
    let r = rig(H);
    let (omega, ratio) = r.omega();
    // Rayleigh: k = 3EI/L³, m_eff = m_tip + (33/140) μ L.
    let s = spec();
    let k = 3.0 * s.ei() / L.powi(3);
    let m_eff = TIP_MASS + 33.0 / 140.0 * s.mass_per_length * L;
    let omega_cf = (k / m_eff).sqrt();
    let e = omega / omega_cf - 1.0;
    println!(
        "ω modal {omega:.4} rad/s ({:.4} Hz), closed form {omega_cf:.4} rad/s ({:+.3}%); \
         next mode {ratio:.1}× higher; I_link {:.1} kg·m²",
        omega / (2.0 * PI),
        100.0 * e,
        r.i_link
    );
    // n = 10 midpoint lumping stiffens by O(1/n²); Rayleigh is an upper
    // bound for the continuum but the lumped chain sits slightly above it.
    assert!(e.abs() < 0.005, "{e}");
    assert!(ratio > 20.0, "{ratio}");
}

/// Peak root moment / rigid ramp moment vs 1 + |sin(ωT/2)|/(ωT/2) within
/// 2 %, for ramps of 0.25 … 4.3 mode periods (T = 1 and 2 periods: exactly 1,
/// the "ramp matched to the mode period" lever); the peak's time matches the
/// single-mode response's, and the quasi-static moment after the ramp is the
/// rigid one.
#[test]
fn ramp_peak_root_moment_matches_single_mode_amplification() {
    for periods in [0.25, 0.5, 1.0, 1.5, 2.0, 4.3] {
        let a = run(periods, H);
        let e = a.simulated / a.predicted - 1.0;
        println!(
            "T = {periods:.2} P: predicted {:.4}, simulated {:.4} ({:+.2}%), quasi-static {:.4}, \
             peak at x = {:.2} m, t = {:.3} s (predicted {:.3} s)",
            a.predicted,
            a.simulated,
            100.0 * e,
            a.mean_ratio,
            a.peak_x,
            a.peak_time,
            a.predicted_peak_time
        );
        assert!(e.abs() < 0.02, "T = {periods} P: {e}");
        assert!((a.mean_ratio - 1.0).abs() < 0.005, "{}", a.mean_ratio);
        assert_eq!(a.peak_x, 0.0);
        if a.predicted > 1.01 {
            let dt = (a.peak_time - a.predicted_peak_time).abs();
            assert!(
                dt < 0.02 * a.period,
                "T = {periods} P: peak time off by {dt} s"
            );
        }
    }
}

/// Step convergence: halving h (1e-4 → 5e-5 s) moves the simulated
/// amplification of the most dynamic ramps by less than 0.1 % (backward-Euler
/// numerical damping is first order in h, so this difference is also the
/// Richardson estimate of the remaining error at h/2).
#[test]
fn halving_the_step_moves_the_peak_by_less_than_a_tenth_of_a_percent() {
    for periods in [0.25, 0.5] {
        let a = run(periods, H);
        let b = run(periods, 0.5 * H);
        let d = b.simulated / a.simulated - 1.0;
        println!(
            "T = {periods:.2} P: h {H:.0e} s → {:.5}, h/2 → {:.5} ({:+.3}%; predicted {:.5})",
            a.simulated,
            b.simulated,
            100.0 * d,
            a.predicted
        );
        assert!(d.abs() < 1e-3, "T = {periods} P: {d}");
    }
}
