//! `[task]`: start configuration and goal.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::body::{Body, BodyRole};
use super::check::Checker;
use super::pose::Pose;

/// Frame in which Cartesian goal values are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalFrame {
    /// The world frame of the scene.
    #[default]
    World,
    /// The robot base frame (`robot.base` in the world).
    Base,
}

/// `[task]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// rad (m for prismatic), start configuration, one value per actuated joint in URDF
    /// order (its length is checked against the robot by the integrator).
    pub q0: Vec<f64>,
    /// What to reach.
    pub goal: Goal,
    /// When the terminal capture counts as done (the verifier's grasp check).
    #[serde(default)]
    pub tolerance: CaptureTolerance,
    /// Set points for the deflected arm (`elastostatic`: the commanded joints
    /// put the deflected EE on the planned path, thesis Sec. 4.1.2) or the
    /// rigid plan's joints (`none`, the default).
    #[serde(default)]
    pub compensation: Compensation,
    /// s, ≥ 0: the window over which `elastostatic` compensation smooths the
    /// plan's velocities and accelerations before it compensates their
    /// quasi-static inertial loads (a time-optimal plan's accelerations jump;
    /// compensating a jump would command one). 0 compensates the static
    /// loads only. Default [`DEFAULT_COMPENSATION_WINDOW`].
    #[serde(default = "default_compensation_window")]
    pub compensation_window: f64,
    /// The EE laws of the verifier's terminal servo, when they are not the
    /// plan's `[limits.ee]` (a plan left free of EE limits, such as a
    /// transport, still ends with a servo to its goal).
    #[serde(default)]
    pub servo: Option<ServoLaws>,
}

/// `[task.servo]`: the trapezoidal EE laws (thesis Eqs. 4.13, 4.15) of the
/// verifier's terminal servo to the goal; `omega0`, `alpha0` default to
/// v₀ / 1 m and a₀ / 1 m as in `[limits.ee]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoLaws {
    /// m/s, > 0: largest EE speed v₀.
    pub v0: f64,
    /// m/s², > 0: largest EE acceleration a₀.
    pub a0: f64,
    /// rad/s, > 0: largest EE angular speed ω₀.
    #[serde(default)]
    pub omega0: Option<f64>,
    /// rad/s², > 0: largest EE angular acceleration α₀.
    #[serde(default)]
    pub alpha0: Option<f64>,
    /// 1/s, > 0: largest proportional gain of the servo on this scene, below
    /// the verifier's `capture.gain` (the smaller one holds). The camera sees
    /// the EE at the tip of the flexible links: a payload that lowers the
    /// first bending mode lowers the gain the loop stands.
    #[serde(default)]
    pub gain: Option<f64>,
}

/// s, the default `task.compensation_window`.
pub const DEFAULT_COMPENSATION_WINDOW: f64 = 1.0;

/// s, the largest `task.compensation_window` (longer than any plan here).
pub const MAX_COMPENSATION_WINDOW: f64 = 1000.0;

fn default_compensation_window() -> f64 {
    DEFAULT_COMPENSATION_WINDOW
}

/// `task.compensation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Compensation {
    /// The rigid plan's joints are commanded.
    #[default]
    None,
    /// Elastostatic compensation of the link deflections under gravity,
    /// payload and the quasi-static inertial loads.
    Elastostatic,
}

/// `[task.tolerance]`: the EE is at the goal (a grasp succeeds) when it is
/// within `position` of the goal (or grasp) pose, within `orientation` of its
/// orientation (pose and grasp goals), and moves slower than `speed`
/// relative to the (steady) target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CaptureTolerance {
    /// m, > 0. Default 5 mm (ASSUMPTION: a gripper's capture range; the
    /// prototype's gravity sag at target A, 24.4 mm in Sec. 4.2, is well outside).
    pub position: f64,
    /// rad, > 0. Default 2 deg.
    pub orientation: f64,
    /// m/s, > 0. Default 5 mm/s.
    pub speed: f64,
    /// s, ≥ 0: how long the EE must stay within all three tolerances before
    /// the grasp counts — the gripper closing on the handle. The grasp time
    /// and errors are those at the end of it. Default 1 s (ASSUMPTION; the
    /// thesis grasps "when the target pose is reached"); 0 grasps at the
    /// first instant inside.
    pub hold: f64,
}

impl Default for CaptureTolerance {
    fn default() -> Self {
        Self {
            position: 0.005,
            orientation: 2f64.to_radians(),
            speed: 0.005,
            hold: 1.0,
        }
    }
}

/// An EE camera that must see the handle at the end of the plan (pinhole model,
/// Sec. 4.3.2: optical axis = camera frame z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraView {
    /// URDF frame of the camera (z = optical axis).
    #[serde(default = "default_camera")]
    pub frame: String,
    /// rad, full horizontal field of view, in (0, π).
    pub fov_x: f64,
    /// rad, full vertical field of view, in (0, π).
    pub fov_y: f64,
    /// m, farthest distance at which the handle is detected, > 0.
    pub max_range: f64,
    /// rad, angular margin every corner of the handle's bounding box must keep to the
    /// edge of the field of view at the end of the plan, in [0, min(fov_x, fov_y)/2);
    /// default 5° ([`DEFAULT_CAMERA_MARGIN`]).
    #[serde(default = "default_camera_margin")]
    pub margin: f64,
}

/// rad, the default `task.goal.camera.margin`: 5°.
pub const DEFAULT_CAMERA_MARGIN: f64 = 5.0 * std::f64::consts::PI / 180.0;

fn default_camera() -> String {
    "camera".to_string()
}

fn default_camera_margin() -> f64 {
    DEFAULT_CAMERA_MARGIN
}

impl CameraView {
    fn validate(&self, c: &mut Checker) {
        c.name("task.goal.camera.frame", &self.frame);
        let mut fov_ok = true;
        for (k, v) in [("fov_x", self.fov_x), ("fov_y", self.fov_y)] {
            if !(v.is_finite() && v > 0.0 && v < std::f64::consts::PI) {
                fov_ok = false;
                c.fail(
                    &format!("task.goal.camera.{k}"),
                    v,
                    "a finite angle in (0, π) (rad)",
                );
            }
        }
        c.positive("task.goal.camera.max_range", self.max_range, "m");
        // A margin of half the smaller FOV or more leaves no direction inside the
        // field of view (the optical axis itself has margin min(fov)/2).
        let half = 0.5 * self.fov_x.min(self.fov_y);
        let m = self.margin;
        if !(m.is_finite() && m >= 0.0) {
            c.fail("task.goal.camera.margin", m, "a finite angle >= 0 (rad)");
        } else if fov_ok && m >= half {
            c.fail(
                "task.goal.camera.margin",
                m,
                format!(
                    "an angle in [0, {half}) rad: below half the smaller field of view \
                     (min(fov_x, fov_y)/2 = {:.3}°)",
                    half.to_degrees()
                ),
            );
        }
    }
}

/// One Cartesian waypoint: a position, with an orientation or not.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartesianWaypoint {
    /// m, EE position.
    pub xyz: [f64; 3],
    /// rad, EE orientation (URDF rpy); None = position only.
    #[serde(default)]
    pub rpy: Option<[f64; 3]>,
}

/// `[task.goal]`, selected by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Goal {
    /// Reach an EE position (orientation free): the 3-DOF prototype task.
    Position {
        /// m, EE position.
        xyz: [f64; 3],
        #[serde(default)]
        frame: GoalFrame,
    },
    /// Reach an EE pose.
    Pose {
        /// EE pose (xyz m, rpy rad).
        pose: Pose,
        #[serde(default)]
        frame: GoalFrame,
    },
    /// End at a pre-grasp pose in front of a handle body. The grasp frame is the handle
    /// body frame composed with `offset`; its z-axis is the outward normal. The EE
    /// grasp pose has its z-axis along −normal (approaching) and its x-axis along the
    /// grasp frame x; the plan ends `standoff` metres back along +normal.
    Grasp {
        /// Name of a body with role `handle`.
        handle: String,
        /// m, distance from the grasp pose back along the normal, >= 0.
        standoff: f64,
        /// Grasp frame in the handle frame.
        #[serde(default)]
        offset: Pose,
        /// Camera that must see the handle at the end of the plan.
        #[serde(default)]
        camera: Option<CameraView>,
    },
    /// Pass through Cartesian waypoints in order (straight segments).
    CartesianWaypoints {
        waypoints: Vec<CartesianWaypoint>,
        #[serde(default)]
        frame: GoalFrame,
    },
    /// Follow a joint path: waypoints after q0, rad, each the length of q0; retimed as a
    /// C² cubic spline.
    JointPath { waypoints: Vec<Vec<f64>> },
}

/// Rotation taking the grasp frame to the EE frame at grasp: π about x
/// (EE z = −normal, EE x = grasp x).
fn approach_flip() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
}

impl Goal {
    /// World poses of the EE at the grasp and at the pre-grasp standoff, for a `Grasp`
    /// goal whose handle is among `bodies` (None otherwise).
    pub fn grasp_poses(&self, bodies: &[Body]) -> Option<(Isometry3<f64>, Isometry3<f64>)> {
        let Goal::Grasp {
            handle,
            standoff,
            offset,
            ..
        } = self
        else {
            return None;
        };
        let body = bodies.iter().find(|b| &b.name == handle)?;
        let grasp_frame = body.pose.to_isometry() * offset.to_isometry();
        let normal = grasp_frame.rotation * Vector3::z();
        let grasp = Isometry3::from_parts(
            grasp_frame.translation,
            grasp_frame.rotation * approach_flip(),
        );
        let pre = Isometry3::from_parts(
            Translation3::from(grasp.translation.vector + normal * *standoff),
            grasp.rotation,
        );
        Some((grasp, pre))
    }
}

impl Task {
    pub(crate) fn validate(&self, bodies: &[Body], c: &mut Checker) {
        if self.q0.is_empty() {
            c.fail("task.q0", "[]", "one value per actuated joint (rad)");
        }
        c.finite_all("task.q0", &self.q0, "rad");
        c.positive("task.tolerance.position", self.tolerance.position, "m");
        c.positive(
            "task.tolerance.orientation",
            self.tolerance.orientation,
            "rad",
        );
        c.positive("task.tolerance.speed", self.tolerance.speed, "m/s");
        c.non_negative("task.tolerance.hold", self.tolerance.hold, "s");
        if let Some(l) = &self.servo {
            c.positive("task.servo.v0", l.v0, "m/s");
            c.positive("task.servo.a0", l.a0, "m/s^2");
            if let Some(w) = l.omega0 {
                c.positive("task.servo.omega0", w, "rad/s");
            }
            if let Some(a) = l.alpha0 {
                c.positive("task.servo.alpha0", a, "rad/s^2");
            }
            if let Some(g) = l.gain {
                c.positive("task.servo.gain", g, "1/s");
            }
        }
        c.within(
            "task.compensation_window",
            self.compensation_window,
            0.0,
            MAX_COMPENSATION_WINDOW,
            "s",
        );
        match &self.goal {
            Goal::Position { xyz, .. } => {
                c.position("task.goal.xyz", xyz);
            }
            Goal::Pose { pose, .. } => pose.validate("task.goal.pose", c),
            Goal::Grasp {
                handle,
                standoff,
                offset,
                camera,
            } => {
                match bodies.iter().find(|b| &b.name == handle) {
                    None => c.fail(
                        "task.goal.handle",
                        format!("{handle:?}"),
                        format!(
                            "the name of a [[body]] with role = \"handle\" (bodies: {:?})",
                            bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>()
                        ),
                    ),
                    Some(b) if b.role != BodyRole::Handle => c.fail(
                        "task.goal.handle",
                        format!("{handle:?} (role {:?})", b.role),
                        "a body with role = \"handle\"",
                    ),
                    Some(_) => {}
                }
                c.non_negative("task.goal.standoff", *standoff, "m");
                offset.validate("task.goal.offset", c);
                if let Some(cam) = camera {
                    cam.validate(c);
                }
            }
            Goal::CartesianWaypoints { waypoints, .. } => {
                if waypoints.is_empty() {
                    c.fail("task.goal.waypoints", "[]", "at least one waypoint");
                }
                let with_rpy = waypoints.iter().filter(|w| w.rpy.is_some()).count();
                if with_rpy != 0 && with_rpy != waypoints.len() {
                    c.fail(
                        "task.goal.waypoints",
                        format!("{with_rpy} of {} with rpy", waypoints.len()),
                        "either every waypoint with `rpy` or none",
                    );
                }
                for (i, w) in waypoints.iter().enumerate() {
                    c.position(&format!("task.goal.waypoints[{i}].xyz"), &w.xyz);
                    if let Some(rpy) = &w.rpy {
                        c.finite_all(&format!("task.goal.waypoints[{i}].rpy"), rpy, "rad");
                    }
                }
            }
            Goal::JointPath { waypoints } => {
                if waypoints.is_empty() {
                    c.fail("task.goal.waypoints", "[]", "at least one joint waypoint");
                }
                for (i, w) in waypoints.iter().enumerate() {
                    let k = format!("task.goal.waypoints[{i}]");
                    if w.len() != self.q0.len() {
                        c.fail(
                            &k,
                            format!("{} values", w.len()),
                            format!("{} values, the length of task.q0", self.q0.len()),
                        );
                    }
                    c.finite_all(&k, w, "rad");
                }
            }
        }
    }
}
