//! The thesis' trapezoidal velocity law (Eqs. 4.11, 4.13, 4.15) and the
//! duration of a straight-line Cartesian motion under it — the baseline that
//! `popup plan` prints as the "thesis law duration".

use serde::{Deserialize, Serialize};

use super::cartesian::CartesianPath;
use super::error::PathError;

/// Speed commanded by the trapezoidal law, Eq. (4.11) (and Eqs. 4.13, 4.15):
/// `min(a₀t, v₀, √(2a₀‖d‖))`, with `t` the time since the start and
/// `remaining = ‖d(t)‖` the distance (or angle) still to go.
pub fn thesis_speed(t: f64, remaining: f64, v0: f64, a0: f64) -> f64 {
    popup_model::trapezoid::speed(t, remaining, v0, a0)
}

/// Duration and shape of one trapezoidal motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trapezoid {
    /// Total duration, s.
    pub duration: f64,
    /// Peak speed reached (= v₀ unless triangular), per second.
    pub peak_speed: f64,
    /// `true` when the motion is too short to reach v₀ (no cruise phase).
    pub triangular: bool,
}

fn check(name: &'static str, value: f64, allow_zero: bool) -> Result<(), PathError> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(())
    } else {
        Err(PathError::InvalidArgument {
            name,
            value,
            expected: if allow_zero {
                "a finite value >= 0"
            } else {
                "a finite value > 0"
            },
        })
    }
}

/// Closed-form duration of a rest-to-rest motion of length `distance` under
/// Eq. (4.11): accelerate at `a0` to `v0`, cruise, decelerate at `a0` (the
/// `√(2a₀‖d‖)` term). With `d ≥ v₀²/a₀`: `T = d/v₀ + v₀/a₀`; shorter motions
/// are triangular, `T = 2√(d/a₀)`, peak speed `√(a₀d)`.
pub fn trapezoid(distance: f64, v0: f64, a0: f64) -> Result<Trapezoid, PathError> {
    check("distance", distance, true)?;
    check("v0", v0, false)?;
    check("a0", a0, false)?;
    let (duration, peak_speed, triangular) = popup_model::trapezoid::duration(distance, v0, a0);
    Ok(Trapezoid {
        duration,
        peak_speed,
        triangular,
    })
}

/// What "distance still to go" the angular law (Eq. 4.15) brakes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AngularMeasure {
    /// The remaining rotation angle θ: the ideal trapezoid, same closed form as
    /// the linear law.
    #[default]
    Angle,
    /// `‖Δε‖ = sin(θ/2)` of Eq. (4.14), as Eq. (4.15) is written: braking
    /// starts earlier and is gentler (≈ α₀/2 near the end), so it lasts longer.
    QuaternionVector,
}

/// Limits of the thesis law. Defaults: the debris-capture values of
/// Sec. 4.3.2 (a₀ = 0.001 m/s², v₀ = 0.01 m/s, α₀ = 0.001 rad/s²,
/// ω₀ = 0.01 rad/s); the prototype of Sec. 4.2 used v₀ = 0.1 m/s, a₀ = 0.05 m/s².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThesisLaw {
    /// Maximum linear speed v₀, m/s (Eqs. 4.11, 4.13).
    pub v0: f64,
    /// Maximum linear acceleration a₀, m/s².
    pub a0: f64,
    /// Maximum angular speed ω₀, rad/s (Eq. 4.15).
    pub omega0: f64,
    /// Maximum angular acceleration α₀, rad/s².
    pub alpha0: f64,
    /// Braking measure of the angular law.
    pub angular_measure: AngularMeasure,
}

impl Default for ThesisLaw {
    fn default() -> Self {
        ThesisLaw {
            v0: 0.01,
            a0: 0.001,
            omega0: 0.01,
            alpha0: 0.001,
            angular_measure: AngularMeasure::Angle,
        }
    }
}

impl ThesisLaw {
    /// Check every field's range.
    pub fn validate(&self) -> Result<(), PathError> {
        for (field, value) in [
            ("thesis_law.v0", self.v0),
            ("thesis_law.a0", self.a0),
            ("thesis_law.omega0", self.omega0),
            ("thesis_law.alpha0", self.alpha0),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PathError::InvalidSettings {
                    field,
                    value,
                    expected: "a finite value > 0",
                });
            }
        }
        Ok(())
    }
}

/// Duration of a straight-line Cartesian motion under the thesis law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThesisLawDuration {
    /// Translation of `distance` m under Eq. (4.13).
    pub linear: Trapezoid,
    /// Rotation of `angle` rad under Eq. (4.15).
    pub angular: Trapezoid,
    /// `max(linear, angular)`, s: position and orientation are controlled
    /// separately and simultaneously (Sec. 4.3.2), the motion ends when both do.
    pub duration: f64,
}

/// Duration of a straight-line motion of length `distance` (m) with a rotation
/// of `angle` (rad) under Eqs. (4.13) and (4.15).
///
/// The angular law brakes on the rotation angle φ by default
/// ([`AngularMeasure::Angle`], the ideal trapezoid); with
/// [`AngularMeasure::QuaternionVector`] it brakes on `‖Δε‖ = sin(φ/2)` exactly
/// as Eq. (4.15) is written ([`quaternion_law`]).
pub fn thesis_law_duration(
    distance: f64,
    angle: f64,
    law: &ThesisLaw,
) -> Result<ThesisLawDuration, PathError> {
    law.validate()?;
    let linear = trapezoid(distance, law.v0, law.a0)?;
    check("angle", angle, true)?;
    let angular = match law.angular_measure {
        AngularMeasure::Angle => trapezoid(angle, law.omega0, law.alpha0)?,
        AngularMeasure::QuaternionVector => quaternion_law(angle, law.omega0, law.alpha0)?,
    };
    Ok(ThesisLawDuration {
        linear,
        angular,
        duration: linear.duration.max(angular.duration),
    })
}

/// Rest-to-rest rotation by `angle` ∈ [0, π] under Eq. (4.15) taken literally:
/// `ω = min(α₀t, ω₀, √(2α₀ sin(θ/2)))`, θ the angle still to go.
///
/// The speed limit `g(θ) = min(ω₀, √(2α₀ sin(θ/2)))` is non-decreasing in θ
/// on [0, π], so the motion accelerates at α₀ until `α₀t = g(θ(t))` (found by
/// bisection), then follows `θ̇ = −g(θ)`: a cruise at ω₀ down to
/// `θ_c = 2 asin(ω₀²/2α₀)` and the braking integral `∫₀^θc dθ/√(2α₀ sin(θ/2))`,
/// evaluated with `θ = u²` (smooth integrand) by composite Simpson.
pub fn quaternion_law(angle: f64, omega0: f64, alpha0: f64) -> Result<Trapezoid, PathError> {
    check("angle", angle, true)?;
    check("omega0", omega0, false)?;
    check("alpha0", alpha0, false)?;
    if angle > std::f64::consts::PI * (1.0 + 1e-12) {
        return Err(PathError::InvalidArgument {
            name: "angle",
            value: angle,
            expected: "a rotation angle in [0, π] (the quaternion error is defined on the shorter rotation)",
        });
    }
    if angle == 0.0 {
        return Ok(Trapezoid {
            duration: 0.0,
            peak_speed: 0.0,
            triangular: true,
        });
    }
    let g = |theta: f64| omega0.min((2.0 * alpha0 * (0.5 * theta.max(0.0)).sin()).sqrt());
    // end of the acceleration phase
    let (mut lo, mut hi) = (0.0, (2.0 * angle / alpha0).sqrt());
    for _ in 0..200 {
        let t = 0.5 * (lo + hi);
        if alpha0 * t < g(angle - 0.5 * alpha0 * t * t) {
            lo = t;
        } else {
            hi = t;
        }
    }
    let ta = 0.5 * (lo + hi);
    let theta_a = (angle - 0.5 * alpha0 * ta * ta).max(0.0);
    let ratio = omega0 * omega0 / (2.0 * alpha0);
    let theta_c = if ratio < 1.0 {
        (2.0 * ratio.asin()).min(theta_a)
    } else {
        theta_a
    };
    let cruise = (theta_a - theta_c) / omega0;
    // braking: ∫_0^θc dθ / √(2α₀ sin(θ/2)), θ = u²
    let f = |u: f64| {
        if u < 1e-9 {
            2.0 / alpha0.sqrt()
        } else {
            2.0 * u / (2.0 * alpha0 * (0.5 * u * u).sin()).sqrt()
        }
    };
    let b = theta_c.sqrt();
    let n = 400;
    let h = b / n as f64;
    let mut sum = f(0.0) + f(b);
    for k in 1..n {
        sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    let braking = sum * h / 3.0;
    let peak = alpha0 * ta;
    Ok(Trapezoid {
        duration: ta + cruise + braking,
        peak_speed: peak,
        triangular: peak < omega0 * (1.0 - 1e-9),
    })
}

/// Thesis-law duration of a whole Cartesian path: the law of Eq. (4.11) drives
/// the EE to one target and stops there, so a path through waypoints is a
/// sequence of rest-to-rest motions, one per segment; the result is the sum of
/// [`thesis_law_duration`] over the segments (length `d_i`, angle `φ_i`).
pub fn path_thesis_duration(path: &CartesianPath, law: &ThesisLaw) -> Result<f64, PathError> {
    let mut total = 0.0;
    for i in 0..path.segment_count() {
        total += thesis_law_duration(path.segment_length(i), path.segment_angle(i), law)?.duration;
    }
    Ok(total)
}
