//! Retime a joint path given as waypoints: `popup retime` and `popup.retime`.
//!
//! Waypoints (CSV, [`popup_model::waypoints`]) → not-a-knot spline → the
//! time-optimal scaling under joint limits and, with a robot, torque and
//! wrinkling limits. With a plan path, a plan file that `popup verify`
//! reads is assembled ([`plan_file`]) and, for a robot with inflatable
//! links, checked in the flexible model and retimed with tighter dynamic
//! limits until it passes, as [`crate::plan`] does.

use nalgebra::Vector3;
use popup_model::beam::Formulation;
use popup_model::bounds::{
    MAX_GRAVITY, MAX_PAYLOAD_KG, MAX_PRESSURE_PA, MAX_RATE_LIMIT, MAX_SAFETY_FACTOR,
    MIN_PRESSURE_PA, MIN_RATE_LIMIT,
};
use popup_model::planfile::{
    hash, LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins, PlanPayload,
    PlanSection, PLAN_SCHEMA_VERSION,
};
use popup_model::robot::{load_robot, Model, Payload};
use popup_model::waypoints::{read_waypoints, Waypoints};
use popup_planner::assemble::{retime, RetimeInput, RobotLimits, Shaper};
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::{
    time_scale_checked, uniform_grid, CheckedScaling, Constraint, JointAcceleration, JointVelocity,
    SamplingSettings, Solver, Status, TimeScalingSettings, MAX_GRID_INTERVALS,
};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::fallback::{fallback_warning, needs_fallback, take_fallback};
use crate::flex_check::{self, Decision, Rounds};
use crate::{ApiError, Observer};

/// What to retime and under which limits (the flags of `popup retime`).
#[derive(Debug, Clone)]
pub struct RetimeRequest {
    /// Waypoints CSV (one row per waypoint; optional `s` column and header).
    pub path: PathBuf,
    /// Robot URDF (its sidecar beside it): adds torque and wrinkling limits.
    pub robot: Option<PathBuf>,
    /// Joint velocity limits, rad/s: empty (the robot's), one for all, or one per joint.
    pub vmax: Vec<f64>,
    /// Joint acceleration limits, rad/s²: as `vmax`.
    pub amax: Vec<f64>,
    /// The robot's EE frame [default: `ee`, else the chain's tip].
    pub ee_frame: Option<String>,
    /// Pressure of every inflatable link, Pa [default: the sidecar's].
    pub pressure: Option<f64>,
    /// Wrinkling formulation.
    pub formulation: Formulation,
    /// Safety factor on the wrinkling moment (≥ 1).
    pub safety_factor: f64,
    /// Payload mass at the EE frame, kg.
    pub payload: Option<f64>,
    /// Gravity in the robot base frame, m/s².
    pub gravity: [f64; 3],
    /// Uniform grid intervals on s ∈ [0, 1].
    pub grid: usize,
    /// The solver; `None` is the convex program with reachability as fallback.
    pub solver: Option<Solver>,
    /// Sample rate of the output, Hz.
    pub rate: f64,
    /// ṡ at s = 0 and at s = 1, 1/s.
    pub start_speed: f64,
    pub end_speed: f64,
    /// Where the plan file will be written: with a robot, assemble it (and
    /// check it in the flexible model when `flex_check`).
    pub plan_path: Option<PathBuf>,
    /// Verify the plan file in the flexible model and slow down until it passes.
    pub flex_check: bool,
}

impl RetimeRequest {
    /// The defaults of `popup retime` for a path file.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        RetimeRequest {
            path: path.into(),
            robot: None,
            vmax: Vec::new(),
            amax: Vec::new(),
            ee_frame: None,
            pressure: None,
            formulation: Formulation::Wielgosz,
            safety_factor: 1.0,
            payload: None,
            gravity: [0.0; 3],
            grid: 1000,
            solver: None,
            rate: 1000.0,
            start_speed: 0.0,
            end_speed: 0.0,
            plan_path: None,
            flex_check: true,
        }
    }

    /// The time-scaling and sampling settings, checked.
    pub fn settings(&self) -> Result<(TimeScalingSettings, SamplingSettings), ApiError> {
        let ts = TimeScalingSettings {
            solver: self.solver.unwrap_or(Solver::Auto),
            sd_start: self.start_speed,
            sd_end: self.end_speed,
            ..Default::default()
        };
        for (key, v) in [
            ("start_speed", self.start_speed),
            ("end_speed", self.end_speed),
        ] {
            if !(0.0..=popup_planner::timescale::MAX_END_SPEED).contains(&v) {
                return Err(ApiError::argument(key, v, "a path speed in [0, 1e4] 1/s"));
            }
        }
        ts.validate()
            .map_err(|e| ApiError::argument("start_speed/end_speed", "", e.to_string()))?;
        let sampling = SamplingSettings {
            rate_hz: self.rate,
            ..Default::default()
        };
        if !(self.rate > 0.0 && self.rate <= popup_planner::timescale::MAX_RATE_HZ) {
            return Err(ApiError::argument(
                "rate",
                self.rate,
                "a sample rate in (0, 1e6] Hz",
            ));
        }
        sampling
            .validate()
            .map_err(|e| ApiError::argument("rate", self.rate, e.to_string()))?;
        if !(2..=MAX_GRID_INTERVALS).contains(&self.grid) {
            return Err(ApiError::argument(
                "grid",
                self.grid,
                format!("a number of intervals in [2, {MAX_GRID_INTERVALS}]"),
            ));
        }
        Ok((ts, sampling))
    }
}

/// A retimed path. `infeasible` is the reason when the time scaling found
/// no trajectory (the status says which kind); the rest describes the
/// trajectory otherwise.
pub struct Retimed {
    pub checked: CheckedScaling,
    /// Warnings for the user (a solver fallback first).
    pub warnings: Vec<String>,
    /// Wall time of the time scaling (its last round), s.
    pub solve_time: f64,
    pub joint_names: Vec<String>,
    /// Binding constraints, largest moment ratio and sections (robot only).
    pub robot: Option<popup_planner::assemble::Retimed>,
    /// The plan file (robot and `plan_path` only).
    pub plan: Option<PlanFile>,
    pub infeasible: Option<String>,
    /// Notes on the input (a reordered CSV header, no flexible check needed).
    pub notes: Vec<String>,
}

impl Retimed {
    /// The sections of the samples (robot only).
    pub fn sections(&self) -> Option<&[PlanSection]> {
        self.robot.as_ref().map(|r| r.sections.as_slice())
    }
}

/// The spline through waypoints, with s mapped onto [0, 1].
pub fn spline(file: &Path, w: &Waypoints) -> Result<CubicSpline, ApiError> {
    CubicSpline::through_waypoints(w).map_err(|e| ApiError::Input {
        file: file.to_path_buf(),
        message: format!("joint path: {e}"),
    })
}

/// The status of a time scaling in words.
pub fn status_text(status: &Status) -> String {
    match status {
        Status::Optimal => "optimal".into(),
        Status::Infeasible {
            stage,
            s,
            constraint,
            detail,
        } => {
            format!("infeasible at stage {stage} (s = {s:.4}): {constraint}: {detail}")
        }
        Status::SolverFailure { clarabel_status } => format!("solver failure: {clarabel_status}"),
    }
}

/// One limit per joint from `values` (empty: `default`, one: for all joints).
pub fn per_joint(
    key: &'static str,
    values: &[f64],
    n: usize,
    default: Option<Vec<f64>>,
) -> Result<Vec<f64>, ApiError> {
    let v = match values.len() {
        0 => default.ok_or_else(|| {
            ApiError::argument(
                key,
                "(none)",
                format!("a limit without a robot (one value or {n} comma-separated)"),
            )
        })?,
        1 => vec![values[0]; n],
        k if k == n => values.to_vec(),
        k => {
            return Err(ApiError::argument(
                key,
                format!("({k} values)"),
                format!("1 or {n} values (one per joint)"),
            ))
        }
    };
    if let Some(bad) = v
        .iter()
        .find(|x| !(MIN_RATE_LIMIT..=MAX_RATE_LIMIT).contains(*x))
    {
        return Err(ApiError::argument(
            key,
            bad,
            format!("values in [{MIN_RATE_LIMIT:e}, {MAX_RATE_LIMIT:e}] (a slower limit only makes plans of 1e9 s and more)"),
        ));
    }
    Ok(v)
}

/// Retime `req.path`.
pub fn retime_path(req: &RetimeRequest, obs: &dyn Observer) -> Result<Retimed, ApiError> {
    let (ts, sampling) = req.settings()?;
    match &req.robot {
        Some(robot) => retime_robot(req, robot, ts, sampling, obs),
        None => retime_joint_limits(req, ts, sampling),
    }
}

fn in_path(req: &RetimeRequest) -> String {
    format!("{}: time scaling", req.path.display())
}

fn warnings_of(checked: &CheckedScaling, fallback: Option<&str>) -> Vec<String> {
    fallback
        .map(str::to_string)
        .into_iter()
        .chain(checked.outcome.warnings.iter().cloned())
        .collect()
}

fn retime_joint_limits(
    req: &RetimeRequest,
    ts: TimeScalingSettings,
    sampling: SamplingSettings,
) -> Result<Retimed, ApiError> {
    let w = read_waypoints(&req.path, None).map_err(|e| ApiError::planner("joint path", e))?;
    let n = w.q[0].len();
    let vmax = per_joint("vmax", &req.vmax, n, None)?;
    let amax = per_joint("amax", &req.amax, n, None)?;
    let path = spline(&req.path, &w)?;
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vmax)),
        Box::new(JointAcceleration::new(amax)),
    ];
    let grid = uniform_grid(0.0, 1.0, req.grid);
    let t0 = Instant::now();
    let solve = |ts: &TimeScalingSettings| {
        time_scale_checked(&path, None, &cons, &grid, ts, &sampling)
            .map_err(|e| ApiError::planner(in_path(req), e))
    };
    let mut checked = solve(&ts)?;
    let mut fallback = None;
    if req.solver.is_none() && needs_fallback(&checked) {
        let ra = solve(&TimeScalingSettings {
            solver: Solver::Ra,
            ..ts.clone()
        })?;
        if take_fallback(&checked, &ra) {
            fallback = Some(fallback_warning(&checked));
            checked = ra;
        }
    }
    let solve_time = t0.elapsed().as_secs_f64();
    let warnings = warnings_of(&checked, fallback.as_deref());
    let infeasible = (!checked.outcome.is_optimal()).then(|| status_text(&checked.outcome.status));
    Ok(Retimed {
        joint_names: w
            .names
            .unwrap_or_else(|| (1..=n).map(|i| format!("joint{i}")).collect()),
        checked,
        warnings,
        solve_time,
        robot: None,
        plan: None,
        infeasible,
        notes: Vec::new(),
    })
}

/// The robot's model with the request's payload attached, its EE frame and
/// the payload record.
fn robot_model(
    req: &RetimeRequest,
    robot: &Path,
) -> Result<(Model, popup_model::robot::FrameId, Option<PlanPayload>), ApiError> {
    let mut model = load_robot(robot).map_err(|e| ApiError::Input {
        file: robot.to_path_buf(),
        message: format!("cannot load robot: {e}"),
    })?;
    let ee =
        popup_model::robot::ee_frame_or_default(&model, req.ee_frame.as_deref()).map_err(|e| {
            ApiError::Input {
                file: robot.to_path_buf(),
                message: format!(
                "an EE frame (--ee-frame) is needed for the payload, EE and wrinkling loads: {e}"
            ),
            }
        })?;
    let ee_link = model.bodies()[model.frame(ee).body].name.clone();
    let payload = match req.payload {
        Some(m) => {
            if !(m > 0.0 && m <= MAX_PAYLOAD_KG) {
                return Err(ApiError::argument(
                    "payload",
                    m,
                    format!("a mass in (0, {MAX_PAYLOAD_KG:e}] kg (see popup_model::bounds)"),
                ));
            }
            let p = Payload::point(m, model.frame(ee).placement.translation.vector);
            model
                .attach_payload(&ee_link, &p)
                .map_err(|e| ApiError::Input {
                    file: robot.to_path_buf(),
                    message: format!("payload: {e}"),
                })?;
            Some(PlanPayload {
                link: ee_link,
                mass: m,
                com: p.com.into(),
                inertia: [0.0; 6],
            })
        }
        None => None,
    };
    Ok((model, ee, payload))
}

/// The limits of the request on `model`.
fn robot_limits(req: &RetimeRequest, robot: &Path, model: &Model) -> Result<RobotLimits, ApiError> {
    let n = model.nq();
    let mut limits = RobotLimits::of_model(model).with_nominal_wrinkling(
        model,
        req.formulation,
        req.safety_factor,
    );
    limits.joint_velocity = per_joint("vmax", &req.vmax, n, Some(limits.joint_velocity))?;
    let missing = limits.missing_accelerations(model);
    if req.amax.is_empty() && !missing.is_empty() {
        return Err(ApiError::Input {
            file: robot.to_path_buf(),
            message: format!("joint(s) {missing:?} have no acceleration limit (a URDF gives none, and no sidecar max_acceleration is given for them); expected --amax (rad/s², one value or one per joint)"),
        });
    }
    limits.joint_acceleration = per_joint("amax", &req.amax, n, Some(limits.joint_acceleration))?;
    if let Some(p) = req.pressure {
        // At 0 Pa a tube has no wrinkling moment: no load is allowed at all.
        if !(MIN_PRESSURE_PA..=MAX_PRESSURE_PA).contains(&p) {
            return Err(ApiError::argument(
                "pressure",
                p,
                format!("a gauge pressure in [1, {MAX_PRESSURE_PA:e}] Pa (at 0 Pa the links carry no bending moment)"),
            ));
        }
        if let Some(w) = limits.wrinkling.as_mut() {
            w.pressures.iter_mut().for_each(|x| *x = p);
        }
    }
    Ok(limits)
}

fn check_scalars(req: &RetimeRequest) -> Result<(), ApiError> {
    if !(1.0..=MAX_SAFETY_FACTOR).contains(&req.safety_factor) {
        return Err(ApiError::argument(
            "safety_factor",
            req.safety_factor,
            format!("a factor in [1, {MAX_SAFETY_FACTOR:e}]"),
        ));
    }
    if req
        .gravity
        .iter()
        .any(|g| g.is_nan() || g.abs() > MAX_GRAVITY)
    {
        return Err(ApiError::argument(
            "gravity",
            format!("{:?}", req.gravity),
            format!("three numbers x,y,z in m/s², each within ±{MAX_GRAVITY:e}"),
        ));
    }
    Ok(())
}

/// What one plan file of a retimed robot path records besides the trajectory.
struct PlanContext<'a> {
    req: &'a RetimeRequest,
    robot: &'a Path,
    model: &'a Model,
    limits: &'a RobotLimits,
    payload: Option<PlanPayload>,
    ee_name: String,
    gravity: Vector3<f64>,
}

/// The plan file of a retimed robot path, its inputs relative to the folder of `plan_path`.
fn plan_file(
    c: &PlanContext,
    plan_path: &Path,
    r: &popup_planner::assemble::Retimed,
    settings: serde_json::Value,
) -> Result<PlanFile, ApiError> {
    let dir = plan_path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let hashed = |f: &Path| {
        hash::hashed_file(dir, f).map_err(|source| ApiError::Io {
            file: f.to_path_buf(),
            source,
        })
    };
    let model = c.model;
    Ok(PlanFile {
        schema_version: PLAN_SCHEMA_VERSION,
        generator: format!("popup {}", env!("CARGO_PKG_VERSION")),
        name: c
            .req
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        inputs: PlanInputs {
            scene: None,
            urdf: hashed(c.robot)?,
            sidecar: match popup_model::robot::load::has_sidecar(c.robot) {
                Some(s) => Some(hashed(&s)?),
                None => None,
            },
            path: Some(hashed(&c.req.path)?),
        },
        robot: model.name().to_string(),
        joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(),
        conditions: PlanConditions {
            gravity: [c.gravity.x, c.gravity.y, c.gravity.z],
            base_xyz: [0.0; 3],
            base_rpy: [0.0; 3],
            payload: c.payload.clone(),
            pressures: model
                .inflatables()
                .iter()
                .zip(
                    c.limits
                        .wrinkling
                        .as_ref()
                        .map(|w| w.pressures.clone())
                        .unwrap_or_default(),
                )
                .map(|(i, p)| LinkPressure {
                    link: model.bodies()[i.body].name.clone(),
                    pressure: p,
                })
                .collect(),
            formulation: c.req.formulation.name().to_string(),
            safety_factor: c.req.safety_factor,
        },
        sections: r.sections.clone(),
        limits: serde_json::to_value(c.limits)
            .map_err(|e| ApiError::planner("the limits as JSON", e))?,
        settings,
        status: r.checked.status_name().into(),
        duration: r.checked.outcome.duration,
        thesis_law_duration: None,
        binding: r.binding.clone(),
        margins: PlanMargins {
            max_moment_ratio: r.max_ratio.clone(),
            min_clearance: None,
            camera: None,
            flexible: None,
            max_base_force_ratio: None,
            max_base_torque_ratio: None,
        },
        rate: c.req.rate,
        ee_frame: Some(c.ee_name.clone()),
        compensation: None,
        deployment: None,
        samples: r.samples.clone(),
    })
}

fn retime_robot(
    req: &RetimeRequest,
    robot: &Path,
    ts: TimeScalingSettings,
    sampling: SamplingSettings,
    obs: &dyn Observer,
) -> Result<Retimed, ApiError> {
    let (model, ee, payload) = robot_model(req, robot)?;
    let mut notes = Vec::new();
    let n = model.nq();
    let waypoint_err = |e: popup_model::waypoints::PathCsvError| ApiError::planner("joint path", e);
    let w = read_waypoints(&req.path, Some(n)).map_err(waypoint_err)?;
    let (w, note) = w
        .in_joint_order(&req.path, &model.joint_names())
        .map_err(waypoint_err)?;
    notes.extend(note);
    w.check_robot(&req.path, &model).map_err(waypoint_err)?;
    let path = spline(&req.path, &w)?;
    check_scalars(req)?;
    let limits = robot_limits(req, robot, &model)?;
    let gravity = Vector3::from(req.gravity);
    // A robot without inflatable links has no bending to check.
    let check = req.plan_path.is_some() && req.flex_check && !model.inflatables().is_empty();
    if req.plan_path.is_some() && req.flex_check && !check {
        notes.push(format!(
            "{} has no inflatable links: no flexible check (`popup verify` still replays the plan)",
            model.name()
        ));
    }
    let context = PlanContext {
        req,
        robot,
        model: &model,
        limits: &limits,
        payload,
        ee_name: model.frame(ee).name.clone(),
        gravity,
    };
    let mut sigma = 1.0;
    let mut shaper: Option<Shaper> = None;
    let mut rounds = Rounds::default();
    loop {
        obs.stage(&format!(
            "time scaling, round {} (dynamic scale {sigma:.3})",
            rounds.verifies + 1
        ));
        let input = RetimeInput {
            model: &model,
            ee,
            gravity,
            limits: limits.scaled(sigma),
            grid_intervals: req.grid,
            settings: ts.clone(),
            sampling: sampling.clone(),
        };
        let t0 = Instant::now();
        let mut r = retime(&input, &path).map_err(|e| ApiError::planner(in_path(req), e))?;
        let mut used = ts.clone();
        let mut fallback = None;
        if req.solver.is_none() && needs_fallback(&r.checked) {
            let ra = RetimeInput {
                settings: TimeScalingSettings {
                    solver: Solver::Ra,
                    ..input.settings.clone()
                },
                limits: input.limits.clone(),
                sampling: input.sampling.clone(),
                ..input
            };
            let alt = retime(&ra, &path).map_err(|e| ApiError::planner(in_path(req), e))?;
            if take_fallback(&r.checked, &alt.checked) {
                fallback = Some(fallback_warning(&r.checked));
                r = alt;
                used.solver = Solver::Ra;
                if check {
                    rounds.lines.push(format!(
                        "scale {sigma:.3}: the convex solver did not solve cleanly, reachability (ra) used"
                    ));
                }
            }
        }
        let solve_time = t0.elapsed().as_secs_f64();
        if let (Some(sh), true) = (&shaper, r.checked.outcome.is_optimal()) {
            r.shaped(&input, sh, sampling.rate_hz);
        }
        let done = |r: popup_planner::assemble::Retimed,
                    plan: Option<PlanFile>,
                    infeasible: Option<String>,
                    notes: Vec<String>| Retimed {
            warnings: warnings_of(&r.checked, fallback.as_deref()),
            checked: r.checked.clone(),
            solve_time,
            joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(),
            robot: Some(r),
            plan,
            infeasible,
            notes,
        };
        if !r.checked.outcome.is_optimal() {
            let advice = match &r.pressure_advice {
                Some(a) => format!(
                    "; feasible from {} (×{:.3} the pressure, duration {:.3} s)",
                    a.pressures
                        .iter()
                        .map(|(l, p)| format!("{l} at {p:.0} Pa"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    a.scale,
                    a.duration
                ),
                None => r
                    .pressure_note
                    .as_ref()
                    .map_or(String::new(), |n| format!("; {n}")),
            };
            let reason = format!(
                "{}{advice}{}",
                status_text(&r.checked.outcome.status),
                if rounds.lines.is_empty() {
                    String::new()
                } else {
                    format!(
                        " (after flexible-check rounds that scaled the dynamic limits to {sigma:.3}: {})",
                        rounds.lines.join("; ")
                    )
                }
            );
            return Ok(done(r, None, Some(reason), notes));
        }
        let Some(plan_path) = &req.plan_path else {
            return Ok(done(r, None, None, notes));
        };
        let mut settings = match &fallback {
            Some(why) => json!({
                "grid": req.grid,
                "time_scaling": used,
                "sampling": sampling,
                "solver_fallback": { "requested": ts.solver, "used": used.solver, "reason": why },
                "shaper": shaper,
            }),
            None => {
                json!({ "grid": req.grid, "time_scaling": used, "sampling": sampling, "shaper": shaper })
            }
        };
        // Which solver answered where `auto` chose (ra, or socp where
        // reachability's duration is above the lower bound).
        if let Some(s) = r.checked.outcome.solver_used {
            settings["time_scaling_solver"] = json!(s);
        }
        let mut plan = plan_file(&context, plan_path, &r, settings)?;
        if !check {
            return Ok(done(r, Some(plan), None, notes));
        }
        let subject = flex_check::Subject {
            input: &req.path,
            noun: "trajectory",
            rounds_of: "retime and verify",
        };
        let scheme = (sigma, shaper.as_ref(), sampling.rate_hz);
        match rounds.check(plan_path, &mut plan, scheme, obs, &subject)? {
            Decision::Accept => return Ok(done(r, Some(plan), None, notes)),
            Decision::Reshape(next) => shaper = Some(next),
            Decision::Rescale(scale) => sigma = scale,
        }
    }
}
