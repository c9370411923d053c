//! Simulated seconds per wall second of a 7-joint arm-like chain with two
//! flexible links (3-D bending), fixed base: cost vs joint type, substeps,
//! root-stub handling, n and dt. Each iteration simulates 0.1 s, so
//! wall-s per sim-s = (reported time) / 0.1 s.
//!
//! Bench ids: `<joint>/n<n>/<stub>/sub<substeps>/dt<dt in µs>`.
//!
//! Measured (2 shared cores, load average 2.4–3.7 from other jobs, so
//! ~1.6× slower than the quiet-machine figures of the rapier note; ranges
//! over two runs), wall-s per sim-s:
//!
//! | joint        | n  | stub   | substeps | dt     | wall/sim  |
//! |--------------|----|--------|----------|--------|-----------|
//! | spherical    | 10 | body   | 4        | 1 ms   | 4.1–5.2   |
//! | spherical    | 10 | body   | 1        | 1 ms   | 0.99–1.45 |
//! | spherical    | 10 | merged | 1        | 1.5 ms | 0.81      |
//! | spherical    | 5  | merged | 1        | 1.5 ms | 0.24      |
//! | cardan       | 10 | body   | 1        | 1 ms   | 2.7–3.7   |
//! | bending pair | 10 | body   | 4        | 1 ms   | 5.0–5.5   |
//! | bending pair | 10 | body   | 1        | 1 ms   | 1.15–1.23 |
//! | bending pair | 10 | merged | 1        | 1.5 ms | 0.63–1.08 |
//! | bending pair | 5  | merged | 1        | 1 ms   | 0.31–0.46 |
//! | bending pair | 5  | merged | 1        | 1.5 ms | 0.14–0.32 |
//! | planar       | 10 | merged | 1        | 1 ms   | 0.30–0.44 |
//! | planar       | 10 | merged | 1        | 1.5 ms | 0.16–0.28 |
//!
//! What sets the cost: `perf` puts 91 % of the time in rapier's dense
//! multibody mass matrix (nalgebra `quadform` JᵀMJ 51 %, Coriolis terms in
//! `update_mass_matrix` 32 %, LU 8 %): per substep ∝ bodies × DoFs², so
//! ∝ substeps/dt × n³. Motor constraints are negligible (removing them
//! changed nothing measurable). Levers, in order: substeps 4 → 1 (×4; f1
//! error stays −0.18 % at dt = 1 ms), n (10 → 5: ×4–5; f1 +0.5 %), dt 1 → 1.5 ms
//! (×1.5; f1 −0.6 % at n = 10, +0.09 % at n = 5 where the two errors
//! cancel), ghost bodies (revolute stacks cost as much as spherical DoFs).
//! 10× real time at n = 10 with 3-D bending is out of reach of rapier's
//! dense multibody on this machine; it needs an O(n) articulated-body
//! solver with implicit joint springs, or n = 5 / planar bending.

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
