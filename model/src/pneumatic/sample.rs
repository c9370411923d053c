//! Sampled pressures and gas of the line over time, for timelines and plots.

use serde::{Deserialize, Serialize};

use super::line::{Line, LineState};

/// The line at one time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Absolute tank pressure, Pa.
    pub tank_pressure: f64,
    /// Absolute regulator outlet pressure, Pa.
    pub regulator_pressure: f64,
    /// Gauge pressure of each link (link 1 first), Pa.
    pub link_pressure: Vec<f64>,
    /// Gas drawn from the full tank so far, kg.
    pub gas_drawn: f64,
    /// Gas vented so far, kg.
    pub gas_vented: f64,
}

impl Sample {
    /// The sample of `line` at `s`.
    pub fn of(line: &Line, s: &LineState) -> Self {
        Self {
            time: s.time,
            tank_pressure: line.tank_pressure(s),
            regulator_pressure: line.regulator_pressure(s),
            link_pressure: (0..line.links())
                .map(|k| line.link_pressure(s, k))
                .collect(),
            gas_drawn: line.gas_drawn(s),
            gas_vented: s.vented,
        }
    }
}

/// Collects samples at least `interval` s apart, plus every forced one (events).
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    interval: f64,
    samples: Vec<Sample>,
}

impl Sampler {
    /// A sampler keeping one sample per `interval` s (0: every step).
    pub fn new(interval: f64) -> Self {
        Self {
            interval,
            samples: Vec::new(),
        }
    }

    /// Records `s` if `force` or it is `interval` after the last sample; a state at the
    /// time of the last sample replaces it.
    pub fn record(&mut self, line: &Line, s: &LineState, force: bool) {
        match self.samples.last() {
            Some(last) if s.time <= last.time => {
                let n = self.samples.len();
                self.samples[n - 1] = Sample::of(line, s);
            }
            Some(last) if !force && s.time < last.time + self.interval * (1.0 - 1e-9) => {}
            _ => self.samples.push(Sample::of(line, s)),
        }
    }

    /// The samples, in time order.
    pub fn into_samples(self) -> Vec<Sample> {
        self.samples
    }
}
