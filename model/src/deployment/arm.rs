//! The deployment and withdrawal of a robot's inflatable links as a plan needs them: the
//! links mapped onto the line and onto the joints that roll them, both sequences, the
//! mission's gas budget, and the wrinkling check of each unroll and roll.
//!
//! **Links and joints.** The line's links are the model's inflatable links in body
//! (topological) order, proximal first; each is rolled by the motor of its parent joint:
//! the first actuated joint on the way from its body to the root (Fig. 2.3: link 2 on
//! joint 3, link 1 on joint 2). A mimic joint counts as its master's motor.
//!
//! **Wrinkling during a motion** (Sec. 2.3.1 with the pressure ramping). Model: the
//! unroll or roll of link k is a rest-to-rest quintic move of its joint j by
//! `unroll_angle` Δ over `motion_duration` T, evaluated in the deployed configuration q0
//! (the task's start) under the scene's gravity, with the other joints at rest. The peaks
//! of the quintic are |q̇| ≤ 15Δ/(8T) and |q̈| ≤ 10Δ/(√3 T²). At fixed q, with only joint j
//! moving, every section wrench is affine in (q̈_j, q̇_j²) (RNEA: M(q) q̈ + q̇_j² c(q) + g),
//! so its bending magnitude is convex in them and its largest value over the box
//! [−q̈max, q̈max] × [0, q̇max²], which holds every instant of the move, is at one of the
//! box's four corners: those four RNEA calls bound the move's demand at q0. It is compared
//! with M_w at the least pressure the timeline guarantees over the window
//! ([`window_min_pressure`], conservative) divided by the safety factor, for the moving
//! link during an unroll and for every link already inflated. A rolling link is being
//! flattened on purpose (its M_w tends to M_w(0)): recorded, not held to it.
//!
//! Limits: the geometry of a partly unrolled link (wound on its shaft) is not modelled:
//! the loads are those of the deployed arm at q0, where the lever arms are the longest of
//! the stowed-to-deployed motion only if q0 is the extended pose; the configuration does
//! not change during the move; a payload held from the start is held during the
//! deployment (conservative). The task's wrinkling check assumes `inflation.pressure`,
//! while the deployment leaves the links at `close_fraction` p_R (plus leaks during the
//! mission, topped up from `top_up_fraction` p_R).

use nalgebra::{DVector, Vector3};
use thiserror::Error;

use super::mission::{mission_budget, BudgetStatus, MissionSettings, Stage};
use super::rules::SequenceSettings;
use super::sequence::{deploy, withdraw};
use super::timeline::{Event, MotionKind, Port, SequenceKind, Timeline, ValveCommand};
use super::wrinkling::window_min_pressure;
use super::DeploymentError;
use crate::beam::collapse::CollapseSettings;
use crate::beam::gas::GasSupply;
use crate::beam::Tube;
use crate::dynamics::rnea;
use crate::planfile::deployment::{
    DeployedLink, MotionCheck, PlanDeployment, PlanEvent, PlanGas, PlanPhase, PlanSequence,
    PressureSample, WindowLink,
};
use crate::pneumatic::{Line, LineSettings};
use crate::robot::{Data, Model};

/// Peak |q̈| of the quintic rest-to-rest move s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ per Δ/T²: 10/√3.
pub const QUINTIC_PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;
/// Peak q̇ of that move per Δ/T: 15/8.
pub const QUINTIC_PEAK_VELOCITY: f64 = 1.875;

/// What the arm's deployment needs besides the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmDeploymentInput {
    /// The sequence rules.
    pub sequence: SequenceSettings,
    /// The line (p_R resolved).
    pub line: LineSettings,
    /// The tank and gas.
    pub gas: GasSupply,
    /// The mission.
    pub mission: MissionSettings,
    /// rad, the rolling joint's travel during one unroll or roll.
    pub unroll_angle: f64,
    /// M_w settings and the safety factor on M_w.
    pub collapse: CollapseSettings,
    /// -, ≥ 1.
    pub safety_factor: f64,
}

/// Why the arm cannot be deployed as asked.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ArmDeploymentError {
    /// The robot has no inflatable link.
    #[error("deployment: the robot has no inflatable link to deploy")]
    NoInflatables,
    /// No actuated joint above an inflatable link: nothing rolls it.
    #[error("deployment: inflatable link `{link}` has no actuated joint between it and the root: no motor rolls it")]
    NoJoint {
        /// URDF link.
        link: String,
    },
    /// A link's tube or the line is invalid.
    #[error("deployment: {source}")]
    Sequence {
        /// The library error.
        #[source]
        source: DeploymentError,
    },
    /// The tank cannot supply the mission.
    #[error(
        "deployment: the tank cannot supply {stage} of link `{link}` ({valve}, cycle {cycle} of {cycles}): \
         the link reached {pressure_reached:.0} Pa of the {pressure_needed:.0} Pa (gauge) at which its \
         inlet closes; that needed {gas_needed:.4e} kg of gas, the tank had {gas_available:.4e} kg usable at \
         p_R = {regulator_pressure:.0} Pa (the whole mission needs {mission_gas:.4e} kg). Feasible with \
         `deployment.gas.tank_volume` >= {tank_volume_needed:.4e} m^3 (now {tank_volume:.4e}) or \
         `deployment.gas.tank_pressure` >= {tank_pressure_needed:.4e} Pa (now {tank_pressure:.4e})"
    )]
    TankShort {
        /// `the deployment` or `a top-up`.
        stage: &'static str,
        /// URDF link.
        link: String,
        /// `V1in`.
        valve: String,
        /// 1-based cycle and the mission's cycles.
        cycle: usize,
        cycles: u32,
        /// Pa gauge.
        pressure_reached: f64,
        pressure_needed: f64,
        /// kg.
        gas_needed: f64,
        gas_available: f64,
        /// kg, Σ over the mission of the deployments' closed form and top-ups.
        mission_gas: f64,
        /// Pa gauge.
        regulator_pressure: f64,
        /// m³, the least tank volume found sufficient (at the tank pressure), and now.
        tank_volume_needed: f64,
        tank_volume: f64,
        /// Pa absolute, the least tank pressure found sufficient (at the volume), and now.
        tank_pressure_needed: f64,
        tank_pressure: f64,
    },
    /// A motion would wrinkle an inflated link.
    #[error(
        "deployment: the {kind} of link `{moving}` by `{joint}` (t = {start:.2} .. {end:.2} s after the \
         {sequence} starts) bends link `{link}` to {moment:.3} N·m, {ratio:.3} x the {allowed:.3} N·m it allows at \
         {pressure:.0} Pa (M_w / safety factor, the least pressure of the window): raise \
         `deployment.sequence.motion_start_fraction`, lengthen `deployment.sequence.motion_duration` or \
         shorten `deployment.unroll_angle`"
    )]
    Wrinkling {
        /// `deployment` or `withdrawal`.
        sequence: &'static str,
        /// `unroll` or `roll`.
        kind: &'static str,
        /// URDF link that moves, and its joint.
        moving: String,
        joint: String,
        /// URDF link that would wrinkle.
        link: String,
        /// s.
        start: f64,
        end: f64,
        /// N·m.
        moment: f64,
        allowed: f64,
        /// -.
        ratio: f64,
        /// Pa gauge.
        pressure: f64,
    },
}

/// The arm's deployment before the times are put on the plan's clock.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmDeployment {
    /// Line order (proximal first): URDF link, joint name, joint q index, tube.
    pub links: Vec<(String, String, usize, Tube)>,
    /// The line.
    pub line: Line,
    /// From the full tank, flat links.
    pub deployment: Timeline,
    /// From the deployment's end.
    pub withdrawal: Timeline,
    /// Σ_k (p_close + p_ambient) V_k / (R T), kg.
    pub closed_form_gas: f64,
    /// The mission budget (sufficient).
    pub budget: super::MissionBudget,
    /// The motion checks, times on the sequences' own clocks.
    pub motions: Vec<MotionCheck>,
}

/// The line's links of `model`, proximal first: (URDF link, joint, q index, tube).
// The Err is the final outcome of the deployment (built once, reported to the user).
#[allow(clippy::result_large_err)]
pub fn line_links(model: &Model) -> Result<Vec<(String, String, usize, Tube)>, ArmDeploymentError> {
    let mut infl: Vec<_> = model.inflatables().iter().collect();
    if infl.is_empty() {
        return Err(ArmDeploymentError::NoInflatables);
    }
    infl.sort_by_key(|i| i.body);
    let bodies = model.bodies();
    let names = model.joint_names();
    infl.iter()
        .map(|i| {
            let name = bodies[i.body].name.clone();
            let mut b = Some(i.body);
            let q = loop {
                match b {
                    None => return Err(ArmDeploymentError::NoJoint { link: name.clone() }),
                    Some(k) => match bodies[k].joint.q_index {
                        Some(q) => break q,
                        None => b = bodies[k].parent,
                    },
                }
            };
            let tube = i.tube().map_err(|e| ArmDeploymentError::Sequence {
                source: DeploymentError::Line(crate::pneumatic::PneumaticError::Supply(e)),
            })?;
            Ok((name, names[q].to_string(), q, tube))
        })
        .collect()
}

fn seq_err(source: DeploymentError) -> ArmDeploymentError {
    ArmDeploymentError::Sequence { source }
}

/// Deploys and withdraws the inflatable links of `model` (q0, gravity in the base frame),
/// budgets the mission and checks every motion (module doc).
// The Err is the final outcome of the deployment (built once, reported to the user).
#[allow(clippy::result_large_err)]
pub fn plan_arm_deployment(
    model: &Model,
    q0: &DVector<f64>,
    gravity: &Vector3<f64>,
    input: &ArmDeploymentInput,
) -> Result<ArmDeployment, ArmDeploymentError> {
    let links = line_links(model)?;
    let tubes: Vec<Tube> = links.iter().map(|l| l.3).collect();
    let line = Line::new(&input.gas, &input.line, &tubes).map_err(|e| seq_err(e.into()))?;
    let start = line.initial_state();
    let budget = mission_budget(&line, &start, &input.sequence, &input.mission).map_err(seq_err)?;
    if let BudgetStatus::Short {
        cycle,
        stage,
        link,
        gas_needed,
        gas_available,
        pressure_reached,
    } = budget.status
    {
        return Err(short(
            &line,
            input,
            &links,
            cycle,
            stage,
            link,
            gas_needed,
            gas_available,
            pressure_reached,
        ));
    }
    let deployment = deploy(&line, &start, &input.sequence).map_err(seq_err)?;
    let withdrawal = withdraw(&line, &deployment.end, &input.sequence).map_err(seq_err)?;
    let p_close = input.sequence.close_fraction * line.settings().regulator.pressure;
    let closed_form_gas = (0..line.links())
        .map(|k| line.link_mass_at(k, p_close))
        .sum();
    let mut motions = Vec::new();
    for t in [&deployment, &withdrawal] {
        for e in &t.events {
            if let Event::Motion {
                start,
                end,
                link,
                kind,
            } = *e
            {
                motions.push(check_motion(
                    model, q0, gravity, input, &links, &tubes, t, link, kind, start, end,
                )?);
            }
        }
    }
    Ok(ArmDeployment {
        links,
        line,
        deployment,
        withdrawal,
        closed_form_gas,
        budget,
        motions,
    })
}

#[allow(clippy::too_many_arguments)]
fn short(
    line: &Line,
    input: &ArmDeploymentInput,
    links: &[(String, String, usize, Tube)],
    cycle: usize,
    stage: Stage,
    link: usize,
    gas_needed: f64,
    gas_available: f64,
    pressure_reached: f64,
) -> ArmDeploymentError {
    let p_r = line.settings().regulator.pressure;
    let pressure_needed = match stage {
        Stage::Deployment => input.sequence.close_fraction * p_r,
        Stage::TopUp => input.mission.top_up_fraction * p_r,
    };
    let p_close = input.sequence.close_fraction * p_r;
    let one: f64 = (0..line.links())
        .map(|k| line.link_mass_at(k, p_close))
        .sum();
    let rt = input.gas.gas_constant * input.gas.temperature;
    let leak =
        input.mission.leak_rate * input.mission.work_duration * line.volumes().iter().sum::<f64>()
            / rt;
    let mission_gas = f64::from(input.mission.deployments) * (one + leak);
    let sufficient = |gas: &GasSupply| -> bool {
        let Ok(l) = Line::new(
            gas,
            &input.line,
            &links.iter().map(|l| l.3).collect::<Vec<_>>(),
        ) else {
            return false;
        };
        matches!(
            mission_budget(&l, &l.initial_state(), &input.sequence, &input.mission),
            Ok(super::MissionBudget {
                status: BudgetStatus::Sufficient { .. },
                ..
            })
        )
    };
    let tank_volume_needed = least(input.gas.tank_volume, |v| {
        sufficient(&GasSupply {
            tank_volume: v,
            ..input.gas
        })
    });
    let tank_pressure_needed = least(input.gas.tank_pressure, |p| {
        sufficient(&GasSupply {
            tank_pressure: p,
            ..input.gas
        })
    });
    ArmDeploymentError::TankShort {
        stage: match stage {
            Stage::Deployment => "the deployment",
            Stage::TopUp => "a top-up",
        },
        link: links[link].0.clone(),
        valve: format!("V{}in", link + 1),
        cycle: cycle + 1,
        cycles: input.mission.deployments,
        pressure_reached,
        pressure_needed,
        gas_needed,
        gas_available,
        mission_gas,
        regulator_pressure: p_r,
        tank_volume_needed,
        tank_volume: input.gas.tank_volume,
        tank_pressure_needed,
        tank_pressure: input.gas.tank_pressure,
    }
}

/// The least x ≥ `x0` with `ok(x)` (monotone), to 0.1 % above, by doubling then bisection;
/// infinity if 2⁴⁰ x0 is not enough.
fn least(x0: f64, ok: impl Fn(f64) -> bool) -> f64 {
    let (mut lo, mut hi) = (x0, 2.0 * x0);
    let mut n = 0;
    while !ok(hi) {
        lo = hi;
        hi *= 2.0;
        n += 1;
        if n > 40 {
            return f64::INFINITY;
        }
    }
    while hi - lo > 1e-3 * lo {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

#[allow(clippy::too_many_arguments)]
// The Err is the final outcome of the deployment (built once, reported to the user).
#[allow(clippy::result_large_err)]
fn check_motion(
    model: &Model,
    q0: &DVector<f64>,
    gravity: &Vector3<f64>,
    input: &ArmDeploymentInput,
    links: &[(String, String, usize, Tube)],
    tubes: &[Tube],
    timeline: &Timeline,
    moving: usize,
    kind: MotionKind,
    start: f64,
    end: f64,
) -> Result<MotionCheck, ArmDeploymentError> {
    let (travel, duration) = (input.unroll_angle, input.sequence.motion_duration);
    // motion_duration > 0 (the scene requires it with a [deployment])
    let v = QUINTIC_PEAK_VELOCITY * travel / duration;
    let a = QUINTIC_PEAK_ACCELERATION * travel / (duration * duration);
    let j = links[moving].2;
    // the inflated links: the moving one and those already deployed (distal) during a
    // deployment; those not yet withdrawn (proximal) and the rolling one during a withdrawal
    let inflated: Vec<usize> = match timeline.kind {
        SequenceKind::Deployment => (moving..links.len()).collect(),
        SequenceKind::Withdrawal => (0..=moving).collect(),
    };
    let demand = corner_moments(model, q0, gravity, j, v, a);
    let infl = model.inflatables();
    let mut out = Vec::new();
    let mut max_ratio: f64 = 0.0;
    for &k in &inflated {
        let pressure = window_min_pressure(&timeline.samples, k, start, end);
        let allowed = input.collapse.wrinkling_moment(&tubes[k], pressure) / input.safety_factor;
        let body = model.body_index(&links[k].0);
        let i = infl.iter().position(|x| Some(x.body) == body);
        let moment = model
            .sections()
            .iter()
            .enumerate()
            .filter(|(_, s)| Some(s.inflatable) == i)
            .map(|(s, _)| demand[s])
            .fold(0.0, f64::max);
        let ratio = if moment == 0.0 {
            0.0
        } else if allowed > 0.0 {
            moment / allowed
        } else {
            f64::INFINITY
        };
        let checked = !(k == moving && kind == MotionKind::Roll);
        if checked {
            max_ratio = max_ratio.max(ratio);
            if ratio > 1.0 {
                return Err(ArmDeploymentError::Wrinkling {
                    sequence: sequence_name(timeline.kind),
                    kind: motion_name(kind),
                    moving: links[moving].0.clone(),
                    joint: links[moving].1.clone(),
                    link: links[k].0.clone(),
                    start: start - timeline.start.time,
                    end: end - timeline.start.time,
                    moment,
                    allowed,
                    ratio,
                    pressure,
                });
            }
        }
        out.push(WindowLink {
            link: links[k].0.clone(),
            pressure,
            allowed_moment: allowed,
            moment,
            ratio: ratio.is_finite().then_some(ratio),
            checked,
        });
    }
    Ok(MotionCheck {
        sequence: sequence_name(timeline.kind).into(),
        kind: motion_name(kind).into(),
        link: links[moving].0.clone(),
        joint: links[moving].1.clone(),
        start,
        end,
        travel,
        peak_velocity: v,
        peak_acceleration: a,
        links: out,
        max_ratio,
    })
}

/// Largest section bending magnitude over the four corners (±a, 0), (±a, v) of joint `j`'s
/// move at q0, per section, N·m.
fn corner_moments(
    model: &Model,
    q0: &DVector<f64>,
    gravity: &Vector3<f64>,
    j: usize,
    v: f64,
    a: f64,
) -> Vec<f64> {
    let n = model.nq();
    let mut data = Data::new(model);
    let mut worst = vec![0.0f64; model.sections().len()];
    for (qd_j, qdd_j) in [(0.0, a), (0.0, -a), (v, a), (v, -a)] {
        let mut qd = DVector::zeros(n);
        let mut qdd = DVector::zeros(n);
        qd[j] = qd_j;
        qdd[j] = qdd_j;
        let loads = rnea(model, &mut data, q0, &qd, &qdd, gravity);
        for (w, s) in worst.iter_mut().zip(&loads.sections) {
            let m = s.bending_magnitude();
            *w = if m.is_nan() { f64::INFINITY } else { w.max(m) };
        }
    }
    worst
}

fn sequence_name(k: SequenceKind) -> &'static str {
    match k {
        SequenceKind::Deployment => "deployment",
        SequenceKind::Withdrawal => "withdrawal",
    }
}

fn motion_name(k: MotionKind) -> &'static str {
    match k {
        MotionKind::Unroll => "unroll",
        MotionKind::Roll => "roll",
    }
}

impl ArmDeployment {
    /// The plan-file record for a task of `duration` s: the deployment shifted to end at
    /// t = 0, the withdrawal to start at t = `duration` ([`crate::planfile::deployment`]).
    pub fn record(&self, duration: f64) -> PlanDeployment {
        let dep_shift = -self.deployment.end.time;
        let wd_shift = duration - self.withdrawal.start.time;
        let name = |k: usize| self.links[k].0.clone();
        let sequence = |t: &Timeline, shift: f64| PlanSequence {
            start: t.start.time + shift,
            end: t.end.time + shift,
            events: t
                .events
                .iter()
                .map(|e| match *e {
                    Event::Valve {
                        time,
                        link,
                        port,
                        command,
                    } => PlanEvent {
                        t: time + shift,
                        action: match command {
                            ValveCommand::Open => "open",
                            ValveCommand::Close => "close",
                        }
                        .into(),
                        valve: Some(format!(
                            "V{}{}",
                            link + 1,
                            match port {
                                Port::In => "in",
                                Port::Out => "out",
                            }
                        )),
                        link: name(link),
                        joint: None,
                        end: None,
                    },
                    Event::Motion {
                        start,
                        end,
                        link,
                        kind,
                    } => PlanEvent {
                        t: start + shift,
                        action: motion_name(kind).into(),
                        valve: None,
                        link: name(link),
                        joint: Some(self.links[link].1.clone()),
                        end: Some(end + shift),
                    },
                })
                .collect(),
            phases: t
                .phases
                .iter()
                .map(|p| PlanPhase {
                    link: name(p.link),
                    joint: self.links[p.link].1.clone(),
                    valve_open: p.valve_open + shift,
                    motion_start: p.motion_start + shift,
                    motion_end: p.motion_end + shift,
                    valve_close: p.valve_close + shift,
                    pressure_start: p.pressure_start,
                    pressure_end: p.pressure_end,
                    gas_drawn: p.gas_drawn,
                    gas_vented: p.gas_vented,
                })
                .collect(),
            samples: t
                .samples
                .iter()
                .map(|s| PressureSample {
                    t: s.time + shift,
                    tank_pressure: s.tank_pressure,
                    link_pressure: s.link_pressure.clone(),
                    gas_drawn: s.gas_drawn,
                })
                .collect(),
            gas_drawn: t.gas_drawn,
            gas_vented: t.gas_vented,
        };
        let margin = match self.budget.status {
            BudgetStatus::Sufficient { margin } => margin,
            BudgetStatus::Short { .. } => 0.0,
        };
        PlanDeployment {
            regulator_pressure: self.line.settings().regulator.pressure,
            links: self
                .links
                .iter()
                .enumerate()
                .map(|(k, l)| DeployedLink {
                    index: k,
                    link: l.0.clone(),
                    joint: l.1.clone(),
                    valve_in: format!("V{}in", k + 1),
                    valve_out: format!("V{}out", k + 1),
                    volume: self.line.volumes()[k],
                })
                .collect(),
            deployment: sequence(&self.deployment, dep_shift),
            withdrawal: sequence(&self.withdrawal, wd_shift),
            gas: PlanGas {
                usable: self.budget.usable_gas_start,
                deployment: self.deployment.gas_drawn,
                closed_form: self.closed_form_gas,
                deployments: self.budget.cycles.len() as u32,
                mission_drawn: self.budget.gas_drawn,
                mission_leaked: self.budget.gas_leaked,
                mission_vented: self.budget.gas_vented,
                margin,
            },
            motions: self
                .motions
                .iter()
                .map(|m| {
                    let shift = if m.sequence == "deployment" {
                        dep_shift
                    } else {
                        wd_shift
                    };
                    MotionCheck {
                        start: m.start + shift,
                        end: m.end + shift,
                        ..m.clone()
                    }
                })
                .collect(),
        }
    }
}
