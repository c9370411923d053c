//! Pre-stressed (reference) geometry of the inflated tube, Eqs. (2.28)–(2.30).
//!
//! The thesis formulas are the small-strain solution of an isotropic closed thin tube
//! (σ_x = p r / (2t), σ_θ = p r / t). For an orthotropic [`Wall`](super::tube::Wall) they are
//! evaluated with E = `wall.e_x` and ν = `wall.nu_xtheta` (an assumption: the thesis gives
//! only the isotropic form).

use super::tube::Tube;

/// Pre-stressed length L_0 = L_∅ (1 + (1 − 2ν)/2 · p r_∅ / (E t_∅)), Eq. (2.28), m.
pub fn prestressed_length(tube: &Tube, pressure: f64) -> f64 {
    let nu = tube.wall.nu_xtheta;
    tube.length * (1.0 + 0.5 * (1.0 - 2.0 * nu) * hoop_strain_scale(tube, pressure))
}

/// Pre-stressed radius r_0 = r_∅ (1 + (2 − ν)/2 · p r_∅ / (E t_∅)), Eq. (2.29), m.
pub fn prestressed_radius(tube: &Tube, pressure: f64) -> f64 {
    let nu = tube.wall.nu_xtheta;
    tube.radius * (1.0 + 0.5 * (2.0 - nu) * hoop_strain_scale(tube, pressure))
}

/// Pre-stressed thickness t_0 = t_∅ − (3ν/E) · p r_∅ / 2, Eq. (2.30), m.
pub fn prestressed_thickness(tube: &Tube, pressure: f64) -> f64 {
    let w = &tube.wall;
    tube.thickness - 3.0 * w.nu_xtheta / w.e_x * pressure * tube.radius * 0.5
}

/// The tube in its pre-stressed reference configuration Ω_0 (Eqs. 2.28–2.30); same wall.
pub fn prestressed_tube(tube: &Tube, pressure: f64) -> Tube {
    Tube {
        radius: prestressed_radius(tube, pressure),
        thickness: prestressed_thickness(tube, pressure),
        length: prestressed_length(tube, pressure),
        wall: tube.wall,
    }
}

/// p r_∅ / (E t_∅), the hoop strain scale shared by Eqs. (2.28)–(2.29).
fn hoop_strain_scale(tube: &Tube, pressure: f64) -> f64 {
    pressure * tube.radius / (tube.wall.e_x * tube.thickness)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::tube::Wall;

    /// Eqs. (2.28)–(2.30) are the isotropic thin-tube strains ε_x = (σ_x − ν σ_θ)/E,
    /// ε_θ = (σ_θ − ν σ_x)/E, ε_t = −ν (σ_x + σ_θ)/E with σ_x = pr/(2t), σ_θ = pr/t.
    #[test]
    fn prestress_matches_membrane_strains() {
        let wall = Wall::isotropic(400e6, 0.2, 1400.0).unwrap();
        let tube = Tube::new(0.055, 0.0005, 0.6, wall).unwrap();
        let p = 50e3;
        let (e, nu) = (400e6, 0.2);
        let sx = p * tube.radius / (2.0 * tube.thickness);
        let st = p * tube.radius / tube.thickness;
        let ex = (sx - nu * st) / e;
        let et = (st - nu * sx) / e;
        let ez = -nu * (sx + st) / e;
        let l0 = prestressed_length(&tube, p);
        let r0 = prestressed_radius(&tube, p);
        let t0 = prestressed_thickness(&tube, p);
        assert!((l0 / tube.length - 1.0 - ex).abs() < 1e-12);
        assert!((r0 / tube.radius - 1.0 - et).abs() < 1e-12);
        assert!((t0 / tube.thickness - 1.0 - ez).abs() < 1e-12);
        // and the pre-stressed tube grows: radius and length up, thickness down.
        let t = prestressed_tube(&tube, p);
        assert!(t.radius > tube.radius && t.length > tube.length && t.thickness < tube.thickness);
    }
}
