//! Plans robust to the defects: iterated plan–campaign rounds (issue 17).
//!
//! Round k plans the scene with its dynamic limits scaled by σ_k (the
//! flexible check on, as `popup plan`; σ_k of a round is the scale its
//! flexible check accepted, which may be below the one asked for), runs the campaign of the defects
//! spec on that plan, and stops when the pass rate's lower 95 % Wilson bound
//! reaches the target. Otherwise the next scale comes from the campaign:
//!
//! - failures that scale with the motion's accelerations (wrinkling,
//!   collapse, torque saturation): σ_{k+1} = σ_k · 0.95 / r_q, with r_q the
//!   target quantile of the samples' largest moment ratio (moment ∝ σ for a
//!   free-floating arm, whose loads are all inertial), clamped to
//!   [0.3, 0.9] σ_k;
//! - any other failure (EE error, capture, clearance, base drift):
//!   σ_{k+1} = 0.7 σ_k.
//!
//! A round that has slowed the motion (σ down by 0.7 or more from an
//! earlier round) without cutting that round's failures by a fifth is futile: the failures do not come from the
//! dynamics (a static offset such as a misalignment's EE error), and slowing
//! down further cannot remove them. Then the outcome says so, with the drawn
//! values that separate the failing samples from the passing ones.

use popup_model::planfile::{FlexibleMargin, PlanFile};
use popup_model::scene::Scene;
use popup_verifier::campaign::summary::{wilson_interval, SampleVerdict, Z95};
use popup_verifier::campaign::CampaignSummary;
use popup_verifier::report::ViolationKind;
use serde::Serialize;
use std::path::Path;

use crate::campaign::{check, prepare_with_plan, CampaignRequest};
use crate::plan::{plan_checked, PlanOptions};
use crate::{ApiError, Observer};

/// What a robust plan must reach.
#[derive(Debug, Clone)]
pub struct RobustRequest {
    /// The campaign of every round (samples, seed, spec, settings, start).
    pub campaign: CampaignRequest,
    /// Pass rate whose lower 95 % bound the robust plan must reach, (0, 1).
    pub target: f64,
    /// Plan–campaign rounds at most (the nominal one included).
    pub max_rounds: usize,
}

impl RobustRequest {
    /// Checks the target and that `samples` can reach it: with no failure
    /// the Wilson lower bound is n / (n + z²), so n ≥ z² t / (1 − t).
    pub fn validate(&self) -> Result<(), ApiError> {
        if !(self.target > 0.0 && self.target < 1.0) {
            return Err(ApiError::argument(
                "target",
                self.target,
                "a pass rate in (0, 1)",
            ));
        }
        let n = self.campaign.samples;
        let best = wilson_interval(n, n, Z95)[0];
        if best < self.target {
            let need = (Z95 * Z95 * self.target / (1.0 - self.target)).ceil();
            return Err(ApiError::argument(
                "samples",
                n,
                format!(
                    "at least {need} samples: with {n} the lower 95 % bound is at most {best:.4} even if every sample passes, below the target {}",
                    self.target
                ),
            ));
        }
        if self.max_rounds == 0 {
            return Err(ApiError::argument("max_rounds", 0, "at least 1 round"));
        }
        Ok(())
    }
}

/// One round: its plan and campaign.
#[derive(Debug, Clone, Serialize)]
pub struct RobustRound {
    /// Factor on the dynamic limits the round planned with.
    pub dynamic_scale: f64,
    /// The plan's duration, s.
    pub duration: f64,
    pub evaluated: usize,
    pub passed: usize,
    pub pass_rate: Option<f64>,
    pub pass_rate_ci95: [f64; 2],
    /// Failures by violation kind.
    pub failures_by_kind: Vec<(ViolationKind, usize)>,
    /// Largest moment ratio over the samples and its target quantile.
    pub max_moment_ratio: Option<f64>,
    pub moment_ratio_quantile: Option<f64>,
    /// Largest EE error over the samples, m.
    pub max_ee_error: Option<f64>,
    #[serde(skip)]
    pub plan: PlanFile,
    #[serde(skip)]
    pub summary: CampaignSummary,
}

/// How the rounds ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RobustStatus {
    /// The last round's lower bound reached the target.
    Reached,
    /// Slowing down did not reduce the failures (`why`: the evidence).
    Futile { why: String },
    /// The rounds ran out.
    RoundsExhausted,
    /// A round's campaign ran the reduced-order model and its validation
    /// against the full model failed (`why`: the figures): its pass rate does
    /// not stand for the full model's. Rerun with the full model.
    Unvalidated { why: String },
    /// The next, slower round has no feasible plan (`why`: the planner's
    /// reason: the dynamic scale also scales the allowed wrinkling moment,
    /// which a static load may not leave room for).
    Infeasible { dynamic_scale: f64, why: String },
}

/// The nominal round first, the robust (last) one at the end.
#[derive(Debug, Clone, Serialize)]
pub struct RobustOutcome {
    pub target: f64,
    pub status: RobustStatus,
    pub rounds: Vec<RobustRound>,
}

impl RobustOutcome {
    /// The nominal round (scale 1).
    pub fn nominal(&self) -> &RobustRound {
        &self.rounds[0]
    }

    /// The last round: the robust plan if the status is `Reached`.
    pub fn last(&self) -> &RobustRound {
        &self.rounds[self.rounds.len() - 1]
    }
}

fn dynamic_kind(k: ViolationKind) -> bool {
    matches!(
        k,
        ViolationKind::Wrinkling | ViolationKind::Collapse | ViolationKind::TorqueSaturation
    )
}

/// The `q`-quantile (nearest rank) of `values`.
fn quantile(mut values: Vec<f64>, q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len());
    Some(values[rank - 1])
}

fn round_of(scale: f64, plan: PlanFile, summary: CampaignSummary, target: f64) -> RobustRound {
    let ratios: Vec<f64> = summary
        .samples
        .iter()
        .filter_map(|s| s.margins.max_moment_ratio)
        .collect();
    let ee = summary
        .samples
        .iter()
        .filter_map(|s| s.margins.max_ee_error)
        .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))));
    RobustRound {
        dynamic_scale: scale,
        duration: plan.duration,
        evaluated: summary.evaluated,
        passed: summary.passed,
        pass_rate: summary.pass_rate,
        pass_rate_ci95: summary.pass_rate_ci95,
        failures_by_kind: summary
            .failures_by_kind
            .iter()
            .map(|(k, n)| (*k, *n))
            .collect(),
        max_moment_ratio: ratios
            .iter()
            .copied()
            .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x)))),
        moment_ratio_quantile: quantile(ratios, target),
        max_ee_error: ee,
        plan,
        summary,
    }
}

/// The drawn values that separate failing from passing samples: for each
/// drawn key, the range among the failures and among the passes.
pub fn separating_draws(summary: &CampaignSummary) -> String {
    let mut keys: Vec<&String> = summary
        .samples
        .iter()
        .flat_map(|s| s.drawn.keys())
        .collect();
    keys.sort();
    keys.dedup();
    let range = |fail: bool, key: &str| {
        summary
            .samples
            .iter()
            .filter(|s| (s.verdict != SampleVerdict::Pass) == fail)
            .filter_map(|s| s.drawn.get(key).copied())
            .fold(None, |a: Option<(f64, f64)>, x| {
                Some(a.map_or((x, x), |(lo, hi)| (lo.min(x), hi.max(x))))
            })
    };
    let mut parts = Vec::new();
    for k in keys {
        if let (Some((flo, fhi)), Some((plo, phi))) = (range(true, k), range(false, k)) {
            parts.push(format!(
                "{k}: failing {flo:.3}..{fhi:.3}, passing {plo:.3}..{phi:.3}"
            ));
        }
    }
    parts.join("; ")
}

/// The earlier round that shows slowing down cannot help, if any: planned
/// at least 1/0.7 times faster than this round (`scale`), which still has
/// more than four fifths of that round's failures. `earlier`: (scale,
/// failures) of each earlier round.
fn futile_against(earlier: &[(f64, usize)], scale: f64, fails: usize) -> Option<usize> {
    earlier
        .iter()
        .position(|&(s, f)| scale <= 0.7 * s + 1e-12 && fails > 0 && fails as f64 > 0.8 * f as f64)
}

/// Why slowing down cannot help, if so ([`futile_against`]), with the evidence.
fn futility(rounds: &[RobustRound], round: &RobustRound) -> Option<String> {
    let fails = |r: &RobustRound| r.evaluated - r.passed;
    let earlier: Vec<(f64, usize)> = rounds.iter().map(|r| (r.dynamic_scale, fails(r))).collect();
    let prev = &rounds[futile_against(&earlier, round.dynamic_scale, fails(round))?];
    Some(format!(
        "{} of {} samples still fail after slowing from dynamic scale {:.3} ({} failed, {:.1} s) to {:.3} ({:.1} s): the failures ({}) do not come from the motion's dynamics, and slowing down cannot remove them. Drawn values: {}",
        fails(round),
        round.evaluated,
        prev.dynamic_scale,
        fails(prev),
        prev.duration,
        round.dynamic_scale,
        round.duration,
        round
            .failures_by_kind
            .iter()
            .map(|(k, n)| format!("{k:?} {n}"))
            .collect::<Vec<_>>()
            .join(", "),
        separating_draws(&round.summary)
    ))
}

/// Why a round's reduced-order campaign does not stand for the full model, if so.
fn unvalidated(summary: &CampaignSummary) -> Option<String> {
    let v = summary.model_validation.as_ref()?;
    Some(format!(
        "the reduced-order model's validation failed on {} sample(s) ({}); rerun with --fidelity full",
        v.samples.len(),
        v.why_not()?
    ))
}

/// The dynamic scale a round's plan was made at: the one its flexible check
/// accepted (it slows a plan the flexible model refuses below the scale
/// asked for), else the one asked for. The next round scales this one: from
/// the one asked for, the check would slow the next round back to the same
/// plan and the rounds would not tighten.
fn accepted_scale(flexible: Option<&FlexibleMargin>, asked: f64) -> f64 {
    flexible.map_or(asked, |m| m.dynamic_scale)
}

fn next_scale(round: &RobustRound) -> f64 {
    let all_dynamic = round.failures_by_kind.iter().all(|(k, _)| dynamic_kind(*k));
    let f = match (all_dynamic, round.moment_ratio_quantile) {
        (true, Some(r)) if r > 0.0 => (0.95 / r).clamp(0.3, 0.9),
        _ => 0.7,
    };
    round.dynamic_scale * f
}

/// Plans `scene` robust to the defects of `req` (module docs); the plans
/// are meant for `plan_dir(round)`.
pub fn robust_plan(
    scene_path: &Path,
    scene: &Scene,
    req: &RobustRequest,
    plan_dir: &dyn Fn(usize) -> std::path::PathBuf,
    obs: &dyn Observer,
) -> Result<RobustOutcome, ApiError> {
    req.validate()?;
    let mut rounds: Vec<RobustRound> = Vec::new();
    let mut scale = 1.0;
    // The spec is read once: every round draws the same samples from it.
    let checked = check(scene_path, scene, &req.campaign)?;
    loop {
        let k = rounds.len();
        obs.stage(&format!(
            "robust round {}: plan at dynamic scale {scale:.3}",
            k + 1
        ));
        let dir = plan_dir(k);
        let planned = match plan_checked(
            scene_path,
            scene,
            &dir,
            PlanOptions {
                flex_check: true,
                dynamic_scale: scale,
            },
            obs,
        ) {
            Ok(p) => p,
            // The nominal plan's infeasibility is the caller's error; a
            // slower round's is this search's answer.
            Err(ApiError::Infeasible { reason, .. }) if k > 0 => {
                return Ok(RobustOutcome {
                    target: req.target,
                    status: RobustStatus::Infeasible {
                        dynamic_scale: scale,
                        why: reason,
                    },
                    rounds,
                })
            }
            Err(e) => return Err(e),
        };
        obs.stage(&format!(
            "robust round {}: campaign of {} samples",
            k + 1,
            req.campaign.samples
        ));
        let accepted = accepted_scale(planned.file.margins.flexible.as_ref(), scale);
        let campaign =
            prepare_with_plan(checked.clone(), scene, &req.campaign, &dir, planned.file)?;
        let summary = campaign.run(&req.campaign, &|_| {});
        let round = round_of(accepted, campaign.plan, summary, req.target);
        obs.note(&format!(
            "robust round {}: dynamic scale {:.3}, {:.2} s, {}/{} passed, 95 % interval [{:.3}, {:.3}]",
            k + 1,
            round.dynamic_scale,
            round.duration,
            round.passed,
            round.evaluated,
            round.pass_rate_ci95[0],
            round.pass_rate_ci95[1]
        ));
        let reached = round.pass_rate_ci95[0] >= req.target;
        let futile = futility(&rounds, &round);
        let next = next_scale(&round);
        let unvalidated = unvalidated(&round.summary);
        rounds.push(round);
        let status = if let Some(why) = unvalidated {
            Some(RobustStatus::Unvalidated { why })
        } else if reached {
            Some(RobustStatus::Reached)
        } else if let Some(why) = futile {
            Some(RobustStatus::Futile { why })
        } else if rounds.len() >= req.max_rounds {
            Some(RobustStatus::RoundsExhausted)
        } else {
            None
        };
        if let Some(status) = status {
            return Ok(RobustOutcome {
                target: req.target,
                status,
                rounds,
            });
        }
        scale = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A round whose reduced-order campaign failed its validation has no
    /// verdict; a validated one, or one on the full model, has.
    #[test]
    fn an_unvalidated_reduced_campaign_stops_the_rounds() {
        use popup_verifier::campaign::fidelity::{FullModelCheck, VALIDATION_TOLERANCE};
        use popup_verifier::campaign::summary::{CampaignHeader, SampleMargins, SampleRecord};
        let header = CampaignHeader {
            scene: "s".into(),
            scene_sha256: None,
            plan_name: "p".into(),
            plan_sha256: "00".into(),
            from: popup_verifier::campaign::CampaignStart::Start,
            capture_mode: popup_verifier::capture::CaptureMode::VisualServo,
            seed: 1,
            n_samples: 1,
            spec: Default::default(),
            settings: Default::default(),
            model: Default::default(),
        };
        let summary = |reduced: f64, full: Option<f64>| {
            let mut r = SampleRecord::error(0, 1, String::new());
            r.error = None;
            r.verdict = SampleVerdict::Pass;
            r.margins = SampleMargins {
                max_moment_ratio: Some(reduced),
                ..SampleMargins::default()
            };
            r.full_model = full.map(|f| FullModelCheck {
                verdict: SampleVerdict::Pass,
                figures: [("max_moment_ratio".to_string(), f)].into(),
                floors: [("max_moment_ratio".to_string(), 0.01)].into(),
            });
            CampaignSummary::build(header.clone(), None, vec![r])
        };
        let off = 0.5 * (1.0 + 2.0 * VALIDATION_TOLERANCE);
        let why = unvalidated(&summary(off, Some(0.5))).expect("2 % off: not validated");
        assert!(
            why.contains("max_moment_ratio 2.00 % (sample 0)") && why.contains("--fidelity full"),
            "{why}"
        );
        assert_eq!(unvalidated(&summary(0.5005, Some(0.5))), None);
        assert_eq!(unvalidated(&summary(0.5, None)), None);
    }

    /// Regression (debris_transport at 10 kPa): round 2 asked for 0.858 of
    /// the nominal's scale 1, the flexible check slowed it to 0.358, the
    /// nominal's own accepted scale, and the round repeated the nominal plan.
    #[test]
    fn the_next_round_scales_the_scale_the_flexible_check_accepted() {
        let flexible = FlexibleMargin {
            verdict: "pass".into(),
            max_moment_ratio: 0.843,
            at: "link1".into(),
            numerical_error: None,
            dynamic_scale: 0.359,
            rounds: 2,
            residual: None,
            shaper: None,
        };
        assert_eq!(accepted_scale(Some(&flexible), 1.0), 0.359);
        assert_eq!(accepted_scale(None, 0.7), 0.7);
    }

    #[test]
    fn quantile_is_the_nearest_rank() {
        let v = vec![0.5, 0.1, 0.9, 0.3];
        assert_eq!(quantile(v.clone(), 0.5), Some(0.3));
        assert_eq!(quantile(v.clone(), 0.99), Some(0.9));
        assert_eq!(quantile(v, 0.0), Some(0.1));
        assert_eq!(quantile(Vec::new(), 0.5), None);
    }

    #[test]
    fn futile_once_a_round_0_7_slower_keeps_four_fifths_of_the_failures() {
        let earlier = [(1.0, 10), (0.8, 9)];
        // 0.75 is not 0.7x slower than 1.0 (nor than 0.8).
        assert_eq!(futile_against(&earlier, 0.75, 9), None);
        // 0.7 of 1.0 with 9 of 10 failures left: futile against round 0.
        assert_eq!(futile_against(&earlier, 0.7, 9), Some(0));
        // 8 of 10 is not more than four fifths: the slowing helped.
        assert_eq!(futile_against(&earlier, 0.7, 8), None);
        // 0.56 = 0.7 x 0.8 with 8 failures: not > 0.8 x 10, but > 0.8 x 9.
        assert_eq!(futile_against(&earlier, 0.56, 8), Some(1));
        assert_eq!(futile_against(&earlier, 0.56, 7), None);
        // No failures left: never futile.
        assert_eq!(futile_against(&earlier, 0.1, 0), None);
    }

    #[test]
    fn too_few_samples_for_the_target_say_how_many() {
        let req = RobustRequest {
            campaign: CampaignRequest::new(50, 1),
            target: 0.95,
            max_rounds: 3,
        };
        // 50 passes of 50: lower bound 50/(50+3.84) = 0.929 < 0.95; need 73.
        let e = req.validate().unwrap_err().to_string();
        assert!(e.contains("at least 73 samples"), "{e}");
        let ok = RobustRequest {
            campaign: CampaignRequest::new(73, 1),
            ..req
        };
        assert!(ok.validate().is_ok());
    }
}
