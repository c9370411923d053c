//! `popup plan SCENE [-o DIR]`: plan the scene's task — a collision-free, time-optimal
//! trajectory under the joint, torque, EE and wrinkling limits — and write `plan.json`,
//! `trajectory.csv` and SVG plots to DIR (default `outputs/<scene-name>/`), then print
//! a one-screen summary. An infeasible plan writes nothing and exits 2 with the
//! constraint, where it binds, and the pressure that would make it feasible; so does a
//! grasp plan whose final pose leaves the handle outside the EE camera's field of view
//! (`task.goal.camera`, with its margin and range).

use anyhow::{bail, Result};
use clap::Args;
use popup_api::plan::{plan_checked, PlanOptions as ApiPlanOptions, Planned};
use popup_model::planfile::PlanFile;
use popup_model::robot::JointKind;
use popup_model::scene::Scene;
use popup_planner::plan::{trajectory_csv, RouteKind, ScenePlan};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::fsutil::{write_atomic, OutputSet};
use crate::progress::{Stage, StageObserver};

/// The scene to plan and where to write the plan.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scene file (TOML, see scenes/README.md).
    pub scene: PathBuf,
    /// Output directory [default: outputs/<scene-name>/].
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Skip the flexible check (the plan is not verified in the flexible
    /// model and may fail `popup verify`; its file has no `margins.flexible`).
    #[arg(long)]
    pub no_flex_check: bool,
    /// Start from the dynamic limits scaled by this factor (0 < x <= 1):
    /// joint and EE accelerations, pseudo-jerk and the allowed wrinkling
    /// moment (the flexible check scales them further while it fails).
    #[arg(long, default_value_t = 1.0)]
    pub dynamic_scale: f64,
    /// Draw revolute joint positions and velocities in degrees in the SVG
    /// plots (plan.json and trajectory.csv stay in radians).
    #[arg(long)]
    pub degrees: bool,
    /// Where `package://` mesh URIs are looked up, before the scene's
    /// `robot.package_paths`, ROS_PACKAGE_PATH, AMENT_PREFIX_PATH and the
    /// folders above the URDF (repeatable).
    #[arg(long = "package-path")]
    pub package_paths: Vec<PathBuf>,
}

/// How [`plan_into_with`] plans and draws.
#[derive(Debug, Clone, Copy)]
pub struct PlanOptions {
    /// Verify in the flexible model and slow down until it passes.
    pub flex_check: bool,
    /// Starting factor on the dynamic limits, (0, 1].
    pub dynamic_scale: f64,
    /// Joint plots in degrees.
    pub degrees: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            flex_check: true,
            dynamic_scale: 1.0,
            degrees: false,
        }
    }
}

/// Run `popup plan`.
pub fn run(args: &PlanArgs) -> Result<ExitCode> {
    let mut scene = Scene::load(&args.scene)?;
    scene
        .robot
        .package_paths
        .splice(0..0, args.package_paths.iter().cloned());
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| Path::new("outputs").join(&scene.name));
    if !(args.dynamic_scale > 0.0 && args.dynamic_scale <= 1.0) {
        bail!(
            "--dynamic-scale must be in (0, 1], got {}",
            args.dynamic_scale
        );
    }
    let options = PlanOptions {
        flex_check: !args.no_flex_check,
        dynamic_scale: args.dynamic_scale,
        degrees: args.degrees,
    };
    let (_, summary) = plan_into_with(&args.scene, &scene, &dir, options)?;
    out!("{summary}");
    Ok(ExitCode::SUCCESS)
}

/// Plans a loaded scene (read from `scene_path`) and writes `plan.json`,
/// `trajectory.csv` and the plots into `dir`; the plan and the one-screen
/// summary. The plan is verified in the flexible model at `popup verify`'s
/// defaults and re-planned with tighter dynamic limits until it passes
/// ([`crate::flex_check`]); `flex_check = false` skips that (the plan file
/// then has no `margins.flexible`).
pub fn plan_into(scene_path: &Path, scene: &Scene, dir: &Path) -> Result<(PlanFile, String)> {
    plan_into_with(scene_path, scene, dir, PlanOptions::default())
}

/// [`plan_into`], with the flexible check on or off: [`popup_api::plan::plan_checked`],
/// then the files.
pub fn plan_into_with(
    scene_path: &Path,
    scene: &Scene,
    dir: &Path,
    options: PlanOptions,
) -> Result<(PlanFile, String)> {
    let dir = dir.to_path_buf();
    // Everything goes into a staging folder beside `dir`, renamed to `dir`
    // once complete: a failed or killed run leaves no partial set. The plan's
    // relative input paths resolve from the staging folder as from `dir`.
    let set = OutputSet::begin(&dir)?;
    let obs = StageObserver {
        stage: Stage::default(),
        indent: "  ",
    };
    let shown = obs.stage.ticker("popup plan");
    let Planned { plan, file, .. } = plan_checked(
        scene_path,
        scene,
        &dir,
        ApiPlanOptions {
            flex_check: options.flex_check,
            dynamic_scale: options.dynamic_scale,
        },
        &obs,
    )?;
    drop(shown);
    let json = file.to_json();
    let kinds: Vec<JointKind> = plan.setup.model.joints().iter().map(|j| j.kind).collect();
    let prismatic: Vec<bool> = kinds.iter().map(|k| *k == JointKind::Prismatic).collect();
    let staged = set.path();
    write_atomic(&staged.join("plan.json"), json.as_bytes())?;
    write_atomic(
        &staged.join("trajectory.csv"),
        trajectory_csv(&file, &prismatic).as_bytes(),
    )?;
    for (name, svg) in super::plan_plots::plots(&file, scene, &kinds, options.degrees)? {
        write_atomic(&staged.join(name), svg.as_bytes())?;
    }
    set.commit()?;
    let text = summary(&plan, &file, &dir);
    Ok((file, text))
}

/// The one-screen summary.
fn summary(plan: &ScenePlan, file: &PlanFile, dir: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "popup plan: {} ({})", file.name, file.robot);
    let route = match &plan.route.kind {
        RouteKind::Cartesian => format!("{} resolved by DLS IK, collision-free", plan.request_kind),
        RouteKind::Joint => "joint path".to_string(),
        RouteKind::Rrt {
            blocked_by,
            blocked_at_s,
            iterations,
            waypoints,
            ..
        } => format!(
            "{} blocked ({blocked_by} at s = {blocked_at_s:.3}) -> RRT-Connect: {iterations} \
             iterations, {waypoints} waypoints after shortcutting/smoothing",
            plan.request_kind
        ),
    };
    let _ = writeln!(
        s,
        "  route:        {route}; {} spline knots",
        plan.route.knots.len()
    );
    let _ = writeln!(
        s,
        "  duration:     {:.3} s ({} samples at {} Hz; grid {} points after {} refinements)",
        file.duration,
        file.samples.len(),
        file.rate,
        plan.retimed.checked.outcome.grid.len(),
        plan.retimed.checked.refinements
    );
    let inflatable = !plan.setup.model.inflatables().is_empty();
    match file.thesis_law_duration {
        // The thesis' law is the inflatable arm's (Eq. 4.11).
        _ if !inflatable => {}
        Some(d) => {
            let law = &plan.settings.thesis_law;
            let rot = if plan.setup.limits.ee_omega0.is_some() {
                format!(", w0 {} rad/s, al0 {} rad/s^2", law.omega0, law.alpha0)
            } else {
                String::new()
            };
            let _ = writeln!(
                s,
                "  thesis law:   {d:.3} s on the same path (Eq. 4.11 trapezoid, v0 {} m/s, a0 {} m/s^2{rot}): plan/thesis = {:.3}",
                law.v0,
                law.a0,
                file.duration / d
            );
        }
        None => {
            let why = plan.thesis_law_note.as_deref().unwrap_or("no EE travel");
            let _ = writeln!(s, "  thesis law:   n/a ({})", crate::fsutil::escaped(why));
        }
    }
    match &file.margins.max_moment_ratio {
        Some(m) => {
            let _ = writeln!(
                s,
                "  wrinkling:    max M/M_allowed = {:.4} at {} (t = {:.2} s; rigid model, allowed moment x dynamic scale)",
                m.value, m.at, m.t
            );
        }
        None if !inflatable => {
            let _ = writeln!(
                s,
                "  wrinkling:    none (no inflatable links); flexible check not needed (`popup verify` still replays the plan)"
            );
        }
        None => {
            let _ = writeln!(s, "  wrinkling:    no sections");
        }
    }
    if let (Some(f), Some(t)) = (
        &file.margins.max_base_force_ratio,
        &file.margins.max_base_torque_ratio,
    ) {
        let _ = writeln!(
            s,
            "  base:         reaction on {}: max |F|/allowed = {:.4} (t = {:.2} s), max |T|/allowed = {:.4} (t = {:.2} s)",
            f.at, f.value, f.t, t.value, t.t
        );
    }
    if let Some(f) = &file.margins.flexible {
        let _ = writeln!(
            s,
            "  flexible:     popup verify (defaults) {}: max M/M_w = {:.4} at {}{}; {} round(s), dynamic limits x{:.3}{}",
            f.verdict.to_uppercase(),
            f.max_moment_ratio,
            f.at,
            f.numerical_error
                .map_or(String::new(), |e| format!(" (+-{e:.4})")),
            f.rounds,
            f.dynamic_scale,
            if f.dynamic_scale < 1.0 {
                " (the rigid-model optimum excites the bending modes)"
            } else {
                ""
            }
        );
        if let Some([a, tol]) = f.residual {
            let shaped = match &f.shaper {
                Some((kind, hz)) => format!(
                    "; motion shaped ({} at {hz:.3} Hz, +{:.2} s)",
                    kind.to_uppercase(),
                    plan.settings.shaper.as_ref().map_or(0.0, |s| s.length())
                ),
                None => String::new(),
            };
            let verdict = if a <= tol {
                "within"
            } else {
                "ABOVE (the end still rings; see README)"
            };
            let _ = writeln!(
                s,
                "  residual:     EE oscillation after the end {:.1} mm, {verdict} the {:.1} mm tolerance{shaped}",
                a * 1e3,
                tol * 1e3
            );
        }
    }
    if let Some(k) = &file.compensation {
        let _ = writeln!(
            s,
            "  compensation: {} (set points for the deflected arm; {}): the rigid joints would put the deflected EE up to {:.1} mm off (t = {:.2} s); largest correction {:.2} mrad at {}; predicted residual {:.1e} m",
            k.kind,
            if k.inertial_window > 0.0 {
                format!("inertial loads of q̇, q̈ smoothed over {} s", k.inertial_window)
            } else {
                "static loads only".to_string()
            },
            k.max_uncompensated_offset.value * 1e3,
            k.max_uncompensated_offset.t,
            k.max_correction.value * 1e3,
            k.max_correction.at,
            k.max_residual
        );
    }
    if let Some(c) = &file.margins.min_clearance {
        let _ = writeln!(
            s,
            "  clearance:    min {:.4} m between {} (t = {:.2} s; margin {} m)",
            c.value, c.at, c.t, plan.clearance
        );
    }
    if let Some(c) = &file.margins.camera {
        let _ = writeln!(
            s,
            "  camera:       `{}` sees {} at the end: margin {:.2} deg (required {:.2} deg), \
             farthest corner {:.3} m (max_range {} m)",
            c.frame,
            c.target,
            c.angular_margin.to_degrees(),
            c.required_margin.to_degrees(),
            c.distance,
            c.max_range
        );
    }
    if let Some(d) = &file.deployment {
        let max = d.motions.iter().map(|m| m.max_ratio).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "  deployment:   {:.1} s before t = 0 ({} valve/motion steps), withdrawal {:.1} s after the task; \
             gas {:.4e} kg per deployment, mission {:.4e} of {:.4e} kg usable (margin {:.4e} kg); \
             unroll/roll max M/M_allowed = {:.4} (plan.json `deployment`; popup verify does not replay it)",
            -d.deployment.start,
            d.deployment.events.len() + d.withdrawal.events.len(),
            d.withdrawal.end - d.withdrawal.start,
            d.gas.deployment,
            d.gas.mission_drawn,
            d.gas.usable,
            d.gas.margin,
            max
        );
    }
    if file.binding.is_empty() {
        let _ = writeln!(s, "  binding:      none");
    } else {
        let _ = writeln!(s, "  binding:");
        for b in &file.binding {
            let _ = writeln!(
                s,
                "    {:<32} {:>4} grid points, s {:.3}..{:.3}, t {:.2}..{:.2} s",
                b.constraint, b.points, b.s_first, b.s_last, b.t_first, b.t_last
            );
        }
    }
    let _ = writeln!(
        s,
        "  wrote:        {}/{{plan.json, trajectory.csv, joint_positions.svg, joint_velocities.svg, {}ee_path_xy.svg, ee_path_xz.svg, ee_path_yz.svg}}",
        dir.display(),
        if file.sections.is_empty() {
            ""
        } else {
            "moment_ratios.svg, "
        }
    );
    s
}
