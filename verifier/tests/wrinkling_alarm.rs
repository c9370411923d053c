//! A plan holding a lab pose passes at its pressure (60 kPa) and fails with a
//! wrinkling violation at link 1 — and only there — at a third of it
//! (the shipped `scenes/defects/underpressure_third.toml`). Pose q = [0, 30, 30]°:
//! link 1 raised 30°, link 2 hanging straight down, so link 2 carries almost
//! no bending and link 1 carries the payload's and link 2's weight.

use crate::common;

use common::*;
use popup_verifier::defects::Defects;
use popup_verifier::report::ViolationKind;
use popup_verifier::settings::VerifySettings;

#[test]
fn hold_passes_at_pressure_and_wrinkles_link1_at_a_third() {
    let (_, model) = robot("popup_prototype");
    let q: Vec<f64> = [0.0f64, 30.0, 30.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let plan = hold_plan(
        &model,
        &q,
        0.5,
        [0.0, 0.0, -9.81],
        60e3,
        Some(point_payload("ee", 2.0)),
    );
    let settings = VerifySettings {
        settle_time: 0.5,
        ..VerifySettings::default()
    };
    let ok = verify(&model, plan.clone(), Defects::default(), settings.clone());
    let r = &ok.report;
    println!(
        "60 kPa: {} {:?} margins {:?}",
        r.verdict, r.violations, r.margins.max_moment_ratio
    );
    assert_eq!(r.verdict, "pass", "{:?}", r.violations);
    let m = r.margins.max_moment_ratio.as_ref().expect("ratio");
    assert!(m.value > 0.2 && m.value < 1.0, "{m:?}");

    let file = repo().join("scenes/defects/underpressure_third.toml");
    let defects = Defects::load(&[file]).expect("defect file");
    assert_eq!(defects.pressure_scale, 0.333);
    let bad = verify(&model, plan, defects, settings);
    let r = &bad.report;
    println!("20 kPa: {} {:?}", r.verdict, r.violations);
    assert_eq!(r.verdict, "fail");
    let wr: Vec<_> = r
        .violations
        .iter()
        .filter(|v| v.kind == ViolationKind::Wrinkling)
        .collect();
    assert!(!wr.is_empty());
    assert!(wr.iter().all(|v| v.at == "link1"), "{wr:?}");
    assert!(wr[0].value > 1.0 && wr[0].t_start >= 0.0 && wr[0].t_start <= 0.1);
    // the ratio scales ~1/p (Wielgosz M_w ∝ p at these pressures): ≈ 3× the 60 kPa ratio
    assert!(
        (wr[0].value / m.value - 3.0).abs() < 0.6,
        "{} vs {}",
        wr[0].value,
        m.value
    );
    assert_eq!(r.links[0].pressure, 60e3 * 0.333);
}
