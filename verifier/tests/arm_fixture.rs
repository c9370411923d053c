//! The bench fixture (7 motor joints, two flexible links) runs stably and its
//! loads are finite; every joint kind gives the same gravity sag.

use popup_verifier::flex::arm::ArmFixture;
use popup_verifier::flex::{FlexLinkSpec, FlexSettings, RootStub, VirtualJointKind};

fn tip_z(kind: VirtualJointKind, stub: RootStub) -> (f64, f64) {
    let mut link = FlexLinkSpec::tube("link", 4.0, 0.085, 0.002, 75e9, 75e9 / 2.6, 1400.0);
    link.beta = 0.01;
    let settings = FlexSettings {
        joint: kind,
        root_stub: stub,
        ..FlexSettings::default()
    };
    let mut arm = ArmFixture::new(&link, &settings, 2.0, 1e-3, 1).expect("arm");
    for i in 0..150 {
        arm.step(i as f64 * 1e-3, 0.0, 0.5).expect("step");
    }
    for l in &arm.links {
        for s in l.loads(&arm.world.multibody_joints).unwrap() {
            assert!(s.moment.iter().all(|m| m.is_finite()), "{:?}", s);
        }
    }
    let tip = arm.links[1].tip_body();
    let m_root = arm.links[0].loads(&arm.world.multibody_joints).unwrap()[0].bending();
    (arm.world.bodies[tip].position().translation.z, m_root)
}

#[test]
fn arm_fixture_sags_the_same_for_every_joint_kind() {
    let (z0, m0) = tip_z(VirtualJointKind::BendingPair, RootStub::OwnBody);
    println!("bending pair: link-2 tip z = {z0:.7} m, link-1 first-joint moment {m0:.5} N·m");
    assert!(m0 > 10.0, "link 1 carries no load: {m0}");
    assert!(z0 < -0.01 && z0 > -1.0, "implausible sag {z0}");
    for (k, s) in [
        (VirtualJointKind::Spherical, RootStub::OwnBody),
        (VirtualJointKind::Cardan, RootStub::LeaveToCaller),
        (VirtualJointKind::BendingPair, RootStub::LeaveToCaller),
    ] {
        let (z, m) = tip_z(k, s);
        println!("{k:?} {s:?}: tip z = {z:.7} m, moment {m:.5} N·m");
        assert!((z - z0).abs() < 0.02 * z0.abs(), "{k:?} {s:?}: {z} vs {z0}");
        assert!((m - m0).abs() < 0.02 * m0, "{k:?} {s:?}: {m} vs {m0}");
    }
}
