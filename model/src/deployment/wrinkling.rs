//! The wrinkling moment of each link while its pressure ramps (Sec. 2.3.1): M_w(p_k(t))
//! with the collapse settings of [`crate::beam::collapse`] (M_w = M_c / 2 of the chosen
//! formulation; no second formula here), and the conservative bound for a motion during a
//! time window.
//!
//! Every formulation's M_w is non-decreasing in the gauge pressure p ≥ 0 (membrane terms
//! ∝ p, shell terms constant or growing with √p), so the least M_w over a window is M_w of
//! the least pressure. A link's pressure is monotone between two samples of a timeline
//! (one valve configuration per sample interval: events are always sampled), so the least
//! pressure over [t₀, t₁] is at least the least sample of the sample intervals that meet
//! the window: that is the bound used, conservative whatever the sample spacing. For a
//! monotone ramp it is the value at the window's start for an inflation and at its end for
//! a deflation ([`ramp_wrinkling_moment`]).

use serde::{Deserialize, Serialize};

use super::timeline::{Event, MotionKind, Timeline};
use crate::beam::collapse::CollapseSettings;
use crate::beam::Tube;
use crate::pneumatic::Sample;

/// M_w(p_k) of every link at every sample of `timeline`, N·m: `[sample][link]`.
pub fn wrinkling_history(
    timeline: &Timeline,
    tubes: &[Tube],
    collapse: &CollapseSettings,
) -> Vec<Vec<f64>> {
    timeline
        .samples
        .iter()
        .map(|s| {
            tubes
                .iter()
                .zip(&s.link_pressure)
                .map(|(tube, &p)| collapse.wrinkling_moment(tube, p))
                .collect()
        })
        .collect()
}

/// M_w of a monotone pressure ramp from `p_start` to `p_end` over a window, N·m: the value
/// at the lower end, M_w(min(p_start, p_end)) (the start for an inflation, the end for a
/// deflation).
pub fn ramp_wrinkling_moment(
    collapse: &CollapseSettings,
    tube: &Tube,
    p_start: f64,
    p_end: f64,
) -> f64 {
    collapse.wrinkling_moment(tube, p_start.min(p_end))
}

/// Least gauge pressure of link `link` over [t0, t1] that `samples` can guarantee, Pa: the
/// least sample of the sample intervals meeting the window (module doc). Outside the
/// sampled span the first or last sample holds. Panics if `samples` is empty.
pub fn window_min_pressure(samples: &[Sample], link: usize, t0: f64, t1: f64) -> f64 {
    assert!(!samples.is_empty(), "no samples");
    let (t0, t1) = (t0.min(t1), t0.max(t1));
    // first sample index at or before t0, last at or after t1
    let lo = samples.iter().rposition(|s| s.time <= t0).unwrap_or(0);
    let hi = samples
        .iter()
        .position(|s| s.time >= t1)
        .unwrap_or(samples.len() - 1);
    samples[lo..=hi.max(lo)]
        .iter()
        .map(|s| s.link_pressure[link])
        .fold(f64::INFINITY, f64::min)
}

/// Least M_w of link `link` over [t0, t1] of `timeline`, N·m: M_w of
/// [`window_min_pressure`].
pub fn window_wrinkling_moment(
    timeline: &Timeline,
    tube: &Tube,
    collapse: &CollapseSettings,
    link: usize,
    t0: f64,
    t1: f64,
) -> f64 {
    collapse.wrinkling_moment(tube, window_min_pressure(&timeline.samples, link, t0, t1))
}

/// The wrinkling bound of one motion phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionBound {
    /// 0-based link that moves.
    pub link: usize,
    /// Unroll or roll.
    pub kind: MotionKind,
    /// s.
    pub start: f64,
    /// s.
    pub end: f64,
    /// Least gauge pressure of the link over the motion, Pa.
    pub pressure: f64,
    /// M_w at that pressure, N·m: the bending moment the motion may put on the link.
    pub wrinkling_moment: f64,
}

/// The bound of every motion of `timeline` on the link it moves (`tubes[link]`). During a
/// roll the link is being flattened on purpose; its bound tends to M_w(0) (0 for the
/// membrane formulations).
pub fn motion_bounds(
    timeline: &Timeline,
    tubes: &[Tube],
    collapse: &CollapseSettings,
) -> Vec<MotionBound> {
    timeline
        .events
        .iter()
        .filter_map(|e| match *e {
            Event::Motion {
                start,
                end,
                link,
                kind,
            } => {
                let pressure = window_min_pressure(&timeline.samples, link, start, end);
                Some(MotionBound {
                    link,
                    kind,
                    start,
                    end,
                    pressure,
                    wrinkling_moment: collapse.wrinkling_moment(&tubes[link], pressure),
                })
            }
            Event::Valve { .. } => None,
        })
        .collect()
}
