//! Pressurised cantilever under a tip force F (Sec. 2.3.2, Eqs. 2.20–2.27).
//!
//! Linear Timoshenko beam with the equivalent moduli E_p, G_p (Eqs. 2.18–2.19), valid
//! while the root moment F L ≤ M_w (Eq. 2.17). All functions use the geometry of the tube
//! passed in: give the pre-stressed tube for the reference configuration (L_0, r_0, t_0).
//! The shear correction is j = [`SHEAR_CORRECTION_THIN_TUBE`].

use super::moduli::{
    equivalent_shear_modulus, equivalent_young_modulus, SHEAR_CORRECTION_THIN_TUBE,
};
use super::section::{second_moment, wall_area};
use super::tube::Tube;

/// Bending stiffness E_p I_0, N·m².
pub fn bending_rigidity(tube: &Tube, pressure: f64) -> f64 {
    equivalent_young_modulus(tube, pressure) * second_moment(tube)
}

/// Shear rigidity G_p S_0 (j = 0.5), N.
pub fn shear_rigidity(tube: &Tube, pressure: f64) -> f64 {
    equivalent_shear_modulus(tube, pressure, SHEAR_CORRECTION_THIN_TUBE) * wall_area(tube)
}

/// Deflection along the beam v(x) = F/(E_p I_0) (L_0 x²/2 − x³/6) + F x/(G_p S_0),
/// Eq. (2.20), m. `x` from the clamped end.
pub fn deflection_at(tube: &Tube, pressure: f64, force: f64, x: f64) -> f64 {
    let l = tube.length;
    force / bending_rigidity(tube, pressure) * (l * x * x / 2.0 - x.powi(3) / 6.0)
        + force * x / shear_rigidity(tube, pressure)
}

/// Rotation along the beam δ(x) = F/(E_p I_0) (L_0 x − x²/2), Eq. (2.21), rad.
pub fn rotation_at(tube: &Tube, pressure: f64, force: f64, x: f64) -> f64 {
    force / bending_rigidity(tube, pressure) * (tube.length * x - x * x / 2.0)
}

/// Tip deflection v(L_0) = F L_0³/(3 E_p I_0) + F L_0/(G_p S_0), Eq. (2.22) (= 2.25), m.
pub fn tip_deflection(tube: &Tube, pressure: f64, force: f64) -> f64 {
    deflection_at(tube, pressure, force, tube.length)
}

/// Euler–Bernoulli tip deflection v(L_0) = F L_0³/(3 E_p I_0), Eq. (2.27), m.
pub fn tip_deflection_euler_bernoulli(tube: &Tube, pressure: f64, force: f64) -> f64 {
    force * tube.length.powi(3) / (3.0 * bending_rigidity(tube, pressure))
}

/// Tip rotation magnitude F L_0²/(2 E_p I_0), Eq. (2.23), rad, with the sign of `force`
/// (the rotation that goes with the deflection, as in Eq. 2.21; Eq. 2.23 prints a minus
/// sign from the convention of Fig. 2.5).
pub fn tip_rotation(tube: &Tube, pressure: f64, force: f64) -> f64 {
    rotation_at(tube, pressure, force, tube.length)
}

/// Shear slenderness α = G_p S_0 L_0² / (E_p I_0), Eq. (2.26); the shear part of the tip
/// deflection is 3/α of the bending part (Eq. 2.25).
pub fn shear_slenderness(tube: &Tube, pressure: f64) -> f64 {
    shear_rigidity(tube, pressure) * tube.length.powi(2) / bending_rigidity(tube, pressure)
}

/// Equivalent rotational stiffness of the cantilever k = F L_0 / δ(L_0) = 2 E_p I_0 / L_0,
/// Eq. (2.24), N·m/rad.
pub fn equivalent_stiffness(tube: &Tube, pressure: f64) -> f64 {
    2.0 * bending_rigidity(tube, pressure) / tube.length
}

/// Minimum pressure for a wrinkle-free tip force, p ≥ 2 F L_0/(π r_0³), Eq. (2.17), Pa.
pub fn minimum_pressure(tube: &Tube, force: f64) -> f64 {
    2.0 * force.abs() * tube.length / (std::f64::consts::PI * tube.radius.powi(3))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::collapse::wrinkling_moment_beam_theory;
    use crate::beam::tube::Wall;
    use std::f64::consts::PI;

    fn tube() -> Tube {
        Tube::new(
            0.055,
            0.0005,
            0.6,
            Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
        )
        .unwrap()
    }

    /// Eq. (2.25): v = F L³/(3 E_p I)(1 + 3/α) equals Eq. (2.22); the deflection and rotation
    /// of Eqs. (2.20)–(2.21) vanish at the clamp; v and δ are linear in F.
    #[test]
    fn shear_split_and_linearity() {
        let t = tube();
        let (p, f) = (30e3, 4.0);
        let alpha = shear_slenderness(&t, p);
        let v = tip_deflection(&t, p, f);
        let split = tip_deflection_euler_bernoulli(&t, p, f) * (1.0 + 3.0 / alpha);
        assert!((v - split).abs() < 1e-12 * v);
        assert_eq!(deflection_at(&t, p, f, 0.0), 0.0);
        assert_eq!(rotation_at(&t, p, f, 0.0), 0.0);
        assert!((tip_deflection(&t, p, 2.0 * f) - 2.0 * v).abs() < 1e-12 * v);
        // closed-form E_p I: (E + p r/(2t)) π r³ t
        let ei = (400e6 + p * 0.055 / 0.001) * PI * 0.055f64.powi(3) * 0.0005;
        assert!((bending_rigidity(&t, p) - ei).abs() < 1e-9 * ei);
        // thin wall: α = 2 G_p L² / (E_p r²) (S = 2πrt, I = πr³t); 3/α ≈ 6 % for this PVC
        // link with j G = 83 MPa, so shear is not negligible for it
        let g_p = 0.5 * 400e6 / 2.4 + p * 0.055 / 0.001;
        let e_p = 400e6 + p * 0.055 / 0.001;
        let a = 2.0 * g_p * 0.36 / (e_p * 0.055 * 0.055);
        assert!((alpha - a).abs() < 1e-9 * a);
    }

    /// Eq. (2.17) is the pressure at which F L equals the beam-theory M_w of Eq. (2.3).
    #[test]
    fn minimum_pressure_inverts_wrinkling_moment() {
        let t = tube();
        let f = 15.0;
        let p = minimum_pressure(&t, f);
        assert!((wrinkling_moment_beam_theory(&t, p) - f * t.length).abs() < 1e-9);
    }
}
