//! Settings of a verification run (typed, with defaults and `validate()`).
//!
//! TOML/JSON keys are the field names; missing keys take their defaults.

use serde::{Deserialize, Serialize};

use crate::error::VerifyError;
use crate::flex::VirtualJointKind;

/// Which model replaces each inflatable link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlexModel {
    /// `Prbm` when every inflatable link has a sidecar `stiffness_table`
    /// (the prototype, as Table 3.4 / Sec. 4.2 of the thesis), else `Distributed`.
    #[default]
    Auto,
    /// n rigid cells with spring–damper virtual joints (Sec. 4.3.2, n = 10).
    Distributed,
    /// One bending virtual joint pair per link from the measured k(p), c(p)
    /// table, saturating at the collapse moment (Fig. 2.14, Fig. 3.15).
    Prbm,
}

/// Joint servo loops (Sec. "Control" of the verifier README): position PD
/// (optionally PID) with velocity feedforward on the motor side, gains from
/// the drive's reflected rotor inertia J = J_r·N²: K_p = J ω², K_d = 2 ζ J ω,
/// K_i = K_p / T_i, ω = 2π·bandwidth. Default: 20 Hz, ζ = 1, no integral
/// (measured: the lab arm's capture went unstable at 50 Hz PD as well).
/// The collocated PD is passive, so stable with any flexible load; an
/// integral is slowed to a tenth of the load crossover
/// ([`crate::control::Gains::from_inertia`]), and even then it destabilised
/// the lab arm's visual-servo capture (two integrators in series: a growing
/// 0.6 Hz oscillation after the grasp point was reached), so it is off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControlSettings {
    /// Closed-loop bandwidth of each joint loop, Hz.
    pub bandwidth_hz: f64,
    /// Damping ratio of each joint loop, -.
    pub damping_ratio: f64,
    /// Integral time T_i, s (`0` = no integral action).
    pub integral_time: f64,
}

impl Default for ControlSettings {
    fn default() -> Self {
        Self {
            bandwidth_hz: 20.0,
            damping_ratio: 1.0,
            integral_time: 0.0,
        }
    }
}

/// s, the longest hold after the plan for the residual oscillation.
pub const MAX_RESIDUAL_HOLD: f64 = 120.0;

/// Free-floating spacecraft base. The bus, its mass properties and its station keeping
/// come from the scene (`[[body]]` with `role = "spacecraft_bus"` named by
/// `robot.mounted_on`, scenes/README.md); these settings only override them (a study
/// of another bus), so no bus number is hidden here.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaseSettings {
    /// `None`: free when the scene's `robot.mounted_on` body is a
    /// `spacecraft_bus`, fixed otherwise.
    pub free: Option<bool>,
    /// Override of the bus mass, kg.
    pub mass: Option<f64>,
    /// Override of the bus inertia about its COM, kg*m^2 `[ixx, iyy, izz, ixy, ixz, iyz]`
    /// (bus body axes).
    pub inertia: Option<[f64; 6]>,
    /// Override of the whole station-keeping table (authority, bandwidth, lag,
    /// tolerances).
    pub station_keeping: Option<popup_model::scene::StationKeeping>,
}

/// Terminal capture by visual servoing (Sec. 4.2–4.3.2; `capture` module).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CaptureSettings {
    /// Control (and camera frame) rate, Hz: the commanded joint velocity is
    /// held between updates.
    pub rate_hz: f64,
    /// Largest proportional gain of the capture laws, 1/s: the commanded EE
    /// velocity is at most `gain` × the error (angular: × the angle error), on
    /// top of the trapezoidal law, whose √(2 a₀ ‖e‖) branch has unbounded gain
    /// at zero error. The camera sees the EE at the tip of the flexible links
    /// (non-collocated): a loop gain near the first bending mode (2π × 2 Hz
    /// ≈ 13 rad/s on both shipped arms) drives the mode, and the lab arm's
    /// capture then grows a ±12 mm oscillation instead of settling. Default
    /// 1/s, about a tenth of that mode.
    pub gain: f64,
    /// Blend window, s: after the EE camera detects the target, the commanded
    /// joint velocities move from the base-camera law to the EE-camera law
    /// over this time (smoothstep weight). 0 = the thesis' hard switch.
    pub blend_time: f64,
    /// Longest capture, s (`None`: 1.5 × the time to cover the initial
    /// distance plus the EE-error tolerance (the offset the plan's end may
    /// leave) — the trapezoidal law's, or the capped gain's exponential
    /// approach to the position tolerance when longer — and the initial
    /// angle, + 20 s).
    pub timeout: Option<f64>,
    /// Camera measurement latency, s.
    pub latency: f64,
    /// Camera noise, 1 σ: position m (each axis), orientation rad (each axis).
    pub noise_position: f64,
    pub noise_angle: f64,
    /// Seed of the camera noise.
    pub seed: u64,
    /// Damping λ of the pseudo-inverse J^T (J J^T + λ² I)^-1 (Eq. 4.17 with
    /// damped least squares; units of J).
    pub damping: f64,
}

impl Default for CaptureSettings {
    fn default() -> Self {
        Self {
            rate_hz: 20.0,
            gain: 1.0,
            blend_time: 2.0,
            timeout: None,
            latency: 0.0,
            noise_position: 0.0,
            noise_angle: 0.0,
            seed: 0,
            damping: 1e-3,
        }
    }
}

/// Default EE tolerance as a fraction of the stretched arm length: 3 %, i.e.
/// 47 mm on the prototype and 0.29 m on the space arm. The static sag of an
/// inflatable arm is expected and is what terminal visual servoing corrects
/// (Sec. 4.2: 29.6 mm on the 1.4 m prototype with 2 kg, about 2 %); an error
/// beyond 3 % means the flexible arm does something the plan did not foresee
/// (a dynamic overshoot, a collapse, a misalignment such as the 4° defect of
/// Sec. 4.3.2, which moves the space arm's EE by about 0.55 m).
pub const DEFAULT_EE_TOLERANCE_FRACTION: f64 = 0.03;

/// Tolerances of the pass criteria.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tolerances {
    /// EE position error vs the plan's EE, m. `None`:
    /// [`DEFAULT_EE_TOLERANCE_FRACTION`] of the robot's stretched length (sum of
    /// the distances joint → joint → EE at q = 0).
    pub ee_error: Option<f64>,
    /// Residual EE oscillation after a plan without a capture, m: the EE should stay
    /// within it of its rest position after the plan's end (default 5 mm, the
    /// capture tolerance of thesis Sec. 4.3.2). `popup plan`'s flexible check
    /// shapes the plan's end until it does; `popup verify` reports it.
    pub residual: f64,
    /// Longest admissible continuous torque saturation of a joint, s.
    pub saturation_time: f64,
    /// Smallest admissible clearance robot ↔ scene body, m.
    pub clearance: f64,
    /// Joint tracking error that counts as a violation, rad (`None`: reported only).
    pub tracking: Option<f64>,
    /// Base position drift (free base), m (`None`: the scene bus's
    /// `station_keeping.position_tolerance`).
    pub base_drift: Option<f64>,
    /// Base attitude drift (free base), rad (`None`: the scene bus's
    /// `station_keeping.attitude_tolerance`).
    pub base_attitude_drift: Option<f64>,
    /// Momentum drift (free base, zero gravity), -: the residuals of
    /// linear and angular momentum after booking the thrusters' impulse,
    /// each relative to the largest sum of its parts' magnitudes seen in the
    /// run (`crate::momentum`, equations there; angular about the system COM).
    ///
    /// Default 0.02. A correct run drifts only by rapier's first-order
    /// integration error: on the space arm's test motion (thrusters off, 4
    /// cells per link, `tests/momentum_conservation.rs`) 2.2e-3 linear and
    /// 3.2e-3 angular at dt = 2 ms, 1.4e-3 / 2.1e-3 at 1 ms, below
    /// `momentum::DRIFT_PER_STEP`·dt; 0.02 leaves a factor 6 above that at
    /// 2 ms. A leak of the bookkeeping is of order one: the former readout
    /// (rigid-body velocities of the previous step, the root's velocity at its
    /// frame origin, angular residual about the world origin over a linear
    /// scale) reported 0.10 / 0.32 on `debris_transport` at dt = 0.5 ms; in the
    /// test an unbooked torque of 2 N·m on the base for 1.3 s already reads
    /// 0.017 (against 0.003 booked), 5 N·m reads above 0.02.
    /// Larger drifts of a run with a large payload are the integrator's and
    /// shrink fast with dt (debris_transport, first 12 s, thrusters off:
    /// 0.071 / 0.148 at 0.5 ms, 0.008 / 0.017 at 0.25 ms); the monitor then
    /// says the step is too coarse for the run.
    pub momentum_drift: f64,
    /// Compare bending moments with M_w / safety factor instead of M_w.
    pub apply_safety_factor: bool,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            ee_error: None,
            residual: 0.005,
            saturation_time: 0.1,
            clearance: 0.0,
            tracking: None,
            base_drift: None,
            base_attitude_drift: None,
            momentum_drift: 0.02,
            apply_safety_factor: false,
        }
    }
}

/// The step-doubling check of every verdict ([`crate::convergence`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConvergenceSettings {
    /// Run the replay at h and 2h and estimate the figures' error.
    pub check: bool,
    /// Admissible estimated error, as a fraction of each figure's limit
    /// (moment ratio: of 1; EE error: of the EE tolerance), -.
    pub tolerance: f64,
    /// Halvings of the step while the estimate is above the tolerance.
    pub max_refinements: usize,
    /// Further halvings for a run whose other checks all pass, so that
    /// only the estimate stands between it and a PASS (default 1: a stiff
    /// joint servo on a light rigid arm, whose first step ω·h = 1.5 only
    /// bounds, needs it: the UR5 reads ±2.4 mm, 6.9 % of its EE tolerance,
    /// at 2.98 / 5.97 ms and ±0.0 at 1.49 / 2.98). A run that fails on
    /// another check is not refined further for its FAIL.
    pub pass_refinements: usize,
}

impl Default for ConvergenceSettings {
    fn default() -> Self {
        Self {
            check: true,
            tolerance: 0.01,
            max_refinements: 2,
            pass_refinements: 1,
        }
    }
}

/// Everything a verification run can be told.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VerifySettings {
    /// Link model.
    pub flex_model: FlexModel,
    /// Cells per link of the distributed model.
    pub n_segments: usize,
    /// rapier joint of each virtual joint (distributed model).
    pub virtual_joint: VirtualJointKind,
    /// PRBM hinge distance from the tube root, m (`None`: L/3). Default 30 mm:
    /// the measured tables (Table 3.2) refer to a hinge at l1 = 30 mm (Sec. 3.1.1).
    pub prbm_hinge: Option<f64>,
    /// Largest time step, s.
    pub dt: f64,
    /// The step is reduced below `dt` until the model's first bending mode
    /// (modal analysis at the start pose) shifts by at most this fraction
    /// under rapier's implicit springs, −(2π f h)²/3 with h = dt / substeps
    /// (`0` = always `dt`).
    pub max_bending_frequency_error: f64,
    /// Solver substeps per step (rapier `num_solver_iterations`).
    pub substeps: usize,
    /// Time the final setpoint is held after the plan ends, s (at least
    /// `residual_periods` periods of the end pose's lowest mode when no capture
    /// follows, so that the residual oscillation is seen).
    pub settle_time: f64,
    /// Periods of the end pose's lowest mode held after a plan without a capture,
    /// for the residual EE oscillation (`report.residual`); 0 = only `settle_time`.
    /// The hold is capped at [`MAX_RESIDUAL_HOLD`].
    pub residual_periods: f64,
    /// Unmonitored pre-roll before the plan's first sample, holding it, s:
    /// the robot starts undeformed and settles into its static deflection
    /// (the plan assumes it starts at rest in equilibrium).
    pub preroll_time: f64,
    /// During the pre-roll every link spring DoF gets at least the damping
    /// β_pre·k (s), so the static deflection is reached within the pre-roll.
    pub preroll_beta: f64,
    /// Rate of the time series and of the collision/EE checks, Hz.
    pub record_rate: f64,
    /// Joint servo loops.
    pub control: ControlSettings,
    /// Spacecraft base.
    pub base: BaseSettings,
    /// Pass criteria.
    pub tolerances: Tolerances,
    /// EE frame (`None`: the scene's `robot.ee_frame`, else `ee`, else the last link).
    pub ee_frame: Option<String>,
    /// Terminal capture (visual servoing).
    pub capture: CaptureSettings,
    /// Step-doubling check of the verdict.
    pub convergence: ConvergenceSettings,
}

impl Default for VerifySettings {
    fn default() -> Self {
        Self {
            flex_model: FlexModel::Auto,
            n_segments: 10,
            virtual_joint: VirtualJointKind::Spherical,
            prbm_hinge: Some(0.03),
            dt: 0.02,
            max_bending_frequency_error: 0.01,
            substeps: 1,
            settle_time: 2.0,
            residual_periods: 2.0,
            preroll_time: 1.0,
            preroll_beta: 0.05,
            record_rate: 50.0,
            control: ControlSettings::default(),
            base: BaseSettings::default(),
            tolerances: Tolerances::default(),
            ee_frame: None,
            capture: CaptureSettings::default(),
            convergence: ConvergenceSettings::default(),
        }
    }
}

fn bad(key: &str, value: f64, expected: &'static str) -> VerifyError {
    VerifyError::Setting {
        key: key.to_string(),
        value,
        expected,
    }
}

fn pos(key: &str, v: f64) -> Result<(), VerifyError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(key, v, "a finite value > 0"))
    }
}

fn nonneg(key: &str, v: f64) -> Result<(), VerifyError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(key, v, "a finite value >= 0"))
    }
}

/// `0 < v <= max`, finite.
fn pos_max(key: &str, v: f64, max: f64, expected: &'static str) -> Result<(), VerifyError> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(())
    } else {
        Err(bad(key, v, expected))
    }
}

/// `0 <= v <= max`, finite.
fn nonneg_max(key: &str, v: f64, max: f64, expected: &'static str) -> Result<(), VerifyError> {
    if v.is_finite() && (0.0..=max).contains(&v) {
        Ok(())
    } else {
        Err(bad(key, v, expected))
    }
}

/// Longest simulated phase (settle, preroll, capture timeout, blend), s: 1e3.
/// The replay steps through it at `dt`; beyond this a run only takes hours.
pub const MAX_PHASE_TIME: f64 = 1e3;
/// Highest rate of recording, capture control or control bandwidth, Hz: 1e4
/// (the recorded samples and control updates scale with it).
pub const MAX_SETTING_RATE: f64 = 1e4;
/// Smallest positive `max_bending_frequency_error`: 1e-3 (0.1 %).
pub const MIN_BENDING_FREQUENCY_ERROR: f64 = 1e-3;
/// Smallest verifier step, s: 1e-4 (the replay's step count is the plan's
/// duration over it).
pub const MIN_DT: f64 = 1e-4;

impl VerifySettings {
    /// Checks every value.
    pub fn validate(&self) -> Result<(), VerifyError> {
        if self.n_segments == 0 || self.n_segments > 200 {
            return Err(bad(
                "n_segments",
                self.n_segments as f64,
                "an integer in 1..=200",
            ));
        }
        if self.substeps == 0 || self.substeps > 64 {
            return Err(bad(
                "substeps",
                self.substeps as f64,
                "an integer in 1..=64",
            ));
        }
        if !(self.dt.is_finite() && self.dt >= MIN_DT && self.dt <= 0.02) {
            return Err(bad("dt", self.dt, "1e-4 s <= dt <= 0.02 s"));
        }
        // A positive error below 1e-3 asks for steps at the 0.1 ms floor of
        // the replay whatever the model (3e-6 ran for more than 20 s on the
        // 3-DOF lab plan): 0 (always `dt`) or a fraction in [1e-3, 0.5).
        let e = self.max_bending_frequency_error;
        if !(e.is_finite() && (e == 0.0 || (MIN_BENDING_FREQUENCY_ERROR..0.5).contains(&e))) {
            return Err(bad(
                "max_bending_frequency_error",
                e,
                "0 or a fraction in [1e-3, 0.5)",
            ));
        }
        if let Some(h) = self.prbm_hinge {
            pos("prbm_hinge", h)?;
        }
        let phase = "a finite value in [0, 1e3] s";
        nonneg_max("settle_time", self.settle_time, MAX_PHASE_TIME, phase)?;
        nonneg_max(
            "residual_periods",
            self.residual_periods,
            1e3,
            "a finite value in [0, 1e3] periods",
        )?;
        nonneg_max("preroll_time", self.preroll_time, MAX_PHASE_TIME, phase)?;
        nonneg("preroll_beta", self.preroll_beta)?;
        let rate = "a finite value in (0, 1e4] Hz";
        pos_max("record_rate", self.record_rate, MAX_SETTING_RATE, rate)?;
        pos_max(
            "control.bandwidth_hz",
            self.control.bandwidth_hz,
            MAX_SETTING_RATE,
            rate,
        )?;
        pos("control.damping_ratio", self.control.damping_ratio)?;
        nonneg_max(
            "control.integral_time",
            self.control.integral_time,
            MAX_PHASE_TIME,
            phase,
        )?;
        crate::base_control::validate_overrides(self)?;
        let t = &self.tolerances;
        if let Some(e) = t.ee_error {
            pos("tolerances.ee_error", e)?;
        }
        if let Some(e) = t.tracking {
            pos("tolerances.tracking", e)?;
        }
        nonneg("tolerances.saturation_time", t.saturation_time)?;
        if !t.clearance.is_finite() {
            return Err(bad(
                "tolerances.clearance",
                t.clearance,
                "a finite value, m",
            ));
        }
        if let Some(x) = t.base_drift {
            pos("tolerances.base_drift", x)?;
        }
        if let Some(x) = t.base_attitude_drift {
            pos("tolerances.base_attitude_drift", x)?;
        }
        pos("tolerances.momentum_drift", t.momentum_drift)?;
        pos("tolerances.residual", t.residual)?;
        pos("convergence.tolerance", self.convergence.tolerance)?;
        if self.convergence.max_refinements > 6 {
            return Err(bad(
                "convergence.max_refinements",
                self.convergence.max_refinements as f64,
                "at most 6 (each halves the step: 64x the steps)",
            ));
        }
        if self.convergence.max_refinements + self.convergence.pass_refinements > 6 {
            return Err(bad(
                "convergence.pass_refinements",
                self.convergence.pass_refinements as f64,
                "at most 6 with max_refinements (each halves the step: 64x the steps)",
            ));
        }
        let c = &self.capture;
        pos_max("capture.rate_hz", c.rate_hz, MAX_SETTING_RATE, rate)?;
        pos("capture.gain", c.gain)?;
        nonneg_max("capture.blend_time", c.blend_time, MAX_PHASE_TIME, phase)?;
        if let Some(x) = c.timeout {
            pos_max(
                "capture.timeout",
                x,
                MAX_PHASE_TIME,
                "a finite value in (0, 1e3] s",
            )?;
        }
        nonneg_max(
            "capture.latency",
            c.latency,
            10.0,
            "a finite value in [0, 10] s",
        )?;
        nonneg("capture.noise_position", c.noise_position)?;
        nonneg("capture.noise_angle", c.noise_angle)?;
        nonneg("capture.damping", c.damping)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(text: &str) -> Result<(), VerifyError> {
        toml::from_str::<VerifySettings>(text)
            .expect("settings parse")
            .validate()
    }

    /// issue 13: values that made the replay hang or step without bound are
    /// refused naming the key (found by the mutation campaign).
    #[test]
    fn hostile_values_are_refused_naming_the_key() {
        assert!(with("").is_ok());
        assert!(with("max_bending_frequency_error = 0.0\ndt = 1e-4").is_ok());
        for (text, key) in [
            ("dt = 1e-300", "dt"),
            ("dt = 5e-5", "dt"),
            ("preroll_time = 1e9", "preroll_time"),
            ("settle_time = 1e308", "settle_time"),
            ("record_rate = 1e308", "record_rate"),
            (
                "max_bending_frequency_error = 3e-6",
                "max_bending_frequency_error",
            ),
            ("[capture]\nrate_hz = 1e308", "capture.rate_hz"),
            ("[capture]\ntimeout = 1e20", "capture.timeout"),
            ("[capture]\nlatency = 1e6", "capture.latency"),
            ("[control]\nbandwidth_hz = 1e12", "control.bandwidth_hz"),
        ] {
            let e = with(text).expect_err(text).to_string();
            assert!(e.contains(key), "{text}: {e}");
        }
    }
}
