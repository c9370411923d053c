//! Simulated seconds per wall second of a 7-joint arm-like chain with two
//! flexible links (3-D bending), fixed base: cost vs joint type, substeps,
//! root-stub handling, n and dt. Each iteration simulates 0.1 s, so
//! wall-s per sim-s = (reported time) / 0.1 s.
//!
//! Bench ids: `<joint>/n<n>/<stub>/sub<substeps>/dt<dt in µs>`.
//!
//! Measured (release, `cargo bench -p popup-verifier --bench flex`, with the
//! rapier patch of `vendor/README.md`; 2 shared cores with 17 % of the CPU
//! time stolen by the host), wall-s per sim-s; the previous figures, before
//! the patch and at load 2.4–3.7, in brackets:
//!
//! | joint        | n  | stub   | substeps | dt     | wall/sim | (before)    |
//! |--------------|----|--------|----------|--------|----------|-------------|
//! | spherical    | 10 | body   | 4        | 1 ms   | 1.96     | (4.1–5.2)   |
//! | spherical    | 10 | body   | 1        | 1 ms   | 0.53     | (0.99–1.45) |
//! | spherical    | 10 | merged | 1        | 1 ms   | 0.53     |             |
//! | spherical    | 10 | merged | 1        | 1.5 ms | 0.34     | (0.81)      |
//! | spherical    | 5  | merged | 1        | 1.5 ms | 0.125    | (0.24)      |
//! | cardan       | 10 | body   | 1        | 1 ms   | 1.03     | (2.7–3.7)   |
//! | bending pair | 10 | body   | 4        | 1 ms   | 1.88     | (5.0–5.5)   |
//! | bending pair | 10 | body   | 1        | 1 ms   | 0.51     | (1.15–1.23) |
//! | bending pair | 10 | merged | 1        | 1.5 ms | 0.34     | (0.63–1.08) |
//! | bending pair | 5  | merged | 1        | 1 ms   | 0.18     | (0.31–0.46) |
//! | bending pair | 5  | merged | 1        | 1.5 ms | 0.12     | (0.14–0.32) |
//! | planar       | 10 | merged | 1        | 1 ms   | 0.16     | (0.30–0.44) |
//! | planar       | 10 | merged | 1        | 1.5 ms | 0.078    | (0.16–0.28) |
//!
//! What sets the cost: rapier's multibody dynamics per substep. Before the
//! patch `perf` put 91 % of the time in its dense mass matrix (nalgebra
//! `quadform` JᵀMJ 51 %, Coriolis terms 32 %, LU 8 %), ∝ bodies × DoFs²; the
//! patch assembles each body's block over its ancestors' DoFs only, as
//! matrix products, which leaves the LU (∝ DoFs³) a larger share. Motor
//! constraints are negligible. Levers, in order: the step (the verifier
//! takes the largest with ≤ 1 % on the arm's first bending mode, ~12 ms on
//! the debris capture, see `benches/verify.rs`), substeps 4 → 1 (×4), n
//! (10 → 5: ×3–4; f1 +0.5 %), ghost bodies (revolute stacks cost as much as
//! spherical DoFs).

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
    // As the `popup` binary: freed memory is kept for the next run.
    popup_model::allocator::retain_freed_memory();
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
