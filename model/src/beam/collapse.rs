//! Collapse and wrinkling moments of a pressurised tube in bending (Sec. 2.3.1,
//! Eqs. 2.3–2.14, 2.35).
//!
//! Every formulation of the thesis gives the **collapse** moment M_c; the wrinkling
//! moment (onset of the first wrinkle) is M_w = M_c / 2 for all of them: exactly so for the
//! membrane beam theory (Eq. 2.3 is half of Stein's Eq. 2.4) and for Veldman (Eq. 2.35),
//! and by the convention the thesis adopts from ref. 73 of the thesis for the others ("it is common to
//! consider M_c = 2 M_w independently from the approach used").
//!
//! Isotropic formulas (Brazier 2.6, Wood 2.7, Zender 2.10) take E = `wall.e_x` and
//! ν = `wall.nu_xtheta`. Orthotropic ones use ν_θx = ν_xθ E_θ / E_x. `pressure` is the
//! internal pressure relative to the outside, Pa.

use std::f64::consts::{PI, SQRT_2};

use serde::{Deserialize, Serialize};

use super::error::{finite, BeamError};
use super::formulation::Formulation;
use super::tube::Tube;

/// The Brazier coefficient 2√2/9 of Eqs. (2.6)–(2.9), (2.14).
pub const BRAZIER_COEFFICIENT: f64 = 2.0 * SQRT_2 / 9.0;

/// Default Δγ for NASA SP-8007 (Eqs. 2.11–2.13) when no reading of Fig. 2.8 is at hand:
/// 0, i.e. the pressure increase of the buckling coefficient is ignored. The curve of
/// Fig. 2.8 is non-negative, so this is the conservative (lower) value of M_c.
pub const NASA_DEFAULT_DELTA_GAMMA: f64 = 0.0;

/// Wrinkling moment of the membrane beam theory, Eq. (2.3): M_w = π p r³ / 2 (σ_x,min = 0
/// at the root).
pub fn wrinkling_moment_beam_theory(tube: &Tube, pressure: f64) -> f64 {
    0.5 * PI * pressure * tube.radius.powi(3)
}

/// Stein (1961), true membrane, Eq. (2.4): M_c = π p r³.
pub fn collapse_stein(tube: &Tube, pressure: f64) -> f64 {
    PI * pressure * tube.radius.powi(3)
}

/// Wielgosz (2002), Eq. (2.5): M_c = (π/4) π p r³ (design factor π/4 ≈ 0.785 on Stein).
pub fn collapse_wielgosz(tube: &Tube, pressure: f64) -> f64 {
    0.25 * PI * collapse_stein(tube, pressure)
}

/// Brazier (1927), unpressurised isotropic shell, Eq. (2.6):
/// M_c = (2√2/9) E π r t² / √(1 − ν²).
pub fn collapse_brazier(tube: &Tube) -> f64 {
    let w = &tube.wall;
    BRAZIER_COEFFICIENT * w.e_x * PI * tube.radius * tube.thickness.powi(2)
        / (1.0 - w.nu_xtheta * w.nu_xtheta).sqrt()
}

/// Wood (1958), Brazier with internal pressure, Eq. (2.7):
/// M_c = (2√2/9) E π r t² √(1/(1 − ν²) + 4 (p/E) (r/t)³). Note the cube of r/t, as printed
/// (Veldman's Eq. 2.14 uses the square).
pub fn collapse_wood(tube: &Tube, pressure: f64) -> f64 {
    let w = &tube.wall;
    let rt = tube.radius / tube.thickness;
    BRAZIER_COEFFICIENT
        * w.e_x
        * PI
        * tube.radius
        * tube.thickness.powi(2)
        * (1.0 / (1.0 - w.nu_xtheta * w.nu_xtheta) + 4.0 * pressure / w.e_x * rt.powi(3)).sqrt()
}

/// Baruch, Brazier for an orthotropic shell, Eq. (2.8):
/// M_c = (2√2/9) π r t² √(E_x E_θ / (1 − ν_xθ ν_θx)).
pub fn collapse_baruch(tube: &Tube) -> f64 {
    let w = &tube.wall;
    BRAZIER_COEFFICIENT
        * PI
        * tube.radius
        * tube.thickness.powi(2)
        * (w.e_x * w.e_theta / w.poisson_determinant()).sqrt()
}

/// Wood & Baruch combined, Eq. (2.9):
/// M_c = (2√2/9) E_x π r t² √(E_θ/E_x) √(1/(1 − ν_xθ ν_θx) + 4 (p/E_θ) (r/t)²).
///
/// The printed Eq. (2.9) closes the second root before the pressure term; we read it, as
/// Eqs. (2.7), (2.14) and (2.33) are written, with the pressure term under the root. This
/// is exactly the shell term of Veldman's Eq. (2.14), see [`veldman_shell_term`].
pub fn collapse_wood_baruch(tube: &Tube, pressure: f64) -> f64 {
    veldman_shell_term(tube, pressure)
}

/// Zender (1962), Eq. (2.10): M_c = π p r³ + π E r t² / (2 √(3 (1 − ν²))).
pub fn collapse_zender(tube: &Tube, pressure: f64) -> f64 {
    let w = &tube.wall;
    collapse_stein(tube, pressure)
        + PI * w.e_x * tube.radius * tube.thickness.powi(2)
            / (2.0 * (3.0 * (1.0 - w.nu_xtheta * w.nu_xtheta)).sqrt())
}

/// NASA SP-8007 knock-down factor γ = 1 − 0.731 (1 − e^(−φ)), φ = √(r/t) / 16, Eq. (2.12).
/// The thesis states it for r/t < 1500; it is evaluated as is beyond.
pub fn nasa_gamma(tube: &Tube) -> f64 {
    let phi = (tube.radius / tube.thickness).sqrt() / 16.0;
    1.0 - 0.731 * (1.0 - (-phi).exp())
}

/// NASA SP-8007 pressure parameter (p/E) (r/t)², the abscissa of Fig. 2.8 (Eq. 2.12), with
/// E = E_x.
pub fn nasa_pressure_parameter(tube: &Tube, pressure: f64) -> f64 {
    pressure / tube.wall.e_x * (tube.radius / tube.thickness).powi(2)
}

/// NASA SP-8007 for an orthotropic wall, Eq. (2.13) (reduces to Eq. 2.11 when isotropic):
/// M_c = 0.8 π p r³ + π r E_x t² (γ / √(3 (1 − ν_xθ ν_θx)) + Δγ), where `delta_gamma` is
/// read from Fig. 2.8 at [`nasa_pressure_parameter`].
pub fn collapse_nasa(tube: &Tube, pressure: f64, delta_gamma: f64) -> f64 {
    let w = &tube.wall;
    0.8 * collapse_stein(tube, pressure)
        + PI * tube.radius
            * w.e_x
            * tube.thickness.powi(2)
            * (nasa_gamma(tube) / (3.0 * w.poisson_determinant()).sqrt() + delta_gamma)
}

/// Shell term of Veldman's Eq. (2.14) (and Wood & Baruch, Eq. 2.9):
/// (2√2/9) E_x π r t² √(E_θ/E_x) √(1/(1 − ν_xθ ν_θx) + 4 (p/E_θ) (r/t)²). Positive at p = 0.
pub fn veldman_shell_term(tube: &Tube, pressure: f64) -> f64 {
    let w = &tube.wall;
    let rt = tube.radius / tube.thickness;
    BRAZIER_COEFFICIENT
        * w.e_x
        * PI
        * tube.radius
        * tube.thickness.powi(2)
        * (w.e_theta / w.e_x).sqrt()
        * (1.0 / w.poisson_determinant() + 4.0 * pressure / w.e_theta * rt * rt).sqrt()
}

/// Veldman (2005), Eq. (2.14): Wielgosz membrane term (2.5) plus the Wood & Baruch shell term,
/// M_c = (π/4) π p r³ + [`veldman_shell_term`]. Valid for moderately long cylinders
/// (L/r > 20).
pub fn collapse_veldman(tube: &Tube, pressure: f64) -> f64 {
    collapse_wielgosz(tube, pressure) + veldman_shell_term(tube, pressure)
}

/// Collapse moment M_c of `tube` at internal pressure `pressure` (Pa) with formulation `f`,
/// N·m. Eqs. (2.4)–(2.14); NASA uses Δγ = [`NASA_DEFAULT_DELTA_GAMMA`] (call
/// [`collapse_nasa`] to give Δγ).
pub fn collapse_moment(f: Formulation, tube: &Tube, pressure: f64) -> f64 {
    match f {
        Formulation::Stein => collapse_stein(tube, pressure),
        Formulation::Wielgosz => collapse_wielgosz(tube, pressure),
        Formulation::Brazier => collapse_brazier(tube),
        Formulation::Wood => collapse_wood(tube, pressure),
        Formulation::Baruch => collapse_baruch(tube),
        Formulation::WoodBaruch => collapse_wood_baruch(tube, pressure),
        Formulation::Zender => collapse_zender(tube, pressure),
        Formulation::Nasa => collapse_nasa(tube, pressure, NASA_DEFAULT_DELTA_GAMMA),
        Formulation::Veldman => collapse_veldman(tube, pressure),
    }
}

/// Wrinkling moment M_w = M_c / 2 of `tube` at `pressure` with formulation `f`, N·m
/// (Eq. 2.3 for the membrane theory, Eq. 2.35 for Veldman, the convention of ref. 73 for the
/// others; see the module doc).
pub fn wrinkling_moment(f: Formulation, tube: &Tube, pressure: f64) -> f64 {
    0.5 * collapse_moment(f, tube, pressure)
}

/// Collapse-moment settings of a scene: the formulation and, for NASA SP-8007, the Δγ read
/// from Fig. 2.8 (default [`NASA_DEFAULT_DELTA_GAMMA`] = 0, conservative).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CollapseSettings {
    /// The formulation (default Wielgosz, the thesis design rule).
    pub formulation: Formulation,
    /// Δγ of Eqs. (2.11)–(2.13), used only by [`Formulation::Nasa`], -.
    pub nasa_delta_gamma: f64,
}

impl Default for CollapseSettings {
    fn default() -> Self {
        Self {
            formulation: Formulation::default(),
            nasa_delta_gamma: NASA_DEFAULT_DELTA_GAMMA,
        }
    }
}

impl CollapseSettings {
    /// Checks Δγ is finite.
    pub fn validate(&self) -> Result<(), BeamError> {
        finite("collapse.nasa_delta_gamma", self.nasa_delta_gamma)?;
        Ok(())
    }

    /// Collapse moment M_c with these settings, N·m (as [`collapse_moment`], but NASA uses
    /// `nasa_delta_gamma`).
    pub fn collapse_moment(&self, tube: &Tube, pressure: f64) -> f64 {
        match self.formulation {
            Formulation::Nasa => collapse_nasa(tube, pressure, self.nasa_delta_gamma),
            f => collapse_moment(f, tube, pressure),
        }
    }

    /// Wrinkling moment M_w = M_c / 2 with these settings, N·m.
    pub fn wrinkling_moment(&self, tube: &Tube, pressure: f64) -> f64 {
        0.5 * self.collapse_moment(tube, pressure)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::tube::Wall;

    fn tube() -> Tube {
        Tube::new(
            0.055,
            0.0005,
            0.6,
            Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
        )
        .unwrap()
    }

    /// Eq. (2.13) reduces to the isotropic Eq. (2.11) (ν_xθ ν_θx = ν²) and is linear in Δγ.
    #[test]
    fn nasa_isotropic_and_delta_gamma() {
        let t = tube();
        let p = 30e3;
        let (r, th, e, nu) = (0.055f64, 0.0005f64, 400e6, 0.2f64);
        let phi = (r / th).sqrt() / 16.0;
        let gamma = 1.0 - 0.731 * (1.0 - (-phi).exp());
        assert!((nasa_gamma(&t) - gamma).abs() < 1e-15);
        let eq_2_11 = 0.8 * PI * p * r.powi(3)
            + PI * r * e * th * th * (gamma / (3.0 * (1.0 - nu * nu)).sqrt() + 0.1);
        assert!((collapse_nasa(&t, p, 0.1) - eq_2_11).abs() < 1e-12 * eq_2_11);
        let d = collapse_nasa(&t, p, 0.2) - collapse_nasa(&t, p, 0.1);
        assert!((d - 0.1 * PI * r * e * th * th).abs() < 1e-9);
        // settings: default Δγ = 0 is the enum dispatch; a given Δγ is used
        let s = CollapseSettings {
            formulation: Formulation::Nasa,
            nasa_delta_gamma: 0.1,
        };
        assert!((s.collapse_moment(&t, p) - eq_2_11).abs() < 1e-12 * eq_2_11);
        let s0 = CollapseSettings {
            formulation: Formulation::Nasa,
            ..CollapseSettings::default()
        };
        assert_eq!(
            s0.collapse_moment(&t, p),
            collapse_moment(Formulation::Nasa, &t, p)
        );
        assert!(CollapseSettings {
            nasa_delta_gamma: f64::NAN,
            ..CollapseSettings::default()
        }
        .validate()
        .is_err());
    }

    /// Closed forms at r = 55 mm, t = 0.5 mm, E = 400 MPa, ν = 0.2, p = 20 kPa.
    #[test]
    fn closed_forms() {
        let t = tube();
        let p = 20e3;
        let (r, th, e, nu) = (0.055f64, 0.0005f64, 400e6, 0.2f64);
        let c = 2.0 * 2f64.sqrt() / 9.0;
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(collapse_wielgosz(&t, p), PI * PI / 4.0 * p * r.powi(3)) < 1e-14);
        let wood = c
            * e
            * PI
            * r
            * th
            * th
            * (1.0 / (1.0 - nu * nu) + 4.0 * p / e * (r / th).powi(3)).sqrt();
        assert!(rel(collapse_wood(&t, p), wood) < 1e-14);
        let zender =
            PI * p * r.powi(3) + PI * e * r * th * th / (2.0 * (3.0 * (1.0 - nu * nu)).sqrt());
        assert!(rel(collapse_zender(&t, p), zender) < 1e-14);
        // Wood (r/t)^3 is stiffer than Wood & Baruch (r/t)^2 under pressure
        assert!(collapse_wood(&t, p) > collapse_wood_baruch(&t, p));
        assert!(rel(nasa_pressure_parameter(&t, p), p / e * (r / th).powi(2)) < 1e-14);
    }

    /// Orthotropic wall: Baruch uses √(E_x E_θ), and ν_θx by reciprocity.
    #[test]
    fn orthotropic_baruch() {
        let wall = Wall::new(400e6, 100e6, 0.3, 50e6, 1400.0).unwrap();
        let t = Tube::new(0.055, 0.0005, 0.6, wall).unwrap();
        let det: f64 = 1.0 - 0.3 * 0.3 * 100e6 / 400e6;
        let expected =
            BRAZIER_COEFFICIENT * PI * 0.055 * 0.0005f64.powi(2) * (400e6 * 100e6 / det).sqrt();
        assert!((collapse_baruch(&t) - expected).abs() < 1e-12 * expected);
    }
}
