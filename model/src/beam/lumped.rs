//! Lumped-parameter (LPM) and pseudo-rigid-body (PRBM) models of the inflated link
//! (Sec. 2.4.1, Eqs. 2.39–2.42, the L/3 PRBM variant; Sec. 3.2.1 stiffness scaling).
//!
//! The chain of [`chain_tip_deflection`] and [`chain_first_frequency`] is the one of
//! Fig. 2.13: n rigid segments of length ℓ = L/n, a rotational spring k_n = EI/ℓ
//! (Eq. 2.42) at the middle point of each segment, x_i = (i − ½) ℓ, i = 1..n; the part
//! from the clamp to x_1 is rigid with the base. Small rotations.

use nalgebra::DMatrix;

use super::cantilever::bending_rigidity;
use super::error::{positive, BeamError};
use super::section::second_moment;
use super::tube::Tube;

/// Single-element LPM stiffness, spring at L_0/2: k = (F L_0/2)/δ(L_0) = E_p I_0 / L_0,
/// Eq. (2.39), N·m/rad.
pub fn lpm_single_stiffness(tube: &Tube, pressure: f64) -> f64 {
    bending_rigidity(tube, pressure) / tube.length
}

/// Single-element LPM tip rotation δ = F L_0² / (2 E_p I_0), Eq. (2.40), rad (the exact
/// cantilever rotation, Eq. 2.23).
pub fn lpm_single_tip_rotation(tube: &Tube, pressure: f64, force: f64) -> f64 {
    force * tube.length.powi(2) / (2.0 * bending_rigidity(tube, pressure))
}

/// Single-element LPM tip deflection, m: the hinge at L_0/2 rotated by δ (Eq. 2.40) moves
/// the tip by δ · L_0/2 = F L_0³ / (4 E_p I_0).
///
/// Eq. (2.41) prints F L_0³ / (2 E_p I_0), i.e. δ · L_0 (a lever of the whole length); the
/// geometry of the model gives half of it, which is what is returned (and what
/// [`chain_tip_deflection`] gives for n = 1).
pub fn lpm_single_tip_deflection(tube: &Tube, pressure: f64, force: f64) -> f64 {
    lpm_single_tip_rotation(tube, pressure, force) * tube.length / 2.0
}

/// Stiffness of one of `segments` LPM springs, k_n = E_p I_0 / ℓ_0 with ℓ_0 = L_0 / n,
/// Eq. (2.42), N·m/rad.
pub fn lpm_segment_stiffness(
    tube: &Tube,
    pressure: f64,
    segments: usize,
) -> Result<f64, BeamError> {
    check_segments(segments)?;
    Ok(bending_rigidity(tube, pressure) * segments as f64 / tube.length)
}

/// Position of the PRBM hinge of the L/3 variant from the clamp, l_1 = L/3, m.
pub fn prbm_third_hinge_position(tube: &Tube) -> f64 {
    tube.length / 3.0
}

/// PRBM L/3 variant stiffness k = 4 E_p I / (3 L), N·m/rad (Sec. 2.4.1): with the hinge at
/// L/3 it gives the exact tip rotation F L²/(2EI) and, with the lever 2L/3, the exact
/// Euler–Bernoulli tip deflection F L³/(3EI).
pub fn prbm_third_stiffness(tube: &Tube, pressure: f64) -> f64 {
    4.0 * bending_rigidity(tube, pressure) / (3.0 * tube.length)
}

/// PRBM L/3 variant: hinge rotation δ = F (2L/3) / k and tip deflection (2L/3) sin δ under a
/// tip force `force`; returns (δ rad, v m).
pub fn prbm_third_tip_response(tube: &Tube, pressure: f64, force: f64) -> (f64, f64) {
    let lever = tube.length - prbm_third_hinge_position(tube);
    let delta = force * lever / prbm_third_stiffness(tube, pressure);
    (delta, lever * delta.sin())
}

/// PRBM stiffness scaled from one link to another of the same material and length by the
/// second moments of area, k_to = k_from · I_to / I_from (Sec. 3.2.1, k = EI/ℓ), N·m/rad.
pub fn scale_stiffness_by_inertia(k_from: f64, from: &Tube, to: &Tube) -> f64 {
    k_from * second_moment(to) / second_moment(from)
}

/// Hinge positions x_i = (i − ½) L/n of the lumped chain, m.
pub fn chain_hinge_positions(length: f64, segments: usize) -> Vec<f64> {
    let ell = length / segments as f64;
    (1..=segments).map(|i| (i as f64 - 0.5) * ell).collect()
}

/// Static tip deflection of the lumped chain (module doc) under a tip force, small
/// rotations: each hinge turns by F (L − x_i)/k_n, the tip moves by Σ F (L − x_i)²/k_n, m.
/// Converges to F L³/(3EI) as n grows (the sum is F L³/(EI) (1/3 − 1/(12 n²))).
pub fn chain_tip_deflection(
    ei: f64,
    length: f64,
    segments: usize,
    force: f64,
) -> Result<f64, BeamError> {
    check_segments(segments)?;
    positive("bending rigidity EI", ei)?;
    positive("length", length)?;
    let k_n = ei * segments as f64 / length;
    Ok(chain_hinge_positions(length, segments)
        .into_iter()
        .map(|x| force * (length - x).powi(2) / k_n)
        .sum())
}

/// First natural frequency of the lumped chain (module doc), Hz, with uniform line mass
/// `mu` (kg/m) over the whole length and an optional point mass `tip_mass` (kg) at the tip.
///
/// Generalised coordinates: the hinge rotations. The transverse displacement is
/// y(x) = Σ_{x_i < x} δ_i (x − x_i), so the mass matrix is
/// M_ij = μ ∫_{max(x_i,x_j)}^L (x − x_i)(x − x_j) dx + m_tip (L − x_i)(L − x_j) and the
/// stiffness K = k_n 𝟙; ω₁² = k_n / λ_max(M). Converges to the Euler–Bernoulli
/// (1.8751²/2π) √(EI/(μL⁴)) as n grows.
pub fn chain_first_frequency(
    ei: f64,
    mu: f64,
    length: f64,
    segments: usize,
    tip_mass: f64,
) -> Result<f64, BeamError> {
    check_segments(segments)?;
    positive("bending rigidity EI", ei)?;
    positive("mass per length", mu)?;
    positive("length", length)?;
    super::error::non_negative("tip mass", tip_mass)?;
    let x = chain_hinge_positions(length, segments);
    let n = segments;
    let m = DMatrix::from_fn(n, n, |i, j| {
        let a = x[i].max(x[j]);
        let d = (x[i] - x[j]).abs();
        let rest = length - a;
        mu * (rest.powi(3) / 3.0 + d * rest.powi(2) / 2.0)
            + tip_mass * (length - x[i]) * (length - x[j])
    });
    let eigen = m.symmetric_eigen();
    let lambda_max = eigen
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if !(lambda_max.is_finite() && lambda_max > 0.0) {
        return Err(BeamError::Eigen { segments });
    }
    let k_n = ei * n as f64 / length;
    Ok((k_n / lambda_max).sqrt() / (2.0 * std::f64::consts::PI))
}

/// Hinge moment of the PRBM with saturation at the collapse moment (Sec. 3.2.1,
/// Fig. 3.15): M(δ) = sign(δ) · min(k |δ|, M_max), N·m — linear with stiffness `stiffness`
/// (N·m/rad) up to `saturation` (N·m, the collapse moment), constant beyond.
pub fn saturated_hinge_moment(stiffness: f64, saturation: f64, deflection: f64) -> f64 {
    (stiffness * deflection.abs())
        .min(saturation.abs())
        .copysign(deflection)
}

/// Tangent stiffness dM/dδ of [`saturated_hinge_moment`], N·m/rad: k below saturation, 0
/// beyond.
pub fn saturated_hinge_tangent(stiffness: f64, saturation: f64, deflection: f64) -> f64 {
    if stiffness * deflection.abs() < saturation.abs() {
        stiffness
    } else {
        0.0
    }
}

fn check_segments(segments: usize) -> Result<(), BeamError> {
    if segments == 0 {
        Err(BeamError::TooFew {
            field: "segments",
            value: segments,
            min: 1,
        })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation() {
        let (k, m) = (388.0, 12.3);
        assert_eq!(saturated_hinge_moment(k, m, 0.01), 3.88);
        assert_eq!(saturated_hinge_moment(k, m, -0.01), -3.88);
        assert_eq!(saturated_hinge_moment(k, m, 0.5), 12.3);
        assert_eq!(saturated_hinge_moment(k, m, -0.5), -12.3);
        assert_eq!(saturated_hinge_tangent(k, m, 0.01), k);
        assert_eq!(saturated_hinge_tangent(k, m, 0.5), 0.0);
    }

    #[test]
    fn hinge_positions_and_segment_stiffness() {
        let x = chain_hinge_positions(1.0, 4);
        assert_eq!(x, vec![0.125, 0.375, 0.625, 0.875]);
        assert!(chain_first_frequency(1.0, 1.0, 1.0, 3, -1.0).is_err());
        assert!(chain_first_frequency(1.0, 0.0, 1.0, 3, 0.0).is_err());
        let tube = Tube::new(
            0.055,
            0.0005,
            0.6,
            crate::beam::tube::Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
        )
        .unwrap();
        let p = 30e3;
        // Eq. (2.42) with n = 1 is Eq. (2.39); k_n grows linearly with n
        let k1 = lpm_segment_stiffness(&tube, p, 1).unwrap();
        assert!((k1 - lpm_single_stiffness(&tube, p)).abs() < 1e-12 * k1);
        let k10 = lpm_segment_stiffness(&tube, p, 10).unwrap();
        assert!((k10 - 10.0 * k1).abs() < 1e-12 * k10);
        assert!(lpm_segment_stiffness(&tube, p, 0).is_err());
        // single element: Eq. (2.39) k with the moment F L/2 at the hinge gives Eq. (2.40)
        let f = 3.0;
        assert!((f * tube.length / 2.0 / k1 - lpm_single_tip_rotation(&tube, p, f)).abs() < 1e-15);
        assert!((prbm_third_hinge_position(&tube) - 0.2).abs() < 1e-15);
        assert!(
            (prbm_third_stiffness(&tube, p) - 4.0 / 3.0 * lpm_single_stiffness(&tube, p)).abs()
                < 1e-9
        );
    }
}
