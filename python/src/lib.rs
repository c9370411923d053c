//! `popup._popup`: the Rust side of the Python package `popup`. Every
//! function calls the same `popup_api` function as the CLI, with the GIL
//! released, and returns JSON text (plan files byte-identical to the CLI's)
//! that `popup/__init__.py` turns into objects with numpy arrays. Errors
//! are Python exceptions carrying popup's message: `InfeasibleError` for a
//! plan that cannot be made, `InputError` for bad input, `PopupError`
//! (their base) for the rest.

use popup_api::campaign::{Campaign, CampaignRequest};
use popup_api::plan::{plan_checked, PlanOptions};
use popup_api::retime::{retime_path, status_text, RetimeRequest};
use popup_api::size::{Material, SizeRequest, Subject};
use popup_api::verify::{load_plan, load_plan_text, DefectSet, VerifyRequest};
use popup_api::{ApiError, Observer};
use popup_model::beam::Formulation;
use popup_model::scene::Scene;
use popup_planner::timescale::Solver;
use popup_verifier::campaign::{CampaignStart, Fidelity, Shard};
use popup_verifier::capture::CaptureMode;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pyo3::create_exception!(
    _popup,
    PopupError,
    PyException,
    "An error of popup (the base of its exceptions)."
);
pyo3::create_exception!(_popup, InfeasibleError, PopupError, "No trajectory satisfies the limits (the message says which constraint binds, where, and what would make it feasible).");
pyo3::create_exception!(
    _popup,
    InputError,
    PopupError,
    "A file, key or argument popup cannot use (the message names it and what was expected)."
);

/// The Python exception of an API error.
fn py_err(e: ApiError) -> PyErr {
    let text = e.full_text();
    match e {
        ApiError::Infeasible { .. } => InfeasibleError::new_err(text),
        ApiError::Argument { .. }
        | ApiError::Input { .. }
        | ApiError::NotFinite { .. }
        | ApiError::ChangedInputs { .. } => InputError::new_err(text),
        _ => PopupError::new_err(text),
    }
}

/// Warnings and notes of a call, handed to Python after it (`warnings.warn`).
#[derive(Default)]
struct Collect {
    messages: Mutex<Vec<(String, String)>>,
}

impl Collect {
    fn push(&self, kind: &str, message: &str) {
        if let Ok(mut m) = self.messages.lock() {
            m.push((kind.to_string(), message.to_string()));
        }
    }

    fn take(self) -> Vec<(String, String)> {
        self.messages.into_inner().unwrap_or_default()
    }
}

impl Observer for Collect {
    fn warn(&self, message: &str) {
        self.push("warning", message);
    }

    fn note(&self, message: &str) {
        self.push("note", message);
    }
}

fn scene_of(path: &Path, package_paths: Vec<PathBuf>) -> Result<Scene, ApiError> {
    let mut scene = Scene::load(path).map_err(|e| ApiError::Input {
        file: path.to_path_buf(),
        message: e.to_string(),
    })?;
    scene.robot.package_paths.splice(0..0, package_paths);
    Ok(scene)
}

type Messages = Vec<(String, String)>;

/// Plans a scene: (plan.json text, the folder the plan is meant for, flexible-check rounds, messages).
#[pyfunction]
#[pyo3(signature = (scene, output=None, flex_check=true, dynamic_scale=1.0, package_paths=Vec::new()))]
fn plan(
    py: Python<'_>,
    scene: PathBuf,
    output: Option<PathBuf>,
    flex_check: bool,
    dynamic_scale: f64,
    package_paths: Vec<PathBuf>,
) -> PyResult<(String, String, Vec<String>, Messages)> {
    py.detach(move || {
        let sc = scene_of(&scene, package_paths)?;
        let dir = output.unwrap_or_else(|| popup_api::plan::default_dir(&sc));
        let obs = Collect::default();
        let planned = plan_checked(
            &scene,
            &sc,
            &dir,
            PlanOptions {
                flex_check,
                dynamic_scale,
            },
            &obs,
        )?;
        Ok((
            planned.file.to_json(),
            dir.display().to_string(),
            planned.rounds,
            obs.take(),
        ))
    })
    .map_err(py_err)
}

fn formulation(name: &str) -> Result<Formulation, ApiError> {
    Formulation::ALL
        .into_iter()
        .find(|f| f.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            ApiError::argument(
                "formulation",
                name,
                format!(
                    "one of {}",
                    Formulation::ALL
                        .iter()
                        .map(|f| f.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
}

fn solver(name: Option<&str>) -> Result<Option<Solver>, ApiError> {
    match name {
        None => Ok(None),
        Some("socp") => Ok(Some(Solver::Socp)),
        Some("ra") => Ok(Some(Solver::Ra)),
        Some("auto") => Ok(Some(Solver::Auto)),
        Some(other) => Err(ApiError::argument(
            "solver",
            other,
            "\"auto\", \"socp\" or \"ra\"",
        )),
    }
}

/// Retimes a waypoint CSV: one JSON object (status, duration, samples, plan file text if any).
#[pyfunction]
#[pyo3(signature = (waypoints, robot=None, vmax=Vec::new(), amax=Vec::new(), payload=None, solver=None, ee_frame=None, pressure=None, formulation="wielgosz", safety_factor=1.0, gravity=[0.0; 3], grid=1000, rate=1000.0, start_speed=0.0, end_speed=0.0, plan_path=None, flex_check=true))]
#[allow(clippy::too_many_arguments)]
fn retime(
    py: Python<'_>,
    waypoints: PathBuf,
    robot: Option<PathBuf>,
    vmax: Vec<f64>,
    amax: Vec<f64>,
    payload: Option<f64>,
    solver: Option<String>,
    ee_frame: Option<String>,
    pressure: Option<f64>,
    formulation: &str,
    safety_factor: f64,
    gravity: [f64; 3],
    grid: usize,
    rate: f64,
    start_speed: f64,
    end_speed: f64,
    plan_path: Option<PathBuf>,
    flex_check: bool,
) -> PyResult<(String, Messages)> {
    let formulation = formulation.to_string();
    py.detach(move || {
        let req = RetimeRequest {
            robot,
            vmax,
            amax,
            ee_frame,
            pressure,
            formulation: self::formulation(&formulation)?,
            safety_factor,
            payload,
            gravity,
            grid,
            solver: self::solver(solver.as_deref())?,
            rate,
            start_speed,
            end_speed,
            plan_path,
            flex_check,
            ..RetimeRequest::new(waypoints)
        };
        let obs = Collect::default();
        let r = retime_path(&req, &obs)?;
        for n in &r.notes {
            obs.note(n);
        }
        for w in &r.warnings {
            obs.warn(w);
        }
        let samples = match &r.robot {
            Some(rr) => serde_json::to_value(&rr.samples),
            None => serde_json::to_value(&r.checked.trajectory.samples),
        }
        .map_err(|e| ApiError::planner("samples as JSON", e))?;
        let value = json!({
            "status": r.checked.status_name(),
            "detail": status_text(&r.checked.outcome.status),
            "infeasible": r.infeasible,
            "duration": r.checked.outcome.duration,
            "solve_time": r.solve_time,
            "grid": r.checked.outcome.grid.len() - 1,
            "joint_names": r.joint_names,
            "binding": r.robot.as_ref().map(|rr| &rr.binding),
            "max_moment_ratio": r.robot.as_ref().and_then(|rr| rr.max_ratio.as_ref()),
            "samples": samples,
            "plan": r.plan.as_ref().map(|p| p.to_json()),
        });
        Ok((value.to_string(), obs.take()))
    })
    .map_err(py_err)
}

fn start(name: &str) -> Result<CampaignStart, ApiError> {
    match name {
        "start" => Ok(CampaignStart::Start),
        "handover" => Ok(CampaignStart::Handover),
        other => Err(ApiError::argument(
            "start",
            other,
            "\"start\" or \"handover\"",
        )),
    }
}

fn fidelity(name: &str) -> Result<Fidelity, ApiError> {
    match name {
        "reduced" => Ok(Fidelity::Reduced),
        "full" => Ok(Fidelity::Full),
        other => Err(ApiError::argument(
            "fidelity",
            other,
            "\"reduced\" or \"full\"",
        )),
    }
}

fn capture(name: &str) -> Result<CaptureMode, ApiError> {
    match name {
        "visual_servo" => Ok(CaptureMode::VisualServo),
        "open_loop" => Ok(CaptureMode::OpenLoop),
        "hold" => Ok(CaptureMode::Hold),
        other => Err(ApiError::argument(
            "capture",
            other,
            "\"visual_servo\", \"open_loop\" or \"hold\"",
        )),
    }
}

/// Verifies a plan (a file, or plan.json text as if at `plan_path`): one report JSON per defect set.
#[pyfunction]
#[pyo3(signature = (plan_path, plan_text=None, defects=Vec::new(), settings=None, segments=None, force=false, capture="visual_servo", start="start"))]
#[allow(clippy::too_many_arguments)]
fn verify(
    py: Python<'_>,
    plan_path: PathBuf,
    plan_text: Option<String>,
    defects: Vec<Vec<PathBuf>>,
    settings: Option<PathBuf>,
    segments: Option<usize>,
    force: bool,
    capture: &str,
    start: &str,
) -> PyResult<(Vec<String>, Messages)> {
    let (capture, start) = (capture.to_string(), start.to_string());
    py.detach(move || {
        let obs = Collect::default();
        let from = self::start(&start)?;
        let loaded = match &plan_text {
            Some(text) => load_plan_text(&plan_path, text, from, force, &obs)?,
            None => load_plan(&plan_path, from, force, &obs)?,
        };
        let mut sets: Vec<DefectSet> = Vec::new();
        let mut names: Vec<String> = Vec::new();
        for files in &defects {
            let mut set = DefectSet::load(files)?;
            set.name = popup_api::verify::distinct_name(&set.name, &names);
            names.push(set.name.clone());
            sets.push(set);
        }
        let req = VerifyRequest {
            defects: sets,
            settings: popup_api::verify::load_settings(settings.as_deref(), segments)?,
            mode: self::capture(&capture)?,
        };
        let outs = popup_api::verify::verify(&loaded, &req)?;
        let reports = outs
            .iter()
            .map(|o| serde_json::to_string(&o.report))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| ApiError::planner("report as JSON", e))?;
        Ok((reports, obs.take()))
    })
    .map_err(py_err)
}

/// Runs a campaign: (campaign.json text, plan.json text, messages).
#[pyfunction]
#[pyo3(signature = (scene, samples, seed, spec=None, shard=None, settings=None, segments=None, start="handover", capture="visual_servo", output=None, fidelity="reduced"))]
#[allow(clippy::too_many_arguments)]
fn campaign(
    py: Python<'_>,
    scene: PathBuf,
    samples: usize,
    seed: u64,
    spec: Option<PathBuf>,
    shard: Option<String>,
    settings: Option<PathBuf>,
    segments: Option<usize>,
    start: &str,
    capture: &str,
    output: Option<PathBuf>,
    fidelity: &str,
) -> PyResult<(String, String, Messages)> {
    let (capture, start) = (capture.to_string(), start.to_string());
    let fidelity = fidelity.to_string();
    py.detach(move || {
        let sc = scene_of(&scene, Vec::new())?;
        let shard = shard
            .as_deref()
            .map(Shard::parse)
            .transpose()
            .map_err(|e| {
                ApiError::argument("shard", shard.clone().unwrap_or_default(), e.to_string())
            })?;
        let req = CampaignRequest {
            spec,
            shard,
            settings: popup_api::verify::load_settings(settings.as_deref(), segments)?,
            mode: self::capture(&capture)?,
            from: self::start(&start)?,
            fidelity: self::fidelity(&fidelity)?,
            ..CampaignRequest::new(samples, seed)
        };
        let dir =
            output.unwrap_or_else(|| Path::new("outputs").join(format!("campaign_{}", sc.name)));
        let obs = Collect::default();
        let c: Campaign = popup_api::campaign::prepare(&scene, &sc, &req, &dir.join("plan"), &obs)?;
        let summary = c.run(&req, &|_| {});
        Ok((summary.to_json(), c.plan.to_json(), obs.take()))
    })
    .map_err(py_err)
}

/// Sizes a tube or a robot's inflatable link: the JSON object of `popup size --json`.
#[pyfunction]
#[pyo3(signature = (radius=None, thickness=None, length=None, pressure=None, robot=None, link=None, ee_frame=None, e_x=None, e_theta=None, nu=None, shear_modulus=None, density=None, formulation="wielgosz", safety_factor=1.0, tip_load=None, accel=None, tank_pressure=None, tank_volume=2e-3))]
#[allow(clippy::too_many_arguments)]
fn size(
    radius: Option<f64>,
    thickness: Option<f64>,
    length: Option<f64>,
    pressure: Option<f64>,
    robot: Option<PathBuf>,
    link: Option<String>,
    ee_frame: Option<String>,
    e_x: Option<f64>,
    e_theta: Option<f64>,
    nu: Option<f64>,
    shear_modulus: Option<f64>,
    density: Option<f64>,
    formulation: &str,
    safety_factor: f64,
    tip_load: Option<f64>,
    accel: Option<f64>,
    tank_pressure: Option<f64>,
    tank_volume: f64,
) -> PyResult<String> {
    let run = || -> Result<String, ApiError> {
        let subject = match (&robot, &link, radius, thickness, length) {
            (Some(robot), Some(link), None, None, None) => {
                Subject::robot_link(robot, link, ee_frame.as_deref(), pressure)?
            }
            (None, None, Some(r), Some(t), Some(l)) => {
                let p = pressure.ok_or_else(|| {
                    ApiError::argument("pressure", "(none)", "a gauge pressure, Pa")
                })?;
                let m = Material {
                    e_x,
                    e_theta,
                    nu,
                    shear_modulus,
                    density,
                };
                Subject::tube(r, t, l, m, p)?
            }
            _ => {
                return Err(ApiError::argument(
                    "radius/thickness/length or robot/link",
                    "",
                    "radius, thickness and length (m), or robot and link",
                ))
            }
        };
        let req = SizeRequest {
            formulation: self::formulation(formulation)?,
            safety_factor,
            tip_load,
            accel,
            tank: tank_pressure.map(|p| (p, tank_volume)),
        };
        Ok(serde_json::Value::Object(popup_api::size::size(&subject, &req)?).to_string())
    };
    run().map_err(py_err)
}

/// The version of the popup crates this module was built from.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _popup(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(retime, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    m.add_function(wrap_pyfunction!(campaign, m)?)?;
    m.add_function(wrap_pyfunction!(size, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add("PopupError", m.py().get_type::<PopupError>())?;
    m.add("InfeasibleError", m.py().get_type::<InfeasibleError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
