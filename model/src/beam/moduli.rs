//! Pressure-equivalent moduli of the inflated tube, Eqs. (2.18)–(2.19).
//!
//! The axial force of the pressure on the end caps, P = p A_0 with A_0 = π r_0², adds to
//! the wall stiffness as if the moduli were raised by P / S_0 (S_0 = 2π r_0 t_0 the wall
//! area). Pass the pre-stressed tube ([`prestressed_tube`](super::prestress::prestressed_tube))
//! for the reference configuration, or the nominal tube where the change is negligible.

use super::section::{enclosed_area, wall_area};
use super::tube::Tube;

/// Shear correction coefficient j of a thin circular tube, 0.5 (Sec. 2.3.2, from ref. 78 of the thesis).
pub const SHEAR_CORRECTION_THIN_TUBE: f64 = 0.5;

/// The pressure stress p A_0 / S_0 = p r / (2 t), Pa.
pub fn pressure_stress(tube: &Tube, pressure: f64) -> f64 {
    pressure * enclosed_area(tube) / wall_area(tube)
}

/// Equivalent Young's modulus E_p(p) = E_x + p A_0 / S_0, Eq. (2.18), Pa.
pub fn equivalent_young_modulus(tube: &Tube, pressure: f64) -> f64 {
    tube.wall.e_x + pressure_stress(tube, pressure)
}

/// Equivalent shear modulus G_p(p) = j G + p A_0 / S_0, Eq. (2.19), Pa, with shear
/// correction `shear_correction` = j ([`SHEAR_CORRECTION_THIN_TUBE`] = 0.5 in the thesis).
pub fn equivalent_shear_modulus(tube: &Tube, pressure: f64, shear_correction: f64) -> f64 {
    shear_correction * tube.wall.shear_modulus + pressure_stress(tube, pressure)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::tube::Wall;

    #[test]
    fn equivalent_moduli() {
        let wall = Wall::new(400e6, 300e6, 0.2, 150e6, 1400.0).unwrap();
        let t = Tube::new(0.055, 0.0005, 0.6, wall).unwrap();
        let p = 40e3;
        let s = p * 0.055 / (2.0 * 0.0005);
        assert!((pressure_stress(&t, p) - s).abs() < 1e-6);
        assert!((equivalent_young_modulus(&t, p) - (400e6 + s)).abs() < 1e-3);
        assert!(
            (equivalent_shear_modulus(&t, p, SHEAR_CORRECTION_THIN_TUBE) - (75e6 + s)).abs() < 1e-3
        );
        assert_eq!(equivalent_young_modulus(&t, 0.0), 400e6);
    }
}
