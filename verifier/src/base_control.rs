//! The free-floating base: which bus floats (mass properties and station keeping from the
//! scene, optionally overridden by the settings) and its station-keeping controller.
//!
//! Controller (thesis Sec. 4.3.2: "a simple PID with pose and velocity loops", thrusters
//! as a first-order lag τ_s): per axis a PD of bandwidth ω = 2π·bandwidth on what the
//! thrusters move, the composite of bus, arm (joints locked) and payload:
//! F = −m_c(ω² e_p + 2ω v), T = −I_c(ω² e_θ + 2ω w) with I_c the composite inertia
//! about the system COM in world axes ([`crate::momentum::composite_inertia`], taken
//! every step as the arm moves: the attitude control knows the arm's configuration from
//! its encoders), so every axis has the bandwidth the scene names. Gains on the bus
//! alone would leave a composite 10–40× heavier (the 1000 kg debris at ~6 m) with a
//! bandwidth of ω/6 and ζ ≈ 0.2. The command is saturated at the thruster authority
//! (‖F‖ ≤ F_max, ‖T‖ ≤ T_max, scaled along its direction) and passes the lag, whose
//! output then stays within the authority too. A quasi-static reaction force F_r leaves
//! a position error F_r/(m_c ω²), a torque T_r an attitude error ≈ I_c⁻¹T_r/ω²: the
//! planner's `base_force`/`base_torque` constraints keep these within the scene's
//! tolerances, with the same composite.
//!
//! Collocated (the bus's own pose and rate), the PD is passive for any flexible arm;
//! against the bus alone its rate gain gives a fast real pole 2ω·I_c/I_bus
//! ([`fastest_pole`]), which the step rule resolves.

use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};
use popup_model::scene::payload::check_inertia;
use popup_model::scene::{bus, Bus, Checker, Scene};

use crate::error::VerifyError;
use crate::settings::VerifySettings;

/// The bus that floats, with the settings' overrides applied. `Ok(None)` for a fixed base.
///
/// A free base forced by `base.free = true` on a scene without a mounted bus (or
/// without a scene) floats a bus given wholly by the settings (`base.mass`,
/// `base.inertia`, `base.station_keeping`), its frame and COM at the robot base
/// `base_pose`: a study bus, every number of it stated where it is set.
///
/// # Errors
/// A free base with neither a scene bus nor all three overrides, or a key that the
/// scene and the overrides both leave out.
pub fn resolve_bus(
    scene: Option<&Scene>,
    base_pose: &Isometry3<f64>,
    s: &VerifySettings,
) -> Result<Option<Bus>, VerifyError> {
    let body = scene.and_then(|sc| {
        let name = sc.robot.mounted_on.as_deref()?;
        sc.bodies
            .iter()
            .find(|b| b.name == name && b.role == popup_model::scene::BodyRole::SpacecraftBus)
    });
    let free = s.base.free.unwrap_or(body.is_some());
    if !free {
        return Ok(None);
    }
    let o = &s.base;
    let Some(body) = body else {
        return match (o.mass, o.inertia, o.station_keeping) {
            (Some(mass), Some(inertia), Some(station_keeping)) => Ok(Some(Bus {
                name: "base".to_string(),
                pose: *base_pose,
                mass,
                com: Vector3::zeros(),
                inertia: bus::inertia_matrix(&inertia),
                station_keeping,
            })),
            _ => Err(VerifyError::Base(
                "a free base needs the scene's spacecraft bus (`robot.mounted_on` naming a \
                 [[body]] with role = \"spacecraft_bus\", mass, inertia and station_keeping) \
                 or all of the settings base.mass, base.inertia and base.station_keeping"
                    .to_string(),
            )),
        };
    };
    let o = &s.base;
    let missing = |key: &str| {
        VerifyError::Base(format!(
            "the spacecraft bus `{}` has no `{key}` (scene key body.{key}, or settings \
             base.{key})",
            body.name
        ))
    };
    let mass = o.mass.or(body.mass).ok_or_else(|| missing("mass"))?;
    let inertia = o
        .inertia
        .or(body.inertia)
        .ok_or_else(|| missing("inertia"))?;
    let station_keeping = o
        .station_keeping
        .or(body.station_keeping)
        .ok_or_else(|| missing("station_keeping"))?;
    Ok(Some(Bus {
        name: body.name.clone(),
        pose: body.pose.to_isometry(),
        mass,
        com: Vector3::from(body.com.unwrap_or_default()),
        inertia: bus::inertia_matrix(&inertia),
        station_keeping,
    }))
}

/// Checks the settings' overrides (range messages as the scene's).
pub fn validate_overrides(s: &VerifySettings) -> Result<(), VerifyError> {
    let mut c = Checker::new();
    let o = &s.base;
    if let Some(m) = o.mass {
        c.positive("base.mass", m, "kg");
    }
    if let Some(i) = &o.inertia {
        if c.finite_all("base.inertia", i, "kg*m^2") {
            if let Err(why) = check_inertia(&bus::inertia_matrix(i)) {
                c.fail("base.inertia", why, "a physical inertia about the COM");
            }
        }
    }
    if let Some(sk) = &o.station_keeping {
        sk.validate("base.station_keeping", &mut c);
    }
    match c.issues().first() {
        None => Ok(()),
        Some(i) => Err(VerifyError::Base(format!(
            "setting `{}` = {}: expected {}",
            i.key, i.found, i.expected
        ))),
    }
}

/// Station-keeping PD through saturated, lagged thrusters (see the module doc).
#[derive(Debug, Clone)]
pub struct BaseController {
    mass: f64,
    /// Bus inertia about its COM in the base body's axes.
    inertia_local: Matrix3<f64>,
    omega: f64,
    lag: f64,
    max_force: f64,
    max_torque: f64,
    /// Thruster output (after the lag), world axes.
    pub force: Vector3<f64>,
    pub torque: Vector3<f64>,
    /// Set point: base position and attitude.
    pub p0: Vector3<f64>,
    pub r0: UnitQuaternion<f64>,
    /// Drift tolerances of the monitor: position m, attitude rad.
    pub position_tolerance: f64,
    pub attitude_tolerance: f64,
}

/// The locked composite the thrusters move: total mass, kg, and inertia about the
/// system COM in world axes, kg·m².
#[derive(Debug, Clone, Copy)]
pub struct Composite {
    pub mass: f64,
    pub inertia: Matrix3<f64>,
}

impl BaseController {
    /// A controller for `bus` holding the base at `pose` (world pose of the base body).
    /// The settings' tolerances, if given, override the scene's.
    pub fn new(bus: &Bus, pose: &Isometry3<f64>, s: &VerifySettings) -> Self {
        let sk = &bus.station_keeping;
        // Bus axes → base-body axes: R_base⁻¹ R_bus I R_busᵀ R_base.
        let r = (pose.rotation.inverse() * bus.pose.rotation).to_rotation_matrix();
        let inertia_local = r.matrix() * bus.inertia * r.matrix().transpose();
        Self {
            mass: bus.mass,
            inertia_local,
            omega: sk.omega(),
            lag: sk.thruster_lag,
            max_force: sk.thruster_force,
            max_torque: sk.thruster_torque,
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            p0: pose.translation.vector,
            r0: pose.rotation,
            position_tolerance: s.tolerances.base_drift.unwrap_or(sk.position_tolerance),
            attitude_tolerance: s
                .tolerances
                .base_attitude_drift
                .unwrap_or(sk.attitude_tolerance),
        }
    }

    /// Hold `pose` from now on.
    pub fn set_reference(&mut self, pose: &Isometry3<f64>) {
        self.p0 = pose.translation.vector;
        self.r0 = pose.rotation;
    }

    /// Advance the thrusters by `dt` at the measured base pose, linear and angular
    /// velocity (world), with the gains on the composite `c` (the bus alone while
    /// rapier has not yet computed the arm's mass properties: c lighter than the
    /// bus); returns the thruster force and torque (world axes, the torque about the
    /// body's centre of mass) to apply during the step.
    pub fn step(
        &mut self,
        pose: &Isometry3<f64>,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        c: &Composite,
        dt: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let om = self.omega;
        let e_pos = pose.translation.vector - self.p0;
        let e_rot = (pose.rotation * self.r0.inverse()).scaled_axis();
        let (mass, inertia) = if c.mass >= self.mass {
            (c.mass, c.inertia)
        } else {
            let r = pose.rotation.to_rotation_matrix();
            (
                self.mass,
                r.matrix() * self.inertia_local * r.matrix().transpose(),
            )
        };
        let f_cmd = saturate(-mass * (om * om * e_pos + 2.0 * om * v), self.max_force);
        let t_cmd = saturate(-inertia * (om * om * e_rot + 2.0 * om * w), self.max_torque);
        let a = if self.lag > 0.0 {
            1.0 - (-dt / self.lag).exp()
        } else {
            1.0
        };
        self.force += (f_cmd - self.force) * a;
        self.torque += (t_cmd - self.torque) * a;
        (self.force, self.torque)
    }
}

/// rad/s, the fastest pole of the station-keeping loop of `bus` moving the composite
/// `c`: ω on the composite, and the real pole 2ω·I_c/I_bus (2ω·m_c/m_bus) of the rate
/// gain against the bus alone (the arm's compliance lets the bus move by itself).
pub fn fastest_pole(bus: &Bus, c: &Composite) -> f64 {
    let omega = bus.station_keeping.omega();
    let i_bus = bus.min_principal_inertia().max(1e-12);
    let i_c = c.inertia.symmetric_eigenvalues().max();
    let ratio = (c.mass / bus.mass).max(i_c / i_bus);
    2.0 * omega * ratio.max(1.0)
}

/// `x` scaled down to norm `max` if longer.
fn saturate(x: Vector3<f64>, max: f64) -> Vector3<f64> {
    let n = x.norm();
    if n > max {
        x * (max / n)
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use popup_model::scene::StationKeeping;

    fn bus() -> Bus {
        Bus {
            name: "bus".into(),
            pose: Isometry3::identity(),
            mass: 1000.0,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(100.0, 200.0, 300.0)),
            station_keeping: StationKeeping {
                thruster_force: 10.0,
                thruster_torque: 5.0,
                bandwidth: 0.1,
                thruster_lag: 0.0,
                position_tolerance: 0.1,
                attitude_tolerance: 0.05,
            },
        }
    }

    #[test]
    fn output_is_saturated_at_the_authority_and_gains_follow_mass_and_inertia() {
        let s = VerifySettings::default();
        let mut c = BaseController::new(&bus(), &Isometry3::identity(), &s);
        // before rapier's mass properties: the bus alone
        let none = Composite {
            mass: 0.0,
            inertia: Matrix3::zeros(),
        };
        let om = 2.0 * std::f64::consts::PI * 0.1;
        // small error: linear PD, K_p = m ω²
        let pose = Isometry3::translation(1e-3, 0.0, 0.0);
        let (f, _) = c.step(&pose, &Vector3::zeros(), &Vector3::zeros(), &none, 0.01);
        assert!((f.x + 1000.0 * om * om * 1e-3).abs() < 1e-9, "{f}");
        // attitude about y uses I_yy
        let pose = Isometry3::rotation(Vector3::new(0.0, 1e-3, 0.0));
        let (_, t) = c.step(&pose, &Vector3::zeros(), &Vector3::zeros(), &none, 0.01);
        assert!((t.y + 200.0 * om * om * 1e-3).abs() < 1e-9, "{t}");
        // large error: saturated
        let pose = Isometry3::new(Vector3::new(5.0, 5.0, 0.0), Vector3::new(0.3, 0.0, 0.0));
        let (f, t) = c.step(&pose, &Vector3::zeros(), &Vector3::zeros(), &none, 0.01);
        assert!((f.norm() - 10.0).abs() < 1e-9 && (t.norm() - 5.0).abs() < 1e-9);
        assert_eq!(c.position_tolerance, 0.1);
    }

    #[test]
    fn gains_follow_the_composite_once_it_is_known() {
        let s = VerifySettings::default();
        let mut c = BaseController::new(&bus(), &Isometry3::identity(), &s);
        let om = 2.0 * std::f64::consts::PI * 0.1;
        let comp = Composite {
            mass: 2500.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(30e3, 20e3, 10e3)),
        };
        let pose = Isometry3::translation(1e-4, 0.0, 0.0);
        let (f, _) = c.step(&pose, &Vector3::zeros(), &Vector3::zeros(), &comp, 0.01);
        assert!((f.x + 2500.0 * om * om * 1e-4).abs() < 1e-9, "{f}");
        let pose = Isometry3::rotation(Vector3::new(1e-5, 0.0, 0.0));
        let (_, t) = c.step(&pose, &Vector3::zeros(), &Vector3::zeros(), &comp, 0.01);
        assert!((t.x + 30e3 * om * om * 1e-5).abs() < 1e-9, "{t}");
        // the rate gain against the bus alone: 2ω·(30e3 / 100)
        assert!((fastest_pole(&bus(), &comp) - 2.0 * om * 300.0).abs() < 1e-9);
    }
}
