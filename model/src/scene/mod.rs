//! Scene files (TOML): robot, environment, inflation, limits, payload, bodies, task and
//! planner settings; validated on load.
//!
//! Conventions: SI units and radians; poses are URDF style `xyz` (m) + `rpy` (rad,
//! `R = Rz(yaw) Ry(pitch) Rx(roll)`); all poses are in the world frame unless a key says
//! otherwise. Paths are written relative to the scene file and resolved by
//! [`Scene::load`]. Every error names the file, the key path and the expected range.
//!
//! - [`error`]: the error types [`SceneError`] and [`Issue`]
//! - [`check`]: the range checker collecting issues
//! - [`span`]: from TOML error offsets to line, column and key path
//! - [`pose`]: the URDF-style [`Pose`]
//! - [`robot`]: sections `robot`, `environment`, `inflation`, `wrinkling`
//! - [`limits`]: section `limits`
//! - [`payload`]: section `payload`
//! - [`body`]: the `body` array and shapes
//! - [`bus`]: the mounted spacecraft bus: mass properties and station keeping
//! - [`task`]: section `task` and goals
//! - [`settings`]: section `planner`
//! - [`verification`]: section `verification` (what `popup export` requires)
//! - [`deployment`](mod@deployment): section `deployment` (deployment and withdrawal on the
//!   pneumatic line, planned around the task)

pub mod body;
pub mod bus;
pub mod check;
pub mod deployment;
pub mod error;
pub mod limits;
pub mod payload;
pub mod pose;
pub mod robot;
pub mod settings;
pub mod span;
pub mod task;
pub mod verification;

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

pub use body::{Body, BodyRole, ShapeSpec};
pub use bus::{Bus, StationKeeping};
pub use check::Checker;
pub use deployment::DeploymentSpec;
pub use error::{Issue, Issues, SceneError};
pub use limits::{EeLimits, JointLimits, JointOverride, Limits, TorqueLimits, TorqueRating};
pub use payload::{Payload, PayloadPhase};
pub use pose::Pose;
pub use robot::{Environment, FormulationName, Inflation, RobotSpec, Wrinkling};
pub use settings::{PlannerSettings, SolverName};
pub use task::{
    CameraView, CaptureTolerance, CartesianWaypoint, Goal, GoalFrame, ServoLaws, Task,
    DEFAULT_CAMERA_MARGIN,
};
pub use verification::Verification;

/// A scene file. Field names are the TOML keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name of the scene.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// `[robot]`.
    pub robot: RobotSpec,
    /// `[environment]`.
    pub environment: Environment,
    /// `[inflation]`: required when the robot has inflatable links (the
    /// planner says so), absent for a rigid robot.
    #[serde(default)]
    pub inflation: Option<Inflation>,
    /// `[wrinkling]`.
    #[serde(default)]
    pub wrinkling: Wrinkling,
    /// `[limits]`.
    #[serde(default)]
    pub limits: Limits,
    /// `[payload]`, none if nothing is carried.
    #[serde(default)]
    pub payload: Option<Payload>,
    /// `[[body]]`.
    #[serde(default, rename = "body")]
    pub bodies: Vec<Body>,
    /// `[task]`.
    pub task: Task,
    /// `[planner]`.
    #[serde(default)]
    pub planner: PlannerSettings,
    /// `[verification]`: the defect sets `popup export` requires PASS reports for.
    #[serde(default)]
    pub verification: Verification,
    /// `[deployment]`: when present the plan deploys the inflatable links before the task
    /// and withdraws them after it (plan.json `deployment`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployment: Option<DeploymentSpec>,
    /// The file this scene was loaded from (empty when parsed from a string).
    #[serde(skip)]
    pub source: PathBuf,
}

impl Scene {
    /// Read, parse, resolve paths and validate a scene file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Scene::parse(&text, path)
    }

    /// Parse and validate scene text as if read from `path` (relative paths in the scene
    /// resolve against `path`'s directory).
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let (line, column) = if e.span().is_some() {
                span::line_column(text, offset)
            } else {
                (0, 0)
            };
            SceneError::Parse {
                file: path.to_path_buf(),
                line,
                column,
                key: span::key_path_at(text, offset),
                message: e.message().trim().to_string(),
            }
        })?;
        scene.source = path.to_path_buf();
        scene.resolve_paths();
        let mut c = Checker::new();
        scene.validate(&mut c);
        if c.issues.is_empty() {
            Ok(scene)
        } else {
            Err(SceneError::Invalid {
                file: path.to_path_buf(),
                issues: Issues(c.issues),
            })
        }
    }

    /// The scene with every inflatable link at `pressure` Pa (gauge): a
    /// design study's override of `[inflation]`, per-link overrides dropped.
    pub fn at_pressure(&self, pressure: f64) -> Scene {
        let mut s = self.clone();
        s.inflation = Some(Inflation {
            pressure,
            pressure_by_link: Default::default(),
        });
        s
    }

    /// Directory that relative paths are resolved against.
    pub fn base_dir(&self) -> &Path {
        self.source.parent().unwrap_or_else(|| Path::new(""))
    }

    fn resolve_paths(&mut self) {
        let dir = self.base_dir().to_path_buf();
        self.robot.urdf = dir.join(&self.robot.urdf);
        for p in &mut self.robot.package_paths {
            *p = dir.join(&*p);
        }
        for b in &mut self.bodies {
            if let ShapeSpec::Mesh { obj, .. } = &mut b.shape {
                *obj = dir.join(&*obj);
            }
        }
    }

    /// Check every value; issues carry key paths. Called by [`Scene::load`].
    pub fn validate(&self, c: &mut Checker) {
        c.name("name", &self.name);
        self.robot.validate(c);
        self.environment.validate(c);
        if let Some(i) = &self.inflation {
            i.validate(c);
        }
        self.wrinkling.validate(c);
        self.limits.validate(c);
        if let Some(p) = &self.payload {
            p.validate(c);
        }
        for (i, b) in self.bodies.iter().enumerate() {
            let k = format!("body[{i}]");
            c.name(&format!("{k}.name"), &b.name);
            if self.bodies[..i].iter().any(|o| o.name == b.name) {
                c.fail(
                    &format!("{k}.name"),
                    &b.name,
                    "a name unique among the bodies",
                );
            }
            b.pose.validate(&format!("{k}.pose"), c);
            b.shape.validate(&format!("{k}.shape"), c);
            let mounted = self.robot.mounted_on.as_deref() == Some(b.name.as_str());
            bus::validate_body(&k, b, mounted, c);
        }
        let names: Vec<&str> = self.bodies.iter().map(|b| b.name.as_str()).collect();
        if let Some(m) = &self.robot.mounted_on {
            if !names.contains(&m.as_str()) {
                c.fail(
                    "robot.mounted_on",
                    format!("{m:?}"),
                    format!("the name of a [[body]] ({names:?})"),
                );
            }
        }
        if let Some(p) = &self.payload {
            for (i, b) in p.carried_bodies.iter().enumerate() {
                if !names.contains(&b.as_str()) {
                    c.fail(
                        &format!("payload.carried_bodies[{i}]"),
                        format!("{b:?}"),
                        format!("the name of a [[body]] ({names:?})"),
                    );
                }
            }
        }
        self.task.validate(&self.bodies, c);
        self.planner.validate(c);
        self.verification.validate(self.base_dir(), c);
        if let Some(d) = &self.deployment {
            d.validate(self.inflation.as_ref(), c);
        }
    }

    /// The spacecraft bus the robot is mounted on (`robot.mounted_on` naming a
    /// `spacecraft_bus` body), with its mass properties and station keeping; None for a
    /// fixed base (no `mounted_on`, or a body of another role).
    pub fn bus(&self) -> Option<Bus> {
        let name = self.robot.mounted_on.as_deref()?;
        let b = self
            .bodies
            .iter()
            .find(|b| b.name == name && b.role == BodyRole::SpacecraftBus)?;
        bus::resolve(b)
    }

    /// World pose of the robot base (`robot.base`).
    pub fn base_isometry(&self) -> Isometry3<f64> {
        self.robot.base.to_isometry()
    }

    /// The transform taking coordinates in `frame` to world coordinates.
    pub fn world_from(&self, frame: GoalFrame) -> Isometry3<f64> {
        match frame {
            GoalFrame::World => Isometry3::identity(),
            GoalFrame::Base => self.base_isometry(),
        }
    }

    /// Bodies carried by the payload from the start of the plan.
    pub fn carried_bodies(&self) -> impl Iterator<Item = &Body> {
        let carried: Vec<&str> = match &self.payload {
            Some(p) if p.held_from == PayloadPhase::Start => {
                p.carried_bodies.iter().map(String::as_str).collect()
            }
            _ => Vec::new(),
        };
        self.bodies
            .iter()
            .filter(move |b| carried.contains(&b.name.as_str()))
    }

    /// Bodies that are static during the plan (all bodies except those carried by a
    /// payload held from the start).
    pub fn static_bodies(&self) -> impl Iterator<Item = &Body> {
        let carried: Vec<&str> = match &self.payload {
            Some(p) if p.held_from == PayloadPhase::Start => {
                p.carried_bodies.iter().map(String::as_str).collect()
            }
            _ => Vec::new(),
        };
        self.bodies
            .iter()
            .filter(move |b| !carried.contains(&b.name.as_str()))
    }
}
