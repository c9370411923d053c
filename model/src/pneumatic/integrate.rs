//! Integration of the line ODE ([`Line::step`], fixed-step RK4) up to the first of a set
//! of events: a link pressure crossing a threshold, or a time. The crossing is located by
//! bisection on the last step (to ~1e-15 of the step), so event times do not depend on the
//! step grid.

use super::line::{Line, LineState, Valves};
use super::sample::Sampler;

/// When to stop integrating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// Link `link`'s gauge pressure ≥ `pressure` (Pa).
    Rising {
        /// 0-based link.
        link: usize,
        /// Gauge pressure, Pa.
        pressure: f64,
    },
    /// Link `link`'s gauge pressure ≤ `pressure` (Pa).
    Falling {
        /// 0-based link.
        link: usize,
        /// Gauge pressure, Pa.
        pressure: f64,
    },
    /// Time ≥ `time` (s).
    Time(f64),
}

/// How an [`advance`] ended. Each carries the state it ended at.
#[derive(Debug, Clone, PartialEq)]
pub enum Advance {
    /// The condition of index `.1` in the `until` list was met (the first one, at the
    /// returned state's time; the lowest index if several were met together).
    Reached(LineState, usize),
    /// The flow that would meet the condition has stopped: the threshold is out of reach
    /// (e.g. the regulator outlet is below it).
    Stalled(LineState),
    /// `max_duration` passed first.
    TimedOut(LineState),
}

impl Advance {
    /// The state it ended at.
    pub fn state(&self) -> &LineState {
        match self {
            Advance::Reached(s, _) | Advance::Stalled(s) | Advance::TimedOut(s) => s,
        }
    }
}

/// Relative flow below which a rising or falling link counts as stalled: 1e-9 of the
/// choked flow of its valve at p_R.
const STALL_RELATIVE_FLOW: f64 = 1e-9;

/// Integrates from `start` with `valves` held until one of `until` holds, the flow
/// driving a pressure condition stalls, or `max_duration` s pass; records samples in
/// `sampler` (the start and end forced).
pub fn advance(
    line: &Line,
    start: &LineState,
    valves: &Valves,
    until: &[Until],
    max_duration: f64,
    sampler: &mut Sampler,
) -> Advance {
    let met_one = |u: &Until, s: &LineState| match *u {
        Until::Rising { link, pressure } => line.link_pressure(s, link) >= pressure,
        Until::Falling { link, pressure } => line.link_pressure(s, link) <= pressure,
        Until::Time(t) => s.time >= t,
    };
    let which = |s: &LineState| until.iter().position(|u| met_one(u, s));
    sampler.record(line, start, true);
    if let Some(i) = which(start) {
        return Advance::Reached(start.clone(), i);
    }
    let dt = line.settings().step;
    let t_end = start.time + max_duration;
    let gas = line.gas();
    let p_ref = line.settings().regulator.absolute_set_point(gas);
    let stall_flow = |valve: &super::Valve| {
        STALL_RELATIVE_FLOW * valve.mass_flow(p_ref, 0.0, gas.temperature, gas.gas_constant)
    };
    let next_time = until
        .iter()
        .filter_map(|u| match *u {
            Until::Time(t) => Some(t),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    let mut s = start.clone();
    loop {
        let h = dt.min(t_end - s.time);
        if h <= 0.0 {
            sampler.record(line, &s, true);
            return Advance::TimedOut(s);
        }
        // land exactly on the next time event
        let (h, lands) = if next_time - s.time <= h {
            (next_time - s.time, true)
        } else {
            (h, false)
        };
        let mut next = line.step(&s, valves, h);
        if lands {
            next.time = next_time;
        }
        if let Some(i) = which(&next) {
            let pressure_met = until
                .iter()
                .any(|u| !matches!(u, Until::Time(_)) && met_one(u, &next));
            let end = if pressure_met {
                // bisection on the step length: some condition holds at hi, none at lo
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if which(&line.step(&s, valves, mid)).is_some() {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let mut end = line.step(&s, valves, hi);
                if lands && hi == h {
                    end.time = next_time;
                }
                end
            } else {
                next
            };
            let i = which(&end).unwrap_or(i);
            sampler.record(line, &end, true);
            return Advance::Reached(end, i);
        }
        let flows = line.flows(&next, valves);
        let stalled = until.iter().any(|u| match *u {
            Until::Rising { link, .. } => {
                flows.inlet[link] <= stall_flow(&line.settings().valve_in)
            }
            Until::Falling { link, .. } => {
                flows.outlet[link] <= stall_flow(&line.settings().valve_out)
            }
            Until::Time(_) => false,
        });
        s = next;
        if stalled {
            sampler.record(line, &s, true);
            return Advance::Stalled(s);
        }
        sampler.record(line, &s, false);
    }
}

/// Time (s, from `start`) for link `link` to reach the fraction `fraction` of p_R with
/// only its Vk_in open, or `None` if it stalls or takes longer than `max_duration`.
pub fn time_to_fill(
    line: &Line,
    start: &LineState,
    link: usize,
    fraction: f64,
    max_duration: f64,
) -> Option<f64> {
    let mut valves = Valves::closed(line.links());
    valves.inlet[link] = true;
    let pressure = fraction * line.settings().regulator.pressure;
    match advance(
        line,
        start,
        &valves,
        &[Until::Rising { link, pressure }],
        max_duration,
        &mut Sampler::new(f64::INFINITY),
    ) {
        Advance::Reached(s, _) => Some(s.time - start.time),
        _ => None,
    }
}

/// Time (s, from `start`) for link `link` to vent down to the fraction `fraction` of p_R
/// with only its Vk_out open, or `None` if it stalls or takes longer than `max_duration`.
pub fn time_to_vent(
    line: &Line,
    start: &LineState,
    link: usize,
    fraction: f64,
    max_duration: f64,
) -> Option<f64> {
    let mut valves = Valves::closed(line.links());
    valves.outlet[link] = true;
    let pressure = fraction * line.settings().regulator.pressure;
    match advance(
        line,
        start,
        &valves,
        &[Until::Falling { link, pressure }],
        max_duration,
        &mut Sampler::new(f64::INFINITY),
    ) {
        Advance::Reached(s, _) => Some(s.time - start.time),
        _ => None,
    }
}
