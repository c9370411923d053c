//! A deployment or withdrawal as data: valve commands and motion phases in time, the link
//! pressures sampled, and the gas drawn and vented per link phase and in total.
//!
//! Link indices are 0-based: thesis link k is index k − 1 and its valves Vk_in, Vk_out.
//! A motion phase of link k is the unroll (deployment) or roll (withdrawal) of the link
//! around the shaft of its proximal joint, by that joint's motor (Fig. 2.3: link 2 on
//! joint 3, link 1 on joint 2); naming the joint is left to whoever holds the robot model.

use serde::{Deserialize, Serialize};

use crate::pneumatic::{LineState, Sample};

/// Deployment (inflate, unroll) or withdrawal (vent, roll).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SequenceKind {
    /// Figs. 2.3a → c.
    Deployment,
    /// Figs. 2.3c → e.
    Withdrawal,
}

/// Which valve of a link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Port {
    /// Vk_in: line → link.
    In,
    /// Vk_out: link → outside.
    Out,
}

/// A valve command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ValveCommand {
    /// Energise (the valves are normally closed).
    Open,
    /// De-energise.
    Close,
}

/// A motion of a link by its joint's motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// Unwind the link from its joint's shaft (deployment).
    Unroll,
    /// Wind the link around its joint's shaft (withdrawal).
    Roll,
}

/// One event of a timeline. Serialised with a `type` tag: `{"type": "valve", ...}`,
/// `{"type": "motion", ...}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Event {
    /// Valve `port` of link `link` commanded at `time` (s).
    Valve {
        /// s.
        time: f64,
        /// 0-based link.
        link: usize,
        /// In or out.
        port: Port,
        /// Open or close.
        command: ValveCommand,
    },
    /// Link `link` unrolled or rolled from `start` to `end` (s).
    Motion {
        /// s.
        start: f64,
        /// s.
        end: f64,
        /// 0-based link.
        link: usize,
        /// Unroll or roll.
        kind: MotionKind,
    },
}

impl Event {
    /// Time the event starts, s.
    pub fn time(&self) -> f64 {
        match self {
            Event::Valve { time, .. } => *time,
            Event::Motion { start, .. } => *start,
        }
    }
}

/// One link's step of a sequence: its valve open, its motion, its valve closed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkPhase {
    /// 0-based link.
    pub link: usize,
    /// Deployment (Vk_in, unroll) or withdrawal (Vk_out, roll).
    pub kind: SequenceKind,
    /// Valve opened, s.
    pub valve_open: f64,
    /// Motion started (the pressure reached the start fraction), s.
    pub motion_start: f64,
    /// Motion ended, s.
    pub motion_end: f64,
    /// Valve closed, s.
    pub valve_close: f64,
    /// Gauge pressure when the valve opened, Pa.
    pub pressure_start: f64,
    /// Gauge pressure when the valve closed, Pa (0 after a roll: the link is flat).
    pub pressure_end: f64,
    /// Gas drawn from the tank in this step, kg.
    pub gas_drawn: f64,
    /// Gas vented in this step, kg.
    pub gas_vented: f64,
}

impl LinkPhase {
    /// End of the step: the later of the valve closing and the motion ending, s.
    pub fn end(&self) -> f64 {
        self.valve_close.max(self.motion_end)
    }
}

/// A whole sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// Deployment or withdrawal.
    pub kind: SequenceKind,
    /// Valve and motion events, by start time.
    pub events: Vec<Event>,
    /// The link steps, in order.
    pub phases: Vec<LinkPhase>,
    /// Sampled line: p_k(t), tank, gas (events always sampled).
    pub samples: Vec<Sample>,
    /// State at the start.
    pub start: LineState,
    /// State at the end.
    pub end: LineState,
    /// Gas drawn from the tank over the sequence, kg.
    pub gas_drawn: f64,
    /// Gas vented over the sequence, kg.
    pub gas_vented: f64,
}

impl Timeline {
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.end.time - self.start.time
    }
}
