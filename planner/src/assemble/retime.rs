//! Retime a joint path of a robot: constraints from the limits, the checked
//! time scaling, the samples of the plan file, which constraints bind where,
//! and — when wrinkling makes it infeasible — the pressure that would do.

use nalgebra::{UnitQuaternion, Vector3};
use popup_model::kinematics::{forward_kinematics, frame_pose_by_id};
use popup_model::planfile::{Binding, EeSample, Margin, PlanSample, PlanSection, SectionSample};
use popup_model::robot::{Data, FrameId, Model};
use serde::Serialize;

use super::error::AssembleError;
use super::limits::{constraints, section_limits, BaseReactionLimit, RobotLimits};
use crate::robot::RobotDynamics;
use crate::spline::CubicSpline;
use crate::timescale::constraints::base_reaction::about_point;
use crate::timescale::{
    emit_rows, minimum_feasible_parameter, time_scale, time_scale_checked, uniform_grid,
    CheckedScaling, Constraint, PathDynamics, Sample, SamplingSettings, SearchError,
    SearchSettings, Solver, Status, TimeScalingSettings,
};
use popup_model::dynamics::rnea;

/// What to retime, and how.
pub struct RetimeInput<'a> {
    /// The robot with its payloads attached.
    pub model: &'a Model,
    /// The EE frame of the EE limits and of the recorded EE pose.
    pub ee: FrameId,
    /// Gravity in the base frame, m/s².
    pub gravity: Vector3<f64>,
    pub limits: RobotLimits,
    /// Number of uniform grid intervals on s ∈ [0, 1].
    pub grid_intervals: usize,
    pub settings: TimeScalingSettings,
    pub sampling: SamplingSettings,
}

/// The pressure that makes an infeasible wrinkling problem feasible.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PressureAdvice {
    /// Factor on every link's pressure.
    pub scale: f64,
    /// Pa, per inflatable link (URDF link name, pressure needed).
    pub pressures: Vec<(String, f64)>,
    /// Duration at that pressure, s.
    pub duration: f64,
}

/// A retimed robot path.
pub struct Retimed {
    pub checked: CheckedScaling,
    pub sections: Vec<PlanSection>,
    pub samples: Vec<PlanSample>,
    pub binding: Vec<Binding>,
    /// Largest bending/allowed ratio over the samples.
    pub max_ratio: Option<Margin>,
    /// Largest ‖F‖ / allowed and ‖T‖ / allowed of the reaction on a station-kept bus
    /// over the samples (None for a fixed base).
    pub max_base_force_ratio: Option<Margin>,
    pub max_base_torque_ratio: Option<Margin>,
    pub pressure_advice: Option<PressureAdvice>,
    /// Why an infeasible wrinkling problem has no pressure advice (not
    /// feasible even at the search's highest pressure, or the search failed).
    pub pressure_note: Option<String>,
}

/// Relative slack under which a constraint row counts as binding.
pub const BINDING_TOLERANCE: f64 = 1e-3;

/// Retime `path` (a C² spline on s ∈ [0, 1]) under `input`.
pub fn retime(input: &RetimeInput, path: &CubicSpline) -> Result<Retimed, AssembleError> {
    let model = input.model;
    let dynamics = RobotDynamics::new(model, input.ee, input.gravity);
    let sections = section_limits(model, input.limits.wrinkling.as_ref())?;
    let cons = constraints(model, &input.limits, &sections);
    let grid = uniform_grid(0.0, 1.0, input.grid_intervals);
    let checked = time_scale_checked(
        path,
        Some(&dynamics),
        &cons,
        &grid,
        &input.settings,
        &input.sampling,
    )?;
    let samples = plan_samples(model, input.ee, &checked.trajectory.samples, &sections);
    let binding = if checked.outcome.is_optimal() {
        binding(path, &dynamics, &cons, &checked, model, &sections)?
    } else {
        Vec::new()
    };
    let max_ratio = max_ratio(&samples, &sections);
    let (max_base_force_ratio, max_base_torque_ratio) = match &input.limits.base {
        Some(b) => base_reaction_ratios(model, &input.gravity, b, &checked.trajectory.samples),
        None => (None, None),
    };
    let (pressure_advice, pressure_note) = match &checked.outcome.status {
        Status::Infeasible { .. } if input.limits.wrinkling.is_some() => {
            match pressure_advice(input, path, &dynamics, &grid)? {
                Ok(a) => (a, None),
                Err(note) => (None, Some(note)),
            }
        }
        _ => (None, None),
    };
    Ok(Retimed {
        checked,
        sections,
        samples,
        binding,
        max_ratio,
        max_base_force_ratio,
        max_base_torque_ratio,
        pressure_advice,
        pressure_note,
    })
}

impl Retimed {
    /// The same motion through `shaper` ([`super::shape`]): the samples convolved at
    /// `rate_hz`, their torques, section moments, EE figures and base reaction
    /// recomputed by RNEA and forward motion on the shaped state, the duration longer
    /// by the shaper's length. Bindings stay those of the time-optimal profile.
    pub fn shaped(&mut self, input: &RetimeInput, shaper: &super::shape::Shaper, rate_hz: f64) {
        let model = input.model;
        let shaped = shaper.shape(&self.checked.trajectory.samples, rate_hz);
        let shaped = with_loads(model, input.ee, &input.gravity, &self.sections, shaped);
        self.samples = plan_samples(model, input.ee, &shaped, &self.sections);
        self.max_ratio = max_ratio(&self.samples, &self.sections);
        if let Some(b) = &input.limits.base {
            (self.max_base_force_ratio, self.max_base_torque_ratio) =
                base_reaction_ratios(model, &input.gravity, b, &shaped);
        }
        let extra = shaper.length();
        self.checked.outcome.duration += extra;
        self.checked.trajectory.duration += extra;
        self.checked.trajectory.samples = shaped;
    }
}

/// Torques, section bending moments and ratios, EE speeds and accelerations of samples
/// whose (q, q̇, q̈) are given: RNEA under `gravity` and forward motion.
fn with_loads(
    model: &Model,
    ee: FrameId,
    gravity: &Vector3<f64>,
    sections: &[PlanSection],
    samples: Vec<Sample>,
) -> Vec<Sample> {
    use popup_model::kinematics::{forward_motion, frame_classical_acceleration, frame_velocity};
    let mut data = Data::new(model);
    samples
        .into_iter()
        .map(|mut s| {
            let v = |x: &[f64]| nalgebra::DVector::from_column_slice(x);
            let (q, qd, qdd) = (v(&s.q), v(&s.qd), v(&s.qdd));
            let loads = rnea(model, &mut data, &q, &qd, &qdd, gravity);
            s.tau = Some(loads.tau.as_slice().to_vec());
            s.bending = loads
                .sections
                .iter()
                .map(|w| w.bending_magnitude())
                .collect();
            s.ratio = s
                .bending
                .iter()
                .zip(sections)
                .map(|(b, sec)| b / sec.allowed_moment)
                .collect();
            forward_motion(model, &mut data, &q, &qd, &qdd);
            let vel = frame_velocity(model, &data, ee);
            let (alpha, acc) = frame_classical_acceleration(model, &data, ee);
            s.ee_angular_speed = Some(Vector3::new(vel[0], vel[1], vel[2]).norm());
            s.ee_speed = Some(Vector3::new(vel[3], vel[4], vel[5]).norm());
            s.ee_angular_accel = Some(alpha.norm());
            s.ee_accel = Some(acc.norm());
            s
        })
        .collect()
}

/// The trajectory samples as plan samples: EE pose by forward kinematics.
fn plan_samples(
    model: &Model,
    ee: FrameId,
    samples: &[Sample],
    sections: &[PlanSection],
) -> Vec<PlanSample> {
    let mut data = Data::new(model);
    samples
        .iter()
        .map(|s| {
            let q = nalgebra::DVector::from_column_slice(&s.q);
            forward_kinematics(model, &mut data, &q);
            let pose = frame_pose_by_id(model, &data, ee);
            let quat: UnitQuaternion<f64> = pose.rotation;
            let p = pose.translation.vector;
            PlanSample {
                t: s.t,
                q: s.q.clone(),
                qd: s.qd.clone(),
                qdd: s.qdd.clone(),
                tau: s.tau.clone().unwrap_or_default(),
                sections: (0..sections.len())
                    .map(|i| SectionSample {
                        moment: s.bending.get(i).copied().unwrap_or(0.0),
                        ratio: s.ratio.get(i).copied().unwrap_or(0.0),
                    })
                    .collect(),
                ee: EeSample {
                    position: [p.x, p.y, p.z],
                    quaternion: [quat.i, quat.j, quat.k, quat.w],
                    speed: s.ee_speed.unwrap_or(0.0),
                    angular_speed: s.ee_angular_speed.unwrap_or(0.0),
                    accel: s.ee_accel.unwrap_or(0.0),
                    angular_accel: s.ee_angular_accel.unwrap_or(0.0),
                },
            }
        })
        .collect()
}

fn max_ratio(samples: &[PlanSample], sections: &[PlanSection]) -> Option<Margin> {
    let mut best: Option<Margin> = None;
    for s in samples {
        for (i, sec) in s.sections.iter().enumerate() {
            if best.as_ref().is_none_or(|b| sec.ratio > b.value) {
                best = Some(Margin {
                    value: sec.ratio,
                    t: s.t,
                    at: sections[i].name.clone(),
                });
            }
        }
    }
    best
}

/// Largest ‖F‖ / F_allow and ‖T_c‖ / T_allow of the reaction on the bus over the samples,
/// from the root wrench of the RNEA at each sample's (q, q̇, q̈).
fn base_reaction_ratios(
    model: &Model,
    gravity: &Vector3<f64>,
    limit: &BaseReactionLimit,
    samples: &[Sample],
) -> (Option<Margin>, Option<Margin>) {
    let mut data = Data::new(model);
    let c = Vector3::from(limit.com);
    let (mut f_max, mut t_max): (Option<Margin>, Option<Margin>) = (None, None);
    for s in samples {
        let v = |x: &[f64]| nalgebra::DVector::from_column_slice(x);
        let w = rnea(model, &mut data, &v(&s.q), &v(&s.qd), &v(&s.qdd), gravity).root;
        let w = about_point(&w, &c);
        let f = Vector3::new(w[3], w[4], w[5]).norm() / limit.max_force;
        let t = Vector3::new(w[0], w[1], w[2]).norm() / limit.max_torque;
        for (best, r) in [(&mut f_max, f), (&mut t_max, t)] {
            if best.as_ref().is_none_or(|b| r > b.value) {
                *best = Some(Margin {
                    value: r,
                    t: s.t,
                    at: limit.bus.clone(),
                });
            }
        }
    }
    (f_max, t_max)
}

/// Name of row `item` of constraint `c`: the joint, section or EE quantity.
fn item_name(c: &dyn Constraint, item: u32, model: &Model, sections: &[PlanSection]) -> String {
    let i = item as usize;
    match c.name() {
        "wrinkling" => format!(
            "wrinkling {}",
            sections.get(i).map_or("?", |s| s.name.as_str())
        ),
        "ee_speed" | "ee_acceleration" => {
            format!("{} {}", c.name(), if i == 0 { "linear" } else { "angular" })
        }
        "pseudo_jerk" | "base_force" | "base_torque" => c.name().to_string(),
        name => format!(
            "{name} {}",
            model.joints().get(i).map_or("?", |j| j.name.as_str())
        ),
    }
}

/// Which constraints are active (slack < [`BINDING_TOLERANCE`] relative) at the grid
/// points of the solution, and where.
fn binding(
    path: &CubicSpline,
    dynamics: &dyn PathDynamics,
    cons: &[Box<dyn Constraint>],
    checked: &CheckedScaling,
    model: &Model,
    sections: &[PlanSection],
) -> Result<Vec<Binding>, AssembleError> {
    let out = &checked.outcome;
    let rows = emit_rows(path, Some(dynamics), cons, &out.grid)?;
    // Times of the grid points.
    let mut t = vec![0.0; out.grid.len()];
    for k in 1..out.grid.len() {
        let ds = out.grid[k] - out.grid[k - 1];
        let v = out.sd[k] + out.sd[k - 1];
        t[k] = t[k - 1] + if v > 0.0 { 2.0 * ds / v } else { 0.0 };
    }
    let mut found: Vec<Binding> = Vec::new();
    let mut note = |name: String, k: usize| match found.iter_mut().find(|b| b.constraint == name) {
        Some(b) => {
            b.points += 1;
            b.s_last = out.grid[k];
            b.t_last = t[k];
        }
        None => found.push(Binding {
            constraint: name,
            points: 1,
            s_first: out.grid[k],
            s_last: out.grid[k],
            t_first: t[k],
            t_last: t[k],
        }),
    };
    for (k, r) in rows.iter().enumerate() {
        let a = out.sdd[k.min(out.sdd.len() - 1)];
        let b = out.sd[k] * out.sd[k];
        if b <= 0.0 {
            continue; // rest at the ends: every speed row is trivially slack
        }
        for row in &r.linear {
            if row.violation(a, b) > -BINDING_TOLERANCE {
                note(
                    item_name(
                        cons[row.source as usize].as_ref(),
                        row.item,
                        model,
                        sections,
                    ),
                    k,
                );
            }
        }
        for cone in &r.cones {
            if cone.violation(a, b) > -BINDING_TOLERANCE {
                note(
                    item_name(
                        cons[cone.source as usize].as_ref(),
                        cone.item,
                        model,
                        sections,
                    ),
                    k,
                );
            }
        }
        if let Some((src, item)) = r.b_hi_source {
            if r.b_hi.is_finite() && (b - r.b_hi) / r.b_hi.abs().max(1e-12) > -BINDING_TOLERANCE {
                if let Some(c) = cons.get(src as usize) {
                    note(item_name(c.as_ref(), item, model, sections), k);
                }
            }
        }
    }
    Ok(found)
}

/// The highest factor on the pressures the advice searches.
pub const MAX_PRESSURE_FACTOR: f64 = 100.0;

/// Bisection on a common factor of every link's pressure (1 to
/// [`MAX_PRESSURE_FACTOR`]); `Err` says why there is no advice. Feasibility
/// does not depend on the solver, so the search runs the robust and fast
/// reachability solver; the duration reported is the convex optimum's when the
/// caller asked for it.
fn pressure_advice(
    input: &RetimeInput,
    path: &CubicSpline,
    dynamics: &dyn PathDynamics,
    grid: &[f64],
) -> Result<Result<Option<PressureAdvice>, String>, AssembleError> {
    let Some(w) = input.limits.wrinkling.as_ref() else {
        return Ok(Ok(None));
    };
    let scaled = |f: f64| {
        let mut limits = input.limits.clone();
        if let Some(w) = limits.wrinkling.as_mut() {
            w.pressures.iter_mut().for_each(|p| *p *= f);
        }
        limits
    };
    let ra = TimeScalingSettings {
        solver: Solver::Ra,
        ..input.settings.clone()
    };
    let upper = MAX_PRESSURE_FACTOR;
    let search = minimum_feasible_parameter(1.0, upper, &SearchSettings::default(), |f| {
        let limits = scaled(f);
        let sections = section_limits(input.model, limits.wrinkling.as_ref()).map_err(|e| {
            crate::timescale::TimeScalingError::InvalidConstraint {
                constraint: "wrinkling".into(),
                index: 0,
                reason: e.to_string(),
            }
        })?;
        let cons = constraints(input.model, &limits, &sections);
        time_scale(path, Some(dynamics), &cons, grid, &ra)
    });
    let found = match search {
        Ok(found) => found,
        Err(SearchError::InfeasibleAtUpper { .. }) => {
            return Ok(Err(format!(
                "raising the pressure does not make it feasible (not even at {upper}× the pressure: another constraint binds)"
            )))
        }
        Err(e) => return Ok(Err(format!("the search for a feasible pressure failed: {e}"))),
    };
    let pressures = input
        .model
        .inflatables()
        .iter()
        .zip(&w.pressures)
        .map(|(i, p)| (input.model.bodies()[i.body].name.clone(), p * found.minimum))
        .collect();
    Ok(Ok(Some(PressureAdvice {
        scale: found.minimum,
        pressures,
        duration: found.outcome.duration,
    })))
}
