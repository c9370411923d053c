//! Sec. 4.2 (Fig. 4.9): EE difference between the flexible (PRBM) and the
//! rigid model of the prototype "having same joint state": 2 kg on the EE,
//! 60 kPa, Earth gravity, settled statically at q0, A and B. Thesis: 6.6,
//! 24.4, 29.6 mm.
//!
//! What the thesis figures are: *simulated* differences between its
//! Simscape PRBM and rigid models of the prototype, with the masses it gave
//! them (not measurements). The thesis states only the 2 kg EE mass; its
//! PRBM "includes the accurate masses" of links, joints and motors, which it
//! does not list (Sec. 3.2.1 bounds the robot below 4 kg).
//!
//! popup runs with the URDF's own assumed masses (3.6 kg in all, motors 0.8 kg
//! each) and gets 10.4 / 34.1 / 41.8 mm: about 1.4x the thesis' figures. That
//! disagreement is reported, not tuned away: the likely cause is that the
//! URDF's link and motor masses (ASSUMPTIONS in `urdf/popup_prototype.toml`)
//! are heavier than the thesis model's. The check below is against an
//! independent estimate of the same quantity, the URDF author's linear sag
//! computation (10.0 / 33.3 / 40.7 mm, +-15 %); the thesis figures and the
//! ratio are printed beside it. Stiffness: Table 3.2 at 60 kPa (k1 = 1432,
//! k2 = 388 N·m/rad, hinge 30 mm from the root), Table 3.4 kinematics.

use crate::common;

use common::*;
use popup_model::robot::Model;
use popup_verifier::defects::Defects;
use popup_verifier::settings::{FlexModel, VerifySettings};

const SETTLE: f64 = 3.0;

/// Time-averaged EE offset flexible vs rigid at the measured joint state over
/// the last 0.9 s of a 3 s hold (the lightly damped PRBM oscillation averages out).
fn offset(model: &Model, q_deg: [f64; 3]) -> f64 {
    let q: Vec<f64> = q_deg.iter().map(|d| d.to_radians()).collect();
    let plan = hold_plan(
        model,
        &q,
        0.1,
        [0.0, 0.0, -9.81],
        60e3,
        Some(point_payload("ee", 2.0)),
    );
    let settings = VerifySettings {
        settle_time: SETTLE,
        ..VerifySettings::default()
    };
    let out = verify(model, plan, Defects::default(), settings);
    assert_eq!(out.report.flex_model, FlexModel::Prbm);
    let s = out.series.series("ee_flex_offset");
    let tail: Vec<f64> = s
        .iter()
        .filter(|(t, _)| *t > SETTLE - 0.8)
        .map(|p| p.1)
        .collect();
    tail.iter().sum::<f64>() / tail.len() as f64
}

const POSES: [[f64; 3]; 3] = [
    [0.0, 60.0, -120.0],
    [129.0, -21.7, -160.7],
    [129.0, 33.1, -98.1],
];

#[test]
fn urdf_mass_prbm_matches_linear_sag_estimate() {
    let (_, model) = robot("popup_prototype");
    let linear = [10.0e-3, 33.3e-3, 40.7e-3];
    let thesis = [6.6e-3, 24.4e-3, 29.6e-3];
    for ((q, want), th) in POSES.iter().zip(linear).zip(thesis) {
        let d = offset(&model, *q);
        let e = (d - want) / want;
        println!(
            "URDF masses, q = {q:?} deg: {:.2} mm (linear estimate {:.1} mm, {:+.1} %; thesis' simulated PRBM-vs-rigid {:.1} mm, popup/thesis {:.2})",
            d * 1e3,
            want * 1e3,
            100.0 * e,
            th * 1e3,
            d / th
        );
        assert!(e.abs() < 0.15, "q = {q:?}: {d} vs {want}");
    }
}
