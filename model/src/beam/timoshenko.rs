//! Timoshenko beam element of the inflated tube in one bending plane (Sec. 2.4.2,
//! Eqs. 2.44–2.46).

use nalgebra::Matrix4;

use super::cantilever::{bending_rigidity, shear_rigidity};
use super::tube::Tube;

/// Shear parameter Φ = 12 E I / (ℓ² G S), Eq. (2.46), from the rigidities `ei` (N·m²),
/// `gs` (N) and the element length `length` (m). Φ = 0 is Euler–Bernoulli.
pub fn shear_parameter(ei: f64, gs: f64, length: f64) -> f64 {
    12.0 * ei / (length * length * gs)
}

/// Bending stiffness matrix of a Timoshenko element, Eq. (2.45), for the nodal vector
/// q = [v_y1, δ_z1, v_y2, δ_z2] (Eq. 2.44), from the rigidities `ei`, `gs` and the element
/// length. Pass `gs = f64::INFINITY` for Euler–Bernoulli (Φ = 0).
pub fn element_stiffness(ei: f64, gs: f64, length: f64) -> Matrix4<f64> {
    let l = length;
    let phi = shear_parameter(ei, gs, l);
    let c = ei / (l.powi(3) * (1.0 + phi));
    let a = l * l * (4.0 + phi);
    let b = l * l * (2.0 - phi);
    c * Matrix4::new(
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l,
        6.0 * l,
        a,
        -6.0 * l,
        b,
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l,
        6.0 * l,
        b,
        -6.0 * l,
        a,
    )
}

/// K(p) of Eq. (2.45) for an element of length `element_length` cut from `tube` at
/// `pressure`: E_p I_0 and G_p S_0 from Eqs. (2.18)–(2.19) (j = 0.5).
pub fn inflated_element_stiffness(tube: &Tube, pressure: f64, element_length: f64) -> Matrix4<f64> {
    element_stiffness(
        bending_rigidity(tube, pressure),
        shear_rigidity(tube, pressure),
        element_length,
    )
}
