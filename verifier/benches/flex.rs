//! Simulated seconds per wall second of a 7-joint arm-like chain with two
//! flexible links (n = 10, 3-D bending), fixed base, dt = 1e-3.
//! Each iteration simulates 0.1 s; sim-s per wall-s = 0.1 s / time.

use criterion::{criterion_group, criterion_main, Criterion};
use popup_verifier::flex::arm::ArmFixture;
use popup_verifier::flex::{BendAxis, FlexLinkSpec, FlexSettings, RootStub, VirtualJointKind};

fn bench(c: &mut Criterion) {
    let mut link = FlexLinkSpec::tube("link", 4.0, 0.085, 0.002, 75e9, 75e9 / 2.6, 1400.0);
    link.beta = 4e-4;
    let mut g = c.benchmark_group("arm7_two_flex_links_0.1s");
    g.sample_size(10);
    let kinds = [
        ("bending_pair", VirtualJointKind::BendingPair),
        ("spherical", VirtualJointKind::Spherical),
        ("cardan", VirtualJointKind::Cardan),
        ("planar", VirtualJointKind::Planar(BendAxis::Z)),
    ];
    let dt = 1e-3;
    for (name, joint) in kinds {
        for stub in [RootStub::OwnBody, RootStub::LeaveToCaller] {
            for substeps in [1usize, 4] {
                let settings = FlexSettings {
                    joint,
                    root_stub: stub,
                    ..FlexSettings::default()
                };
                let mut arm = ArmFixture::new(&link, &settings, 2.0, dt, substeps).expect("arm");
                let stub_name = match stub {
                    RootStub::OwnBody => "stub_body",
                    RootStub::LeaveToCaller => "stub_merged",
                };
                let mut t = 0.0;
                g.bench_function(format!("{name}/{stub_name}/substeps{substeps}"), |b| {
                    b.iter(|| {
                        for _ in 0..100 {
                            arm.step(t, 0.3, 0.5).expect("step");
                            t += dt;
                        }
                    })
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
