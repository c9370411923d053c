//! Small validators shared by the URDF and sidecar conversion.

use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen};

use super::error::RobotError;

/// `Ok` if `value` is finite, else [`RobotError::NonFinite`].
pub(crate) fn finite(
    file: &Path,
    element: &str,
    field: &str,
    value: f64,
) -> Result<(), RobotError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RobotError::NonFinite {
            file: file.to_path_buf(),
            element: element.to_string(),
            field: field.to_string(),
            value,
        })
    }
}

/// `Ok` if `value > 0`, else [`RobotError::InvalidValue`].
pub(crate) fn positive(file: &Path, key: &str, value: f64) -> Result<(), RobotError> {
    if value > 0.0 {
        Ok(())
    } else {
        Err(RobotError::InvalidValue {
            file: file.to_path_buf(),
            key: key.to_string(),
            value,
            expected: "a value > 0",
        })
    }
}

/// Why a (mass, rotational inertia about the COM) pair is not physical, if it
/// is not: negative mass, a non-symmetric or not positive semi-definite
/// tensor, or principal moments violating the triangle inequality
/// `I₁ + I₂ ≥ I₃`. Tolerance: `1e-9` of the trace.
pub fn inertia_problem(mass: f64, inertia: &Matrix3<f64>) -> Option<String> {
    if !mass.is_finite() || inertia.iter().any(|v| !v.is_finite()) {
        return Some("expected finite mass and inertia".into());
    }
    if mass < 0.0 {
        return Some(format!("mass {mass} kg is negative; expected mass >= 0"));
    }
    if mass > crate::bounds::MAX_LINK_MASS_KG {
        return Some(format!(
            "mass {} kg; expected at most {:e} kg",
            crate::bounds::shown(mass),
            crate::bounds::MAX_LINK_MASS_KG
        ));
    }
    if inertia
        .iter()
        .any(|v| v.abs() > crate::bounds::MAX_LINK_INERTIA)
    {
        return Some(format!(
            "an inertia entry beyond {:e} kg*m^2",
            crate::bounds::MAX_LINK_INERTIA
        ));
    }
    let tr = inertia.trace().abs();
    let tol = 1e-9 * tr.max(1e-12);
    if (inertia - inertia.transpose()).abs().max() > tol {
        return Some("inertia tensor is not symmetric".into());
    }
    let mut ev: Vec<f64> = SymmetricEigen::new(*inertia)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    ev.sort_by(f64::total_cmp);
    if ev[0] < -tol {
        return Some(format!(
            "inertia tensor has principal moment {:.6e} < 0; expected positive semi-definite",
            ev[0]
        ));
    }
    if ev[0] + ev[1] < ev[2] - tol {
        return Some(format!(
            "principal moments {:.6e}, {:.6e}, {:.6e} violate the triangle inequality I1 + I2 >= I3",
            ev[0], ev[1], ev[2]
        ));
    }
    None
}
