//! Cross-section properties of the thin-walled tube.
//!
//! The thesis uses thin-wall properties throughout (e.g. I = π r³ t in the curvature,
//! Eq. 2.37), so [`second_moment`] and [`polar_moment`] are the thin-wall values about the
//! mid-surface radius; [`second_moment_exact`] gives the exact annulus for comparison
//! (they differ by the factor 1 + t²/(4r²)). The wall area is exact for an annulus of
//! mid-surface radius r: π((r + t/2)² − (r − t/2)²) = 2π r t.

use std::f64::consts::PI;

use super::tube::Tube;

/// Wall cross-section area S = 2π r t (exact for the annulus about the mid-surface), m².
pub fn wall_area(tube: &Tube) -> f64 {
    2.0 * PI * tube.radius * tube.thickness
}

/// Area enclosed by the mid-surface A = π r², on which the pressure acts on the end cap
/// (P = p A, Sec. 2.3.2), m².
pub fn enclosed_area(tube: &Tube) -> f64 {
    PI * tube.radius * tube.radius
}

/// Thin-wall second moment of area about a diameter I = π r³ t, m⁴ (used by the thesis,
/// Eq. 2.37).
pub fn second_moment(tube: &Tube) -> f64 {
    PI * tube.radius.powi(3) * tube.thickness
}

/// Exact annulus second moment π/4 ((r + t/2)⁴ − (r − t/2)⁴) = π r³ t (1 + t²/(4 r²)), m⁴.
pub fn second_moment_exact(tube: &Tube) -> f64 {
    let r_out = tube.radius + 0.5 * tube.thickness;
    let r_in = tube.radius - 0.5 * tube.thickness;
    0.25 * PI * (r_out.powi(4) - r_in.powi(4))
}

/// Thin-wall polar (torsion) constant J = 2π r³ t = 2 I, m⁴.
pub fn polar_moment(tube: &Tube) -> f64 {
    2.0 * second_moment(tube)
}

/// Mass of the wall per unit length μ = ρ · 2π r t, kg/m (the gas is not included).
pub fn mass_per_length(tube: &Tube) -> f64 {
    tube.wall.density * wall_area(tube)
}

/// Internal (gas) volume V = π r² L, taking the mid-surface radius, m³.
pub fn enclosed_volume(tube: &Tube) -> f64 {
    enclosed_area(tube) * tube.length
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::tube::Wall;

    #[test]
    fn thin_wall_and_exact_annulus() {
        let tube = Tube::new(
            0.055,
            0.0005,
            0.6,
            Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
        )
        .unwrap();
        let (r, t) = (0.055f64, 0.0005f64);
        let exact_area = PI * ((r + t / 2.0).powi(2) - (r - t / 2.0).powi(2));
        assert!((wall_area(&tube) - exact_area).abs() < 1e-12 * exact_area);
        let ratio = second_moment_exact(&tube) / second_moment(&tube);
        assert!((ratio - (1.0 + t * t / (4.0 * r * r))).abs() < 1e-12);
        assert_eq!(polar_moment(&tube), 2.0 * second_moment(&tube));
        assert!((mass_per_length(&tube) - 1400.0 * 2.0 * PI * r * t).abs() < 1e-12);
        assert!((enclosed_volume(&tube) - PI * r * r * 0.6).abs() < 1e-15);
    }
}
