//! Simulated seconds per wall second of a 7-joint arm-like chain with two
//! flexible links (3-D bending), fixed base: cost vs joint type, substeps,
//! root-stub handling, n and dt. Each iteration simulates 0.1 s, so
//! sim-s per wall-s = 0.1 s / (reported time).
//!
//! Bench ids: `<joint>/n<n>/<stub>/sub<substeps>/dt<dt in µs>`.

use criterion::{criterion_group, criterion_main, Criterion};
use popup_verifier::flex::arm::ArmFixture;
use popup_verifier::flex::{BendAxis, FlexLinkSpec, FlexSettings, RootStub, VirtualJointKind};

struct Case {
    name: &'static str,
    joint: VirtualJointKind,
    n: usize,
    stub: RootStub,
    substeps: usize,
    dt: f64,
}

const fn case(
    name: &'static str,
    joint: VirtualJointKind,
    n: usize,
    stub: RootStub,
    substeps: usize,
    dt: f64,
) -> Case {
    Case {
        name,
        joint,
        n,
        stub,
        substeps,
        dt,
    }
}

fn bench(c: &mut Criterion) {
    use RootStub::{LeaveToCaller as Merged, OwnBody as Own};
    use VirtualJointKind::{BendingPair as Bp, Cardan, Spherical};
    let planar = VirtualJointKind::Planar(BendAxis::Z);
    let cases = [
        case("spherical", Spherical, 10, Own, 4, 1e-3),
        case("spherical", Spherical, 10, Own, 1, 1e-3),
        case("spherical", Spherical, 10, Merged, 1, 1e-3),
        case("spherical", Spherical, 10, Merged, 1, 1.5e-3),
        case("spherical", Spherical, 5, Merged, 1, 1.5e-3),
        case("cardan", Cardan, 10, Own, 1, 1e-3),
        case("bending_pair", Bp, 10, Own, 4, 1e-3),
        case("bending_pair", Bp, 10, Own, 1, 1e-3),
        case("bending_pair", Bp, 10, Merged, 1, 1e-3),
        case("bending_pair", Bp, 10, Merged, 1, 1.5e-3),
        case("bending_pair", Bp, 5, Merged, 1, 1e-3),
        case("bending_pair", Bp, 5, Merged, 1, 1.5e-3),
        case("planar", planar, 10, Merged, 1, 1e-3),
        case("planar", planar, 10, Merged, 1, 1.5e-3),
    ];
    let mut link = FlexLinkSpec::tube("link", 4.0, 0.085, 0.002, 75e9, 75e9 / 2.6, 1400.0);
    link.beta = 4e-4;
    let mut g = c.benchmark_group("arm7_two_flex_links_0.1s");
    g.sample_size(10);
    for k in cases {
        let settings = FlexSettings {
            joint: k.joint,
            n_segments: k.n,
            root_stub: k.stub,
            ..FlexSettings::default()
        };
        let mut arm = ArmFixture::new(&link, &settings, 2.0, k.dt, k.substeps).expect("arm");
        let stub = match k.stub {
            Own => "stub_body",
            Merged => "stub_merged",
        };
        let steps = (0.1 / k.dt).round() as usize;
        let mut t = 0.0;
        let id = format!(
            "{}/n{}/{stub}/sub{}/dt{}",
            k.name,
            k.n,
            k.substeps,
            (k.dt * 1e6).round()
        );
        g.bench_function(id, |b| {
            b.iter(|| {
                for _ in 0..steps {
                    arm.step(t, 0.3, 0.5).expect("step");
                    t += k.dt;
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
