//! Speed of the per-grid-point work of the planner on the 7-DOF fixture arm.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{DVector, Vector3};
use popup_model::dynamics::{affine_loads, crba, rnea};
use popup_model::kinematics::{frame_jacobian, frame_path_derivatives, ReferenceFrame};
use popup_model::robot::{load_robot, Data};

fn bench(c: &mut Criterion) {
    // As the `popup` binary: freed memory is kept for the next run.
    popup_model::allocator::retain_freed_memory();
    let path = format!("{}/tests/fixtures/arm7.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = load_robot(path).expect("fixture loads");
    let mut data = Data::new(&model);
    let q = DVector::from_fn(7, |i, _| 0.1 * i as f64 - 0.3);
    let q1 = DVector::from_fn(7, |i, _| 0.2 - 0.05 * i as f64);
    let q2 = DVector::from_fn(7, |i, _| 0.03 * i as f64);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let tool = model.frame_id("tool").expect("tool frame");
    c.bench_function("rnea_7dof", |b| {
        b.iter(|| rnea(&model, &mut data, black_box(&q), &q1, &q2, &g).tau[0])
    });
    c.bench_function("crba_7dof", |b| {
        b.iter(|| crba(&model, &mut data, black_box(&q))[(0, 0)])
    });
    c.bench_function("affine_loads_7dof", |b| {
        b.iter(|| affine_loads(&model, &mut data, black_box(&q), &q1, &q2, &g))
    });
    c.bench_function("frame_jacobian_7dof", |b| {
        b.iter(|| frame_jacobian(&model, &mut data, black_box(&q), tool, ReferenceFrame::Base))
    });
    c.bench_function("frame_path_derivatives_7dof", |b| {
        b.iter(|| frame_path_derivatives(&model, &mut data, tool, black_box(&q), &q1, &q2))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
