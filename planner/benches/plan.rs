//! Planning a whole scene (what `popup plan` does before writing files): robot and
//! collision world set-up, the route (DLS IK along the Cartesian approach, or
//! RRT-Connect), the checked time-optimal retiming and the clearance of every sample.
//!
//! Issue target: the whole debris capture under 1 s in release.
//! Run: `cargo bench -p popup-planner --bench plan`.

use criterion::{criterion_group, criterion_main, Criterion};
use popup_model::scene::Scene;
use popup_planner::plan::plan_scene;

fn scene(name: &str) -> Scene {
    Scene::load(format!(
        "{}/../scenes/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn bench(c: &mut Criterion) {
    // As the `popup` binary: freed memory is kept for the next run.
    popup_model::allocator::retain_freed_memory();
    let mut g = c.benchmark_group("plan_scene");
    g.sample_size(10);
    for name in [
        "debris_capture",
        "debris_capture_array",
        "debris_transport",
        "lab_target_a",
        "lab_target_b",
    ] {
        let s = scene(name);
        g.bench_function(name, |b| {
            b.iter(|| {
                let p = plan_scene(&s).unwrap();
                assert!(p.retimed.checked.outcome.is_optimal());
                p.retimed.checked.outcome.duration
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
