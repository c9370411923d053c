//! Pure closed forms for a thin-walled circular tube and an Euler–Bernoulli
//! cantilever, used to size the lumped model and to validate it.

use std::f64::consts::PI;

/// Second moment of area of a thin-walled circular tube, I = π r³ t
/// (thin-wall limit of π (r_o⁴ − r_i⁴)/4; r is the mid-surface radius).
pub fn tube_area_moment(radius: f64, thickness: f64) -> f64 {
    PI * radius.powi(3) * thickness
}

/// Polar moment of area of a thin-walled circular tube, J = 2 π r³ t.
pub fn tube_polar_moment(radius: f64, thickness: f64) -> f64 {
    2.0 * PI * radius.powi(3) * thickness
}

/// Mass per unit length of a thin-walled tube, μ = ρ · 2 π r t.
pub fn tube_mass_per_length(radius: f64, thickness: f64, density: f64) -> f64 {
    density * 2.0 * PI * radius * thickness
}

/// Lumped-parameter bending stiffness of one virtual joint, k = E·I/ℓ
/// (Sec. 2.4.1 "Lumped-Parameter Models", k_n = EI/ℓ with ℓ the cell length).
pub fn lumped_bending_stiffness(ei: f64, cell_length: f64) -> f64 {
    ei / cell_length
}

/// Lumped-parameter torsion stiffness of one virtual joint, k_t = G·J/ℓ.
pub fn lumped_torsion_stiffness(gj: f64, cell_length: f64) -> f64 {
    gj / cell_length
}

/// Stiffness-proportional (Rayleigh) damping c_n = β k_n (Sec. 2.4.1).
pub fn proportional_damping(beta: f64, stiffness: f64) -> f64 {
    beta * stiffness
}

/// Equivalent PRBM stiffness for a joint at l1 = L/3, k = 4EI/(3L) (Sec. 2.4.1).
pub fn prbm_third_length_stiffness(ei: f64, length: f64) -> f64 {
    4.0 * ei / (3.0 * length)
}

/// Euler–Bernoulli cantilever tip deflection under a tip force, v = F L³/(3EI).
pub fn cantilever_tip_deflection(force: f64, length: f64, ei: f64) -> f64 {
    force * length.powi(3) / (3.0 * ei)
}

/// Euler–Bernoulli cantilever tip rotation under a tip force, θ = F L²/(2EI).
pub fn cantilever_tip_rotation(force: f64, length: f64, ei: f64) -> f64 {
    force * length.powi(2) / (2.0 * ei)
}

/// Twist of a uniform shaft under an end torque, φ = T L/(GJ).
pub fn shaft_twist(torque: f64, length: f64, gj: f64) -> f64 {
    torque * length / gj
}

/// First bending eigenvalue of a clamped–free Euler–Bernoulli beam, β₁L.
pub const CANTILEVER_BETA1_L: f64 = 1.875_104_068_711_961;

/// First bending frequency of a clamped–free Euler–Bernoulli beam without tip
/// mass, f₁ = (β₁L)²/(2π) · √(EI/(μ L⁴)), in Hz.
pub fn cantilever_first_frequency(ei: f64, mass_per_length: f64, length: f64) -> f64 {
    CANTILEVER_BETA1_L.powi(2) / (2.0 * PI) * (ei / (mass_per_length * length.powi(4))).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 4 m Vectran tube of the rapier note: EI = 2.894e5, GJ = 2.226e5, μ = 1.4954.
    #[test]
    fn vectran_tube_section_matches_note() {
        let (r, t) = (0.085, 0.002);
        let ei = 75e9 * tube_area_moment(r, t);
        assert!((ei - 2.894e5).abs() / 2.894e5 < 1e-3, "EI {ei}");
        let g = 75e9 / (2.0 * 1.3);
        let gj = g * tube_polar_moment(r, t);
        assert!((gj - 2.226e5).abs() / 2.226e5 < 1e-3, "GJ {gj}");
        let mu = tube_mass_per_length(r, t, 1400.0);
        assert!((mu - 1.4954).abs() < 1e-4, "mu {mu}");
        let f1 = cantilever_first_frequency(ei, mu, 4.0);
        assert!((f1 - 15.386).abs() < 0.01, "f1 {f1}");
    }

    /// The L/3 PRBM reproduces the EB tip deflection: (2L/3)·F L²/(2EI)·... = F L³/(3EI).
    #[test]
    fn third_length_prbm_reproduces_tip_deflection() {
        let (f, l, ei) = (10.0, 0.6, 120.0);
        let k = prbm_third_length_stiffness(ei, l);
        let delta = f * (2.0 * l / 3.0) / k;
        let v = 2.0 * l / 3.0 * delta;
        let eb = cantilever_tip_deflection(f, l, ei);
        assert!((v - eb).abs() / eb < 1e-12);
        assert!((delta - cantilever_tip_rotation(f, l, ei)).abs() < 1e-12);
    }
}
