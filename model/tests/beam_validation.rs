//! Validation of the beam physics against `/work/shared/VALIDATION.md`, tables
//! "Inflatable beam formulas" and "Link stiffness and dynamics" (pure beam rows).
//!
//! Values the thesis does not state are assumed here and said so at each use:
//! - PVC prototype wall (links v1/v2, prototype): E_x = E_θ = 400 MPa, ν = 0.2, the
//!   parameters of Figs. 2.9, 2.11, 2.12; density 1400 kg/m³ (typical PVC, only used for
//!   masses). G = E/(2(1+ν)).
//! - Vectran wall of the space arm: E = 75 GPa, t = 2 mm (Sec. 4.3.2); ν = 0.3 and density
//!   1400 kg/m³ assumed (neither enters E_p or the moments checked).
//! - Canadarm-sized link: the Wielgosz moments do not depend on the wall; a PVC wall
//!   with t = 0.5 mm is used only to build a valid `Tube`.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use popup_model::beam::cantilever::{
    bending_rigidity, equivalent_stiffness, shear_rigidity, tip_deflection,
    tip_deflection_euler_bernoulli, tip_rotation,
};
use popup_model::beam::collapse::{
    collapse_baruch, collapse_brazier, collapse_stein, collapse_veldman, collapse_wielgosz,
    collapse_wood_baruch, veldman_shell_term,
};
use popup_model::beam::dynamics::{
    cantilever_first_frequency, damping_ratio_from_log_decrement, log_decrement,
    undamped_frequency, CANTILEVER_FIRST_ROOT,
};
use popup_model::beam::gas::{inflations_per_tank, tank_volume_per_inflation, GasSupply};
use popup_model::beam::lumped::{
    chain_first_frequency, chain_tip_deflection, lpm_single_tip_deflection,
    prbm_third_tip_response, scale_stiffness_by_inertia,
};
use popup_model::beam::moduli::equivalent_young_modulus;
use popup_model::beam::post_wrinkling::{
    veldman_curvature, veldman_load_deflection, veldman_tip_deflection, veldman_wrinkle_angle,
};
use popup_model::beam::section::{mass_per_length, second_moment};
use popup_model::beam::sizing::{allowed_force_at, allowed_tip_force, max_payload_mass};
use popup_model::beam::timoshenko::element_stiffness;
use popup_model::beam::{collapse_moment, wrinkling_moment, BeamError, Formulation, Tube, Wall};

/// PVC wall of Figs. 2.9/2.11/2.12 (density assumed, see module doc).
fn pvc() -> Wall {
    Wall::isotropic(400e6, 0.2, 1400.0).expect("valid PVC wall")
}

/// Link v1/v2 and prototype link 2: r = 55 mm, t = 0.5 mm, L = 600 mm (Sec. 3.1.1).
fn link_v2() -> Tube {
    Tube::new(0.055, 0.0005, 0.6, pvc()).expect("valid tube")
}

/// Prototype link 1: r = 85 mm, same wall and length (Sec. 3.2.1, Table 3.3).
fn prototype_link1() -> Tube {
    Tube::new(0.085, 0.0005, 0.6, pvc()).expect("valid tube")
}

/// Space-arm link: L = 4 m, r = 85 mm, Vectran E = 75 GPa, t = 2 mm (Sec. 4.3.2).
fn space_link() -> Tube {
    let vectran = Wall::isotropic(75e9, 0.3, 1400.0).expect("valid Vectran wall");
    Tube::new(0.085, 0.002, 4.0, vectran).expect("valid tube")
}

/// Canadarm-sized link: L = 6 m, r = 165 mm (Sec. 1.2.1); wall irrelevant to the checks.
fn canadarm_link() -> Tube {
    Tube::new(0.165, 0.0005, 6.0, pvc()).expect("valid tube")
}

// ---------------------------------------------------------------------------------------
// Inflatable beam formulas
// ---------------------------------------------------------------------------------------

/// Table 3.1, column M_c: Wielgosz (2.5) at r = 55 mm, 10..60 kPa, ±0.05 N·m.
#[test]
fn table_3_1_wielgosz_collapse_moments() {
    let tube = link_v2();
    let expected = [4.1, 8.2, 12.3, 16.4, 20.5, 24.6];
    for (i, m_expected) in expected.iter().enumerate() {
        let p = 10e3 * (i + 1) as f64;
        let m_c = collapse_moment(Formulation::Wielgosz, &tube, p);
        println!("Table 3.1: p = {p} Pa, M_c = {m_c:.4} N*m (thesis {m_expected})");
        assert!(
            (m_c - m_expected).abs() <= 0.05,
            "p = {p}: M_c = {m_c}, expected {m_expected} ± 0.05"
        );
    }
}

/// Sec. 3.1.2: "the theoretical collapse moment at 30 kPa is calculated as M_c = 12 Nm".
/// The thesis rounds to the unit, so the tolerance is ±0.5 N·m.
#[test]
fn wielgosz_at_30_kpa_is_about_12() {
    let m_c = collapse_moment(Formulation::Wielgosz, &link_v2(), 30e3);
    println!("Sec. 3.1.2: M_c(30 kPa) = {m_c:.3} N*m");
    assert!((m_c - 12.0).abs() < 0.5, "M_c = {m_c}");
}

/// Issue acceptance: r = 0.055, t = 0.0005, L = 0.6, p = 60000 → Wielgosz M_c ≈ 24.6 N·m
/// and allowed tip force M_w/L = M_c/(2L) ≈ 20.5 N.
#[test]
fn issue_acceptance_prototype_link() {
    let tube = link_v2();
    let m_c = collapse_moment(Formulation::Wielgosz, &tube, 60e3);
    let f = allowed_tip_force(Formulation::Wielgosz, &tube, 60e3);
    println!("acceptance: M_c = {m_c:.4} N*m, allowed tip force = {f:.4} N");
    assert!((m_c - 24.6).abs() < 0.05, "M_c = {m_c}");
    assert!((f - 20.5).abs() < 0.05, "F = {f}");
    assert!((f - m_c / (2.0 * tube.length)).abs() < 1e-12);
}

/// Sec. 3.2.1 / Table 3.3: sized "to reach a payload of 20 N, without showing wrinkles,
/// at a pressure of 60 kPa", fully extended. Link 2 (r = 55 mm) is the critical one: its
/// root sees the payload at L2 = 0.6 m; link 1 (r = 85 mm) at ≥ L1 + L2 = 1.2 m (1.4 m
/// with the joints, the full reach of Sec. 3.2.1) still allows more.
#[test]
fn prototype_payload_about_20_n() {
    let p = 60e3;
    let f2 = allowed_tip_force(Formulation::Wielgosz, &link_v2(), p);
    let m_w1 = wrinkling_moment(Formulation::Wielgosz, &prototype_link1(), p);
    let f1 = allowed_force_at(m_w1, 1.4).unwrap();
    println!("prototype payload: link 2 allows {f2:.2} N, link 1 (lever 1.4 m) {f1:.2} N");
    // ≥ 20 N (the design target) and within 5 % of it.
    assert!((20.0..21.0).contains(&f2), "F = {f2}");
    assert!(f1 > f2, "link 2 must be the critical link");
}

/// Sec. 4.3.2: r = 85 mm, p = 50 kPa → M_w = 39 N·m (Wielgosz). The formula gives
/// 37.9 N·m; VALIDATION accepts 38–39, so we require ±3 % of the thesis's 39.
#[test]
fn space_arm_wrinkling_moment() {
    let m_w = wrinkling_moment(Formulation::Wielgosz, &space_link(), 50e3);
    println!("space arm: M_w = {m_w:.3} N*m (thesis 39)");
    assert!((m_w - 39.0).abs() / 39.0 < 0.03, "M_w = {m_w}");
    assert!((m_w - 38.0).abs() < 0.5, "M_w = {m_w} does not round to 38");
}

/// Sec. 4.3.2: a0 = 0.001 m/s², fully extended → ≈ 4500 kg. Lever-arm assumption: the
/// payload force m·a0 acts at the EE, 2 × 4 m = 8 m from the root of link 1 (joint lengths
/// neglected). This gives 4.7 t; ±10 % of 4500 kg (order-of-magnitude row).
#[test]
fn space_arm_payload() {
    let m_w = wrinkling_moment(Formulation::Wielgosz, &space_link(), 50e3);
    let m = max_payload_mass(m_w, 0.001, 2.0 * 4.0).unwrap();
    println!("space arm payload: {m:.0} kg (thesis 4500)");
    assert!((m - 4500.0).abs() / 4500.0 < 0.10, "m = {m}");
}

/// Sec. 1.2.1: Canadarm1-sized links (L = 6 m, r = 165 mm, 100 kPa) → "40 N of load applied
/// on the EE without showing wrinkles, that means moving ... 15000 kg at 0.0025 m/s²".
/// Lever-arm assumption: the EE at the full Canadarm1 reach, 15.2 m from the shoulder (the
/// thesis takes "Canadarm1 dimensions" as reference); this gives 36.5 N, and the two links
/// alone (12 m) would give 46 N, so the thesis's 40 N lies between the two readings.
#[test]
fn canadarm_sized_link_tip_load() {
    let m_w = wrinkling_moment(Formulation::Wielgosz, &canadarm_link(), 100e3);
    let f_reach = allowed_force_at(m_w, 15.2).unwrap();
    let f_links = allowed_force_at(m_w, 12.0).unwrap();
    let mass = max_payload_mass(m_w, 0.0025, 15.2).unwrap();
    println!(
        "Canadarm: M_w = {m_w:.1} N*m, F(15.2 m) = {f_reach:.1} N, F(12 m) = {f_links:.1} N, \
         payload at 0.0025 m/s^2 = {mass:.0} kg"
    );
    assert!((f_reach - 40.0).abs() / 40.0 < 0.10, "F = {f_reach}");
    assert!(f_reach < 40.0 && 40.0 < f_links);
    assert!((mass - 15000.0).abs() / 15000.0 < 0.05, "m = {mass}");
}

/// Fig. 2.9: Veldman > Stein > Wielgosz for r = 55 mm, t = 0.5 mm, E = 400 MPa, ν = 0.2.
/// Assumed pressure range of the figure: 1–100 kPa (the tested link range is 10–90 kPa,
/// Sec. 3.2.2). Veldman's shell term is positive at p = 0, where the membranes vanish.
#[test]
fn fig_2_9_ordering_and_shell_term() {
    let tube = link_v2();
    for k in 1..=100 {
        let p = 1e3 * k as f64;
        let stein = collapse_moment(Formulation::Stein, &tube, p);
        let wielgosz = collapse_moment(Formulation::Wielgosz, &tube, p);
        let veldman = collapse_moment(Formulation::Veldman, &tube, p);
        assert!(
            veldman > stein && stein > wielgosz,
            "p = {p}: Veldman {veldman}, Stein {stein}, Wielgosz {wielgosz}"
        );
    }
    let shell0 = veldman_shell_term(&tube, 0.0);
    println!("Fig 2.9: Veldman shell term at p = 0: {shell0:.3} N*m");
    assert!(shell0 > 0.0);
    assert_eq!(collapse_moment(Formulation::Stein, &tube, 0.0), 0.0);
    assert_eq!(collapse_moment(Formulation::Wielgosz, &tube, 0.0), 0.0);
    // at p = 0 and isotropic, the shell term is Brazier's (2.6): (2√2/9) E π r t²/√(1−ν²)
    let brazier =
        2.0 * 2f64.sqrt() / 9.0 * 400e6 * PI * 0.055 * 0.0005f64.powi(2) / (1.0 - 0.04f64).sqrt();
    assert!(
        (shell0 - brazier).abs() < 1e-9 * brazier,
        "{shell0} vs {brazier}"
    );
}

/// Parameters of Figs. 2.11–2.12 at 50 kPa.
fn veldman_case() -> (Tube, f64) {
    (link_v2(), 50e3)
}

/// Eq. (2.35): M_w = ½(π/2)² p r³ + ½ (2√2/9) E_x π r t² √(E_θ/E_x) √(1/(1−νν) + 4p/E_θ (r/t)²),
/// written out independently, equals half of Veldman's M_c; θ_w = 0 for all M ≤ M_w.
#[test]
fn veldman_no_wrinkles_below_wrinkling_moment() {
    let (tube, p) = veldman_case();
    let (r, t, e) = (0.055f64, 0.0005f64, 400e6);
    let m_w_eq = 0.5 * (PI / 2.0).powi(2) * p * r.powi(3)
        + 0.5
            * (2.0 * 2f64.sqrt() / 9.0)
            * e
            * PI
            * r
            * t
            * t
            * (1.0 / (1.0 - 0.04) + 4.0 * p / e * (r / t).powi(2)).sqrt();
    let m_w = wrinkling_moment(Formulation::Veldman, &tube, p);
    println!("Veldman: M_w = {m_w:.4} N*m, M_c = {:.4} N*m", 2.0 * m_w);
    assert!((m_w - m_w_eq).abs() < 1e-9 * m_w_eq, "{m_w} vs {m_w_eq}");
    for k in 0..=100 {
        let m = m_w * k as f64 / 100.0;
        assert_eq!(veldman_wrinkle_angle(&tube, p, m).unwrap(), 0.0, "M = {m}");
    }
    // just above M_w the wrinkle opens
    assert!(veldman_wrinkle_angle(&tube, p, m_w * (1.0 + 1e-6)).unwrap() > 0.0);
}

/// θ_w → π as M → M_c: near collapse g(θ) ≈ 2 − u²/5 with u = π − θ_w, so
/// M = M_c (1 − ε) gives u ≈ √(10 ε); and M ≥ M_c is an error, never a panic.
#[test]
fn veldman_wrinkle_angle_tends_to_pi_at_collapse() {
    let (tube, p) = veldman_case();
    let m_c = collapse_veldman(&tube, p);
    let mut prev = 0.0;
    for &eps in &[1e-1, 1e-2, 1e-4, 1e-6, 1e-8] {
        let theta = veldman_wrinkle_angle(&tube, p, m_c * (1.0 - eps)).unwrap();
        let u = PI - theta;
        println!("Veldman: M = M_c(1 - {eps:e}) -> theta_w = {theta:.8}, pi - theta_w = {u:.3e}");
        assert!(theta > prev, "θ_w must grow with M");
        prev = theta;
        if eps <= 1e-4 {
            let asym = (10.0 * eps).sqrt();
            assert!((u - asym).abs() / asym < 0.01, "u = {u}, √(10ε) = {asym}");
        }
    }
    for m in [m_c, 1.5 * m_c, -m_c] {
        assert!(matches!(
            veldman_wrinkle_angle(&tube, p, m),
            Err(BeamError::Collapsed { .. })
        ));
    }
    for m in [f64::INFINITY, f64::NAN] {
        assert!(matches!(
            veldman_wrinkle_angle(&tube, p, m),
            Err(BeamError::NotFinite { .. })
        ));
    }
    // every M in [M_w, M_c) has a solution (dense sweep, no error, monotone)
    let m_w = 0.5 * m_c;
    let mut prev = -1.0;
    for k in 0..2000 {
        let m = m_w + (m_c - m_w) * k as f64 / 2000.0;
        let theta = veldman_wrinkle_angle(&tube, p, m).unwrap();
        assert!((0.0..PI).contains(&theta) && theta >= prev);
        prev = theta;
    }
}

/// Curvature continuous at M_w (Eqs. 2.36/2.37 meet), equal to M_w/(π E t r³) there,
/// increasing faster than linear beyond, unbounded at collapse.
#[test]
fn veldman_curvature_continuous_at_wrinkling() {
    let (tube, p) = veldman_case();
    let m_w = wrinkling_moment(Formulation::Veldman, &tube, p);
    let m_c = 2.0 * m_w;
    let ei = PI * 400e6 * 0.0005 * 0.055f64.powi(3);
    let below = veldman_curvature(&tube, p, m_w * (1.0 - 1e-9)).unwrap();
    let above = veldman_curvature(&tube, p, m_w * (1.0 + 1e-9)).unwrap();
    let at = m_w / ei;
    assert!((below - at).abs() < 1e-6 * at);
    assert!(
        (above - at).abs() < 1e-3 * at,
        "jump at M_w: {below} vs {above}"
    );
    // beyond M_w the section softens: κ/M grows
    let k1 = veldman_curvature(&tube, p, 0.7 * m_c).unwrap() / (0.7 * m_c);
    let k2 = veldman_curvature(&tube, p, 0.9 * m_c).unwrap() / (0.9 * m_c);
    assert!(1.0 / ei < k1 && k1 < k2);
    let near = veldman_curvature(&tube, p, m_c * (1.0 - 1e-8)).unwrap();
    assert!(near > 1e6 * at, "κ near collapse = {near}");
    // sign follows the moment
    assert!(veldman_curvature(&tube, p, -0.3 * m_c).unwrap() < 0.0);
}

/// Fig. 2.12 load–deflection: linear (F L³/(3 E_x I)) up to F = M_w/L, softer beyond,
/// finite right below the collapse force, error at it.
#[test]
fn veldman_load_deflection_curve() {
    let (tube, p) = veldman_case();
    let l = tube.length;
    let m_c = collapse_veldman(&tube, p);
    let ei = PI * 400e6 * 0.0005 * 0.055f64.powi(3);
    let f_w = 0.5 * m_c / l;
    for &frac in &[0.1, 0.5, 1.0] {
        let f = frac * f_w;
        let v = veldman_tip_deflection(&tube, p, f).unwrap();
        let lin = f * l.powi(3) / (3.0 * ei);
        assert!((v - lin).abs() < 1e-9 * lin, "F = {f}: {v} vs {lin}");
    }
    let curve = veldman_load_deflection(&tube, p, 41, 0.99).unwrap();
    let mut prev_secant = f64::INFINITY;
    for w in curve.windows(2) {
        assert!(w[1].tip_deflection > w[0].tip_deflection);
        let secant = w[1].force / w[1].tip_deflection;
        assert!(
            secant <= prev_secant * (1.0 + 1e-9),
            "secant stiffness must not grow"
        );
        prev_secant = secant;
    }
    let last = curve.last().unwrap();
    let lin_last = last.force * l.powi(3) / (3.0 * ei);
    println!(
        "Fig 2.12: F = {:.2} N (0.99 F_c): v/L = {:.4}, linear would be {:.4}, root θ_w = {:.3}",
        last.force,
        last.tip_deflection / l,
        lin_last / l,
        last.root_wrinkle_angle
    );
    assert!(last.tip_deflection > 1.2 * lin_last && last.tip_deflection.is_finite());
    assert!(matches!(
        veldman_tip_deflection(&tube, p, m_c / l),
        Err(BeamError::Collapsed { .. })
    ));
}

/// Sec. 4.3.2, Eq. (2.18): E = 75 GPa, t = 2 mm, r = 85 mm, p = 50 kPa → E_p/E − 1 < 1e-3;
/// it equals p r/(2 t E).
#[test]
fn equivalent_modulus_of_vectran_tube() {
    let tube = space_link();
    let e = 75e9;
    let ratio = equivalent_young_modulus(&tube, 50e3) / e - 1.0;
    println!("Vectran: E_p/E - 1 = {ratio:.3e}");
    assert!(ratio > 0.0 && ratio < 1e-3);
    let closed = 50e3 * 0.085 / (2.0 * 0.002 * e);
    assert!((ratio - closed).abs() < 1e-9 * closed);
}

/// Sec. 3.2.2: a 2 dm³ tank at 30 MPa inflates both prototype links (r = 85, 55 mm,
/// L = 0.6 m) at 50 kPa "more than 10 times". Checked in vacuum (ambient 0) and in the
/// laboratory (ambient 101 325 Pa, links filled from flat).
#[test]
fn prototype_tank_budget() {
    let links = [prototype_link1(), link_v2()];
    let space = GasSupply::default();
    let lab = GasSupply {
        ambient_pressure: 101_325.0,
        ..GasSupply::default()
    };
    let n_space = inflations_per_tank(&links, 50e3, &space).unwrap();
    let n_lab = inflations_per_tank(&links, 50e3, &lab).unwrap();
    println!("tank budget: {n_space} inflations in vacuum, {n_lab} in the lab");
    assert!(n_space > 10 && n_lab > 10);
    // closed form, vacuum: (30e6 − 50e3) · 2e-3 / (50e3 · π (r1² + r2²) L)
    let v = PI * (0.085f64.powi(2) + 0.055f64.powi(2)) * 0.6;
    let expected = ((30e6 - 50e3) * 2e-3 / (50e3 * v)).floor() as u64;
    assert_eq!(n_space, expected);
}

/// Sec. 1.2.1: two links L = 6 m, r = 165 mm at 100 kPa from a 30 MPa tank → "the tank
/// volume per inflation cycle is 4 dm³". Assumptions: both links, vacuum outside, tank
/// drained down to the link pressure; this gives 3.4 dm³ (the thesis rounds up; it is
/// also "< 0.4 % of 1.3 m³" = 5.2 dm³). Tolerance ±25 %: one link (1.7 dm³) or laboratory
/// ambient (6.9 dm³) would fail.
#[test]
fn canadarm_tank_volume_per_inflation() {
    let links = [canadarm_link(), canadarm_link()];
    let v = tank_volume_per_inflation(&links, 100e3, &GasSupply::default()).unwrap();
    println!("Canadarm: tank volume per inflation = {:.3} dm^3", v * 1e3);
    assert!((v - 4e-3).abs() / 4e-3 < 0.25, "V = {v}");
    assert!(v < 0.004 * 1.3);
}

// ---------------------------------------------------------------------------------------
// Link stiffness and dynamics (pure beam rows)
// ---------------------------------------------------------------------------------------

/// Sec. 3.2.1: k1 = k2 · I1/I2 (same wall and length, r1 = 85 mm, r2 = 55 mm). With the
/// thin-wall I = π r³ t the ratio is (85/55)³ = 3.69; from k̂2 = 388 N·m/rad at 60 kPa
/// (Table 3.2) link 1 gets ≈ 1432 N·m/rad.
#[test]
fn prbm_stiffness_scaling() {
    let k2 = 388.0;
    let k1 = scale_stiffness_by_inertia(k2, &link_v2(), &prototype_link1());
    let ratio = (0.085f64 / 0.055).powi(3);
    println!("PRBM scaling: k1 = {k1:.1} N*m/rad");
    assert!((k1 / k2 - ratio).abs() < 1e-12);
    assert!((k1 - 1432.0).abs() < 1.0);
}

/// Table 3.1: the mean of the six stiffness estimates is k̄ = 173 N·m/rad.
#[test]
fn link_v1_mean_stiffness() {
    let k = [182.56, 187.30, 155.89, 174.42, 169.44, 166.66];
    let mean = k.iter().sum::<f64>() / k.len() as f64;
    assert!((mean - 173.0).abs() < 0.5, "k̄ = {mean}");
}

/// Table 3.2 consistency: with ζ = ĉ ω_n / (2 k̂) (Eq. 3.4 read as c = 2 ζ I_M ω_n, and
/// I_M = k̂/ω_n², Eq. 3.2) and f_n = f_s/√(1−ζ²) (Eq. 3.3), every row implies the same
/// hinge inertia Ī_M within 1 % — the thesis computed k̂ from one averaged Ī_M. Rows are
/// p = 10..90 kPa (the pressure column is garbled in the text; 60 kPa is
/// f_s = 16.56 Hz, c = 0.429, k̂ = 388 as in VALIDATION).
#[test]
fn table_3_2_rows_share_one_inertia() {
    let rows = [
        (15.04, 0.557, 321.0),
        (15.63, 0.547, 347.0),
        (15.94, 0.463, 360.0),
        (16.17, 0.450, 370.0),
        (16.44, 0.433, 382.0),
        (16.56, 0.429, 388.0),
        (16.65, 0.412, 392.0),
        (16.83, 0.407, 401.0),
        (16.93, 0.406, 405.0),
    ];
    let inertias: Vec<f64> = rows
        .iter()
        .map(|&(f_s, c, k)| {
            // fixed point: ζ depends on ω_n, ω_n on ζ
            let mut zeta = 0.0;
            for _ in 0..50 {
                let w_n = 2.0 * PI * undamped_frequency(f_s, zeta);
                zeta = c * w_n / (2.0 * k);
            }
            let w_n = 2.0 * PI * undamped_frequency(f_s, zeta);
            k / (w_n * w_n)
        })
        .collect();
    let mean = inertias.iter().sum::<f64>() / inertias.len() as f64;
    println!("Table 3.2: I_M per row = {inertias:.5?}, mean {mean:.5} kg m^2");
    for i in &inertias {
        assert!((i - mean).abs() / mean < 0.01, "I_M = {i}, mean {mean}");
    }
}

/// Lumped chain (Fig. 2.13, springs EI/ℓ at the segment middles): tip deflection
/// → F L³/(3EI) as n grows, error exactly 1/(4n²) relative.
#[test]
fn lumped_chain_static_convergence() {
    let tube = link_v2();
    let ei = bending_rigidity(&tube, 0.0);
    let (l, f) = (tube.length, 10.0);
    let exact = f * l.powi(3) / (3.0 * ei);
    let mut prev = f64::INFINITY;
    for n in [1usize, 2, 3, 5, 10, 20, 50, 100] {
        let v = chain_tip_deflection(ei, l, n, f).unwrap();
        let err = (exact - v) / exact;
        assert!(err > 0.0 && err < prev, "n = {n}: error {err}");
        assert!((err - 1.0 / (4.0 * (n * n) as f64)).abs() < 1e-12);
        prev = err;
    }
    assert!(prev < 1e-4);
    // n = 1 is the single LPM element (hinge at L/2)
    let v1 = chain_tip_deflection(ei, l, 1, f).unwrap();
    assert!((v1 - lpm_single_tip_deflection(&tube, 0.0, f)).abs() < 1e-15);
    assert!(matches!(
        chain_tip_deflection(ei, l, 0, f),
        Err(BeamError::TooFew { .. })
    ));
}

/// Lumped chain first frequency → (1.8751²/2π) √(EI/(μL⁴)) as n grows; with a tip mass
/// the documented single-mode approximation agrees with the fine chain within 2 %.
#[test]
fn lumped_chain_frequency_convergence() {
    let tube = link_v2();
    let ei = bending_rigidity(&tube, 0.0);
    let mu = mass_per_length(&tube);
    let l = tube.length;
    let eb = CANTILEVER_FIRST_ROOT.powi(2) / (2.0 * PI) * (ei / (mu * l.powi(4))).sqrt();
    assert!((cantilever_first_frequency(ei, mu, l, 0.0) - eb).abs() < 1e-12 * eb);
    let mut prev = f64::INFINITY;
    let mut errors = Vec::new();
    for n in [1usize, 2, 5, 10, 20, 40] {
        let f = chain_first_frequency(ei, mu, l, n, 0.0).unwrap();
        let err = (f - eb).abs() / eb;
        errors.push((n, err));
        assert!(err < prev, "n = {n}: error {err} not below {prev}");
        prev = err;
    }
    println!("chain frequency errors vs Euler-Bernoulli ({eb:.3} Hz): {errors:?}");
    assert!(errors[3].1 < 0.01, "n = 10 error {}", errors[3].1);
    assert!(prev < 1e-3);
    for ratio in [0.1, 1.0, 10.0] {
        let m_tip = ratio * mu * l;
        let chain = chain_first_frequency(ei, mu, l, 60, m_tip).unwrap();
        let approx = cantilever_first_frequency(ei, mu, l, m_tip);
        assert!(
            (approx - chain).abs() / chain < 0.02,
            "m_tip/μL = {ratio}: {approx} vs {chain}"
        );
    }
}

/// Eq. (3.1): ζ = Δ/√(4π² + Δ²) inverts the decrement Δ = 2πζ/√(1−ζ²) of a viscously
/// damped oscillator; also from a sampled free decay, peak to peak.
#[test]
fn log_decrement_damping_ratio() {
    for zeta in [0.001, 0.01, 0.0575, 0.2, 0.5] {
        let delta = 2.0 * PI * zeta / (1.0f64 - zeta * zeta).sqrt();
        let back = damping_ratio_from_log_decrement(delta);
        assert!((back - zeta).abs() < 1e-12, "{zeta} -> {back}");
    }
    // free decay x(t) = e^{−ζ ω_n t} cos(ω_d t): peaks one damped period apart
    let (zeta, w_n) = (0.05, 2.0 * PI * 16.0);
    let w_d = w_n * (1.0f64 - zeta * zeta).sqrt();
    let x = |t: f64| (-zeta * w_n * t).exp() * (w_d * t).cos();
    let t_d = 2.0 * PI / w_d;
    let delta = log_decrement(x(3.0 * t_d), x(4.0 * t_d));
    assert!((damping_ratio_from_log_decrement(delta) - zeta).abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------
// Closed forms of Sec. 2.3.2 and 2.4
// ---------------------------------------------------------------------------------------

/// A cantilever of n Timoshenko elements (Eq. 2.45) under a tip force reproduces Eq. (2.22)
/// exactly (the element is exact for end loads), and Eq. (2.27) with Φ = 0.
#[test]
fn timoshenko_elements_reproduce_tip_deflection() {
    let tube = link_v2();
    let p = 30e3;
    let (ei, gs) = (bending_rigidity(&tube, p), shear_rigidity(&tube, p));
    let force = 5.0;
    for (gs_used, expected) in [
        (gs, tip_deflection(&tube, p, force)),
        (
            f64::INFINITY,
            tip_deflection_euler_bernoulli(&tube, p, force),
        ),
    ] {
        for n in [1usize, 3, 8] {
            let le = tube.length / n as f64;
            let k_e = element_stiffness(ei, gs_used, le);
            let dofs = 2 * (n + 1);
            let mut k = DMatrix::<f64>::zeros(dofs, dofs);
            for e in 0..n {
                for a in 0..4 {
                    for b in 0..4 {
                        k[(2 * e + a, 2 * e + b)] += k_e[(a, b)];
                    }
                }
            }
            // clamp node 0: keep dofs 2..
            let kr = k.view((2, 2), (dofs - 2, dofs - 2)).into_owned();
            let mut rhs = DVector::<f64>::zeros(dofs - 2);
            rhs[dofs - 4] = force;
            let q = kr.lu().solve(&rhs).expect("stiffness matrix is regular");
            let v = q[dofs - 4];
            assert!(
                (v - expected).abs() < 1e-9 * expected,
                "n = {n}: {v} vs {expected}"
            );
            let rot = q[dofs - 3];
            let rot_expected = tip_rotation(&tube, p, force);
            assert!((rot - rot_expected).abs() < 1e-9 * rot_expected);
        }
    }
}

/// Eq. (2.24) k = 2 E_p I/L gives back the tip rotation (2.23): k δ = F L; the L/3 PRBM
/// (k = 4EI/(3L)) gives the exact Euler–Bernoulli tip deflection for small loads.
#[test]
fn equivalent_stiffness_and_prbm_third() {
    let tube = link_v2();
    let p = 40e3;
    let f = 2.0;
    let k = equivalent_stiffness(&tube, p);
    assert!((k * tip_rotation(&tube, p, f) - f * tube.length).abs() < 1e-12);
    let (delta, v) = prbm_third_tip_response(&tube, p, f);
    assert!((delta - tip_rotation(&tube, p, f)).abs() < 1e-15);
    let v_eb = tip_deflection_euler_bernoulli(&tube, p, f);
    assert!((v - v_eb).abs() / v_eb < 1e-5, "{v} vs {v_eb}");
    // thin-wall I = π r³ t
    assert!((second_moment(&tube) - PI * 0.055f64.powi(3) * 0.0005).abs() < 1e-20);
}

/// Formulation consistency: isotropic Baruch = Brazier; Wood & Baruch at p = 0 = Baruch;
/// Veldman = Wielgosz + Wood & Baruch; Stein = 2 × beam-theory M_w (Eq. 2.3).
#[test]
fn formulation_cross_checks() {
    let tube = link_v2();
    let p = 20e3;
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(collapse_baruch(&tube), collapse_brazier(&tube)) < 1e-12);
    assert!(rel(collapse_wood_baruch(&tube, 0.0), collapse_baruch(&tube)) < 1e-12);
    assert!(
        rel(
            collapse_veldman(&tube, p),
            collapse_wielgosz(&tube, p) + collapse_wood_baruch(&tube, p)
        ) < 1e-12
    );
    assert!(
        rel(
            2.0 * (PI * p * 0.055f64.powi(3) / 2.0),
            collapse_stein(&tube, p)
        ) < 1e-12
    );
    for f in Formulation::ALL {
        let m_c = collapse_moment(f, &tube, p);
        let m_w = wrinkling_moment(f, &tube, p);
        assert!(m_c > 0.0 && (m_w - 0.5 * m_c).abs() < 1e-12 * m_c, "{f}");
    }
}
