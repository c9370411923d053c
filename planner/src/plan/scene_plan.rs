//! [`plan_scene`]: a scene file in, a retimed collision-free trajectory out (ending
//! where the EE camera sees the handle, for grasp goals with a camera).

use popup_model::planfile::{CameraMargin, Margin};
use popup_model::scene::{Scene, SolverName};
use serde::Serialize;

use super::camera_check::check_camera;
use super::error::PlanError;
use super::goal::{capture_leg, request, Request};
use super::route::{route, BoundedKinematics, CaptureLeg, Route, RouteSettings};
use super::setup::RobotSetup;
use super::world::SceneWorld;
use crate::assemble::{retime, RetimeInput, Retimed};
use crate::path::{path_thesis_duration, thesis_law_duration, Kinematics, PathSettings, ThesisLaw};
use crate::robot::RobotKinematics;
use crate::rrt::RrtSettings;
use crate::timescale::{SamplingSettings, Solver, TimeScalingSettings};

/// Every setting of a scene plan (recorded in the plan file).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanSettings {
    pub route: RouteSettings,
    /// Uniform grid intervals on s: scene `planner.grid` points − 1, raised to
    /// `min_intervals_per_knot` per spline piece.
    pub grid_intervals: usize,
    pub min_intervals_per_knot: usize,
    pub time_scaling: TimeScalingSettings,
    pub sampling: SamplingSettings,
    /// The thesis law the duration is compared with: the scene's EE limits where given,
    /// else the Sec. 4.3.2 values.
    pub thesis_law: ThesisLaw,
    /// Factor on the dynamic limits (0 < σ ≤ 1, see [`RobotLimits::scaled`]):
    /// how the flexible check of `popup plan` tightens a plan the flexible
    /// model rejects. 1 = the scene's limits.
    pub dynamic_scale: f64,
    /// Input shaper applied to the time-optimal motion (None: none), for a quiet end
    /// ([`crate::assemble::shape`]; `popup plan`'s flexible check sets it from the
    /// verifier's residual oscillation).
    pub shaper: Option<crate::assemble::Shaper>,
}

impl PlanSettings {
    /// The settings of `scene` (`[planner]`, `[limits.ee]`) with the defaults elsewhere.
    pub fn of_scene(scene: &Scene) -> Self {
        let p = &scene.planner;
        let e = &scene.limits.ee;
        let d = ThesisLaw::default();
        PlanSettings {
            route: RouteSettings {
                path: PathSettings::default(),
                rrt: RrtSettings::from_scene(p),
                knot_spacing: 0.1,
                check_samples: 400,
                max_densify: 4,
            },
            grid_intervals: p.grid.saturating_sub(1).max(1),
            min_intervals_per_knot: 4,
            time_scaling: TimeScalingSettings {
                solver: match p.solver {
                    SolverName::Socp => Solver::Socp,
                    SolverName::Ra => Solver::Ra,
                    SolverName::Auto => Solver::Auto,
                },
                ..TimeScalingSettings::default()
            },
            sampling: SamplingSettings {
                rate_hz: p.rate,
                // RRT splines bend sharply between close knots: allow more local
                // refinement than the default before the post-check gives up.
                max_refinements: 6,
                ..SamplingSettings::default()
            },
            thesis_law: ThesisLaw {
                v0: e.v0.unwrap_or(d.v0),
                a0: e.a0.unwrap_or(d.a0),
                omega0: e.omega0.unwrap_or(d.omega0),
                alpha0: e.alpha0.unwrap_or(d.alpha0),
                angular_measure: d.angular_measure,
            },
            dynamic_scale: 1.0,
            shaper: None,
        }
    }
}

/// A planned scene. The retiming may be infeasible (`retimed.checked.outcome.status`).
pub struct ScenePlan {
    pub setup: RobotSetup,
    pub settings: PlanSettings,
    pub request_kind: &'static str,
    pub route: Route,
    pub retimed: Retimed,
    /// Duration of the thesis' trapezoid law (Eq. 4.11) on the same path, s.
    pub thesis_law_duration: Option<f64>,
    /// Why the thesis' law has no duration on this path (its error), if so.
    pub thesis_law_note: Option<String>,
    /// Smallest clearance over the samples, and where.
    pub min_clearance: Option<Margin>,
    /// m, the clearance margin the route keeps.
    pub clearance: f64,
    /// How the EE camera sees the handle at the end (grasp goals with a camera).
    pub camera: Option<CameraMargin>,
}

/// EE arc length (m) and accumulated rotation angle (rad) along a spline.
fn ee_travel<K: Kinematics>(kin: &K, route: &Route, n: usize) -> (f64, f64) {
    let (mut len, mut ang) = (0.0, 0.0);
    let mut prev = kin.ee_pose(&route.spline.eval(0.0));
    for k in 1..=n {
        let p = kin.ee_pose(&route.spline.eval(k as f64 / n as f64));
        len += (p.translation.vector - prev.translation.vector).norm();
        ang += p.rotation.angle_to(&prev.rotation);
        prev = p;
    }
    (len, ang)
}

/// Plan `scene` with its own settings.
pub fn plan_scene(scene: &Scene) -> Result<ScenePlan, PlanError> {
    plan_scene_with(scene, PlanSettings::of_scene(scene))
}

/// Plan `scene` with `settings`.
pub fn plan_scene_with(scene: &Scene, settings: PlanSettings) -> Result<ScenePlan, PlanError> {
    let setup = RobotSetup::new(scene)?;
    let model = &setup.model;
    let robot_kin = RobotKinematics::new(model, setup.ee);
    let kin = BoundedKinematics {
        inner: &robot_kin,
        lower: setup.lower.clone(),
        upper: setup.upper.clone(),
    };
    let world = SceneWorld::new(scene, model, &setup.q0)?;
    let start = kin.ee_pose(&setup.q0);
    let req = request(scene, &start, &setup.q0)?;
    let leg_world = match (&scene.task.goal, capture_leg(scene)?) {
        (popup_model::scene::Goal::Grasp { handle, .. }, Some(path)) => {
            let mut w = SceneWorld::new(scene, model, &setup.q0)?;
            w.allow_gripper_on(model.frame(setup.ee).body, handle)?;
            Some((path, w))
        }
        _ => None,
    };
    let leg = leg_world.as_ref().map(|(path, world)| CaptureLeg {
        path: path.clone(),
        world,
    });
    let route = route(&kin, &world, &req, &setup.q0, &settings.route, leg.as_ref())?;
    // The path ends where the plan ends: check the camera before the retiming.
    let camera = check_camera(scene, model, &route.spline.eval(1.0))?;

    let law = settings.thesis_law;
    let rotation_limited = setup.limits.ee_omega0.is_some() || setup.limits.ee_alpha0.is_some();
    let thesis_law = match (&route.cartesian, &req) {
        (Some(path), _) => path_thesis_duration(path, &law).map_err(|e| e.to_string()),
        (None, req) => {
            let (len, ang) = ee_travel(&kin, &route, 1000);
            let position_only = matches!(
                req,
                Request::Cartesian {
                    task: crate::path::TaskSpace::Position,
                    ..
                }
            );
            let ang = if position_only && !rotation_limited {
                0.0
            } else {
                ang
            };
            thesis_law_duration(len, ang, &law)
                .map(|d| d.duration)
                .map_err(|e| e.to_string())
        }
    };
    let (thesis_law_duration, thesis_law_note) = match thesis_law {
        Ok(d) => (Some(d), None),
        Err(e) => (None, Some(e)),
    };

    // At least `min_intervals_per_knot` grid intervals per spline piece, so that the
    // constraints hold between grid points of splines with many knots (RRT routes).
    let mut settings = settings;
    settings.grid_intervals = settings
        .grid_intervals
        .max(settings.min_intervals_per_knot * (route.knots.len().max(2) - 1));
    let input = RetimeInput {
        model,
        ee: setup.ee,
        gravity: setup.gravity,
        limits: setup.limits.scaled(settings.dynamic_scale),
        grid_intervals: settings.grid_intervals,
        settings: settings.time_scaling.clone(),
        sampling: settings.sampling.clone(),
    };
    let mut retimed = retime(&input, &route.spline)?;
    if let (Some(shaper), true) = (&settings.shaper, retimed.checked.outcome.is_optimal()) {
        retimed.shaped(&input, shaper, settings.sampling.rate_hz);
    }

    let mut min_clearance: Option<Margin> = None;
    for s in &retimed.samples {
        let r = world.check(&s.q)?;
        if min_clearance
            .as_ref()
            .is_none_or(|m| r.min_distance < m.value)
        {
            min_clearance = Some(Margin {
                value: r.min_distance,
                t: s.t,
                at: r
                    .closest
                    .map_or_else(String::new, |p| format!("{} – {}", p.a, p.b)),
            });
        }
    }
    Ok(ScenePlan {
        request_kind: req.kind(),
        setup,
        settings,
        route,
        retimed,
        thesis_law_duration,
        thesis_law_note,
        min_clearance,
        clearance: scene.planner.clearance,
        camera,
    })
}
