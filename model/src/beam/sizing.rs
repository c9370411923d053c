//! Sizing helpers: the loads a link carries without wrinkles (Secs. 1.2.1, 3.2.1, 4.3.2).

use super::collapse::wrinkling_moment;
use super::error::{positive, BeamError};
use super::formulation::Formulation;
use super::tube::Tube;

/// Largest tip force of the tube as a cantilever without wrinkles, F = M_w / L, N
/// (M_w = M_c/2 of formulation `f`; the thesis design rule is Wielgosz, Sec. 3.2.1).
pub fn allowed_tip_force(f: Formulation, tube: &Tube, pressure: f64) -> f64 {
    wrinkling_moment(f, tube, pressure) / tube.length
}

/// Largest force at distance `lever_arm` (m) from a section of wrinkling moment
/// `wrinkling_moment` (N·m), F = M_w / l, N.
pub fn allowed_force_at(wrinkling_moment: f64, lever_arm: f64) -> Result<f64, BeamError> {
    positive("lever arm", lever_arm)?;
    Ok(wrinkling_moment / lever_arm)
}

/// Largest payload mass accelerated at `acceleration` (m/s²) without wrinkles,
/// m = M_w / (a · l), kg.
///
/// Lever-arm assumption: the payload's inertial force m·a acts at the end effector,
/// perpendicular to the arm, at distance `lever_arm` from the critical section (the root
/// of the first inflatable link); for the fully extended arm of the thesis
/// (Secs. 1.2.1, 4.3.2) l = the sum of the inflatable link lengths, joints neglected. The
/// inertia of the arm itself and gravity are neglected (free flyer in orbit).
pub fn max_payload_mass(
    wrinkling_moment: f64,
    acceleration: f64,
    lever_arm: f64,
) -> Result<f64, BeamError> {
    positive("acceleration", acceleration)?;
    positive("lever arm", lever_arm)?;
    Ok(wrinkling_moment / (acceleration * lever_arm))
}

/// Smallest pressure at which formulation `f` gives M_w / sf ≥ `moment`, by bisection
/// (every formulation's M_w is non-decreasing in p). `None` if even 100 MPa is not enough.
pub fn pressure_for_moment(f: Formulation, tube: &Tube, moment: f64, sf: f64) -> Option<f64> {
    let ok = |p: f64| wrinkling_moment(f, tube, p) / sf >= moment;
    if ok(0.0) {
        return Some(0.0);
    }
    let mut hi = 1e3;
    while !ok(hi) {
        hi *= 2.0;
        if hi > 1e8 {
            return None;
        }
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-9 * hi {
            break;
        }
    }
    Some(hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_and_errors() {
        assert_eq!(max_payload_mass(40.0, 0.001, 8.0).unwrap(), 5000.0);
        assert_eq!(allowed_force_at(40.0, 8.0).unwrap(), 5.0);
        assert!(matches!(
            max_payload_mass(40.0, 0.0, 8.0),
            Err(BeamError::NotPositive {
                field: "acceleration",
                ..
            })
        ));
        assert!(max_payload_mass(40.0, 0.001, f64::NAN).is_err());
        assert!(allowed_force_at(40.0, -1.0).is_err());
    }
}
