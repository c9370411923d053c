//! Sec. 4.3.2 defect: 4° between joint 3 and link 1 of the space arm
//! (`scenes/defects/misalign_j3_4deg.toml`). Zero gravity, joints held at
//! the non-singular example pose q = [0, 30, 0, 60, 0, 30, 0]°: the
//! open-loop EE moves by the chord 2 sin(2°)·r ≈ 0.0698·r, r = the distance
//! from the misaligned interface (link 1 root) to the EE perpendicular to
//! the rotation axis (the arm lies in the x–z plane, the axis is y).

use crate::common;

use common::*;
use nalgebra::{Isometry3, Vector3};
use popup_verifier::defects::Defects;
use popup_verifier::robot::kin;
use popup_verifier::settings::VerifySettings;

#[test]
fn four_degree_misalignment_moves_ee_by_angle_times_distal_length() {
    let (_, model) = robot("popup_space7");
    let q: Vec<f64> = [0.0f64, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let plan = hold_plan(&model, &q, 0.1, [0.0; 3], 50e3, None);
    let settings = VerifySettings {
        settle_time: 0.0,
        preroll_time: 0.0,
        ..VerifySettings::default()
    };
    let nominal = verify(&model, plan.clone(), Defects::default(), settings.clone());
    let file = repo().join("scenes/defects/misalign_j3_4deg.toml");
    let defects = Defects::load(&[file]).expect("defect file");
    let bent = verify(&model, plan, defects, settings);
    let (a, b) = (
        Vector3::from(nominal.final_ee),
        Vector3::from(bent.final_ee),
    );
    // interface point: the link-1 root face (link1 frame origin), rigid FK
    let poses = kin::link_poses(
        &model,
        &kin::nominal_origins(&model),
        &q,
        &Isometry3::identity(),
    );
    let root = poses[model.body_index("link1").expect("link1")]
        .translation
        .vector;
    let r = a - root;
    let r_perp = (r - Vector3::y() * r.y).norm();
    let want = 2.0 * (2f64.to_radians()).sin() * r_perp;
    let got = (b - a).norm();
    println!(
        "EE moved {:.4} m, expected {:.4} m (r = {:.3} m, 0.0698 r = {:.4}); nominal EE {:?}, plan EE {:?}",
        got, want, r_perp, 0.0698 * r_perp, a, ee_of(&model, &q)
    );
    assert!(((got - want) / want).abs() < 0.10, "{got} vs {want}");
    // the nominal replay holds the planned EE (zero gravity: no sag)
    let planned = Vector3::from(ee_of(&model, &q));
    assert!((a - planned).norm() < 2e-3, "{a:?} vs {planned:?}");
}
