//! First bending frequency of a cantilever and damping from the logarithmic decrement
//! (Secs. 2.4, 3.1.2).

use std::f64::consts::PI;

use super::cantilever::bending_rigidity;
use super::section::mass_per_length;
use super::tube::Tube;

/// First root β₁L = 1.875104… of the clamped–free characteristic equation
/// 1 + cos βL cosh βL = 0.
pub const CANTILEVER_FIRST_ROOT: f64 = 1.875_104_068_711_961;

/// Effective tip mass fraction of the distributed mass used by
/// [`cantilever_first_frequency`]: 3 / (β₁L)⁴ ≈ 0.2427 (exact for no tip mass; Rayleigh's
/// static-shape value is 33/140 ≈ 0.2357).
pub const EFFECTIVE_MASS_FRACTION: f64 = 3.0
    / (CANTILEVER_FIRST_ROOT
        * CANTILEVER_FIRST_ROOT
        * CANTILEVER_FIRST_ROOT
        * CANTILEVER_FIRST_ROOT);

/// First bending frequency of a uniform Euler–Bernoulli cantilever, Hz:
/// f₁ = (β₁L)²/(2π) · √(EI/(μ L⁴)), from the rigidity `ei` (N·m²), mass per length `mu`
/// (kg/m), length (m).
///
/// With a tip mass `tip_mass` (kg) the documented approximation is the single-mode
/// spring–mass f₁ ≈ (1/2π) √(3EI/L³ / (m_tip + 0.2427 μL)), with the effective mass fraction
/// [`EFFECTIVE_MASS_FRACTION`] = 3/(β₁L)⁴ chosen so that it is exact at m_tip = 0 and
/// exact asymptotically for m_tip ≫ μL (within about 1.5 % between, see the tests against
/// the lumped chain).
pub fn cantilever_first_frequency(ei: f64, mu: f64, length: f64, tip_mass: f64) -> f64 {
    let k = 3.0 * ei / length.powi(3);
    let m = tip_mass + EFFECTIVE_MASS_FRACTION * mu * length;
    (k / m).sqrt() / (2.0 * PI)
}

/// First bending frequency of the inflated tube as a cantilever with E_p (Eq. 2.18), the
/// wall mass per length (gas neglected) and an optional tip mass, Hz. See
/// [`cantilever_first_frequency`].
pub fn tube_first_frequency(tube: &Tube, pressure: f64, tip_mass: f64) -> f64 {
    cantilever_first_frequency(
        bending_rigidity(tube, pressure),
        mass_per_length(tube),
        tube.length,
        tip_mass,
    )
}

/// Logarithmic decrement Δ = ln(x_n / x_{n+1}) of two successive peak amplitudes (Eq. 3.1).
pub fn log_decrement(x_n: f64, x_n1: f64) -> f64 {
    (x_n / x_n1).ln()
}

/// Damping ratio from the logarithmic decrement, ζ = Δ / √(4π² + Δ²), Eq. (3.1) (the
/// thesis prints √(4π² + Δ); the square is the standard, dimensionally consistent form).
pub fn damping_ratio_from_log_decrement(delta: f64) -> f64 {
    delta / (4.0 * PI * PI + delta * delta).sqrt()
}

/// Undamped natural frequency from the damped one, f_n = f_s / √(1 − ζ²), Eq. (3.3), Hz.
pub fn undamped_frequency(damped_frequency: f64, zeta: f64) -> f64 {
    damped_frequency / (1.0 - zeta * zeta).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_and_tip_mass_limits() {
        let b = CANTILEVER_FIRST_ROOT;
        assert!((1.0 + b.cos() * b.cosh()).abs() < 1e-12);
        // heavy tip mass: the spring–mass limit √(3EI/L³/m)/(2π)
        let (ei, mu, l, m) = (100.0, 0.2, 0.6, 1e4);
        let f = cantilever_first_frequency(ei, mu, l, m);
        let limit = (3.0 * ei / l.powi(3) / m).sqrt() / (2.0 * PI);
        assert!((f - limit).abs() / limit < 1e-4);
        assert!((undamped_frequency(10.0, 0.6) - 12.5).abs() < 1e-12);
        assert_eq!(log_decrement(2.0, 1.0), 2f64.ln());
    }
}
