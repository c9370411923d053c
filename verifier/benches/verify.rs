//! Speed of `popup verify` on the space arm (popup_space7, two 4 m links
//! with 3-D flexible (spherical) virtual joints, fixed base, zero gravity):
//! a 2 s joint motion (all 7 joints, raised-cosine, 0.1 rad) replayed by the
//! full verifier (servo loops, load/EE/clearance monitors at the default
//! record rate). Each iteration simulates 2 s + 0.2 s settle, so
//! sim-s per wall-s = 2.2 / (reported time).
//!
//! Bench ids: `n<n>/dt<dt µs>/sub<substeps>`; `modal` is the default step rule
//! (the largest step ≤ 20 ms that shifts the arm's first bending mode by ≤ 1 %),
//! the others force a fixed step; `n3/modal/sub1` is the reduced-order model
//! `popup campaign` runs by default (`campaign::fidelity`). Figures in the
//! verifier README ("Speed").

use criterion::{criterion_group, criterion_main, Criterion};
use popup_model::planfile::{
    EeSample, HashedFile, LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins,
    PlanSample, PLAN_SCHEMA_VERSION,
};
use popup_model::robot::{load_robot, Model};
use popup_verifier::defects::Defects;
use popup_verifier::replay::{run, Job};
use popup_verifier::settings::VerifySettings;

fn plan(model: &Model) -> PlanFile {
    let q0 = [0.0f64, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0].map(|d| d.to_radians());
    let (t_end, amp) = (2.0, 0.1);
    let samples = (0..=20)
        .map(|i| {
            let t = i as f64 * t_end / 20.0;
            let w = std::f64::consts::PI / t_end;
            let s = 0.5 * (1.0 - (w * t).cos());
            let sd = 0.5 * w * (w * t).sin();
            PlanSample {
                t,
                q: q0.iter().map(|q| q + amp * s).collect(),
                qd: q0.iter().map(|_| amp * sd).collect(),
                qdd: vec![0.0; 7],
                tau: vec![0.0; 7],
                sections: Vec::new(),
                ee: EeSample {
                    position: [7.17, 0.0, 4.28],
                    quaternion: [0.0, 0.0, 0.0, 1.0],
                    speed: 0.0,
                    angular_speed: 0.0,
                    accel: 0.0,
                    angular_accel: 0.0,
                },
            }
        })
        .collect();
    let hf = |p: &str| HashedFile {
        path: p.into(),
        sha256: String::new(),
    };
    PlanFile {
        schema_version: PLAN_SCHEMA_VERSION,
        generator: "bench".into(),
        name: "bench".into(),
        inputs: PlanInputs {
            scene: None,
            urdf: hf("a.urdf"),
            sidecar: Some(hf("a.toml")),
            path: None,
        },
        robot: model.name().into(),
        joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(),
        conditions: PlanConditions {
            gravity: [0.0; 3],
            base_xyz: [0.0; 3],
            base_rpy: [0.0; 3],
            payload: None,
            pressures: ["link1", "link2"]
                .iter()
                .map(|l| LinkPressure {
                    link: l.to_string(),
                    pressure: 50e3,
                })
                .collect(),
            formulation: "wielgosz".into(),
            safety_factor: 1.0,
        },
        sections: Vec::new(),
        limits: serde_json::Value::Null,
        settings: serde_json::Value::Null,
        status: "optimal".into(),
        duration: t_end,
        thesis_law_duration: None,
        binding: Vec::new(),
        margins: PlanMargins {
            max_moment_ratio: None,
            min_clearance: None,
            camera: None,
            flexible: None,
            max_base_force_ratio: None,
            max_base_torque_ratio: None,
        },
        rate: 10.0,
        ee_frame: None,
        compensation: None,
        deployment: None,
        samples,
    }
}

fn bench(c: &mut Criterion) {
    // As the `popup` binary: freed memory is kept for the next run.
    popup_model::allocator::retain_freed_memory();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let model = load_robot(root.join("urdf/popup_space7.urdf")).expect("robot");
    let p = plan(&model);
    let mut g = c.benchmark_group("space7_verify_2.2s");
    g.sample_size(10);
    for (n, dt, sub) in [
        (10, None, 1),
        // The reduced-order model of `popup campaign` (campaign::fidelity).
        (3, None, 1),
        (10, Some(1.5e-3), 1),
        (10, Some(1e-3), 1),
        (5, Some(2e-3), 1),
    ] {
        let defaults = VerifySettings::default();
        let settings = VerifySettings {
            n_segments: n,
            dt: dt.unwrap_or(defaults.dt),
            max_bending_frequency_error: if dt.is_some() {
                0.0
            } else {
                defaults.max_bending_frequency_error
            },
            substeps: sub,
            settle_time: 0.2,
            preroll_time: 0.0,
            ..defaults
        };
        let id = match dt {
            Some(dt) => format!("n{n}/dt{}/sub{sub}", (dt * 1e6).round()),
            None => format!("n{n}/modal/sub{sub}"),
        };
        g.bench_function(id, |b| {
            b.iter(|| {
                let out = run(Job {
                    plan_path: "bench".into(),
                    plan: p.clone(),
                    model: model.clone(),
                    urdf: None,
                    scene: None,
                    defects: Defects::default(),
                    settings: settings.clone(),
                    changed_inputs: Vec::new(),
                    forced: false,
                    terminal: None,
                    progress: None,
                })
                .expect("run");
                assert!(out.report.simulated_time > 2.1);
                out.report.verdict
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
