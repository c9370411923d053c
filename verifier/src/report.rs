//! The verification report (`report.json`) and time series (`timeseries.csv`).

use serde::{Deserialize, Serialize};

use crate::defects::Defects;
use crate::settings::{FlexModel, VerifySettings};

/// Schema version of [`Report`].
pub const REPORT_SCHEMA_VERSION: u32 = 1;

/// What was violated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// Bending moment ≥ M_w (or M_w / SF) at a virtual joint: wrinkling alarm.
    Wrinkling,
    /// Bending moment ≥ M_c: collapse.
    Collapse,
    /// A robot part closer to a scene body than the clearance tolerance.
    Collision,
    /// A joint at its peak torque for longer than the tolerance.
    TorqueSaturation,
    /// EE farther from the plan's EE than the tolerance.
    EeError,
    /// Joint tracking error above the tolerance (only if one is set).
    Tracking,
    /// Free base moved or turned beyond the tolerance.
    BaseDrift,
    /// Total momentum of the free system drifted beyond the tolerance.
    MomentumDrift,
    /// The simulation produced non-finite values.
    Numerical,
    /// The terminal capture ended without a grasp within the scene's tolerances.
    Grasp,
}

fn checked_by_default() -> bool {
    true
}

/// One violation episode: from `t_start` to `t_end`, worst at `t_worst`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    pub kind: ViolationKind,
    /// Where: link and position along it, joint, or body pair.
    pub at: String,
    /// s
    pub t_start: f64,
    pub t_end: f64,
    pub t_worst: f64,
    /// Worst value and its limit (units of the kind: ratio, m, s, rad, ...).
    pub value: f64,
    pub limit: f64,
}

/// A margin: value, time and place.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Margin {
    pub value: f64,
    pub t: f64,
    pub at: String,
}

/// Worst values of the run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Margins {
    /// Largest bending / M_w (or / allowed with `apply_safety_factor`).
    pub max_moment_ratio: Option<Margin>,
    /// Largest bending / M_c.
    pub max_collapse_ratio: Option<Margin>,
    /// Largest EE error vs the plan's EE, m.
    pub max_ee_error: Option<Margin>,
    /// EE offset from the rigid kinematics at the measured joint state at the
    /// end of the run, m (the flexible-vs-rigid difference of Sec. 4.2).
    pub final_ee_flex_offset: Option<Margin>,
    /// At the end of the run: the EE's distance from the plan's EE (the
    /// intended pose; `max_ee_error` is its largest value over the checked
    /// span), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_ee_error: Option<Margin>,
    /// At the end of the run: the EE's distance from the rigid forward
    /// kinematics of the commanded joints (the plan's `q`, elastostatically
    /// compensated or not; the run's geometry), m. With compensation this is
    /// the deflection the set points anticipate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_ee_offset_from_commanded: Option<Margin>,
    /// Smallest clearance robot ↔ scene, m.
    pub min_clearance: Option<Margin>,
    /// Largest joint tracking error, rad.
    pub max_tracking_error: Option<Margin>,
    /// Largest |τ| / peak torque.
    pub max_torque_ratio: Option<Margin>,
    /// Largest link tip deflection, m.
    pub max_deflection: Option<Margin>,
    /// Free base: largest position drift (m) and attitude drift (rad).
    pub max_base_drift: Option<Margin>,
    pub max_base_attitude_drift: Option<Margin>,
    /// Free base, zero gravity: largest momentum drift relative to the largest
    /// sum of the parts' momenta; linear and angular.
    pub linear_momentum_drift: Option<Margin>,
    pub angular_momentum_drift: Option<Margin>,
}

/// One flexible link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkReport {
    pub link: String,
    /// Replay pressure, Pa.
    pub pressure: f64,
    /// N·m at the replay pressure.
    pub wrinkling_moment: f64,
    pub collapse_moment: f64,
    pub allowed_moment: f64,
    /// Simulated free length, m.
    pub length: f64,
    /// Virtual joints (stations).
    pub virtual_joints: usize,
    /// Largest bending moment, N·m, where and when.
    pub max_moment: f64,
    pub max_moment_t: f64,
    pub max_moment_x: f64,
}

/// `report.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub schema_version: u32,
    pub generator: String,
    /// The plan file as given, and its name.
    pub plan: String,
    /// SHA-256 of the plan file's bytes as verified (set by `popup verify`;
    /// `popup export` exports a plan only with a PASS report of these bytes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan_file_sha256: Option<String>,
    /// SHA-256 of `settings` as JSON (the verifier settings of the run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings_sha256: Option<String>,
    /// The defect files of the run, as given (none: the nominal run);
    /// `defects` holds their combined values.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub defect_files: Vec<String>,
    pub plan_name: String,
    pub robot: String,
    /// `pass` or `fail`.
    pub verdict: String,
    /// The plan's inputs had changed and `--force` was given.
    pub forced: bool,
    /// The inputs that had changed (paths as recorded in the plan).
    pub changed_inputs: Vec<String>,
    pub violations: Vec<Violation>,
    pub margins: Margins,
    pub links: Vec<LinkReport>,
    /// Link model used and whether the base floats.
    pub flex_model: FlexModel,
    pub free_base: bool,
    pub ee_frame: String,
    pub terminal_controller: String,
    /// The EE-error tolerance used, m.
    pub ee_tolerance: f64,
    /// Whether an EE error above `ee_tolerance` is a violation; false when
    /// the terminal controller corrects the EE with its camera (a closed-loop
    /// capture), which makes the approach's EE error a margin only. After
    /// `plan_end` a capture is judged by its grasp instead.
    #[serde(default = "checked_by_default")]
    pub ee_error_checked: bool,
    /// s, time-series time at which the plan's motion ends (a hold or a
    /// capture follows until `simulated_time`).
    #[serde(default)]
    pub plan_end: f64,
    /// Scene bodies not checked for collision (meshes).
    pub unchecked_bodies: Vec<String>,
    /// s
    pub simulated_time: f64,
    pub wall_time: f64,
    pub settings: VerifySettings,
    pub defects: Defects,
    /// The terminal capture (visual servoing or open loop), when one ran.
    #[serde(default)]
    pub capture: Option<CaptureReport>,
    /// The simulated model's modes at the start pose and the time step's effect.
    #[serde(default)]
    pub modal: Option<ModalCheck>,
    /// The step-doubling estimate of the figures' numerical error
    /// ([`crate::convergence`]; `None` when the check is off).
    #[serde(default)]
    pub numerical: Option<crate::convergence::NumericalCheck>,
    /// The EE's oscillation after a plan without a capture (`None` with a capture).
    #[serde(default)]
    pub residual: Option<Residual>,
}

/// The EE's residual oscillation while the final set point is held after the plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Residual {
    /// m, the largest distance of the EE from its rest position after the plan's end.
    pub amplitude: f64,
    /// m, the tolerance it is compared with (`tolerances.residual`).
    pub tolerance: f64,
    /// s after the plan's end from which the EE stays within the tolerance of its
    /// rest position (0: always; `None`: not by the end of the hold).
    pub settle_time: Option<f64>,
    /// Hz, the end pose's lowest mode (the hold lasts `residual_periods` of its
    /// periods, the rest position is the EE's mean over the last one).
    pub mode_hz: Option<f64>,
    /// s, how long the final set point was held.
    pub hold: f64,
    /// The ringing seen in the hold: damped frequency, Hz, and damping ratio, from
    /// the spacing and decay of the extrema of the EE's deviation along its largest
    /// direction (log decrement over half periods); `None` with fewer than two
    /// extrema.
    #[serde(default)]
    pub observed: Option<(f64, f64)>,
}

impl Residual {
    /// From the EE positions `(t − t_end, p)` of the hold: rest position = their mean
    /// over the last `period` s (the whole hold if shorter or unknown).
    pub fn from_hold(
        samples: &[(f64, [f64; 3])],
        period: Option<f64>,
        tolerance: f64,
        mode_hz: Option<f64>,
    ) -> Option<Self> {
        let (t_last, _) = *samples.last()?;
        let from = period.map_or(0.0, |p| (t_last - p).max(0.0));
        let tail: Vec<&[f64; 3]> = samples
            .iter()
            .filter(|(t, _)| *t >= from)
            .map(|(_, p)| p)
            .collect();
        let n = tail.len() as f64;
        let mut rest = [0.0; 3];
        for p in &tail {
            for k in 0..3 {
                rest[k] += p[k] / n;
            }
        }
        let dist = |p: &[f64; 3]| {
            ((p[0] - rest[0]).powi(2) + (p[1] - rest[1]).powi(2) + (p[2] - rest[2]).powi(2)).sqrt()
        };
        let amplitude = samples.iter().map(|(_, p)| dist(p)).fold(0.0, f64::max);
        let last_out = samples
            .iter()
            .filter(|(_, p)| dist(p) > tolerance)
            .map(|(t, _)| *t)
            .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.max(t))));
        let settle_time = match last_out {
            None => Some(0.0),
            Some(t) if t < t_last => Some(t),
            Some(_) => None,
        };
        let dev: Vec<(f64, [f64; 3])> = samples
            .iter()
            .map(|(t, p)| (*t, [p[0] - rest[0], p[1] - rest[1], p[2] - rest[2]]))
            .collect();
        Some(Self {
            amplitude,
            tolerance,
            settle_time,
            mode_hz,
            hold: t_last,
            observed: ringing(&dev),
        })
    }
}

/// (damped frequency Hz, damping ratio) of the oscillation `dev(t)` (module doc of
/// [`Residual::observed`]): the extrema of its projection on its largest deviation,
/// those above a tenth of the largest; half period = their mean spacing, log
/// decrement δ = mean ln(|y_k|/|y_k+1|) per half period, ζ = δ/√(π² + δ²).
fn ringing(dev: &[(f64, [f64; 3])]) -> Option<(f64, f64)> {
    let norm = |d: &[f64; 3]| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let big = dev
        .iter()
        .max_by(|a, b| norm(&a.1).total_cmp(&norm(&b.1)))?;
    let n = norm(&big.1);
    if n <= 0.0 {
        return None;
    }
    let u = [big.1[0] / n, big.1[1] / n, big.1[2] / n];
    let y: Vec<(f64, f64)> = dev
        .iter()
        .map(|(t, d)| (*t, d[0] * u[0] + d[1] * u[1] + d[2] * u[2]))
        .collect();
    let floor = 0.1 * n;
    let mut ext: Vec<(f64, f64)> = Vec::new();
    for w in y.windows(3) {
        let (a, b, c) = (w[0].1, w[1].1, w[2].1);
        if b.abs() > floor && ((b > a && b >= c) || (b < a && b <= c)) {
            // one extremum per half wave: a new one only after a sign change
            match ext.last_mut() {
                Some(last) if last.1.signum() == b.signum() => {
                    if b.abs() > last.1.abs() {
                        *last = w[1];
                    }
                }
                _ => ext.push(w[1]),
            }
        }
    }
    if ext.len() < 2 {
        return None;
    }
    let k = (ext.len() - 1) as f64;
    let half = ext.windows(2).map(|w| w[1].0 - w[0].0).sum::<f64>() / k;
    let delta = ext
        .windows(2)
        .map(|w| (w[0].1.abs() / w[1].1.abs()).ln())
        .sum::<f64>()
        / k;
    let delta = delta.max(0.0);
    let zeta = delta / (std::f64::consts::PI.powi(2) + delta * delta).sqrt();
    Some((0.5 / half, zeta))
}

#[cfg(test)]
mod residual_tests {
    use super::*;

    /// A damped ringing of known frequency and damping is read back from its samples.
    #[test]
    fn ringing_reads_back_frequency_and_damping() {
        let (fd, zeta) = (0.08, 0.15);
        let wd = 2.0 * std::f64::consts::PI * fd;
        let w = wd / (1.0f64 - zeta * zeta).sqrt();
        let samples: Vec<(f64, [f64; 3])> = (0..4000)
            .map(|i| {
                let t = i as f64 * 0.01;
                let y = 0.02 * (-zeta * w * t).exp() * (wd * t).cos();
                (t, [0.6 * y, 0.0, 0.8 * y])
            })
            .collect();
        let r = Residual::from_hold(&samples, Some(12.5), 0.005, None).unwrap();
        let (f, z) = r.observed.unwrap();
        assert!((f - fd).abs() < 0.002 * fd, "{f}");
        assert!((z - zeta).abs() < 0.01, "{z}");
        assert!((r.amplitude - 0.02).abs() < 1e-3, "{}", r.amplitude);
        let settle = r.settle_time.unwrap();
        // 0.02 e^{-ζωt} = 0.005 at t = ln 4 / (ζω), within a half period
        let closed = 4f64.ln() / (zeta * w);
        assert!((settle - closed).abs() < 0.5 / fd, "{settle} vs {closed}");
    }
}

/// Modal check of the replay model (`flex::modal`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalCheck {
    /// Lowest non-rigid mode, Hz (servo loops included).
    pub first_mode_hz: Option<f64>,
    /// Lowest mode with most of its strain energy in the flexible links, Hz,
    /// at the start pose and at the end pose. (With the drives on the motor
    /// side the lowest modes are shared by drives and links, so this can be
    /// far above the first mode that bends the links; the step uses
    /// `resolved_hz`.)
    pub first_bending_hz: Option<f64>,
    pub first_bending_end_hz: Option<f64>,
    /// Integration step h = dt / substeps, s.
    pub step: f64,
    /// The frequency error of the higher of the two from rapier's implicit
    /// springs, −(2π f h)²/3.
    pub bending_frequency_error: Option<f64>,
    /// Above this frequency no mode rings (links critically damped by
    /// D = βK, or held by the drives), Hz; the step resolves every mode below.
    #[serde(default)]
    pub cutoff_hz: Option<f64>,
    /// The highest mode below the cutoff (start or end pose), Hz, and its
    /// frequency error at the step.
    #[serde(default)]
    pub resolved_hz: Option<f64>,
    #[serde(default)]
    pub resolved_frequency_error: Option<f64>,
}

/// How the terminal capture went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaptureReport {
    /// `visual_servo` or `open_loop`.
    pub mode: String,
    /// Whether the grasp conditions held (position, orientation, relative speed).
    pub grasped: bool,
    /// Time of the grasp, s (plan clock), if any.
    pub t_grasp: Option<f64>,
    /// At the grasp or at the end: EE position error to the grasp pose, m.
    pub position_error: f64,
    /// EE orientation error to the grasp pose, rad.
    pub orientation_error: f64,
    /// EE speed relative to the handle, m/s.
    pub relative_speed: f64,
    /// When the EE camera first saw the handle (switch to EE-frame control), s.
    pub t_switch: Option<f64>,
    /// At the first EE-camera detection: the largest difference between the
    /// EE-camera and base-camera joint-velocity commands, rad/s — the jump a
    /// hard switch makes there.
    pub switch_velocity_gap: f64,
    /// Largest step change of the commanded joint velocity between two control
    /// updates, rad/s (the switch discontinuity of Sec. 4.3.2; small with the blend).
    pub max_joint_velocity_jump: f64,
    /// Tolerances used: position m, orientation rad, relative speed m/s.
    pub tolerance_position: f64,
    pub tolerance_orientation: f64,
    pub tolerance_speed: f64,
    /// Time the EE had to stay within the tolerances before the grasp (the
    /// gripper closing), s.
    #[serde(default)]
    pub tolerance_hold: f64,
    /// Start of the EE's last continuous stay within the tolerances, s (the
    /// hold ran from here to `t_grasp`), if it was inside at the end.
    #[serde(default)]
    pub t_within: Option<f64>,
}

impl Report {
    /// True when no violation was found.
    pub fn passed(&self) -> bool {
        self.violations.is_empty()
    }
}

/// A `timeseries.csv` header cell's column name, without its ` [unit]`
/// (`"q_joint1 [rad]"` → `"q_joint1"`; a cell without a unit as it is).
pub fn column_name(cell: &str) -> &str {
    let c = cell.trim();
    match c.find(" [") {
        Some(i) if c.ends_with(']') => &c[..i],
        _ => c,
    }
}

/// Time series at the record rate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeSeries {
    pub columns: Vec<String>,
    /// SI unit of each column ("-" for ratios), written into the CSV header.
    pub units: Vec<&'static str>,
    pub rows: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// CSV text: a header of `name [unit]` (the unit left out where none is
    /// known), then one line per row; shortest round-trip floats.
    pub fn to_csv(&self) -> String {
        let header: Vec<String> = self
            .columns
            .iter()
            .enumerate()
            .map(|(i, c)| match self.units.get(i) {
                Some(u) => format!("{c} [{u}]"),
                None => c.clone(),
            })
            .collect();
        let mut s = header.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }

    /// Index of a column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// (t, value) pairs of a column.
    pub fn series(&self, name: &str) -> Vec<(f64, f64)> {
        match self.column(name) {
            Some(i) => self.rows.iter().map(|r| (r[0], r[i])).collect(),
            None => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_cells_lose_their_unit_and_csv_headers_carry_it() {
        assert_eq!(column_name("q_joint1 [rad]"), "q_joint1");
        assert_eq!(column_name(" t [s] "), "t");
        assert_eq!(column_name("ee_x"), "ee_x");
        assert_eq!(column_name("odd [name"), "odd [name");
        let ts = TimeSeries {
            columns: vec!["t".into(), "q_j".into()],
            units: vec!["s", "rad"],
            rows: vec![vec![0.0, 1.5]],
        };
        let csv = ts.to_csv();
        assert_eq!(csv, "t [s],q_j [rad]\n0,1.5\n");
        let names: Vec<&str> = csv
            .lines()
            .next()
            .unwrap()
            .split(',')
            .map(column_name)
            .collect();
        assert_eq!(names, ts.columns);
    }
}
