//! The deployment and withdrawal sequences of Sec. 2.1.2 (Fig. 2.3) for an N-link arm.
//!
//! Deployment, distal link first (thesis: link 2 with joint 3's motor and V2in, then link 1
//! with joint 2's motor and V1in). For each link k = N, …, 1:
//! 1. Vk_in opens;
//! 2. once p_k ≥ `motion_start_fraction` p_R the motor unrolls the link for
//!    `motion_duration`;
//! 3. once p_k ≥ `close_fraction` p_R, Vk_in closes;
//! 4. the next link starts when both the valve is closed and the motion has ended.
//!
//! Withdrawal, distal link first (thesis: V2out and roll link 2 with motor 3, then V1out and
//! motor 2). For each link k = N, …, 1:
//! 1. Vk_out opens;
//! 2. once p_k ≤ `roll_start_fraction` p_R the motor rolls the link for `motion_duration`;
//! 3. Vk_out closes at the later of p_k ≤ `vent_fraction` p_R and the end of the roll; the
//!    roll flattens the link, so the gas it still holds leaves with it (counted vented; the
//!    link is flat, m_k = 0, as a stowed link of [`crate::pneumatic::link`]).

use super::error::DeploymentError;
use super::rules::SequenceSettings;
use super::timeline::{Event, LinkPhase, MotionKind, Port, SequenceKind, Timeline, ValveCommand};
use crate::pneumatic::{advance, Advance, Line, LineState, Sampler, Until, Valves};

/// Builds the deployment of all links of `line` from `start` (e.g.
/// [`Line::initial_state`]). Errors: [`DeploymentError::TankShort`] naming the link the
/// tank cannot fill, [`DeploymentError::PhaseTimeout`], invalid settings.
pub fn deploy(
    line: &Line,
    start: &LineState,
    rules: &SequenceSettings,
) -> Result<Timeline, DeploymentError> {
    check(line, start, rules)?;
    let p_r = line.settings().regulator.pressure;
    let mut sampler = Sampler::new(rules.sample_interval);
    let mut events = Vec::new();
    let mut phases = Vec::new();
    let mut s = start.clone();
    for k in (0..line.links()).rev() {
        let s0 = s.clone();
        let t_open = s.time;
        let deadline = t_open + rules.max_phase_duration;
        let mut valves = Valves::closed(line.links());
        valves.inlet[k] = true;
        events.push(valve(t_open, k, Port::In, ValveCommand::Open));
        let p_motion = rules.motion_start_fraction * p_r;
        let p_close = rules.close_fraction * p_r;
        let fill = |s: &LineState, until: &[Until], sampler: &mut Sampler| {
            let out = advance(line, s, &valves, until, deadline - s.time, sampler);
            match out {
                Advance::Reached(s, i) => Ok((s, i)),
                Advance::Stalled(end) => Err(DeploymentError::TankShort {
                    link: k,
                    pressure_reached: line.link_pressure(&end, k),
                    pressure_needed: p_close,
                    gas_needed: line.link_mass_at(k, p_close) - s0.link_mass[k],
                    gas_available: line.usable_gas(&s0),
                    tank_pressure: line.tank_pressure(&end),
                }),
                Advance::TimedOut(end) => Err(DeploymentError::PhaseTimeout {
                    link: k,
                    kind: SequenceKind::Deployment,
                    pressure_reached: line.link_pressure(&end, k),
                    pressure_needed: p_close,
                    limit: rules.max_phase_duration,
                }),
            }
        };
        let (at_motion, _) = fill(&s, &[rising(k, p_motion)], &mut sampler)?;
        let motion_start = at_motion.time;
        let motion_end = motion_start + rules.motion_duration;
        let (first, which) = fill(
            &at_motion,
            &[rising(k, p_close), Until::Time(motion_end)],
            &mut sampler,
        )?;
        let at_close = if which == 0 {
            first
        } else {
            fill(&first, &[rising(k, p_close)], &mut sampler)?.0
        };
        let valve_close = at_close.time;
        events.push(valve(valve_close, k, Port::In, ValveCommand::Close));
        events.push(Event::Motion {
            start: motion_start,
            end: motion_end,
            link: k,
            kind: MotionKind::Unroll,
        });
        let pressure_end = line.link_pressure(&at_close, k);
        s = at_close;
        if motion_end > s.time {
            // valves closed, nothing flows: time passes to the end of the unroll
            s = match advance(
                line,
                &s,
                &Valves::closed(line.links()),
                &[Until::Time(motion_end)],
                f64::INFINITY,
                &mut sampler,
            ) {
                Advance::Reached(s, _) => s,
                other => other.state().clone(),
            };
        }
        phases.push(LinkPhase {
            link: k,
            kind: SequenceKind::Deployment,
            valve_open: t_open,
            motion_start,
            motion_end,
            valve_close,
            pressure_start: line.link_pressure(&s0, k),
            pressure_end,
            gas_drawn: s0.tank_mass - s.tank_mass,
            gas_vented: s.vented - s0.vented,
        });
    }
    Ok(finish(
        SequenceKind::Deployment,
        start,
        s,
        events,
        phases,
        sampler,
    ))
}

/// Builds the withdrawal of all links of `line` from `start` (e.g. the end of a
/// deployment). Errors: [`DeploymentError::VentStalled`],
/// [`DeploymentError::PhaseTimeout`], invalid settings.
pub fn withdraw(
    line: &Line,
    start: &LineState,
    rules: &SequenceSettings,
) -> Result<Timeline, DeploymentError> {
    check(line, start, rules)?;
    let p_r = line.settings().regulator.pressure;
    let mut sampler = Sampler::new(rules.sample_interval);
    let mut events = Vec::new();
    let mut phases = Vec::new();
    let mut s = start.clone();
    for k in (0..line.links()).rev() {
        let s0 = s.clone();
        let t_open = s.time;
        let deadline = t_open + rules.max_phase_duration;
        let mut valves = Valves::closed(line.links());
        valves.outlet[k] = true;
        events.push(valve(t_open, k, Port::Out, ValveCommand::Open));
        let p_roll = rules.roll_start_fraction * p_r;
        let p_vent = rules.vent_fraction * p_r;
        let vent = |s: &LineState, until: &[Until], sampler: &mut Sampler| match advance(
            line,
            s,
            &valves,
            until,
            deadline - s.time,
            sampler,
        ) {
            Advance::Reached(s, i) => Ok((s, i)),
            Advance::Stalled(end) => Err(DeploymentError::VentStalled {
                link: k,
                pressure_reached: line.link_pressure(&end, k),
                pressure_needed: p_vent,
            }),
            Advance::TimedOut(end) => Err(DeploymentError::PhaseTimeout {
                link: k,
                kind: SequenceKind::Withdrawal,
                pressure_reached: line.link_pressure(&end, k),
                pressure_needed: p_vent,
                limit: rules.max_phase_duration,
            }),
        };
        let (at_roll, _) = vent(&s, &[falling(k, p_roll)], &mut sampler)?;
        let motion_start = at_roll.time;
        let motion_end = motion_start + rules.motion_duration;
        let (first, which) = vent(
            &at_roll,
            &[falling(k, p_vent), Until::Time(motion_end)],
            &mut sampler,
        )?;
        let second = if which == 0 {
            [Until::Time(motion_end)]
        } else {
            [falling(k, p_vent)]
        };
        let (mut end, _) = vent(&first, &second, &mut sampler)?;
        // the roll flattens the link: what it still holds leaves through Vk_out
        end.vented += end.link_mass[k];
        end.link_mass[k] = 0.0;
        sampler.record(line, &end, true);
        let valve_close = end.time;
        events.push(Event::Motion {
            start: motion_start,
            end: motion_end,
            link: k,
            kind: MotionKind::Roll,
        });
        events.push(valve(valve_close, k, Port::Out, ValveCommand::Close));
        phases.push(LinkPhase {
            link: k,
            kind: SequenceKind::Withdrawal,
            valve_open: t_open,
            motion_start,
            motion_end,
            valve_close,
            pressure_start: line.link_pressure(&s0, k),
            pressure_end: line.link_pressure(&end, k),
            gas_drawn: s0.tank_mass - end.tank_mass,
            gas_vented: end.vented - s0.vented,
        });
        s = end;
    }
    Ok(finish(
        SequenceKind::Withdrawal,
        start,
        s,
        events,
        phases,
        sampler,
    ))
}

fn check(line: &Line, start: &LineState, rules: &SequenceSettings) -> Result<(), DeploymentError> {
    rules.validate()?;
    if start.link_mass.len() != line.links() {
        return Err(DeploymentError::StateMismatch {
            state_links: start.link_mass.len(),
            line_links: line.links(),
        });
    }
    Ok(())
}

fn rising(link: usize, pressure: f64) -> Until {
    Until::Rising { link, pressure }
}

fn falling(link: usize, pressure: f64) -> Until {
    Until::Falling { link, pressure }
}

fn valve(time: f64, link: usize, port: Port, command: ValveCommand) -> Event {
    Event::Valve {
        time,
        link,
        port,
        command,
    }
}

fn finish(
    kind: SequenceKind,
    start: &LineState,
    end: LineState,
    mut events: Vec<Event>,
    phases: Vec<LinkPhase>,
    sampler: Sampler,
) -> Timeline {
    events.sort_by(|a, b| a.time().total_cmp(&b.time()));
    Timeline {
        kind,
        events,
        phases,
        samples: sampler.into_samples(),
        gas_drawn: start.tank_mass - end.tank_mass,
        gas_vented: end.vented - start.vented,
        start: start.clone(),
        end,
    }
}
