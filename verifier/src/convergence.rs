//! The verdict's own numerics: step doubling (Richardson).
//!
//! Every replay runs twice, at the chosen step h and at 2h (in parallel).
//! rapier's implicit integration is first order (p = 1), so the error of the
//! figures at h is estimated as e ≈ |x_h − x_2h| / (2^p − 1) = |x_h − x_2h|
//! (DESIGN.md, "When the arm is flexible"). The figures checked are each
//! link's largest moment ratio (limit 1) and the largest EE error (limit: the
//! EE tolerance). A verdict is given only when every estimate is below
//! `convergence.tolerance` (1 %) of its limit; otherwise the replay is run
//! again at h/2 (the previous h run becomes the coarse one), up to
//! `convergence.max_refinements` times. A run still above the tolerance then
//! fails with a `numerical` violation that says so.

use serde::{Deserialize, Serialize};

use crate::report::Report;

/// The step-doubling estimate of a replay's numerical error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NumericalCheck {
    /// Step of the reported run and of its coarse twin, s.
    pub step: f64,
    pub coarse_step: f64,
    /// Estimated error of each link's largest moment ratio (report `links`
    /// order), and the largest of them (ratio units: the limit is 1).
    pub link_moment_ratio_error: Vec<f64>,
    pub max_moment_ratio_error: f64,
    /// Estimated error of the largest EE error vs the plan, m.
    pub ee_error_error: f64,
    /// The EE estimate as a fraction of the EE tolerance.
    pub ee_error_fraction: f64,
    /// Halvings of the step after the first pair.
    pub refinements: usize,
    /// Every estimate below the tolerance.
    pub converged: bool,
}

/// Compares the fine run (step h) with the coarse one (2h). `tolerance`: the
/// admissible error as a fraction of each figure's limit.
pub fn estimate(
    fine: &Report,
    coarse: &Report,
    step: f64,
    refinements: usize,
    tolerance: f64,
) -> NumericalCheck {
    let ratio = |r: &Report, i: usize| {
        let l = &r.links[i];
        let limit = if r.settings.tolerances.apply_safety_factor {
            l.allowed_moment
        } else {
            l.wrinkling_moment
        };
        l.max_moment / limit
    };
    let link_err: Vec<f64> = (0..fine.links.len().min(coarse.links.len()))
        .map(|i| (ratio(fine, i) - ratio(coarse, i)).abs())
        .collect();
    let max_link = link_err.iter().copied().fold(0.0, f64::max);
    let ee = |r: &Report| r.margins.max_ee_error.as_ref().map_or(0.0, |m| m.value);
    let ee_err = (ee(fine) - ee(coarse)).abs();
    let ee_frac = ee_err / fine.ee_tolerance.max(1e-12);
    let ok = |x: f64| x.is_finite() && x <= tolerance;
    NumericalCheck {
        step,
        coarse_step: 2.0 * step,
        converged: ok(max_link) && ok(ee_frac),
        link_moment_ratio_error: link_err,
        max_moment_ratio_error: max_link,
        ee_error_error: ee_err,
        ee_error_fraction: ee_frac,
        refinements,
    }
}
