//! The replay's data, built without I/O from a loaded plan, robot, scene and
//! verify runs: what to draw ([`super::geometry`]), and for each frame of the
//! planned motion and of each simulated run the world pose of every drawn
//! link, the EE position, and for a run each tube's moment ratio and bend.
//!
//! **The simulated arm.** Its links are placed by forward kinematics of the
//! simulated joint angles (`q_<joint>` of `timeseries.csv`) on the planned
//! base pose, with each inflatable link bent as a cantilever: tip
//! displacement δ = `deflection_<link>` (the verifier's tip deflection) and
//! tip slope 3δ/(2L), carried to every link beyond it. The time series has
//! no direction for δ: it is taken as the part across the tube of the
//! simulated EE's offset from the rigid arm at the same joint angles
//! (`ee_x/y/z` − FK). A free base's drift and defect misalignments are not
//! in the time series: they show in that offset, not in the base pose.

use std::path::Path;

use anyhow::Result;
use nalgebra::{DVector, Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use popup_model::kinematics::{forward_kinematics, joint_local_pose};
use popup_model::planfile::PlanFile;
use popup_model::robot::{Data, FrameId, Model};
use popup_model::scene::{Goal, Scene};
use serde::Serialize;

use super::geometry::{robot_links, scene_bodies, BodyView, LinkView};
use super::num::{pose7, r4};
use super::report::{SimRun, ViolationView};

/// The most frames a track keeps (the page shows the nearest frame).
pub const MAX_FRAMES: usize = 1500;

/// A marked instant of the timeline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phase {
    pub t: f64,
    pub label: String,
}

/// An arm's motion: per frame the time, the world pose of every drawn link
/// (7 numbers each, in the order of [`ViewData::links`]) and the EE position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Track {
    pub t: Vec<f64>,
    pub poses: Vec<Vec<f64>>,
    pub ee: Vec<[f64; 3]>,
}

/// The EE camera's field of view at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraShot {
    pub t: f64,
    /// World pose of the camera frame (z = optical axis).
    pub pose: [f64; 7],
    /// What the instant is (`plan end`, `camera switch`).
    pub label: String,
}

/// A simulated run of `popup verify`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunView {
    /// The report folder's name.
    pub name: String,
    pub verdict: String,
    pub track: Track,
    /// Indices into [`ViewData::links`] of the inflatable links, in the
    /// order of `ratio` and `bend`.
    pub tubes: Vec<usize>,
    /// Per frame, per tube: the largest moment / M_w since the previous frame.
    pub ratio: Vec<Vec<f64>>,
    /// Per frame, per tube: the bend as a vector in the link frame (x, y, z)
    /// across the tube: direction of the bend, length the arc's turning
    /// angle, rad ([`arc_angle`]).
    pub bend: Vec<Vec<f64>>,
    /// Per frame, per tube: the verifier's tip deflection, m.
    pub tip: Vec<Vec<f64>>,
    pub phases: Vec<Phase>,
    pub violations: Vec<ViolationView>,
    pub camera: Option<CameraShot>,
}

/// The EE camera model of the scene's grasp goal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraModel {
    pub frame: String,
    /// rad, full fields of view; m, detection range.
    pub fov_x: f64,
    pub fov_y: f64,
    pub max_range: f64,
    /// At the plan's end (where the planner checks it).
    pub planned: CameraShot,
}

/// Everything the page shows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewData {
    pub plan: String,
    pub robot: String,
    /// s, the plan's duration and the end of the timeline.
    pub duration: f64,
    pub t_end: f64,
    pub links: Vec<LinkView>,
    pub bodies: Vec<BodyView>,
    pub planned: Track,
    pub phases: Vec<Phase>,
    pub runs: Vec<RunView>,
    pub camera: Option<CameraModel>,
    /// Messages for the legend.
    pub notes: Vec<String>,
}

/// What [`build`] reads.
pub struct Inputs<'a> {
    pub plan: &'a PlanFile,
    pub model: &'a Model,
    pub urdf: &'a urdf_rs::Robot,
    pub urdf_dir: &'a Path,
    pub scene: Option<&'a Scene>,
    pub runs: &'a [SimRun],
}

/// Indices of at most `max` of `n` rows, evenly strided, the last included.
pub fn subsample(n: usize, max: usize) -> Vec<usize> {
    if n == 0 {
        return Vec::new();
    }
    let step = n.div_ceil(max.max(2) - 1).max(1);
    let mut idx: Vec<usize> = (0..n).step_by(step).collect();
    if idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    idx
}

/// Forward kinematics with optional bends: world pose of every body at `q`;
/// `bend[b]` (link frame) moves everything beyond body `b`.
struct Kin<'a> {
    model: &'a Model,
    base: Isometry3<f64>,
    data: Data,
}

impl<'a> Kin<'a> {
    fn new(model: &'a Model, base: Isometry3<f64>) -> Self {
        Self {
            model,
            base,
            data: Data::new(model),
        }
    }

    /// Rigid world poses (the model's forward kinematics).
    fn rigid(&mut self, q: &[f64]) -> Vec<Isometry3<f64>> {
        forward_kinematics(self.model, &mut self.data, &DVector::from_column_slice(q));
        self.data.body_pose.iter().map(|p| self.base * p).collect()
    }

    /// World poses with body `b`'s children moved by `bend[b]`.
    fn bent(&self, q: &[f64], bend: &[Option<Isometry3<f64>>]) -> Vec<Isometry3<f64>> {
        let q = DVector::from_column_slice(q);
        let mut poses: Vec<Isometry3<f64>> = Vec::with_capacity(self.model.nbodies());
        for body in self.model.bodies() {
            let pose = match body.parent {
                Some(p) => {
                    let local = joint_local_pose(body, &q);
                    match &bend[p] {
                        Some(b) => poses[p] * b * local,
                        None => poses[p] * local,
                    }
                }
                None => self.base,
            };
            poses.push(pose);
        }
        poses
    }
}

/// rad, the largest turning angle of [`arc_angle`]: where the tip's offset
/// L(1 − cos φ)/φ of an arc of length L is largest (0.7246 L).
const MAX_ARC_ANGLE: f64 = 2.3311;

/// rad, the turning angle φ of a circular arc of length `length` whose tip is
/// `delta` off the straight line: L(1 − cos φ)/φ = δ (≈ 2δ/L when small),
/// at most [`MAX_ARC_ANGLE`] (a larger δ is drawn at the widest arc).
pub fn arc_angle(delta: f64, length: f64) -> f64 {
    let offset = |phi: f64| (1.0 - phi.cos()) / phi;
    if !(delta > 0.0 && length > 0.0) {
        return 0.0;
    }
    let target = delta / length;
    if target >= offset(MAX_ARC_ANGLE) {
        return MAX_ARC_ANGLE;
    }
    let (mut lo, mut hi) = (0.0, MAX_ARC_ANGLE);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if mid > 0.0 && offset(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The motion of a tube's tip section (link frame) when the tube, root fixed,
/// bends into a circular arc of its length turning by `phi` towards the unit
/// vector `n` across it: what moves everything beyond the tube.
fn tip_bend(
    root: &Vector3<f64>,
    axis: &Unit<Vector3<f64>>,
    length: f64,
    n: &Vector3<f64>,
    phi: f64,
) -> Isometry3<f64> {
    let Some(k) = Unit::try_new(axis.cross(n), 1e-12) else {
        return Isometry3::identity();
    };
    if phi < 1e-12 || length <= 0.0 {
        return Isometry3::identity();
    }
    let a = axis.into_inner();
    let tip = root + a * length;
    let bent = root + (a * phi.sin() + n * (1.0 - phi.cos())) * (length / phi);
    Translation3::from(bent) * UnitQuaternion::from_axis_angle(&k, phi) * Translation3::from(-tip)
}

fn flat_poses(links: &[LinkView], poses: &[Isometry3<f64>]) -> Vec<f64> {
    links.iter().flat_map(|l| pose7(&poses[l.body])).collect()
}

/// The camera of the scene's grasp goal, if its frame is in the model.
fn camera_of(scene: Option<&Scene>, model: &Model) -> Option<(String, FrameId, [f64; 3])> {
    let Goal::Grasp {
        camera: Some(c), ..
    } = &scene?.task.goal
    else {
        return None;
    };
    let id = model.frame_id(&c.frame)?;
    Some((c.frame.clone(), id, [c.fov_x, c.fov_y, c.max_range]))
}

fn frame_world(model: &Model, poses: &[Isometry3<f64>], id: FrameId) -> Isometry3<f64> {
    let f = model.frame(id);
    poses[f.body] * f.placement
}

/// Build the replay's data.
pub fn build(inp: &Inputs) -> Result<ViewData> {
    let plan = inp.plan;
    let model = inp.model;
    let mut notes = Vec::new();
    let base = popup_model::scene::Pose {
        xyz: plan.conditions.base_xyz,
        rpy: plan.conditions.base_rpy,
    }
    .to_isometry();
    let packages = popup_model::mesh::PackagePaths::from_env(
        inp.scene.map_or(&[][..], |s| &s.robot.package_paths[..]),
    );
    let mut links = robot_links(model, inp.urdf, inp.urdf_dir, &packages, &mut notes)?;
    let mut kin = Kin::new(model, base);

    // Bodies carried from the start ride on the payload link.
    let mut carry = None;
    if let (Some(scene), Some(first)) = (inp.scene, plan.samples.first()) {
        if let Some(p) = scene
            .payload
            .as_ref()
            .filter(|_| scene.carried_bodies().next().is_some())
        {
            if let Some(body) = model.body_index(&p.frame) {
                let idx = match links.iter().position(|l| l.body == body) {
                    Some(i) => i,
                    None => {
                        links.push(LinkView {
                            name: p.frame.clone(),
                            body,
                            parts: Vec::new(),
                            tube: None,
                        });
                        links.len() - 1
                    }
                };
                carry = Some((idx, kin.rigid(&first.q)[body]));
            }
        }
    }
    let bodies = match inp.scene {
        Some(s) => scene_bodies(s, carry)?,
        None => {
            notes.push("the plan has no scene (popup retime): only the arm is drawn".into());
            Vec::new()
        }
    };

    // The planned motion.
    let idx = subsample(plan.samples.len(), MAX_FRAMES);
    let mut planned = Track {
        t: Vec::with_capacity(idx.len()),
        poses: Vec::with_capacity(idx.len()),
        ee: Vec::with_capacity(idx.len()),
    };
    for &i in &idx {
        let s = &plan.samples[i];
        let poses = kin.rigid(&s.q);
        planned.t.push(r4(s.t));
        planned.poses.push(flat_poses(&links, &poses));
        let ee = base * Point3::from(s.ee.position);
        planned.ee.push([ee.x, ee.y, ee.z].map(r4));
    }
    let duration = plan.samples.last().map_or(0.0, |s| s.t);
    let phases = vec![Phase {
        t: r4(duration),
        label: "plan end".into(),
    }];

    let cam = camera_of(inp.scene, model);
    let camera = match (&cam, plan.samples.last()) {
        (Some((frame, id, [fx, fy, range])), Some(last)) => Some(CameraModel {
            frame: frame.clone(),
            fov_x: r4(*fx),
            fov_y: r4(*fy),
            max_range: r4(*range),
            planned: CameraShot {
                t: r4(last.t),
                pose: pose7(&frame_world(model, &kin.rigid(&last.q), *id)),
                label: "plan end".into(),
            },
        }),
        _ => {
            if inp.scene.is_some() {
                notes.push("no EE camera in the scene's goal: no field of view drawn".into());
            }
            None
        }
    };

    let mut runs = Vec::new();
    for run in inp.runs {
        runs.push(run_view(
            run,
            model,
            &links,
            &mut kin,
            cam.as_ref().map(|c| c.1),
        )?);
        notes.extend(run.notes.iter().cloned());
    }
    if !runs.is_empty() {
        notes.push(
            "simulated arm: joint angles of timeseries.csv on the planned base; each tube bent into an arc whose tip is off by the verifier's tip deflection, in the direction of the simulated EE's offset from the rigid arm (an estimate: the time series has no direction)"
                .into(),
        );
    }
    let t_end = runs
        .iter()
        .filter_map(|r| r.track.t.last().copied())
        .fold(r4(duration), f64::max);
    Ok(ViewData {
        plan: plan.name.clone(),
        robot: model.name().to_string(),
        duration: r4(duration),
        t_end,
        links,
        bodies,
        planned,
        phases,
        runs,
        camera,
        notes,
    })
}

/// One simulated run as drawn frames.
fn run_view(
    run: &SimRun,
    model: &Model,
    links: &[LinkView],
    kin: &mut Kin,
    camera: Option<FrameId>,
) -> Result<RunView> {
    // The report's EE frame, else the last link's frame (reports always name one).
    let ee_id = run
        .ee_frame
        .as_deref()
        .and_then(|f| model.frame_id(f))
        .or_else(|| model.bodies().last().and_then(|b| model.frame_id(&b.name)))
        .unwrap_or(FrameId(0));
    // The tubes, in the order of the run's links.
    let tubes: Vec<(usize, usize, &popup_model::robot::Inflatable)> = run
        .links
        .iter()
        .enumerate()
        .filter_map(|(k, name)| {
            let li = links.iter().position(|l| &l.name == name)?;
            let f = model
                .inflatables()
                .iter()
                .find(|f| f.body == links[li].body)?;
            Some((k, li, f))
        })
        .collect();
    let idx = subsample(run.t.len(), MAX_FRAMES);
    let mut track = Track {
        t: Vec::new(),
        poses: Vec::new(),
        ee: Vec::new(),
    };
    let (mut ratio, mut bend, mut tip) = (Vec::new(), Vec::new(), Vec::new());
    let mut prev = 0;
    for &i in &idx {
        let q = &run.q[i];
        let rigid = kin.rigid(q);
        let ee_rigid = frame_world(model, &rigid, ee_id).translation.vector;
        let offset = Vector3::from(run.ee[i]) - ee_rigid;
        let mut bends = vec![None; model.nbodies()];
        let (mut frame_bend, mut frame_tip) = (Vec::new(), Vec::new());
        for (k, _, f) in &tubes {
            let r = rigid[f.body].rotation;
            let local = r.inverse() * offset;
            let across = local - f.axis.into_inner() * local.dot(&f.axis);
            let delta = run.deflection[i][*k];
            let (n, phi) = match across.try_normalize(1e-9) {
                Some(n) => (n, arc_angle(delta, f.params.free_length)),
                None => (Vector3::zeros(), 0.0),
            };
            bends[f.body] = Some(tip_bend(&f.root, &f.axis, f.params.free_length, &n, phi));
            frame_bend.extend([n.x * phi, n.y * phi, n.z * phi].map(r4));
            frame_tip.push(r4(delta));
        }
        let poses = kin.bent(q, &bends);
        track.t.push(r4(run.t[i]));
        track.poses.push(flat_poses(links, &poses));
        track.ee.push(run.ee[i].map(r4));
        // The peak since the previous kept row, so that subsampling keeps peaks.
        ratio.push(
            tubes
                .iter()
                .map(|(k, _, _)| {
                    r4(run.ratio[prev..=i]
                        .iter()
                        .map(|row| row[*k])
                        .fold(0.0, f64::max))
                })
                .collect(),
        );
        bend.push(frame_bend);
        tip.push(frame_tip);
        prev = i + 1;
    }
    let mut phases = Vec::new();
    if let Some(t) = run.t_switch {
        phases.push(Phase {
            t: r4(t),
            label: "camera switch".into(),
        });
    }
    if let Some(t) = run.t_grasp {
        phases.push(Phase {
            t: r4(t),
            label: "grasp".into(),
        });
    }
    let shot = match (camera, run.t_switch) {
        (Some(id), Some(ts)) => {
            let i = run.t.partition_point(|&t| t < ts).min(run.t.len() - 1);
            Some(CameraShot {
                t: r4(ts),
                pose: pose7(&frame_world(model, &kin.rigid(&run.q[i]), id)),
                label: "camera switch".into(),
            })
        }
        _ => None,
    };
    let name = run.dir.file_name().map_or_else(
        || run.dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    Ok(RunView {
        name,
        verdict: run.verdict.clone(),
        track,
        tubes: tubes.iter().map(|(_, li, _)| *li).collect(),
        ratio,
        bend,
        tip,
        phases,
        violations: run
            .violations
            .iter()
            .map(|v| ViolationView {
                t_start: r4(v.t_start),
                t_end: r4(v.t_end),
                t_worst: r4(v.t_worst),
                value: r4(v.value),
                limit: r4(v.limit),
                ..v.clone()
            })
            .collect(),
        camera: shot,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsampling_keeps_the_ends_and_the_bound() {
        assert_eq!(subsample(0, 10), Vec::<usize>::new());
        assert_eq!(subsample(3, 10), vec![0, 1, 2]);
        for n in [10, 1501, 15000, 15001] {
            let idx = subsample(n, MAX_FRAMES);
            assert!(idx.len() <= MAX_FRAMES, "{n}: {}", idx.len());
            assert_eq!((idx[0], *idx.last().unwrap()), (0, n - 1));
        }
    }

    #[test]
    fn an_arc_bend_keeps_the_length_and_puts_the_tip_delta_off() {
        let (l, delta) = (2.0, 0.1);
        let phi = arc_angle(delta, l);
        assert!((l * (1.0 - phi.cos()) / phi - delta).abs() < 1e-12, "{phi}");
        assert!((phi - 2.0 * delta / l).abs() < 2e-3, "small bends: 2δ/L");
        let (axis, down) = (Vector3::x_axis(), Vector3::new(0.0, 0.0, -1.0));
        let b = tip_bend(&Vector3::zeros(), &axis, l, &down, phi);
        let tip = b * Point3::new(2.0, 0.0, 0.0);
        assert!((tip.z + delta).abs() < 1e-12, "{tip}");
        assert!(
            (tip.coords.norm() - l * (phi / 2.0).sin() / (phi / 2.0)).abs() < 1e-12,
            "chord"
        );
        // one metre beyond the tip: along the tip's tangent, turned by φ downwards
        let beyond = b * Point3::new(3.0, 0.0, 0.0) - tip;
        assert!((beyond - Vector3::new(phi.cos(), 0.0, -phi.sin())).norm() < 1e-12);
        assert_eq!(
            tip_bend(&Vector3::zeros(), &axis, l, &down, 0.0),
            Isometry3::identity()
        );
        assert_eq!(arc_angle(5.0, l), MAX_ARC_ANGLE, "past the widest arc");
        assert_eq!(arc_angle(0.0, l), 0.0);
    }
}
