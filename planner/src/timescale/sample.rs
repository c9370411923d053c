//! Trajectory at a fixed rate from a time scaling (grid, ṡ).
//!
//! Between grid points s̈ = a_k is constant, so with τ = t − t_k:
//! ṡ = ṡ_k + a_k τ, s = s_k + ṡ_k τ + a_k τ²/2, and
//! t_{k+1} − t_k = 2Δs_k/(ṡ_k + ṡ_{k+1}).
use serde::{Deserialize, Serialize};

use super::constraint::Constraint;
use super::constraints::BENDING_COMPONENTS;
use super::dynamics::PathDynamics;
use super::emit::validate_constraints;
use super::error::TimeScalingError;
use super::outcome::TimeScalingOutcome;
use super::path::{JointPath, Needs, PathPoint};
use super::settings::{SamplingSettings, MAX_SAMPLES};

/// One sample of a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    pub s: f64,
    pub sd: f64,
    pub sdd: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// Joint torques (with dynamics).
    pub tau: Option<Vec<f64>>,
    /// Bending moment ‖P·w‖ at each section (with dynamics), N·m.
    pub bending: Vec<f64>,
    /// bending / allowed moment (when a constraint gives section limits).
    pub ratio: Vec<f64>,
    /// ‖ṗ‖, ‖ω‖, ‖p̈‖, ‖ω̇‖ of the end effector (with dynamics).
    pub ee_speed: Option<f64>,
    pub ee_angular_speed: Option<f64>,
    pub ee_accel: Option<f64>,
    pub ee_angular_accel: Option<f64>,
}

impl Sample {
    /// A sample of the state only (path parameter and joints); torques, moments and
    /// EE figures left empty.
    pub fn state(
        t: f64,
        s: f64,
        sd: f64,
        sdd: f64,
        q: Vec<f64>,
        qd: Vec<f64>,
        qdd: Vec<f64>,
    ) -> Self {
        Self {
            t,
            s,
            sd,
            sdd,
            q,
            qd,
            qdd,
            tau: None,
            bending: Vec::new(),
            ratio: Vec::new(),
            ee_speed: None,
            ee_angular_speed: None,
            ee_accel: None,
            ee_angular_accel: None,
        }
    }
}

/// Samples at `rate_hz` from t = 0, plus one at the final time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    pub rate_hz: f64,
    pub duration: f64,
    pub samples: Vec<Sample>,
}

/// Where a time falls: interval k, s, ṡ, s̈.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Located {
    pub k: usize,
    pub t: f64,
    pub s: f64,
    pub sd: f64,
    pub sdd: f64,
}

/// Times i/rate (and the final time) located on the grid. Empty unless the
/// outcome is optimal. An error for a rate outside (0, 1e6] Hz, an outcome
/// whose ṡ/s̈ do not match its grid, or more than [`MAX_SAMPLES`] samples
/// (checked before allocating).
pub(crate) fn locate_samples(
    out: &TimeScalingOutcome,
    rate_hz: f64,
) -> Result<Vec<Located>, TimeScalingError> {
    SamplingSettings {
        rate_hz,
        ..Default::default()
    }
    .validate()?;
    if !out.is_optimal() || out.grid.len() < 2 {
        return Ok(Vec::new());
    }
    let g = &out.grid;
    let n = g.len() - 1;
    if out.sd.len() != n + 1 || out.sdd.len() != n {
        return Err(TimeScalingError::OutcomeShape {
            grid: g.len(),
            sd: out.sd.len(),
            sdd: out.sdd.len(),
        });
    }
    let mut t0 = vec![0.0; n + 1];
    for k in 0..n {
        t0[k + 1] = t0[k] + 2.0 * (g[k + 1] - g[k]) / (out.sd[k] + out.sd[k + 1]);
    }
    let total = t0[n];
    let samples = total * rate_hz;
    // Also rejects NaN.
    if samples.is_nan() || samples > MAX_SAMPLES as f64 {
        return Err(TimeScalingError::TooManySamples {
            duration: total,
            rate_hz,
            samples,
            max: MAX_SAMPLES,
        });
    }
    let count = samples.floor() as usize;
    let mut res = Vec::with_capacity(count + 2);
    let mut k = 0;
    let mut push = |t: f64, k: &mut usize| {
        while *k + 1 < n && t > t0[*k + 1] {
            *k += 1;
        }
        let tau = (t - t0[*k]).max(0.0);
        let a = out.sdd[*k];
        let sd = (out.sd[*k] + a * tau).max(0.0);
        let s = (g[*k] + out.sd[*k] * tau + 0.5 * a * tau * tau).clamp(g[*k], g[*k + 1]);
        res.push(Located {
            k: *k,
            t,
            s,
            sd,
            sdd: a,
        });
    };
    for i in 0..=count {
        push(i as f64 / rate_hz, &mut k);
    }
    if total - count as f64 / rate_hz > 1e-12 {
        push(total, &mut k);
    }
    Ok(res)
}

/// What a [`Sample`] needs of the path point: loads and EE derivatives
/// whenever there are dynamics.
pub(crate) fn sample_needs(dynamics: Option<&dyn PathDynamics>) -> Needs {
    Needs {
        loads: dynamics.is_some(),
        ee: dynamics.is_some(),
    }
}

/// The sample at `l` from its path point `pt` (evaluated with at least
/// [`sample_needs`]); `limits` the sections' allowed moments, if any.
pub(crate) fn sample_at(pt: &PathPoint, l: &Located, limits: Option<&[f64]>) -> Sample {
    let (a, b) = (l.sdd, l.sd * l.sd);
    let qd = &pt.dq * l.sd;
    let qdd = &pt.dq * a + &pt.ddq * b;
    let mut bending = Vec::new();
    let mut tau = None;
    if let Some(ld) = &pt.loads {
        tau = Some(
            (&ld.tau[0] * a + &ld.tau[1] * b + &ld.tau[2])
                .as_slice()
                .to_vec(),
        );
        bending = ld
            .sections
            .iter()
            .map(|w| {
                let v = w[0] * a + w[1] * b + w[2];
                v[BENDING_COMPONENTS[0]].hypot(v[BENDING_COMPONENTS[1]])
            })
            .collect();
    }
    let ratio = match limits {
        Some(m) => bending.iter().zip(m).map(|(b, m)| b / m).collect(),
        None => Vec::new(),
    };
    let ee = pt.ee;
    Sample {
        t: l.t,
        s: l.s,
        sd: l.sd,
        sdd: l.sdd,
        q: pt.q.as_slice().to_vec(),
        qd: qd.as_slice().to_vec(),
        qdd: qdd.as_slice().to_vec(),
        tau,
        bending,
        ratio,
        ee_speed: ee.map(|e| e.p1.norm() * l.sd),
        ee_angular_speed: ee.map(|e| e.w1.norm() * l.sd),
        ee_accel: ee.map(|e| (e.p1 * a + e.p2 * b).norm()),
        ee_angular_accel: ee.map(|e| (e.w1 * a + e.w2 * b).norm()),
    }
}

/// Sample a time scaling at `rate_hz` (torques, section moments and their
/// ratio to the allowed moment, end-effector speed and acceleration when
/// `dynamics` is given).
///
/// Errors (no panic) for constraints that do not fit the path (e.g. a limit
/// vector longer than the joint count), a rate outside (0, 1e6] Hz, an
/// outcome whose ṡ/s̈ do not match its grid, or more than
/// [`MAX_SAMPLES`] samples.
pub fn sample_trajectory(
    path: &dyn JointPath,
    dynamics: Option<&dyn PathDynamics>,
    constraints: &[Box<dyn Constraint>],
    outcome: &TimeScalingOutcome,
    rate_hz: f64,
) -> Result<Trajectory, TimeScalingError> {
    validate_constraints(
        path,
        dynamics,
        constraints,
        outcome.grid.first().copied().unwrap_or(0.0),
    )?;
    let located = locate_samples(outcome, rate_hz)?;
    let limits = constraints.iter().find_map(|c| c.section_limits());
    let needs = sample_needs(dynamics);
    let samples = located
        .into_iter()
        .map(|l| sample_at(&PathPoint::evaluate(path, dynamics, needs, l.s), &l, limits))
        .collect();
    Ok(Trajectory {
        rate_hz,
        duration: outcome.duration,
        samples,
    })
}
