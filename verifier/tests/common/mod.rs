//! Test helpers: synthetic plans that hold a joint configuration.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use popup_model::planfile::{
    EeSample, HashedFile, LinkPressure, PlanConditions, PlanFile, PlanInputs, PlanMargins,
    PlanPayload, PlanSample, PLAN_SCHEMA_VERSION,
};
use popup_model::robot::{load_robot, Model};
use popup_verifier::defects::Defects;
use popup_verifier::replay::{run, Job, Outcome};
use popup_verifier::robot::kin;
use popup_verifier::settings::VerifySettings;

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn robot(name: &str) -> (PathBuf, Model) {
    let p = repo().join("urdf").join(format!("{name}.urdf"));
    let m = load_robot(&p).expect("robot");
    (p, m)
}

/// EE (frame `ee`) position in the base frame by the verifier's rigid FK.
pub fn ee_of(model: &Model, q: &[f64]) -> [f64; 3] {
    let f = model.frame(model.frame_id("ee").expect("ee"));
    let poses = kin::link_poses(
        model,
        &kin::nominal_origins(model),
        q,
        &Isometry3::identity(),
    );
    let p = (poses[f.body] * f.placement).translation.vector;
    [p.x, p.y, p.z]
}

/// A plan holding `q` for `duration` s, samples every 0.1 s.
pub fn hold_plan(
    model: &Model,
    q: &[f64],
    duration: f64,
    gravity: [f64; 3],
    pressure: f64,
    payload: Option<PlanPayload>,
) -> PlanFile {
    let n = (duration / 0.1).round().max(1.0) as usize;
    let ee = ee_of(model, q);
    let samples = (0..=n)
        .map(|i| PlanSample {
            t: i as f64 * duration / n as f64,
            q: q.to_vec(),
            qd: vec![0.0; q.len()],
            qdd: vec![0.0; q.len()],
            tau: vec![0.0; q.len()],
            sections: Vec::new(),
            ee: EeSample {
                position: ee,
                quaternion: [0.0, 0.0, 0.0, 1.0],
                speed: 0.0,
                angular_speed: 0.0,
                accel: 0.0,
                angular_accel: 0.0,
            },
        })
        .collect();
    let hf = |p: &str| HashedFile {
        path: p.into(),
        sha256: String::new(),
    };
    PlanFile {
        schema_version: PLAN_SCHEMA_VERSION,
        generator: "test".into(),
        name: "hold".into(),
        inputs: PlanInputs {
            scene: None,
            urdf: hf("robot.urdf"),
            sidecar: Some(hf("robot.toml")),
            path: None,
        },
        robot: model.name().into(),
        joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(),
        conditions: PlanConditions {
            gravity,
            base_xyz: [0.0; 3],
            base_rpy: [0.0; 3],
            payload,
            pressures: model
                .inflatables()
                .iter()
                .map(|f| LinkPressure {
                    link: f.params.link.clone(),
                    pressure,
                })
                .collect(),
            formulation: "wielgosz".into(),
            safety_factor: 1.0,
        },
        sections: Vec::new(),
        limits: serde_json::Value::Null,
        settings: serde_json::Value::Null,
        status: "optimal".into(),
        duration,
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

pub fn point_payload(link: &str, mass: f64) -> PlanPayload {
    PlanPayload {
        link: link.into(),
        mass,
        com: [0.0; 3],
        inertia: [0.0; 6],
    }
}

pub fn verify(
    model: &Model,
    plan: PlanFile,
    defects: Defects,
    settings: VerifySettings,
) -> Outcome {
    run(Job {
        plan_path: "plan.json".into(),
        plan,
        model: model.clone(),
        urdf: None,
        scene: None,
        defects,
        settings,
        changed_inputs: Vec::new(),
        forced: false,
        terminal: None,
        progress: None,
    })
    .expect("run")
}

/// Scales every number in attribute values `name="…"` of the given attribute names.
fn scale_attrs(text: &str, attrs: &[&str], factor: f64) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    'outer: while !rest.is_empty() {
        for a in attrs {
            let key = format!(" {a}=\"");
            if rest.starts_with(&key) {
                let after = &rest[key.len()..];
                let end = after.find('"').expect("closing quote");
                let v: f64 = after[..end].parse().expect("number");
                out.push_str(&format!("{key}{}\"", v * factor));
                rest = &after[end + 1..];
                continue 'outer;
            }
        }
        let c = rest.chars().next().expect("char");
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// A copy of a shipped robot whose own masses (URDF links and tube walls)
/// are scaled by `factor`, in a fresh temporary directory.
pub fn robot_with_mass_scale(name: &str, factor: f64, tag: &str) -> Model {
    let dir = std::env::temp_dir().join(format!("popup-verify-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let urdf =
        std::fs::read_to_string(repo().join("urdf").join(format!("{name}.urdf"))).expect("urdf");
    let urdf = scale_attrs(
        &urdf,
        &["value", "ixx", "iyy", "izz", "ixy", "ixz", "iyz"],
        factor,
    );
    let side =
        std::fs::read_to_string(repo().join("urdf").join(format!("{name}.toml"))).expect("toml");
    let side: String = side
        .lines()
        .map(|l| {
            if let Some(v) = l.strip_prefix("density = ") {
                let num: f64 = v
                    .split_whitespace()
                    .next()
                    .expect("v")
                    .parse()
                    .expect("density");
                format!("density = {}", num * factor)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.join(format!("{name}.urdf")), urdf).expect("write");
    std::fs::write(dir.join(format!("{name}.toml")), side).expect("write");
    let m = load_robot(dir.join(format!("{name}.urdf"))).expect("scaled robot");
    let _ = std::fs::remove_dir_all(&dir);
    m
}

/// A plan moving every joint by `amp` rad along a raised cosine in `t_end` s
/// (EE positions by the rigid FK), from `q0`.
pub fn motion_plan(
    model: &Model,
    q0: &[f64],
    amp: f64,
    t_end: f64,
    gravity: [f64; 3],
    pressure: f64,
) -> PlanFile {
    let mut plan = hold_plan(model, q0, t_end, gravity, pressure, None);
    let w = std::f64::consts::PI / t_end;
    for s in &mut plan.samples {
        let t = s.t;
        let (p, v) = (0.5 * (1.0 - (w * t).cos()), 0.5 * w * (w * t).sin());
        s.q = q0.iter().map(|q| q + amp * p).collect();
        s.qd = vec![amp * v; q0.len()];
        s.ee.position = ee_of(model, &s.q);
    }
    plan
}
