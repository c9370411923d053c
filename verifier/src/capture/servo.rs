//! The visual-servo capture controller (thesis Fig. 4.19) and its open-loop
//! comparison case.
//!
//! Every control period (the camera frame rate) the controller
//! 1. reads the base camera (eye-to-hand): the target pose in the robot base
//!    frame, and closes the loop with the rigid-model (RBM) kinematics
//!    `x_e = k(q)` at the measured joints: errors Eq. (4.12) and (4.14) in
//!    the base frame, Jacobian `J_b`;
//! 2. tests whether the EE camera (eye-in-hand) sees the target: every
//!    feature point inside the pinhole field of view and within range
//!    ([`popup_model::camera::Pinhole`]), from the camera's actual (flexible,
//!    defective) pose. If it does, the target pose is measured in the EE
//!    frame (`x_e^e = 0`; the camera-to-EE mount is a known rigid transform),
//!    and the loop is closed in the EE frame with `J_e` of Eq. (4.18);
//! 3. desired EE velocity from the trapezoidal laws Eqs. (4.13), (4.15), joint
//!    velocities by the right pseudo-inverse, Eqs. (4.16)–(4.17);
//! 4. blends the two commands over `blend_time` when the EE camera's view
//!    appears or is lost (smoothstep weight), so the joint velocities stay
//!    continuous: the smoother transition the thesis names as future work.
//!    With `blend_time = 0` it switches as in the thesis.
//!
//! The joint reference integrates the commanded velocity; the servo loops of
//! [`crate::control`] track it. The grasp succeeds when the actual EE is
//! within the scene's tolerances of the target pose and its speed is below
//! the tolerance, and has stayed so for `task.tolerance.hold` (the gripper
//! closing, default 1 s); the run then ends. `open_loop` never uses the EE camera:
//! the rigid-model control of Fig. 4.6, which misses by the links'
//! deflection and any misalignment.

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use popup_model::kinematics::{
    forward_kinematics, frame_jacobian, frame_pose_by_id, ReferenceFrame,
};
use popup_model::robot::{Data, FrameId, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::law::{joint_velocity, quaternion_error, trapezoid_velocity};
use super::target::Target;
use crate::control::{Setpoint, TerminalController, TerminalState};
use crate::report::CaptureReport;
use crate::robot::kin;
use crate::settings::CaptureSettings;

/// One camera reading.
#[derive(Debug, Clone)]
struct Reading {
    t: f64,
    /// Target pose in the robot base frame (base camera).
    base: Isometry3<f64>,
    /// Target pose in the EE frame when the EE camera sees it.
    ee: Option<Isometry3<f64>>,
    /// Rigid-model EE pose in the base frame when the reading was taken.
    x_e: Isometry3<f64>,
}

/// The capture controller.
#[derive(Clone)]
pub struct CaptureController {
    model: Model,
    data: Data,
    ee: FrameId,
    /// The camera frame's model body and placement in it.
    camera: Option<(usize, Isometry3<f64>)>,
    target: Target,
    settings: CaptureSettings,
    use_ee_camera: bool,
    duration: f64,
    lower: DVector<f64>,
    upper: DVector<f64>,
    // state
    q_ref: Vec<f64>,
    qd_cmd: DVector<f64>,
    next_update: f64,
    weight: f64,
    /// Blend weight of the EE-camera law against the corrected base law.
    view_weight: f64,
    /// The last EE-camera joint-velocity command.
    last_camera: Option<DVector<f64>>,
    /// Base-frame correction of the base camera's target from the last EE-camera view.
    correction: Option<Isometry3<f64>>,
    readings: std::collections::VecDeque<Reading>,
    rng: ChaCha8Rng,
    updates: usize,
    // outcome
    t_switch: Option<f64>,
    t_grasp: Option<f64>,
    /// Since when the EE has been within every tolerance (the hold running).
    t_inside: Option<f64>,
    max_jump: f64,
    switch_gap: f64,
    last_errors: (f64, f64, f64),
}

/// Smoothstep 3w² − 2w³ (C¹ blend weight).
fn smoothstep(w: f64) -> f64 {
    let w = w.clamp(0.0, 1.0);
    w * w * (3.0 - 2.0 * w)
}

/// Box–Muller standard normal.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.gen_range(f64::EPSILON..1.0);
    let u2: f64 = rng.gen();
    let u1: f64 = u1;
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

fn iso(p: &[f64; 3], q: &[f64; 4]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2])),
    )
}

impl CaptureController {
    /// `q_start`: the plan's last setpoint; `use_ee_camera = false` is the
    /// open-loop (rigid-model) comparison case.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: Model,
        ee: FrameId,
        camera: Option<(usize, Isometry3<f64>)>,
        target: Target,
        settings: CaptureSettings,
        use_ee_camera: bool,
        duration: f64,
        q_start: Vec<f64>,
    ) -> Self {
        let data = Data::new(&model);
        let n = model.nq();
        let (lower, upper) = (model.lower_limits(), model.upper_limits());
        Self {
            data,
            ee,
            camera,
            target,
            settings,
            use_ee_camera,
            duration,
            lower,
            upper,
            q_ref: q_start,
            qd_cmd: DVector::zeros(n),
            next_update: 0.0,
            weight: 0.0,
            correction: None,
            view_weight: 0.0,
            last_camera: None,
            readings: Default::default(),
            rng: ChaCha8Rng::seed_from_u64(settings.seed),
            updates: 0,
            t_switch: None,
            t_grasp: None,
            t_inside: None,
            max_jump: 0.0,
            switch_gap: 0.0,
            last_errors: (f64::INFINITY, f64::INFINITY, f64::INFINITY),
            model,
        }
    }

    fn noisy(&mut self, pose: Isometry3<f64>) -> Isometry3<f64> {
        let (sp, sa) = (self.settings.noise_position, self.settings.noise_angle);
        if sp == 0.0 && sa == 0.0 {
            return pose;
        }
        let mut r = || normal(&mut self.rng);
        let dp = Vector3::new(r(), r(), r()) * sp;
        let da = Vector3::new(r(), r(), r()) * sa;
        Isometry3::from_parts(
            Translation3::from(pose.translation.vector + dp),
            UnitQuaternion::from_scaled_axis(da) * pose.rotation,
        )
    }

    /// What the cameras see now (exact, then noise).
    fn read(&mut self, st: &TerminalState<'_>) -> Reading {
        let base_w = iso(&st.base_position, &st.base_quaternion);
        let ee_w = iso(&st.ee_position, &st.ee_quaternion);
        let target = self.target.pose;
        let base = self.noisy(base_w.inverse() * target);
        let sees = match (&self.target.camera, self.camera) {
            (None, _) => true,
            (Some((_, pinhole)), Some((body, placement))) => {
                let cam_w = kin::to_iso(&st.sim.link_pose(body)) * placement;
                let inv = cam_w.inverse();
                self.target.features.iter().all(|p| {
                    let pc: Point3<f64> = inv * p;
                    pinhole.sees(&pc.coords, 0.0)
                })
            }
            (Some(_), None) => false,
        };
        let ee = if sees && self.use_ee_camera {
            Some(self.noisy(ee_w.inverse() * target))
        } else {
            None
        };
        let q = DVector::from_column_slice(&self.q_ref);
        forward_kinematics(&self.model, &mut self.data, &q);
        let x_e = frame_pose_by_id(&self.model, &self.data, self.ee);
        Reading {
            t: st.since_end,
            base,
            ee,
            x_e,
        }
    }

    /// Joint velocities from an error (linear e_p, angular e_o) and a Jacobian
    /// with rows [ω; v], in the frame the errors are written in.
    fn command(
        &self,
        e_p: Vector3<f64>,
        e_o: Vector3<f64>,
        jac: &nalgebra::Matrix6xX<f64>,
        t: f64,
    ) -> DVector<f64> {
        let tg = &self.target;
        // The law's gain is unbounded at zero error (√(2 a₀ ‖e‖)): cap it at
        // `capture.gain` (or the scene's lower one), below the first bending
        // mode, and at half the remaining error per control period
        // (sampled-data limit, rate/2), so the held command neither drives
        // the links nor overshoots.
        let gain = tg.gain(&self.settings);
        let cap = |v: Vector3<f64>, e: &Vector3<f64>| {
            let lim = gain * e.norm();
            if v.norm() > lim {
                v * (lim / v.norm())
            } else {
                v
            }
        };
        let v = cap(trapezoid_velocity(&e_p, t, tg.v0, tg.a0), &e_p);
        let n = jac.ncols();
        if tg.orientation {
            let w = cap(trapezoid_velocity(&e_o, t, tg.omega0, tg.alpha0), &e_o);
            let mut j = DMatrix::zeros(6, n);
            j.rows_mut(0, 3).copy_from(&jac.rows(3, 3));
            j.rows_mut(3, 3).copy_from(&jac.rows(0, 3));
            let vd = DVector::from_iterator(6, v.iter().chain(w.iter()).copied());
            joint_velocity(&j, &vd, self.settings.damping)
        } else {
            let j = DMatrix::from(jac.rows(3, 3));
            joint_velocity(
                &j,
                &DVector::from_column_slice(v.as_slice()),
                self.settings.damping,
            )
        }
    }

    fn update(&mut self, st: &TerminalState<'_>) {
        let now = self.read(st);
        // The rigid-model EE pose at the current joint reference (computed by `read`).
        let x_e = now.x_e;
        self.readings.push_back(now);
        // The newest reading at least `latency` old.
        let due = st.since_end - self.settings.latency;
        while self.readings.len() > 1 && self.readings[1].t <= due + 1e-12 {
            self.readings.pop_front();
        }
        let r = self.readings[0].clone();
        let t = st.since_end;
        // The rigid-model kinematics run on the joint reference the controller
        // integrates (the motors track it): the kinematic loop closes without the
        // servo lag (with the measured joints and no gain cap, a first version
        // limit-cycled at the lab target).
        let q = DVector::from_column_slice(&self.q_ref);
        let jb = frame_jacobian(
            &self.model,
            &mut self.data,
            &q,
            self.ee,
            ReferenceFrame::Base,
        );
        // 1. Base camera with the rigid-model kinematics, base frame (Fig. 4.6).
        let base_law = |goal: &Isometry3<f64>, this: &Self| {
            let e_p = goal.translation.vector - x_e.translation.vector;
            let e_o = quaternion_error(&x_e.rotation, &goal.rotation);
            this.command(e_p, e_o, &jb, t)
        };
        let qd_base = base_law(&r.base, self);
        // 2. EE camera, EE frame (x_e^e = 0, Q_e^e = identity; J_e of Eq. 4.18).
        let visible = r.ee.is_some() && r.t <= due + 1e-12;
        if let Some(m) = r.ee.filter(|_| visible) {
            // Hand-eye correction: where the EE camera puts the target relative
            // to the rigid-model EE, as a correction of the base camera's reading.
            self.correction = Some((r.x_e * m) * r.base.inverse());
            let je = frame_jacobian(
                &self.model,
                &mut self.data,
                &q,
                self.ee,
                ReferenceFrame::Local,
            );
            let e_o = quaternion_error(&UnitQuaternion::identity(), &m.rotation);
            self.last_camera = Some(self.command(m.translation.vector, e_o, &je, t));
        }
        // Out of view again (close to the handle the offset camera loses the grasp
        // point): the base camera with the last EE-camera correction.
        let qd_corrected = self.correction.map(|c| base_law(&(c * r.base), self));
        if visible && self.t_switch.is_none() {
            self.t_switch = Some(st.t);
            if let Some(e) = &self.last_camera {
                self.switch_gap = (e - &qd_base).amax();
            }
        }
        // 3. Blends over `blend_time` (smoothstep weights; 0 s = hard switches as in
        // the thesis): base law -> EE side after the first view (for good), and on
        // the EE side the camera law <-> the corrected base law as the view comes and goes.
        let period = 1.0 / self.settings.rate_hz;
        let ramp = |w: f64, goal: f64| {
            if self.settings.blend_time > 0.0 {
                let step = period / self.settings.blend_time;
                if goal > w {
                    (w + step).min(goal)
                } else {
                    (w - step).max(goal)
                }
            } else {
                goal
            }
        };
        if self.t_switch.is_some() {
            self.weight = ramp(self.weight, 1.0);
            self.view_weight = ramp(self.view_weight, if visible { 1.0 } else { 0.0 });
        }
        let ee_side = match (&self.last_camera, &qd_corrected) {
            (Some(cam), Some(corr)) => {
                let v = smoothstep(self.view_weight);
                Some(cam * v + corr * (1.0 - v))
            }
            _ => None,
        };
        let w = smoothstep(self.weight);
        let cmd = match &ee_side {
            Some(e) => &qd_base * (1.0 - w) + e * w,
            None => qd_base,
        };
        if self.updates > 0 {
            let jump = (&cmd - &self.qd_cmd).amax();
            self.max_jump = self.max_jump.max(jump);
        }
        self.qd_cmd = cmd;
        self.updates += 1;
    }

    fn check_grasp(&mut self, st: &TerminalState<'_>) {
        let ee_w = iso(&st.ee_position, &st.ee_quaternion);
        let tg = &self.target;
        let ep = (ee_w.translation.vector - tg.pose.translation.vector).norm();
        let eo = if tg.orientation {
            ee_w.rotation.angle_to(&tg.pose.rotation)
        } else {
            0.0
        };
        let speed = Vector3::from(st.ee_velocity).norm();
        self.last_errors = (ep, eo, speed);
        if ep <= tg.tol_position && eo <= tg.tol_orientation && speed <= tg.tol_speed {
            let since = *self.t_inside.get_or_insert(st.t);
            if st.t - since >= tg.tol_hold - 1e-9 {
                self.t_grasp = Some(st.t);
            }
        } else {
            self.t_inside = None;
        }
    }
}

impl TerminalController for CaptureController {
    fn boxed_clone(&self) -> Box<dyn TerminalController> {
        Box::new(self.clone())
    }
    fn name(&self) -> &str {
        if self.use_ee_camera {
            "visual_servo"
        } else {
            "open_loop"
        }
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn setpoint(&mut self, st: &TerminalState<'_>) -> Setpoint {
        if st.since_end + 1e-12 >= self.next_update {
            self.update(st);
            self.next_update += 1.0 / self.settings.rate_hz;
        }
        for (i, q) in self.q_ref.iter_mut().enumerate() {
            *q = (*q + self.qd_cmd[i] * st.dt).clamp(self.lower[i], self.upper[i]);
        }
        self.check_grasp(st);
        Setpoint {
            q: self.q_ref.clone(),
            qd: self.qd_cmd.iter().copied().collect(),
        }
    }

    fn finished(&self) -> bool {
        self.t_grasp.is_some()
    }

    fn corrects_ee(&self) -> bool {
        self.use_ee_camera
    }

    fn target_position(&self) -> Option<[f64; 3]> {
        Some(self.target.pose.translation.vector.into())
    }

    fn target_body(&self) -> Option<&str> {
        self.target.body.as_deref()
    }

    fn report(&self) -> Option<CaptureReport> {
        let (ep, eo, sp) = self.last_errors;
        Some(CaptureReport {
            mode: self.name().to_string(),
            grasped: self.t_grasp.is_some(),
            t_grasp: self.t_grasp,
            position_error: ep,
            orientation_error: eo,
            relative_speed: sp,
            t_switch: self.t_switch,
            switch_velocity_gap: self.switch_gap,
            max_joint_velocity_jump: self.max_jump,
            tolerance_position: self.target.tol_position,
            tolerance_orientation: self.target.tol_orientation,
            tolerance_speed: self.target.tol_speed,
            tolerance_hold: self.target.tol_hold,
            t_within: self.t_inside,
        })
    }
}
