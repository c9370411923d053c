//! The flexible check of `popup plan` (and `popup retime -o plan.json`): the planner's wrinkling bound is a
//! rigid-model bound, and the flexible arm exceeds it where the motion
//! excites its bending modes (a moment ramp of duration T overshoots by
//! |sin(ωT/2)|/(ωT/2); DESIGN.md, "When the arm is flexible"). So `popup plan`
//! verifies its own plan with `popup verify`'s defaults (the same replay, the
//! same capture, the same tolerances) and, while the flexible model rejects
//! it, plans again with its dynamic limits scaled down
//! ([`popup_planner::assemble::RobotLimits::scaled`]): by 0.9/r when the
//! flexible moment ratio r exceeds 1, by 0.6 for any other failure (EE
//! error, base drift, torque saturation all scale with the accelerations).
//! A plan is called feasible only when the verifier passes it.

use popup_model::planfile::{FlexibleMargin, PlanFile};
use popup_planner::assemble::{Shaper, ShaperKind};
use popup_verifier::capture::{terminal_for, CaptureMode};
use popup_verifier::defects::Defects;
use popup_verifier::error::VerifyError;
use popup_verifier::progress::ProgressSlot;
use popup_verifier::replay::{load_inputs, run, Job};
use popup_verifier::report::{Report, ViolationKind};
use popup_verifier::settings::VerifySettings;
use std::path::Path;

use crate::{ApiError, Observer};

/// Plan-and-verify rounds before `popup plan` gives up.
pub const MAX_ROUNDS: usize = 6;

/// `popup verify`'s default run of `file` (as if written at `plan_path`),
/// reporting its simulated time into `progress` if given.
pub fn verify_default(
    plan_path: &Path,
    file: &PlanFile,
    progress: Option<ProgressSlot>,
) -> Result<Report, VerifyError> {
    let (model, urdf, scene) = load_inputs(plan_path, file)?;
    let settings = VerifySettings::default();
    let terminal = terminal_for(
        file,
        &model,
        scene.as_ref(),
        &settings,
        CaptureMode::VisualServo,
    )?;
    let out = run(Job {
        plan_path: plan_path.to_path_buf(),
        plan: file.clone(),
        model,
        urdf: Some(urdf),
        scene,
        defects: Defects::default(),
        settings,
        changed_inputs: Vec::new(),
        forced: false,
        terminal,
        progress,
    })?;
    Ok(out.report)
}

/// What the flexible model said (for the plan file).
pub fn margin(report: &Report, dynamic_scale: f64, rounds: usize) -> FlexibleMargin {
    let m = report.margins.max_moment_ratio.as_ref();
    FlexibleMargin {
        verdict: report.verdict.clone(),
        max_moment_ratio: m.map_or(0.0, |m| m.value),
        at: m.map_or_else(String::new, |m| format!("{} (t = {:.2} s)", m.at, m.t)),
        numerical_error: report.numerical.as_ref().map(|n| n.max_moment_ratio_error),
        dynamic_scale,
        rounds,
        residual: report.residual.as_ref().map(|r| [r.amplitude, r.tolerance]),
        shaper: None,
    }
}

/// Why slowing down further cannot help, if so: both rounds failed on the
/// EE error alone, and the slower round's EE error is still at least
/// [`STATIC_EE_SHARE`] of the faster one's. An error that does not shrink
/// with the accelerations is a static offset (the links' deflection under
/// gravity or a payload, a model that does not match), not a dynamic one.
pub fn futile(previous: Option<&Report>, now: &Report) -> Option<String> {
    let ee_only = |r: &Report| {
        !r.violations.is_empty()
            && r.violations
                .iter()
                .all(|v| v.kind == ViolationKind::EeError)
    };
    let prev = previous?;
    if !(ee_only(prev) && ee_only(now)) {
        return None;
    }
    let a = prev.margins.max_ee_error.as_ref()?.value;
    let b = now.margins.max_ee_error.as_ref()?.value;
    let tracking = now
        .margins
        .max_tracking_error
        .as_ref()
        .map_or(String::new(), |t| {
            format!(
                "; the worst joint tracking error is {:.4} rad at {} (t = {:.2} s)",
                t.value, t.at, t.t
            )
        });
    (b >= STATIC_EE_SHARE * a).then(|| {
        format!(
            "the EE error stays at {:.1} mm ({:.1} mm in the faster round; tolerance {:.1} mm) although the motion is slower, so the motion's accelerations do not cause it and slowing down cannot remove it: it is a static offset (the links' deflection under gravity or a payload) or a joint loop that does not hold its set point (a weak loop sized on a small rotor_inertia, a torque limit){tracking} (to see where: run again with --no-flex-check, then popup verify on the result); check the robot's masses, stiffness and sidecar drive data",
            b * 1e3,
            a * 1e3,
            now.ee_tolerance * 1e3
        )
    })
}

/// Share of the previous round's EE error that a slower round must go
/// below for the error to count as dynamic ([`futile`]): a dynamic error
/// falls with the accelerations, by 0.6 or more per round.
pub const STATIC_EE_SHARE: f64 = 0.8;

/// The next dynamic scale after a failed round at `sigma`.
pub fn next_scale(sigma: f64, report: &Report) -> f64 {
    let r = report
        .margins
        .max_moment_ratio
        .as_ref()
        .map_or(0.0, |m| m.value);
    let f = if r > 1.0 { 0.9 / r } else { 0.6 };
    sigma * f.clamp(0.05, 0.8)
}

/// One round for the progress line and the error message: scale, duration,
/// flexible ratio and, on a failure, what failed.
pub fn round_line(scale: f64, duration: f64, m: &FlexibleMargin, report: &Report) -> String {
    let failed = if report.verdict == "pass" {
        String::new()
    } else {
        format!(" FAIL ({})", failures(report))
    };
    format!(
        "scale {scale:.3}: {duration:.1} s, flexible M/M_w {:.3}{failed}",
        m.max_moment_ratio
    )
}

/// The failures of a report, one short phrase each (the first few).
pub fn failures(report: &Report) -> String {
    let mut seen: Vec<String> = Vec::new();
    for v in &report.violations {
        let s = format!("{:?} at {}", v.kind, v.at);
        if !seen.contains(&s) {
            seen.push(s);
        }
    }
    let n = seen.len();
    seen.truncate(4);
    if n > 4 {
        seen.push(format!("{} more", n - 4));
    }
    seen.join(", ")
}

/// The next input shaper for a plan that passed but still rings after its end
/// (residual EE oscillation above its tolerance): ZV first, then ZVD on the same design
/// mode (the more robust shaper for the same ringing); `None` when within the
/// tolerance or already ZVD-shaped. The design mode is the ringing the verifier saw in
/// the hold (damped frequency and damping from its extrema), else the end pose's
/// lowest undamped mode; impulse times on the plan's sample grid (`rate_hz`).
/// The shaper and a line saying why.
pub fn next_shaper(
    report: &Report,
    current: Option<&Shaper>,
    rate_hz: f64,
) -> Option<(Shaper, String)> {
    let r = report
        .residual
        .as_ref()
        .filter(|r| r.amplitude > r.tolerance)?;
    let (f, z) = match (current, r.observed) {
        (Some(s), _) => (s.frequency, s.damping),
        (None, Some((fd, z))) => (fd / (1.0 - z * z).max(1e-6).sqrt(), z),
        (None, None) => (r.mode_hz?, 0.0),
    };
    let kind = match current.map(|s| s.kind) {
        None => ShaperKind::Zv,
        Some(ShaperKind::Zv) => ShaperKind::Zvd,
        Some(ShaperKind::Zvd) => return None,
    };
    let why = format!(
        "residual EE oscillation {:.1} mm > {:.1} mm at {f:.3} Hz, damping {z:.2}: shaping the motion ({kind:?})",
        r.amplitude * 1e3,
        r.tolerance * 1e3
    );
    Some((Shaper::new(kind, f, z, 1.0 / rate_hz), why))
}

/// The plan file's record of a shaper: (`zv` | `zvd`, design frequency Hz).
pub fn shaper_record(s: Option<&Shaper>) -> Option<(String, f64)> {
    s.map(|s| {
        (
            match s.kind {
                ShaperKind::Zv => "zv",
                ShaperKind::Zvd => "zvd",
            }
            .to_string(),
            s.frequency,
        )
    })
}

/// What a round of the flexible check decided.
#[derive(Debug)]
pub enum Decision {
    /// The flexible model passes the plan as it is.
    Accept,
    /// It passes, but the EE still rings after the plan: plan again with
    /// this shaper.
    Reshape(Shaper),
    /// It fails: plan again with the dynamic limits scaled to this.
    Rescale(f64),
}

/// The rounds of plan (or retime) and verify so far: one line each, the
/// verifications run and the last report.
#[derive(Debug, Default)]
pub struct Rounds {
    pub lines: Vec<String>,
    pub verifies: usize,
    previous: Option<Report>,
}

/// What the rounds are of, for the messages: the input the errors name,
/// what is planned ("plan", "trajectory") and the loop ("plan and verify").
pub struct Subject<'a> {
    pub input: &'a Path,
    pub noun: &'a str,
    pub rounds_of: &'a str,
}

impl Rounds {
    /// One round: `popup verify`'s default replay of `file` (as if written
    /// at `plan_path`), its margin into `file.margins.flexible`, its line,
    /// and what to do next; the plan planned at dynamic scale `sigma` with
    /// `shaper`, sampled at `rate_hz`. Infeasible where the rounds stop
    /// helping ([`futile`]) or after [`MAX_ROUNDS`].
    pub fn check(
        &mut self,
        plan_path: &Path,
        file: &mut PlanFile,
        (sigma, shaper, rate_hz): (f64, Option<&Shaper>, f64),
        obs: &dyn Observer,
        subject: &Subject,
    ) -> Result<Decision, ApiError> {
        let slot = obs.replay(&format!(
            "flexible check, round {}: popup verify's default replay",
            self.verifies + 1
        ));
        let report = verify_default(plan_path, file, slot).map_err(|e| {
            ApiError::verifier(
                format!("{}: verifying the plan", subject.input.display()),
                e,
            )
        })?;
        self.verifies += 1;
        let verifies = self.verifies;
        let mut m = margin(&report, sigma, verifies);
        m.shaper = shaper_record(shaper);
        self.lines
            .push(round_line(sigma, file.duration, &m, &report));
        obs.note(&format!(
            "flexible check round {verifies}: {} ({:.1} s wall)",
            self.lines[self.lines.len() - 1],
            report.wall_time
        ));
        file.margins.flexible = Some(m);
        if report.verdict == "pass" {
            // A quiet end: shape the motion while the EE still rings beyond the
            // residual tolerance after the plan (ZV, then ZVD).
            return Ok(match next_shaper(&report, shaper, rate_hz) {
                Some((next, why)) if verifies < MAX_ROUNDS => {
                    obs.note(&why);
                    Decision::Reshape(next)
                }
                _ => Decision::Accept,
            });
        }
        // Stopped where the rounds stop helping (saying why), or after the last.
        let stopped = futile(self.previous.as_ref(), &report)
            .map(|why| (", stopped", format!("{why}; rounds: ")));
        if stopped.is_some() || verifies >= MAX_ROUNDS {
            let (stopped, why) = stopped.unwrap_or_default();
            return Err(ApiError::Infeasible {
                input: subject.input.to_path_buf(),
                reason: format!(
                    "no {} that the flexible model accepts{stopped} after {verifies} rounds of {}: {why}{}",
                    subject.noun,
                    subject.rounds_of,
                    self.lines.join("; ")
                ),
            });
        }
        let next = next_scale(sigma, &report);
        self.previous = Some(report);
        Ok(Decision::Rescale(next))
    }
}
