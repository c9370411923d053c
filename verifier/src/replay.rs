//! The replay: build the robot, follow the plan with the servo loops, then
//! the terminal controller, and monitor everything (see the crate README
//! for the pass criteria).

use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::{Point3, Vector3};
use popup_model::planfile::PlanFile;
use popup_model::robot::Model;
use popup_model::scene::Scene;
use rayon::prelude::*;

use crate::base_control::BaseController;
use crate::collision::CollisionModel;
use crate::control::{HoldFinal, Reference, Servo, Setpoint, TerminalController, TerminalState};
use crate::convergence;
use crate::coupling::CouplingServo;
use crate::defects::Defects;
use crate::episodes::Episodes;
use crate::error::VerifyError;
use crate::flex::modal::{first_bending, implicit_frequency_error, step_for, Mode};
use crate::flex::StationLoad;
use crate::momentum::{momentum, MomentumMonitor};
use crate::progress::ProgressSlot;
use crate::report::{
    LinkReport, Margin, Margins, ModalCheck, Report, Residual, TimeSeries, ViolationKind,
    REPORT_SCHEMA_VERSION,
};
use crate::robot::kin::{self, to_na};
use crate::robot::{build_robot, RobotSim};
use crate::settings::{VerifySettings, DEFAULT_EE_TOLERANCE_FRACTION};

/// Everything one run needs (owned, so runs can go in parallel).
pub struct Job {
    /// The plan file path as given (for the report).
    pub plan_path: PathBuf,
    pub plan: PlanFile,
    pub model: Model,
    pub urdf: Option<urdf_rs::Robot>,
    pub scene: Option<Scene>,
    pub defects: Defects,
    pub settings: VerifySettings,
    /// Inputs that changed since planning (run only with `--force`).
    pub changed_inputs: Vec<String>,
    pub forced: bool,
    /// `None`: [`HoldFinal`] for `settings.settle_time`.
    pub terminal: Option<Box<dyn TerminalController>>,
    /// Where the runs report their simulated time (`None`: nowhere).
    pub progress: Option<ProgressSlot>,
}

/// What a run produces.
pub struct Outcome {
    pub report: Report,
    pub series: TimeSeries,
    /// Final EE position in the world, m (tests, campaigns).
    pub final_ee: [f64; 3],
}

/// Largest bending moment of a link and where (root extrapolated from the
/// first two stations, as [`crate::flex::LoadMonitor`]).
fn peak_bending(loads: &[StationLoad]) -> (f64, f64) {
    let mut best = (0.0, 0.0);
    for l in loads {
        if l.bending() > best.0 || l.bending().is_nan() {
            best = (l.bending(), l.x);
        }
    }
    if loads.len() >= 2 && loads[1].x > loads[0].x {
        let (a, b) = (&loads[0], &loads[1]);
        let s = a.x / (b.x - a.x);
        let my = a.moment[1] + s * (a.moment[1] - b.moment[1]);
        let mz = a.moment[2] + s * (a.moment[2] - b.moment[2]);
        let m = my.hypot(mz);
        if m > best.0 {
            best = (m, 0.0);
        }
    }
    best
}

fn keep_max(m: &mut Option<Margin>, value: f64, t: f64, at: &str) {
    if m.as_ref().is_none_or(|x| value > x.value || value.is_nan()) {
        *m = Some(Margin {
            value,
            t,
            at: at.to_string(),
        });
    }
}

fn keep_min(m: &mut Option<Margin>, value: f64, t: f64, at: &str) {
    if m.as_ref().is_none_or(|x| value < x.value) {
        *m = Some(Margin {
            value,
            t,
            at: at.to_string(),
        });
    }
}

/// Stretched length of the robot: the sum of the distances between
/// consecutive actuated joints and from the last one to the EE at q = 0, m.
pub fn reach(model: &Model, ee_body: usize, ee_placement: &nalgebra::Isometry3<f64>) -> f64 {
    let origins = kin::nominal_origins(model);
    let poses = kin::link_poses(
        model,
        &origins,
        &vec![0.0; model.nq()],
        &nalgebra::Isometry3::identity(),
    );
    let mut pts: Vec<Vector3<f64>> = model
        .joints()
        .iter()
        .map(|j| poses[j.body].translation.vector)
        .collect();
    pts.push((poses[ee_body] * ee_placement).translation.vector);
    pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// The EE error the replay tolerates, m: `tolerances.ee_error`, else
/// [`DEFAULT_EE_TOLERANCE_FRACTION`] of the robot's [`reach`].
pub fn ee_tolerance(
    model: &Model,
    ee_body: usize,
    ee_placement: &nalgebra::Isometry3<f64>,
    settings: &VerifySettings,
) -> f64 {
    settings
        .tolerances
        .ee_error
        .unwrap_or_else(|| DEFAULT_EE_TOLERANCE_FRACTION * reach(model, ee_body, ee_placement))
}

impl Job {
    /// The same job again, with the terminal controller in its current
    /// (unstarted) state.
    pub fn duplicate(&self) -> Job {
        Job {
            plan_path: self.plan_path.clone(),
            plan: self.plan.clone(),
            model: self.model.clone(),
            urdf: self.urdf.clone(),
            scene: self.scene.clone(),
            defects: self.defects.clone(),
            settings: self.settings.clone(),
            changed_inputs: self.changed_inputs.clone(),
            forced: self.forced,
            terminal: self.terminal.as_ref().map(|t| t.boxed_clone()),
            progress: self.progress.clone(),
        }
    }
}

/// Runs one job, with its numerical error checked by step doubling
/// ([`crate::convergence`]): the replay at the chosen step h and at 2h run in
/// parallel; while the estimate is above the tolerance the step is halved.
/// The outcome is the finest run, its report carrying the estimate
/// (`numerical`); a run that does not converge fails with a `numerical`
/// violation.
pub fn run(job: Job) -> Result<Outcome, VerifyError> {
    job.settings.validate()?;
    let c = job.settings.convergence;
    if !c.check {
        return simulate(job, 1.0);
    }
    let wall = Instant::now();
    let spare = job.duplicate();
    let coarse_job = job.duplicate();
    let (fine, coarse) = rayon::join(|| simulate(job, 1.0), || simulate(coarse_job, 2.0));
    let (mut fine, mut coarse) = (fine?, coarse?);
    let mut scale = 1.0;
    let mut refinements = 0;
    loop {
        let step = fine.report.modal.as_ref().map_or(0.0, |m| m.step);
        let check =
            convergence::estimate(&fine.report, &coarse.report, step, refinements, c.tolerance);
        // A run that passes but for the estimate may halve its step further.
        let passes = fine.report.verdict == "pass";
        let cap = c.max_refinements + if passes { c.pass_refinements } else { 0 };
        let done = check.converged || refinements >= cap;
        if done {
            if !check.converged {
                let worst = check.max_moment_ratio_error.max(check.ee_error_fraction);
                fine.report.violations.push(crate::report::Violation {
                    kind: ViolationKind::Numerical,
                    at: format!(
                        "step-doubling estimate at h = {:.3e} s (moment ratio {:.2e}, EE {:.2e} of its tolerance)",
                        step, check.max_moment_ratio_error, check.ee_error_fraction
                    ),
                    t_start: 0.0,
                    t_end: fine.report.simulated_time,
                    t_worst: 0.0,
                    value: worst,
                    limit: c.tolerance,
                });
                fine.report.verdict = "fail".into();
            }
            fine.report.numerical = Some(check);
            fine.report.wall_time = wall.elapsed().as_secs_f64();
            return Ok(fine);
        }
        refinements += 1;
        scale *= 0.5;
        coarse = fine;
        fine = simulate(spare.duplicate(), scale)?;
    }
}

/// One replay at `step_scale` × the step [`choose_step`] picks.
///
/// A step whose loop torques would exceed a drive's peak is taken again from
/// a snapshot of the state before it, with those joints saturated. Most
/// replays never saturate, and the snapshot (a copy of the whole multibody
/// with its workspaces) was ~8 % of a step, so the replay first runs without
/// snapshots; at the first step that needs one it starts over with a
/// snapshot before every step. The two runs take the same steps until then,
/// so the outcome is the one a replay with snapshots throughout gives.
fn simulate(job: Job, step_scale: f64) -> Result<Outcome, VerifyError> {
    let again = job.duplicate();
    match simulate_with(job, step_scale, false)? {
        Some(out) => Ok(out),
        None => simulate_with(again, step_scale, true)?.ok_or_else(|| VerifyError::Multibody {
            what: "a replay with snapshots asked for one (internal error)".into(),
        }),
    }
}

/// [`simulate`]'s replay; `snapshots`: before every step (else `None` at the
/// first step that would need one).
fn simulate_with(
    mut job: Job,
    step_scale: f64,
    snapshots: bool,
) -> Result<Option<Outcome>, VerifyError> {
    let wall = Instant::now();
    let s = job.settings.clone();
    s.validate()?;
    let plan = &job.plan;
    let model = &job.model;
    let mut sim = build_robot(model, plan, job.scene.as_ref(), &job.defects, &s)?;
    let reference = Reference::from_plan(plan);
    let last = plan.samples.last().map(|x| x.q.clone()).unwrap_or_default();
    let given = job.terminal.take();
    let holds = given.is_none();
    let collisions = CollisionModel::new(model, job.urdf.as_ref(), job.scene.as_ref())?;
    let ee_tol = ee_tolerance(model, sim.ee_body, &sim.ee_placement, &s);
    let is_capture = given.as_ref().is_some_and(|t| t.report().is_some());
    let t0 = reference.start();
    let t_plan_end = reference.end();
    let mut servo = Servo::new(&sim, &s.control);
    // A one-sample plan (a handover start) ends where it starts: its start
    // modes are the end modes, so the second model is not built.
    let single = job.plan.samples.len() == 1;
    let end_modes = if single {
        None
    } else {
        end_pose_modes(&job, &s)?
    };
    let (dt, start_modes) = choose_step(
        &mut sim,
        &mut servo,
        &reference.at(t0),
        end_modes.as_deref(),
        &s,
    )?;
    let end_modes = if single {
        start_modes.clone()
    } else {
        end_modes
    };
    // A plan without a capture holds its end long enough to see the residual
    // oscillation of the end pose's lowest mode.
    let residual_mode = end_modes.as_deref().and_then(lowest_mode);
    let mut terminal = given.unwrap_or_else(|| {
        let hold = residual_mode.map_or(0.0, |f| {
            (s.residual_periods / f).min(crate::settings::MAX_RESIDUAL_HOLD)
        });
        Box::new(HoldFinal {
            q: last,
            duration: s.settle_time.max(hold),
        })
    });
    let t_total = t_plan_end + terminal.duration();
    let mut hold_ee: Vec<(f64, [f64; 3])> = Vec::new();
    let dt = (dt * step_scale).max(1e-5);
    sim.world.integration_parameters.dt = dt;
    let pre_steps = (s.preroll_time / dt).round() as usize;
    let steps = ((t_total - t0) / dt).ceil().max(1.0) as usize + pre_steps;
    if pre_steps > 0 {
        sim.set_min_link_damping(Some(s.preroll_beta))?;
    }
    let every = ((1.0 / (s.record_rate * dt)).round() as usize).max(1);
    let mut ep = Episodes::default();
    let mut margins = Margins::default();
    let nq = model.nq();
    let mut sat_time = vec![0.0; nq];
    let mut link_peak: Vec<(f64, f64, f64)> = vec![(0.0, 0.0, 0.0); sim.links.len()];
    let tol = s.tolerances;
    let zero_g = plan.conditions.gravity.iter().all(|g| *g == 0.0);

    // Time series columns.
    let mut columns = vec!["t".to_string()];
    let mut units = vec!["s"];
    for (n, j) in model.joint_names().iter().zip(model.joints()) {
        let (q_unit, tau_unit) = if j.kind == popup_model::robot::JointKind::Prismatic {
            ("m", "N")
        } else {
            ("rad", "N*m")
        };
        columns.push(format!("q_ref_{n}"));
        columns.push(format!("q_{n}"));
        columns.push(format!("tau_{n}"));
        units.extend([q_unit, q_unit, tau_unit]);
    }
    for l in &sim.links {
        columns.push(format!("moment_ratio_{}", l.name));
        columns.push(format!("deflection_{}", l.name));
        units.extend(["-", "m"]);
    }
    columns.extend(
        [
            "ee_x",
            "ee_y",
            "ee_z",
            "ee_error",
            "ee_flex_offset",
            "clearance",
            "base_drift",
            "target_distance",
        ]
        .iter()
        .map(|c| c.to_string()),
    );
    units.extend(["m"; 8]);
    let mut series = TimeSeries {
        columns,
        units,
        rows: Vec::new(),
    };

    let mut base_ctl = sim.bus.as_ref().map(|bus| {
        let pose = kin::to_iso(sim.world.bodies[sim.base].position());
        BaseController::new(bus, &pose, &s)
    });
    let mut mom = MomentumMonitor::default();
    let mut ratio_now = vec![0.0; sim.links.len()];
    let mut defl_max = vec![0.0f64; sim.links.len()];
    let mut final_ee = [0.0; 3];
    let mut simulated = 0.0;

    // Progress in steps (the pre-roll included), reported every 256 steps.
    let shown = job
        .progress
        .as_ref()
        .map(|p| (p, p.sink.start(&p.label, step_scale, steps as f64 * dt)));
    for step in 0..steps {
        if let Some((p, i)) = shown.filter(|_| step % 256 == 0) {
            p.sink.update(i, step as f64 * dt);
        }
        let preroll = step < pre_steps;
        let t = t0 + (step as f64 - pre_steps as f64) * dt;
        let tn = t + dt;
        let (q, qd) = sim.joint_state();
        let sp: Setpoint = if preroll {
            reference.at(t0)
        } else if tn <= t_plan_end {
            reference.at(tn)
        } else {
            if terminal.finished() {
                break;
            }
            let ee = sim.ee_pose();
            let eb = &sim.world.bodies[sim.body_of[sim.ee_body].0];
            let c = to_na(eb.center_of_mass());
            let w = to_na(eb.angvel());
            let v = to_na(eb.linvel()) + w.cross(&(to_na(ee.translation) - c));
            let base = kin::to_iso(&sim.link_pose(0));
            let bq = base.rotation;
            terminal.setpoint(&TerminalState {
                t: tn,
                since_end: tn - t_plan_end,
                q: &q,
                qd: &qd,
                ee_position: [ee.translation.x, ee.translation.y, ee.translation.z],
                ee_quaternion: [ee.rotation.x, ee.rotation.y, ee.rotation.z, ee.rotation.w],
                ee_velocity: [v.x, v.y, v.z],
                ee_angular_velocity: [w.x, w.y, w.z],
                base_position: base.translation.vector.into(),
                base_quaternion: [bq.i, bq.j, bq.k, bq.w],
                dt,
                sim: &sim,
            })
        };
        let base_wrench = base_ctl.as_mut().map(|bc| {
            let b = &sim.world.bodies[sim.base];
            let pose = kin::to_iso(b.position());
            let (mass, inertia) = crate::momentum::composite_inertia(&sim);
            let comp = crate::base_control::Composite { mass, inertia };
            let (f, tq) = bc.step(&pose, &to_na(b.linvel()), &to_na(b.angvel()), &comp, dt);
            // The thrusters' impulse over the step, about the COM at its start
            // (where rapier's J(q)ᵀ applies it).
            mom.book(f, to_na(b.center_of_mass()), tq, dt);
            (kin::to_vec(&f), kin::to_vec(&tq))
        });
        // The step, taken again from its snapshot with the joints whose
        // torque would exceed the peak saturated (at most once per joint).
        let snapshot = snapshots.then(|| sim.snapshot());
        let mut force: Vec<Option<f64>> = vec![None; nq];
        let mut attempt = 0;
        let (q, qd) = loop {
            if attempt > 0 {
                match &snapshot {
                    Some(s) => sim.restore(s),
                    None => return Ok(None),
                }
            }
            for (_, b) in sim.world.bodies.iter_mut() {
                b.reset_forces(false);
                b.reset_torques(false);
            }
            servo.apply(&mut sim, &sp, &q, &qd, dt, &force)?;
            if let Some((f, tq)) = base_wrench {
                let b = &mut sim.world.bodies[sim.base];
                b.add_force(f, true);
                b.add_torque(tq, true);
            }
            for l in &sim.links {
                l.flex.prepare_step(&mut sim.world.multibody_joints)?;
            }
            sim.world.step();
            if step == 0 {
                // The free root's DoF layout is final after the first step.
                sim.reset_dof_parameters()?;
                if pre_steps > 0 {
                    sim.set_min_link_damping(Some(s.preroll_beta))?;
                }
            }
            let (q1, qd1) = sim.joint_state();
            let over = servo.over_limit(&sim, &q1, &qd1);
            if over.is_empty() || attempt == nq {
                break (q1, qd1);
            }
            for (i, sign) in over {
                force[i] = Some(sign);
            }
            attempt += 1;
        };
        if pre_steps > 0 && step + 1 == pre_steps {
            sim.set_min_link_damping(None)?;
        }
        servo.record(&sim, &q, &qd);
        let finite = q.iter().chain(qd.iter()).all(|v| v.is_finite())
            && sim.ee_pose().translation.is_finite();
        if !finite {
            ep.observe(ViolationKind::Numerical, "state", tn, f64::INFINITY, 0.0);
            break;
        }
        if preroll {
            if sim.free_base {
                // Momentum bookkeeping and base set point start after the pre-roll.
                if let Some(bc) = base_ctl.as_mut() {
                    bc.set_reference(&kin::to_iso(sim.world.bodies[sim.base].position()));
                }
                mom.reset();
            }
            continue;
        }
        simulated = tn - t0;
        // Link loads every step.
        for (li, l) in sim.links.iter().enumerate() {
            let loads = l.flex.loads(&sim.world.multibody_joints)?;
            let (m, x) = peak_bending(&loads);
            let mw = if tol.apply_safety_factor {
                l.allowed_moment
            } else {
                l.limits.wrinkling
            };
            let at = format!("{} x={:.3} m", l.name, x);
            let rw = m / mw;
            let rc = m / l.limits.collapse;
            ratio_now[li] = rw;
            ep.observe(ViolationKind::Wrinkling, &l.name, tn, rw, 1.0 - 1e-12);
            ep.observe(ViolationKind::Collapse, &l.name, tn, rc, 1.0 - 1e-12);
            keep_max(&mut margins.max_moment_ratio, rw, tn, &at);
            keep_max(&mut margins.max_collapse_ratio, rc, tn, &at);
            if m > link_peak[li].0 {
                link_peak[li] = (m, tn, x);
            }
        }
        // Joints every step.
        for j in &sim.joints {
            let i = j.q_index;
            let e = (sp.q[i] - q[i]).abs();
            keep_max(&mut margins.max_tracking_error, e, tn, &j.name);
            if let Some(tt) = tol.tracking {
                ep.observe(ViolationKind::Tracking, &j.name, tn, e, tt);
            }
            keep_max(
                &mut margins.max_torque_ratio,
                servo.torque[i].abs() / j.peak_torque,
                tn,
                &j.name,
            );
            sat_time[i] = if servo.is_saturated(i) {
                sat_time[i] + dt
            } else {
                0.0
            };
            ep.observe(
                ViolationKind::TorqueSaturation,
                &j.name,
                tn,
                sat_time[i],
                tol.saturation_time,
            );
        }
        // Mimic joints: how far each coupling is from m·q_ref + o.
        if !sim.mimics.is_empty() {
            let theta = CouplingServo::positions(&sim);
            for (m, th) in sim.mimics.iter().zip(theta) {
                let e = (CouplingServo::target(m, &sp).0 - th).abs();
                keep_max(&mut margins.max_tracking_error, e, tn, &m.name);
                if let Some(tt) = tol.tracking {
                    ep.observe(ViolationKind::Tracking, &m.name, tn, e, tt);
                }
            }
        }
        if !(step - pre_steps).is_multiple_of(every) && step + 1 != steps {
            continue;
        }
        // Recorded checks.
        let ee = sim.ee_pose();
        let ee_w = to_na(ee.translation);
        final_ee = [ee_w.x, ee_w.y, ee_w.z];
        if holds && tn >= t_plan_end - 1e-9 {
            hold_ee.push((tn - t_plan_end, final_ee));
        }
        let plan_ee = plan_ee_at(plan, tn);
        let ee_err = (ee_w - (sim.base_pose * Point3::from(plan_ee)).coords).norm();
        let ee_err = if ee_err.is_finite() {
            ee_err
        } else {
            f64::INFINITY
        };
        // After the plan's end a capture follows its own target (the grasp
        // check); a closed-loop capture also makes the approach's EE error a
        // margin, since the EE camera corrects it.
        let capturing = tn > t_plan_end + 1e-9 && is_capture;
        if !capturing {
            keep_max(&mut margins.max_ee_error, ee_err, tn, &sim.ee_frame);
            if !terminal.corrects_ee() {
                ep.observe(ViolationKind::EeError, &sim.ee_frame, tn, ee_err, ee_tol);
            }
        }
        // Rigid kinematics (defect origins) at the measured joint state, on the actual base pose.
        let base_now = kin::to_iso(sim.world.bodies[sim.base].position());
        let rigid = kin::link_poses(model, &sim.origins, &q, &base_now);
        let ee_rigid = (rigid[sim.ee_body] * sim.ee_placement).translation.vector;
        let flex_off = (ee_w - ee_rigid).norm();
        margins.final_ee_flex_offset = Some(Margin {
            value: flex_off,
            t: tn,
            at: sim.ee_frame.clone(),
        });
        // The same at the commanded joints, and the error to the plan's EE, at the end.
        let commanded = kin::link_poses(model, &sim.origins, &sp.q, &base_now);
        let ee_cmd = (commanded[sim.ee_body] * sim.ee_placement)
            .translation
            .vector;
        margins.final_ee_offset_from_commanded = Some(Margin {
            value: (ee_w - ee_cmd).norm(),
            t: tn,
            at: sim.ee_frame.clone(),
        });
        margins.final_ee_error = Some(Margin {
            value: ee_err,
            t: tn,
            at: sim.ee_frame.clone(),
        });
        let defl = sim.deflections();
        for (li, d) in defl.iter().enumerate() {
            defl_max[li] = defl_max[li].max(*d);
            keep_max(&mut margins.max_deflection, *d, tn, &sim.links[li].name);
        }
        let skip = if capturing {
            terminal.target_body()
        } else {
            None
        };
        let clearance = collisions.clearance(&sim, model, skip)?;
        if let Some(c) = &clearance {
            keep_min(&mut margins.min_clearance, c.distance, tn, &c.pair);
            ep.observe(
                ViolationKind::Collision,
                &c.pair,
                tn,
                -c.distance,
                -tol.clearance,
            );
        }
        let mut drift = 0.0;
        if sim.free_base {
            let bc = base_ctl.as_ref();
            if let Some((p0, r0, tol_p, tol_r)) =
                bc.map(|b| (b.p0, b.r0, b.position_tolerance, b.attitude_tolerance))
            {
                drift = (base_now.translation.vector - p0).norm();
                let ang = (base_now.rotation * r0.inverse()).angle();
                keep_max(&mut margins.max_base_drift, drift, tn, "base");
                keep_max(&mut margins.max_base_attitude_drift, ang, tn, "base");
                ep.observe(ViolationKind::BaseDrift, "base position", tn, drift, tol_p);
                ep.observe(ViolationKind::BaseDrift, "base attitude", tn, ang, tol_r);
            }
            if zero_g && step > 0 {
                let d = mom.check(&momentum(&sim, &[]));
                if d.meaningful {
                    keep_max(&mut margins.linear_momentum_drift, d.linear, tn, "linear");
                    keep_max(
                        &mut margins.angular_momentum_drift,
                        d.angular,
                        tn,
                        "angular",
                    );
                    ep.observe(
                        ViolationKind::MomentumDrift,
                        "linear",
                        tn,
                        d.linear,
                        tol.momentum_drift,
                    );
                    ep.observe(
                        ViolationKind::MomentumDrift,
                        "angular",
                        tn,
                        d.angular,
                        tol.momentum_drift,
                    );
                }
            }
        }
        let mut row = vec![tn];
        for (i, qi) in q.iter().enumerate().take(nq) {
            row.extend([sp.q[i], *qi, servo.torque[i]]);
        }
        for (li, d) in defl.iter().enumerate() {
            row.extend([ratio_now[li], *d]);
        }
        row.extend([
            ee_w.x,
            ee_w.y,
            ee_w.z,
            ee_err,
            flex_off,
            clearance.map_or(f64::NAN, |c| c.distance),
            drift,
            match terminal.target_position() {
                Some(p) if capturing => (ee_w - Vector3::from(p)).norm(),
                _ => f64::NAN,
            },
        ]);
        series.rows.push(row);
    }

    let links = sim
        .links
        .iter()
        .zip(&link_peak)
        .map(|(l, p)| LinkReport {
            link: l.name.clone(),
            pressure: l.pressure,
            wrinkling_moment: l.limits.wrinkling,
            collapse_moment: l.limits.collapse,
            allowed_moment: l.allowed_moment,
            length: l.length,
            virtual_joints: l.flex.stations.len(),
            max_moment: p.0,
            max_moment_t: p.1,
            max_moment_x: p.2,
        })
        .collect();
    let modal = modal_check(
        start_modes.as_deref(),
        end_modes.as_deref(),
        dt / s.substeps as f64,
        ringing_cutoff(&sim, &s),
    );
    let capture = terminal.report();
    if let Some(c) = &capture {
        if !c.grasped {
            // Not grasped is a failure even when the last position error is
            // inside its tolerance (the hold, the orientation or the speed
            // did not hold): the value is the error over its tolerance, at
            // least just above 1.
            let ratio = c.position_error / c.tolerance_position.max(1e-12);
            ep.observe(
                ViolationKind::Grasp,
                &sim.ee_frame,
                t0 + simulated,
                ratio.max(1.0 + 1e-9),
                1.0,
            );
        }
    }
    let violations = ep.into_violations();
    let report = Report {
        schema_version: REPORT_SCHEMA_VERSION,
        generator: format!("popup-verifier {}", env!("CARGO_PKG_VERSION")),
        plan: job.plan_path.display().to_string(),
        plan_file_sha256: None,
        settings_sha256: None,
        defect_files: Vec::new(),
        plan_name: plan.name.clone(),
        robot: model.name().to_string(),
        verdict: if violations.is_empty() {
            "pass"
        } else {
            "fail"
        }
        .to_string(),
        forced: job.forced,
        changed_inputs: job.changed_inputs.clone(),
        violations,
        margins,
        links,
        flex_model: sim.flex_model,
        free_base: sim.free_base,
        ee_frame: sim.ee_frame.clone(),
        terminal_controller: terminal.name().to_string(),
        ee_tolerance: ee_tol,
        ee_error_checked: !terminal.corrects_ee(),
        plan_end: t_plan_end,
        unchecked_bodies: collisions.skipped.clone(),
        simulated_time: simulated,
        wall_time: wall.elapsed().as_secs_f64(),
        settings: s,
        defects: job.defects.clone(),
        capture,
        modal,
        numerical: None,
        residual: if holds {
            Residual::from_hold(
                &hold_ee,
                residual_mode.map(|f| 1.0 / f),
                tol.residual,
                residual_mode,
            )
        } else {
            None
        },
    };
    Ok(Some(Outcome {
        report,
        series,
        final_ee,
    }))
}

/// The time step: `settings.dt`, reduced until every dynamic of the
/// simulated system that can ring is resolved:
///
/// - every mode of the model at the start and end poses (`flex::modal`,
///   drives included) below the cutoff f_c shifts by at most
///   `max_bending_frequency_error` under rapier's implicit springs
///   (−(2π f h)²/3, h = dt / substeps). Above f_c nothing rings: the links'
///   damping D = βK gives a link mode of frequency f the damping ratio
///   ζ = β·2πf/2, at least 0.5 above f = 0.5/(πβ) (the smallest β of any link
///   spring), and modes above the drives' bandwidth are held by their
///   critically damped loops. f_c = min(0.5/(πβ_min), drive bandwidth);
/// - the drives' own critically damped pole ω_s = 2π·bandwidth: ω_s·h ≤ 1.5
///   (backward Euler, L-stable; the step-doubling estimate of [`run`] checks
///   what the step does to the figures);
/// - the base controller's pole likewise (the thruster lag is integrated
///   exactly for a command held over the step, so it sets no bound).
///
/// A 1 µs probe step first lets rapier settle the DoF layout and mass
/// properties (and sets the servo springs); the modes at the start pose are
/// returned for the report.
fn choose_step(
    sim: &mut RobotSim,
    servo: &mut Servo,
    start: &Setpoint,
    end_modes: Option<&[Mode]>,
    s: &VerifySettings,
) -> Result<(f64, Option<Vec<Mode>>), VerifyError> {
    let modes = probe_modes(sim, servo, start)?;
    let mut dt = s.dt;
    let substeps = s.substeps as f64;
    if s.max_bending_frequency_error > 0.0 {
        if let Some(f) = highest_ringing(modes.as_deref(), end_modes, ringing_cutoff(sim, s)) {
            let h = step_for(f, s.max_bending_frequency_error);
            dt = dt.min(h * substeps);
        }
        let w_servo = Servo::pole(&s.control);
        let w_base = sim.bus.as_ref().map_or(0.0, |b| {
            let (mass, inertia) = crate::momentum::composite_inertia(sim);
            crate::base_control::fastest_pole(b, &crate::base_control::Composite { mass, inertia })
        });
        let w = w_servo.max(w_base);
        if w > 0.0 {
            dt = dt.min(MAX_POLE_STEP * substeps / w);
        }
        dt = dt.max(1e-4);
    }
    sim.world.integration_parameters.dt = dt;
    Ok((dt, modes))
}

/// Largest ω·h for the drives' and the base controller's critically damped
/// poles (backward Euler: stable at any step; the step-doubling estimate
/// checks the figures).
const MAX_POLE_STEP: f64 = 1.5;

/// Damping ratio from which a link mode counts as not ringing: with D = βK a
/// mode of frequency f has ζ = π β f (overshoot of a step below 16 % at 0.5).
const RINGING_DAMPING: f64 = 0.5;

/// The highest mode of the start- and end-pose models (rigid-body modes
/// skipped) at or below `cutoff`, Hz: the one the step must resolve.
fn highest_ringing(start: Option<&[Mode]>, end: Option<&[Mode]>, cutoff: f64) -> Option<f64> {
    [start, end]
        .into_iter()
        .flatten()
        .flat_map(|m| m.iter())
        .map(|m| m.frequency)
        .filter(|f| *f > RIGID_MODE_HZ && *f <= cutoff)
        .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |a| a.max(f))))
}

/// Hz, below which a mode counts as a rigid-body mode (the free base's).
const RIGID_MODE_HZ: f64 = 1e-3;

/// The lowest non-rigid mode, Hz (modes are sorted by frequency).
fn lowest_mode(modes: &[Mode]) -> Option<f64> {
    modes
        .iter()
        .map(|m| m.frequency)
        .find(|f| *f > RIGID_MODE_HZ)
}

/// The frequency above which no mode of the model rings, Hz:
/// min(ζ_r/(π β_min), drive bandwidth), β = c/k of every link spring DoF,
/// ζ_r = [`RINGING_DAMPING`].
fn ringing_cutoff(sim: &RobotSim, s: &VerifySettings) -> f64 {
    let beta = sim
        .links
        .iter()
        .flat_map(|l| l.flex.stations.iter())
        .flat_map(|st| st.elements.iter())
        .flat_map(|el| el.dofs.iter())
        .filter(|d| d.law.stiffness > 0.0)
        .map(|d| d.law.damping / d.law.stiffness)
        .fold(f64::INFINITY, f64::min);
    let link = if beta > 0.0 {
        RINGING_DAMPING / (std::f64::consts::PI * beta)
    } else {
        f64::INFINITY
    };
    link.min(s.control.bandwidth_hz)
}

/// One 1 µs step with the servo springs set, then the modes.
fn probe_modes(
    sim: &mut RobotSim,
    servo: &mut Servo,
    sp: &Setpoint,
) -> Result<Option<Vec<Mode>>, VerifyError> {
    let (q, qd) = sim.joint_state();
    servo.apply(sim, sp, &q, &qd, 0.0, &[])?;
    sim.world.integration_parameters.dt = 1e-6;
    sim.world.step();
    sim.reset_dof_parameters()?;
    Ok(sim.modes())
}

/// The modes of the same model built at the plan's last sample (the end pose).
fn end_pose_modes(job: &Job, s: &VerifySettings) -> Result<Option<Vec<Mode>>, VerifyError> {
    let Some(last) = job.plan.samples.last() else {
        return Ok(None);
    };
    let mut end = job.plan.clone();
    end.samples = vec![last.clone()];
    let mut sim = build_robot(&job.model, &end, job.scene.as_ref(), &job.defects, s)?;
    let mut servo = Servo::new(&sim, &s.control);
    let sp = Setpoint {
        q: last.q.clone(),
        qd: vec![0.0; last.q.len()],
    };
    probe_modes(&mut sim, &mut servo, &sp)
}

/// The report's modal check: first modes at the start and the end pose, and
/// the worse frequency error at step `h`.
fn modal_check(
    start: Option<&[Mode]>,
    end: Option<&[Mode]>,
    h: f64,
    cutoff: f64,
) -> Option<ModalCheck> {
    let resolved = highest_ringing(start, end, cutoff);
    let first = |m: Option<&[Mode]>| m.and_then(lowest_mode);
    let bend = |m: Option<&[Mode]>| {
        m.and_then(|m| first_bending(m, RIGID_MODE_HZ))
            .map(|x| x.frequency)
    };
    let (b0, b1) = (bend(start), bend(end));
    let worst = match (b0, b1) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    };
    start?;
    Some(ModalCheck {
        first_mode_hz: first(start),
        first_bending_hz: b0,
        first_bending_end_hz: b1,
        step: h,
        bending_frequency_error: worst.map(|f| implicit_frequency_error(f, h)),
        cutoff_hz: cutoff.is_finite().then_some(cutoff),
        resolved_hz: resolved,
        resolved_frequency_error: resolved.map(|f| implicit_frequency_error(f, h)),
    })
}

/// The plan's EE position (base frame) at `t`, linear between samples, held after the end.
fn plan_ee_at(plan: &PlanFile, t: f64) -> Vector3<f64> {
    let s = &plan.samples;
    let v = |i: usize| Vector3::from(s[i].ee.position);
    if t <= s[0].t {
        return v(0);
    }
    let n = s.len();
    if t >= s[n - 1].t {
        return v(n - 1);
    }
    let i = s.partition_point(|x| x.t <= t) - 1;
    let a = (t - s[i].t) / (s[i + 1].t - s[i].t);
    v(i) * (1.0 - a) + v(i + 1) * a
}

/// The plan reduced to its last sample (the handover pose at the plan's end),
/// at rest: a run of it starts there in static equilibrium (the pre-roll
/// settles the flexible links) and goes straight to the terminal controller.
/// [`Reference::at`] holds a one-sample plan; the EE reference is the plan's
/// final EE. Time stays on the plan's clock (the sample keeps its `t`).
pub fn handover_plan(plan: &PlanFile) -> PlanFile {
    let mut p = plan.clone();
    if let Some(mut last) = p.samples.pop() {
        last.qd.iter_mut().for_each(|v| *v = 0.0);
        last.qdd.iter_mut().for_each(|v| *v = 0.0);
        last.ee.speed = 0.0;
        last.ee.angular_speed = 0.0;
        last.ee.accel = 0.0;
        last.ee.angular_accel = 0.0;
        p.samples = vec![last];
    }
    p.name = format!("{}_handover", plan.name);
    // One sample: the compensation's per-sample record does not apply.
    p.compensation = None;
    p.duration = 0.0;
    p.thesis_law_duration = None;
    p.binding.clear();
    p
}

/// Runs jobs in parallel (rayon); results in job order.
pub fn run_all(jobs: Vec<Job>) -> Vec<Result<Outcome, VerifyError>> {
    jobs.into_par_iter().map(run).collect()
}

/// Loads the robot, URDF and scene a plan points to.
pub fn load_inputs(
    plan_path: &Path,
    plan: &PlanFile,
) -> Result<(Model, urdf_rs::Robot, Option<Scene>), VerifyError> {
    let urdf_path = PlanFile::resolve(plan_path, &plan.inputs.urdf);
    let robot_err = |message: String| VerifyError::Plan {
        plan: plan_path.display().to_string(),
        message,
    };
    let model = popup_model::robot::load_robot(&urdf_path).map_err(|e| robot_err(e.to_string()))?;
    let urdf = popup_model::robot::read_urdf(&urdf_path).map_err(|e| robot_err(e.to_string()))?;
    let scene = match &plan.inputs.scene {
        Some(h) => Some(
            Scene::load(PlanFile::resolve(plan_path, h)).map_err(|e| robot_err(e.to_string()))?,
        ),
        None => None,
    };
    Ok((model, urdf, scene))
}

#[cfg(test)]
mod tests {
    use super::*;
    use popup_model::planfile::{
        EeSample, HashedFile, PlanConditions, PlanInputs, PlanMargins, PlanSample,
        PLAN_SCHEMA_VERSION,
    };

    fn sample(t: f64, q: f64) -> PlanSample {
        PlanSample {
            t,
            q: vec![q; 2],
            qd: vec![0.1; 2],
            qdd: vec![0.2; 2],
            tau: vec![0.0; 2],
            sections: Vec::new(),
            ee: EeSample {
                position: [q, 0.0, 0.0],
                quaternion: [0.0, 0.0, 0.0, 1.0],
                speed: 0.3,
                angular_speed: 0.0,
                accel: 0.0,
                angular_accel: 0.0,
            },
        }
    }

    #[test]
    fn handover_plan_keeps_the_last_sample_at_rest() {
        let file = |p: &str| HashedFile {
            path: p.into(),
            sha256: "x".into(),
        };
        let plan = PlanFile {
            schema_version: PLAN_SCHEMA_VERSION,
            generator: "test".into(),
            name: "p".into(),
            inputs: PlanInputs {
                scene: None,
                urdf: file("r.urdf"),
                sidecar: Some(file("r.toml")),
                path: None,
            },
            robot: "r".into(),
            joint_names: vec!["a".into(), "b".into()],
            conditions: PlanConditions {
                gravity: [0.0; 3],
                base_xyz: [0.0; 3],
                base_rpy: [0.0; 3],
                payload: None,
                pressures: Vec::new(),
                formulation: "wielgosz".into(),
                safety_factor: 1.0,
            },
            sections: Vec::new(),
            limits: serde_json::Value::Null,
            settings: serde_json::Value::Null,
            status: "optimal".into(),
            duration: 2.0,
            thesis_law_duration: Some(3.0),
            binding: Vec::new(),
            margins: PlanMargins {
                max_moment_ratio: None,
                min_clearance: None,
                camera: None,
                flexible: None,
                max_base_force_ratio: None,
                max_base_torque_ratio: None,
            },
            rate: 1.0,
            ee_frame: None,
            compensation: None,
            deployment: None,
            samples: vec![sample(0.0, 0.0), sample(1.0, 0.5), sample(2.0, 1.0)],
        };
        let h = handover_plan(&plan);
        assert_eq!(h.samples.len(), 1);
        let s = &h.samples[0];
        assert_eq!((s.t, s.q.clone()), (2.0, vec![1.0; 2]));
        assert_eq!((s.qd.clone(), s.qdd.clone()), (vec![0.0; 2], vec![0.0; 2]));
        assert_eq!(s.ee.speed, 0.0);
        assert_eq!(h.name, "p_handover");
        assert_eq!(h.inputs, plan.inputs);
        // The replay reference holds it: start = end = the plan's end, at rest.
        let r = Reference::from_plan(&h);
        assert_eq!((r.start(), r.end()), (2.0, 2.0));
        let sp = r.at(5.0);
        assert_eq!((sp.q, sp.qd), (vec![1.0; 2], vec![0.0; 2]));
        assert_eq!(plan_ee_at(&h, 0.0), Vector3::new(1.0, 0.0, 0.0));
    }
}
