//! What the capture goes for: the scene's goal as a world pose, the points
//! the EE camera must see, and the tolerances of a successful grasp.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use popup_model::camera::Pinhole;
use popup_model::scene::{Goal, GoalFrame, Scene};

use crate::settings::CaptureSettings;

/// The capture target.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// EE pose to reach, world frame (the grasp pose, or the goal position
    /// with the orientation unused).
    pub pose: Isometry3<f64>,
    /// The scene body grasped (the handle): the gripper may touch it during
    /// the capture, so the clearance check leaves it out after the plan's end.
    pub body: Option<String>,
    /// Whether the orientation is controlled and checked (pose / grasp goals).
    pub orientation: bool,
    /// Points the EE camera must see to detect the target (world frame): the
    /// grasp point (the handle's grasp frame origin), or the goal point — a
    /// point is visible when its pinhole projection falls on the sensor
    /// (Sec. 4.3.2).
    pub features: Vec<Point3<f64>>,
    /// The EE camera (`None`: exact feedback of the target in the EE frame at
    /// all times, as in the prototype simulation of Sec. 4.2).
    pub camera: Option<(String, Pinhole)>,
    /// Grasp tolerances: position m, orientation rad, relative speed m/s, and
    /// the time the EE must stay within them, s.
    pub tol_position: f64,
    pub tol_orientation: f64,
    pub tol_speed: f64,
    pub tol_hold: f64,
    /// EE limits of Eqs. (4.13), (4.15): v₀ m/s, a₀ m/s², ω₀ rad/s, α₀ rad/s².
    pub v0: f64,
    pub a0: f64,
    pub omega0: f64,
    pub alpha0: f64,
    /// 1/s, the scene's cap on the servo gain (`task.servo.gain`), if any.
    pub gain: Option<f64>,
}

impl Target {
    /// 1/s, the servo's proportional gain cap: `capture.gain`, the scene's
    /// `task.servo.gain` when smaller, and half the control rate (a held
    /// command closes at most half the error per period).
    pub fn gain(&self, settings: &CaptureSettings) -> f64 {
        self.gain
            .unwrap_or(f64::INFINITY)
            .min(settings.gain)
            .min(0.5 * settings.rate_hz)
    }
}

/// The servo's EE laws: `[task.servo]`, else the plan's `[limits.ee]`;
/// missing angular laws ω₀ = v₀ / 1 m, α₀ = a₀ / 1 m.
fn limits(scene: &Scene) -> Option<(f64, f64, f64, f64)> {
    let (v0, a0, omega0, alpha0) = match &scene.task.servo {
        Some(l) => (l.v0, l.a0, l.omega0, l.alpha0),
        None => {
            let ee = &scene.limits.ee;
            (ee.v0?, ee.a0?, ee.omega0, ee.alpha0)
        }
    };
    Some((
        v0,
        a0,
        omega0.unwrap_or(v0 / 1.0),
        alpha0.unwrap_or(a0 / 1.0),
    ))
}

/// The target of a scene's goal, `None` for goals without one (waypoint and
/// joint paths) or without the EE laws v₀, a₀ (`[task.servo]` or
/// `[limits.ee]`).
pub fn target_of(scene: &Scene) -> Option<Target> {
    let (v0, a0, omega0, alpha0) = limits(scene)?;
    let base = scene.robot.base.to_isometry();
    let in_world = |frame: &GoalFrame, iso: Isometry3<f64>| match frame {
        GoalFrame::World => iso,
        GoalFrame::Base => base * iso,
    };
    let tol = &scene.task.tolerance;
    let (pose, orientation, features, camera, body) = match &scene.task.goal {
        Goal::Position { xyz, frame } => {
            let p = in_world(
                frame,
                Isometry3::from_parts(
                    Translation3::new(xyz[0], xyz[1], xyz[2]),
                    UnitQuaternion::identity(),
                ),
            );
            let f = vec![Point3::from(p.translation.vector)];
            (p, false, f, None, None)
        }
        Goal::Pose { pose, frame } => {
            let p = in_world(frame, pose.to_isometry());
            let f = vec![Point3::from(p.translation.vector)];
            (p, true, f, None, None)
        }
        Goal::Grasp { camera, handle, .. } => {
            let (grasp, _pre) = scene.task.goal.grasp_poses(&scene.bodies)?;
            let f = vec![Point3::from(grasp.translation.vector)];
            let cam = camera
                .as_ref()
                .map(|c| (c.frame.clone(), Pinhole::from_view(c)));
            (grasp, true, f, cam, Some(handle.clone()))
        }
        Goal::CartesianWaypoints { .. } | Goal::JointPath { .. } => return None,
    };
    Some(Target {
        pose,
        body,
        orientation,
        features,
        camera,
        tol_position: tol.position,
        tol_orientation: tol.orientation,
        tol_speed: tol.speed,
        tol_hold: tol.hold,
        v0,
        a0,
        omega0,
        alpha0,
        gain: scene.task.servo.and_then(|l| l.gain),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn transport(edit: impl Fn(&str) -> String) -> Scene {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/debris_transport.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        Scene::parse(&edit(&text), &path).unwrap()
    }

    #[test]
    fn task_servo_gives_the_laws_and_caps_the_gain_below_capture_gain() {
        let t = target_of(&transport(|t| t.to_string())).expect("a pose goal with [task.servo]");
        // v0, a0 of [task.servo]; omega0, alpha0 = v0 / 1 m, a0 / 1 m.
        assert_eq!((t.v0, t.a0, t.omega0, t.alpha0), (0.01, 0.001, 0.01, 0.001));
        assert!(t.orientation && t.camera.is_none());
        let c = CaptureSettings::default();
        assert_eq!(c.gain, 1.0);
        assert_eq!(t.gain(&c), 0.02);
        // The smaller cap holds: capture.gain, then half the control rate.
        assert_eq!(t.gain(&CaptureSettings { gain: 0.01, ..c }), 0.01);
        assert_eq!(t.gain(&CaptureSettings { rate_hz: 0.02, ..c }), 0.01);
        // Without [task.servo], the plan's [limits.ee] has no v0, a0: no servo.
        let bare = transport(|t| {
            let (a, b) = (
                t.find("[task.servo]").unwrap(),
                t.find("[planner]").unwrap(),
            );
            format!("{}{}", &t[..a], &t[b..])
        });
        assert!(bare.task.servo.is_none());
        assert!(target_of(&bare).is_none());
    }
}
