//! Veldman's post-wrinkling model of the inflated cantilever (Sec. 2.3.3,
//! Eqs. 2.31–2.37, Figs. 2.11–2.12).
//!
//! Beyond the wrinkling moment a wrinkled sector of opening angle θ_w (Fig. 2.6) carries
//! no axial stress. Equilibrium of the taut and wrinkled regions gives (Eq. 2.34)
//!
//! M = g(θ_w) · M_c / 2,  g(θ) = (π − θ + cos θ sin θ) / (sin θ + (π − θ) cos θ),
//!
//! where M_c is Veldman's collapse moment (Eq. 2.14): the bracket of Eq. (2.34) is M_c / π,
//! and g rises monotonically from g(0) = 1 (so M_w = M_c/2, Eq. 2.35) to g(π) = 2 (collapse,
//! wrinkles over half the section). The curvature in the wrinkled region is
//! κ = M / (E_x t r³ h(θ_w)), h(θ) = π − θ + cos θ sin θ (Eq. 2.36), which is the taut
//! κ = M / (π E_x t r³) (Eq. 2.37) at θ_w = 0, so κ is continuous at M_w; κ → ∞ as M → M_c.
//!
//! The thesis writes the elastic curve as d²y/dx² = 1/κ (Eq. 2.38); with κ = M/(E I) the
//! curvature itself, the relation is d²y/dx² = κ, which is what is integrated here.
//!
//! [`wrinkle_angle`] solves Eq. (2.34) for any collapse moment (any formulation), by
//! bisection on the monotone g: no panics, an error for M ≥ M_c.

use std::f64::consts::PI;

use super::collapse::collapse_veldman;
use super::error::{non_negative, BeamError};
use super::tube::Tube;

/// u = π − θ below which the series forms of g, h are used (cancellation in the direct
/// formulas near θ = π).
const SERIES_LIMIT: f64 = 0.5;

/// h(θ) = π − θ + cos θ sin θ, the taut-section factor of Eqs. (2.31), (2.36); h(0) = π,
/// h(π) = 0. Computed without cancellation near θ = π.
pub fn taut_factor(theta: f64) -> f64 {
    let u = PI - theta;
    if u < SERIES_LIMIT {
        // h = u − sin(2u)/2 = (x − sin x)/2 with x = 2u.
        let x = 2.0 * u;
        let mut term = x.powi(3) / 6.0;
        let mut sum = 0.0;
        let mut k = 1;
        while k < 20 {
            sum += term;
            let n = (2 * k + 2) as f64;
            term *= -x * x / (n * (n + 1.0));
            k += 1;
        }
        0.5 * sum
    } else {
        u + theta.cos() * theta.sin()
    }
}

/// sin θ + (π − θ) cos θ, the denominator of g; π at θ = 0, 0 at θ = π, computed without
/// cancellation near θ = π.
fn wrinkle_denominator(theta: f64) -> f64 {
    let u = PI - theta;
    if u < SERIES_LIMIT {
        // sin u − u cos u = Σ_{k≥1} (−1)^(k+1) 2k u^(2k+1) / (2k+1)!
        let mut power_over_fact = u.powi(3) / 6.0; // u^(2k+1)/(2k+1)! for k = 1
        let mut sum = 0.0;
        let mut k = 1;
        while k < 20 {
            let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
            sum += sign * 2.0 * k as f64 * power_over_fact;
            let n = (2 * k + 2) as f64;
            power_over_fact *= u * u / (n * (n + 1.0));
            k += 1;
        }
        sum
    } else {
        theta.sin() + u * theta.cos()
    }
}

/// g(θ) of Eq. (2.34) (the right-hand side of Eq. 2.31 divided by π/2): g(0) = 1,
/// g(π) = 2 (limit), monotone in between. `theta` is clamped to [0, π].
pub fn wrinkle_moment_ratio(theta: f64) -> f64 {
    let theta = theta.clamp(0.0, PI);
    if PI - theta < 1e-300 {
        return 2.0;
    }
    taut_factor(theta) / wrinkle_denominator(theta)
}

/// Wrinkle opening angle θ_w for a bending moment `moment` (magnitude used) given the
/// collapse moment `collapse` (Eq. 2.34 written as M = g(θ_w) M_c / 2): θ_w = 0 for
/// |M| ≤ M_c/2, and the unique θ_w ∈ (0, π) with g(θ_w) = 2|M|/M_c for M_c/2 < |M| < M_c.
///
/// Errors: [`BeamError::Collapsed`] if |M| ≥ M_c (also for M_c ≤ 0, e.g. a membrane at
/// p = 0), [`BeamError::NotFinite`] for NaN input.
pub fn wrinkle_angle(moment: f64, collapse: f64) -> Result<f64, BeamError> {
    let m = moment.abs();
    if !m.is_finite() {
        return Err(BeamError::NotFinite {
            field: "bending moment",
            value: moment,
        });
    }
    if !collapse.is_finite() {
        return Err(BeamError::NotFinite {
            field: "collapse moment",
            value: collapse,
        });
    }
    if m >= collapse {
        return Err(BeamError::Collapsed {
            moment: m,
            collapse,
        });
    }
    let target = 2.0 * m / collapse;
    if target <= 1.0 {
        return Ok(0.0);
    }
    // Bracketed bisection: g(lo) < target <= g(hi) with g monotone increasing.
    let (mut lo, mut hi) = (0.0_f64, PI);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if wrinkle_moment_ratio(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Wrinkle opening angle θ_w at bending moment `moment` in `tube` at `pressure`,
/// Veldman's Eq. (2.34) (M_c from Eq. 2.14). See [`wrinkle_angle`].
pub fn veldman_wrinkle_angle(tube: &Tube, pressure: f64, moment: f64) -> Result<f64, BeamError> {
    wrinkle_angle(moment, collapse_veldman(tube, pressure))
}

/// Curvature of the section at bending moment `moment`, Eqs. (2.36)–(2.37), 1/m, with the
/// sign of `moment`: κ = M / (E_x t r³ h(θ_w)), h(0) = π (taut, M ≤ M_w). M_c from
/// Veldman's Eq. (2.14). Errors as [`wrinkle_angle`].
pub fn veldman_curvature(tube: &Tube, pressure: f64, moment: f64) -> Result<f64, BeamError> {
    let theta = veldman_wrinkle_angle(tube, pressure, moment)?;
    Ok(moment / (tube.wall.e_x * tube.thickness * tube.radius.powi(3) * taut_factor(theta)))
}

/// Tip deflection of the cantilever under tip force `force` with Veldman's post-wrinkling
/// curvature (the load–deflection curve of Fig. 2.12), m.
///
/// With M(x) = F (L − x), the unit-load (moment-area) integral v(L) = ∫_0^L κ(M(x)) (L − x) dx
/// is evaluated: exactly over the taut part (κ linear in M), by adaptive Simpson over the
/// wrinkled part near the root. Errors: [`BeamError::Collapsed`] if |F| L ≥ M_c.
pub fn veldman_tip_deflection(tube: &Tube, pressure: f64, force: f64) -> Result<f64, BeamError> {
    let f = force.abs();
    if !f.is_finite() {
        return Err(BeamError::NotFinite {
            field: "tip force",
            value: force,
        });
    }
    let l = tube.length;
    let m_c = collapse_veldman(tube, pressure);
    if f * l >= m_c {
        return Err(BeamError::Collapsed {
            moment: f * l,
            collapse: m_c,
        });
    }
    let ei = PI * tube.wall.e_x * tube.thickness * tube.radius.powi(3);
    // s = L − x, distance from the tip; taut for s ≤ s_w.
    let s_w = if f > 0.0 { (0.5 * m_c / f).min(l) } else { l };
    let taut = f * s_w.powi(3) / (3.0 * ei);
    if s_w >= l {
        return Ok(taut.copysign(force));
    }
    let integrand = |s: f64| -> f64 {
        // κ(F s) s; s < L so F s < M_c: the curvature exists.
        veldman_curvature(tube, pressure, f * s).map_or(f64::NAN, |k| k * s)
    };
    let wrinkled = adaptive_simpson(&integrand, s_w, l, 1e-10 * (taut + 1e-12), 14);
    if !wrinkled.is_finite() {
        return Err(BeamError::Collapsed {
            moment: f * l,
            collapse: m_c,
        });
    }
    Ok((taut + wrinkled).copysign(force))
}

/// One point of the load–deflection curve (Fig. 2.12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadDeflectionPoint {
    /// Tip force F, N.
    pub force: f64,
    /// Tip deflection v(L), m.
    pub tip_deflection: f64,
    /// Wrinkle opening angle at the root θ_w(F L), rad.
    pub root_wrinkle_angle: f64,
}

/// Veldman load–deflection curve (Fig. 2.12): `samples` tip forces evenly spaced in
/// [0, `max_fraction` · M_c / L], `max_fraction` in (0, 1).
pub fn veldman_load_deflection(
    tube: &Tube,
    pressure: f64,
    samples: usize,
    max_fraction: f64,
) -> Result<Vec<LoadDeflectionPoint>, BeamError> {
    if samples < 2 {
        return Err(BeamError::TooFew {
            field: "samples",
            value: samples,
            min: 2,
        });
    }
    non_negative("max_fraction", max_fraction)?;
    if max_fraction >= 1.0 || max_fraction == 0.0 {
        return Err(BeamError::NotPositive {
            field: "max_fraction (expected in (0, 1))",
            value: max_fraction,
        });
    }
    let f_max = max_fraction * collapse_veldman(tube, pressure) / tube.length;
    (0..samples)
        .map(|i| {
            let force = f_max * i as f64 / (samples - 1) as f64;
            Ok(LoadDeflectionPoint {
                force,
                tip_deflection: veldman_tip_deflection(tube, pressure, force)?,
                root_wrinkle_angle: veldman_wrinkle_angle(tube, pressure, force * tube.length)?,
            })
        })
        .collect()
}

/// One point of the elastic curve of the cantilever (Fig. 2.11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticCurvePoint {
    /// Distance from the clamped end x, m.
    pub x: f64,
    /// Deflection y(x), m.
    pub deflection: f64,
    /// Bending moment M(x) = F (L − x), N·m.
    pub moment: f64,
    /// Wrinkle opening angle θ_w(x), rad.
    pub wrinkle_angle: f64,
}

/// Elastic curve of the cantilever under tip force `force` with Veldman's curvature
/// (Fig. 2.11): `points` ≥ 2 stations evenly spaced on [0, L]; d²y/dx² = κ(M(x)) (see the
/// module doc on Eq. 2.38) integrated twice from y(0) = y'(0) = 0 by the trapezoidal rule
/// (second order in the spacing). Errors: [`BeamError::Collapsed`] if |F| L ≥ M_c.
pub fn veldman_elastic_curve(
    tube: &Tube,
    pressure: f64,
    force: f64,
    points: usize,
) -> Result<Vec<ElasticCurvePoint>, BeamError> {
    if points < 2 {
        return Err(BeamError::TooFew {
            field: "points",
            value: points,
            min: 2,
        });
    }
    let l = tube.length;
    let h = l / (points - 1) as f64;
    let mut out = Vec::with_capacity(points);
    let (mut slope, mut y, mut prev_kappa) = (0.0, 0.0, 0.0);
    for i in 0..points {
        let x = i as f64 * h;
        let moment = force * (l - x);
        let wrinkle_angle = veldman_wrinkle_angle(tube, pressure, moment)?;
        let kappa = veldman_curvature(tube, pressure, moment)?;
        if i > 0 {
            let new_slope = slope + 0.5 * h * (prev_kappa + kappa);
            y += 0.5 * h * (slope + new_slope);
            slope = new_slope;
        }
        prev_kappa = kappa;
        out.push(ElasticCurvePoint {
            x,
            deflection: y,
            moment,
            wrinkle_angle,
        });
    }
    Ok(out)
}

/// Adaptive Simpson quadrature with an absolute tolerance and a depth limit (no panics;
/// returns NaN if the integrand does).
fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    let fa = f(a);
    let fb = f(b);
    let m = 0.5 * (a + b);
    let fm = f(m);
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    simpson_step(f, a, b, fa, fm, fb, whole, tol, depth)
}

#[allow(clippy::too_many_arguments)]
fn simpson_step(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let lm = 0.5 * (a + m);
    let rm = 0.5 * (m + b);
    let flm = f(lm);
    let frm = f(rm);
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if !delta.is_finite() {
        return f64::NAN;
    }
    if depth == 0 || delta.abs() <= 15.0 * tol {
        left + right + delta / 15.0
    } else {
        simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)
            + simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratio_is_monotone_from_one_to_two() {
        let n = 20000;
        let mut prev = wrinkle_moment_ratio(0.0);
        assert!((prev - 1.0).abs() < 1e-15);
        for i in 1..=n {
            let g = wrinkle_moment_ratio(PI * i as f64 / n as f64);
            assert!(g >= prev, "g not monotone at i = {i}: {g} < {prev}");
            prev = g;
        }
        assert!((prev - 2.0).abs() < 1e-12);
        // series and direct branches agree at the switch
        let t = PI - SERIES_LIMIT;
        let direct_h = (PI - t) + t.cos() * t.sin();
        let direct_d = t.sin() + (PI - t) * t.cos();
        assert!((taut_factor(t) - direct_h).abs() < 1e-14);
        assert!((wrinkle_denominator(t) - direct_d).abs() < 1e-14);
    }

    #[test]
    fn angle_inverts_ratio() {
        let m_c = 30.0;
        for &theta in &[0.1, 0.5, 1.0, 2.0, 3.0, 3.1, PI - 1e-3] {
            let m = wrinkle_moment_ratio(theta) * m_c / 2.0;
            let back = wrinkle_angle(m, m_c).unwrap();
            assert!((back - theta).abs() < 1e-7, "{theta} -> {back}");
        }
        assert_eq!(wrinkle_angle(14.0, m_c).unwrap(), 0.0);
        assert!(matches!(
            wrinkle_angle(30.0, m_c),
            Err(BeamError::Collapsed { .. })
        ));
        assert!(matches!(
            wrinkle_angle(f64::NAN, m_c),
            Err(BeamError::NotFinite { .. })
        ));
        assert!(matches!(
            wrinkle_angle(1.0, 0.0),
            Err(BeamError::Collapsed { .. })
        ));
    }

    /// The adaptive quadrature of the load–deflection curve agrees with a fine composite
    /// Simpson rule of the same integral, also close to collapse.
    #[test]
    fn tip_deflection_matches_fine_quadrature() {
        use crate::beam::tube::Wall;
        let wall = Wall::isotropic(400e6, 0.2, 1400.0).unwrap();
        let tube = Tube::new(0.055, 0.0005, 0.6, wall).unwrap();
        let p = 50e3;
        let m_c = collapse_veldman(&tube, p);
        for frac in [0.6, 0.9, 0.99] {
            let f = frac * m_c / tube.length;
            let v = veldman_tip_deflection(&tube, p, f).unwrap();
            let n = 20_000;
            let h = tube.length / n as f64;
            let g = |s: f64| veldman_curvature(&tube, p, f * s).unwrap() * s;
            let mut sum = g(0.0) + g(tube.length);
            for i in 1..n {
                sum += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i as f64 * h);
            }
            let fine = sum * h / 3.0;
            assert!((v - fine).abs() < 1e-6 * fine, "F = {f}: {v} vs {fine}");
        }
    }

    /// The elastic curve ends at the tip deflection of the load–deflection curve, and is
    /// the Euler–Bernoulli curve F/(EI)(L x²/2 − x³/6) below wrinkling.
    #[test]
    fn elastic_curve_matches_closed_form_and_tip() {
        use crate::beam::tube::Wall;
        let wall = Wall::isotropic(400e6, 0.2, 1400.0).unwrap();
        let tube = Tube::new(0.055, 0.0005, 0.6, wall).unwrap();
        let p = 50e3;
        let l = tube.length;
        let m_c = collapse_veldman(&tube, p);
        let ei = PI * 400e6 * 0.0005 * 0.055f64.powi(3);
        let f = 0.4 * m_c / l;
        let curve = veldman_elastic_curve(&tube, p, f, 401).unwrap();
        for pt in &curve {
            let exact = f / ei * (l * pt.x * pt.x / 2.0 - pt.x.powi(3) / 6.0);
            assert!((pt.deflection - exact).abs() <= 1e-5 * (f * l.powi(3) / (3.0 * ei)));
            assert_eq!(pt.wrinkle_angle, 0.0);
        }
        let f = 0.8 * m_c / l;
        let curve = veldman_elastic_curve(&tube, p, f, 801).unwrap();
        let tip = veldman_tip_deflection(&tube, p, f).unwrap();
        let last = curve.last().unwrap();
        assert!(
            (last.deflection - tip).abs() < 1e-3 * tip,
            "{} vs {tip}",
            last.deflection
        );
        assert!(curve[0].wrinkle_angle > 0.0 && last.wrinkle_angle == 0.0);
        assert!(veldman_elastic_curve(&tube, p, m_c / l, 11).is_err());
    }
}
