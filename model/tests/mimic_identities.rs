//! URDF `<mimic>` joints against the same tree coupled by hand.
//!
//! `mimic_arm.urdf` has four coordinates and four mimic joints (one distal
//! of its master, a gripper's sibling finger, a mimic of a mimic, a
//! prismatic mimic of a revolute); `mimic_arm_free.urdf` is the same tree
//! with every joint independent (eight coordinates). With the coupling
//! `q_full = G q + g0` (G, g0 written out below from the URDF, not from the
//! model), pinocchio-style identities must hold:
//! body poses and section wrenches equal, `J = J_full G`,
//! `τ = Gᵀ τ_full(G q + g0, G q̇, G q̈)`, `M = Gᵀ M_full G`; and on the mimic
//! model alone `M q̈ + h = RNEA` and the Jacobian against central
//! differences of the forward kinematics.

use nalgebra::{DMatrix, DVector, Vector3};
use popup_model::dynamics::{crba, nonlinear_effects, rnea};
use popup_model::kinematics::{
    forward_kinematics, forward_motion, frame_classical_acceleration, frame_jacobian,
    frame_path_derivatives, frame_pose_by_id, frame_velocity, ReferenceFrame,
};
use popup_model::robot::{load_robot, Data, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn fixture(name: &str) -> String {
    format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str) -> Model {
    match load_robot(fixture(name)) {
        Ok(m) => m,
        Err(e) => panic!("fixture {name} must load: {e}"),
    }
}

/// Rows of the coupling, by joint of the free model: (joint, master, m, o).
const COUPLING: [(&str, &str, f64, f64); 8] = [
    ("j1", "j1", 1.0, 0.0),
    ("j2", "j2", 1.0, 0.0),
    ("j3", "j2", -0.7, 0.2),
    ("j4", "j4", 1.0, 0.0),
    ("finger_l", "finger_l", 1.0, 0.0),
    ("finger_r", "finger_l", -1.0, 0.0),
    // aux = 1.5 j3 − 0.1 = 1.5 (−0.7 j2 + 0.2) − 0.1
    ("aux", "j2", -1.05, 0.2),
    ("slide", "j1", 0.05, 0.01),
];

/// `G` (nq_full × nq) and `g0` in the free model's and the mimic model's
/// coordinate orders.
fn coupling(mimic: &Model, free: &Model) -> (DMatrix<f64>, DVector<f64>) {
    let mut g = DMatrix::zeros(free.nq(), mimic.nq());
    let mut g0 = DVector::zeros(free.nq());
    for (joint, master, m, o) in COUPLING {
        let r = free.joint_index(joint).expect("free joint");
        let c = mimic.joint_index(master).expect("master");
        g[(r, c)] = m;
        g0[r] = o;
    }
    (g, g0)
}

struct Pair {
    mimic: Model,
    free: Model,
    g: DMatrix<f64>,
    g0: DVector<f64>,
    dm: Data,
    df: Data,
}

fn pair() -> Pair {
    let mimic = load("mimic_arm.urdf");
    let free = load("mimic_arm_free.urdf");
    let (g, g0) = coupling(&mimic, &free);
    let dm = Data::new(&mimic);
    let df = Data::new(&free);
    Pair {
        mimic,
        free,
        g,
        g0,
        dm,
        df,
    }
}

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> DVector<f64> {
    DVector::from_iterator(
        model.nq(),
        model.joints().iter().map(|j| {
            let lo = j.lower.max(-2.0);
            let hi = j.upper.min(2.0);
            rng.gen_range(lo..hi)
        }),
    )
}

fn random_vec(n: usize, rng: &mut ChaCha8Rng, scale: f64) -> DVector<f64> {
    DVector::from_iterator(n, (0..n).map(|_| rng.gen_range(-scale..scale)))
}

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// Largest entry of `a − b` relative to `1 + max|b|`.
fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / (1.0 + b.abs().max())
}

#[test]
fn structure_couplings_and_narrowed_limits() {
    let p = pair();
    let m = &p.mimic;
    assert_eq!(m.nq(), 4);
    assert_eq!(m.joint_names(), ["j1", "j2", "j4", "finger_l"]);
    assert_eq!(p.free.nq(), 8);
    let body = |link: &str| &m.bodies()[m.body_index(link).expect("link")];
    let aux = body("aux_link")
        .joint
        .mimic
        .clone()
        .expect("aux is a mimic");
    assert_eq!(aux.master, "j2");
    assert!((aux.multiplier + 1.05).abs() < 1e-15 && (aux.offset - 0.2).abs() < 1e-15);
    assert_eq!(body("aux_link").joint.q_index, m.joint_index("j2"));
    assert_eq!(body("slider").joint.q_index, Some(0));
    assert_eq!(m.mimic_bodies().len(), 4);
    // j3 = −0.7 j2 + 0.2 within [−0.5, 1.0]: j2 ∈ [−8/7, 1]; |q̇_j3| ≤ 1 → 1/0.7.
    let j2 = &m.joints()[1];
    assert!((j2.lower + 0.8 / 0.7).abs() < 1e-12, "{}", j2.lower);
    assert!((j2.upper - 1.0).abs() < 1e-12, "{}", j2.upper);
    assert!((j2.velocity - 1.0 / 0.7).abs() < 1e-12);
    // finger_r = −finger_l within [−0.04, 0]: the same range; others unchanged.
    let fl = &m.joints()[3];
    assert_eq!((fl.lower, fl.upper, fl.velocity), (0.0, 0.04, 0.2));
    assert_eq!((m.joints()[0].lower, m.joints()[0].upper), (-2.5, 2.5));
}

#[test]
fn poses_sections_and_jacobians_match_the_hand_coupled_tree() {
    let mut p = pair();
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let frames = [
        "tool",
        "finger_r",
        "aux_link",
        "slider",
        "link2_mid",
        "link3",
    ];
    let mut worst_pose = 0.0_f64;
    let mut worst_jac = 0.0_f64;
    for _ in 0..20 {
        let q = random_q(&p.mimic, &mut rng);
        let qf = &p.g * &q + &p.g0;
        forward_kinematics(&p.mimic, &mut p.dm, &q);
        forward_kinematics(&p.free, &mut p.df, &qf);
        for (a, b) in p.dm.body_pose.iter().zip(&p.df.body_pose) {
            worst_pose = worst_pose.max((a.to_homogeneous() - b.to_homogeneous()).abs().max());
        }
        for name in frames {
            let fm = p.mimic.frame_id(name).expect("frame");
            let ff = p.free.frame_id(name).expect("frame");
            for r in [ReferenceFrame::Base, ReferenceFrame::Local] {
                let jm = frame_jacobian(&p.mimic, &mut p.dm, &q, fm, r);
                let jf = frame_jacobian(&p.free, &mut p.df, &qf, ff, r);
                let jm = DMatrix::from_column_slice(6, p.mimic.nq(), jm.as_slice());
                let jf = DMatrix::from_column_slice(6, p.free.nq(), jf.as_slice());
                worst_jac = worst_jac.max(rel_err(&jm, &(&jf * &p.g)));
            }
        }
    }
    eprintln!("mimic_arm: poses {worst_pose:.1e}, J vs J_full G {worst_jac:.1e}");
    assert_eq!(p.dm.body_pose.len(), p.df.body_pose.len());
    assert!(worst_pose < 1e-12, "poses differ by {worst_pose:e}");
    assert!(worst_jac < 1e-12, "J vs J_full G: {worst_jac:e}");
    // The coupling matters: without it (q_full = [q, 0…] by name) the
    // tool pose differs.
    let q = DVector::from_vec(vec![0.3, 0.4, 0.05, 0.02]);
    let mut naive = DVector::zeros(p.free.nq());
    for (i, n) in p.mimic.joint_names().iter().enumerate() {
        naive[p.free.joint_index(n).expect("joint")] = q[i];
    }
    forward_kinematics(&p.mimic, &mut p.dm, &q);
    forward_kinematics(&p.free, &mut p.df, &naive);
    let tool = p.mimic.frame_id("tool").expect("tool");
    let d = (frame_pose_by_id(&p.mimic, &p.dm, tool).translation.vector
        - frame_pose_by_id(&p.free, &p.df, tool).translation.vector)
        .norm();
    assert!(d > 1e-2, "the uncoupled tree should differ, {d}");
}

#[test]
fn rnea_and_mass_matrix_are_the_contracted_full_ones() {
    let mut p = pair();
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let (mut worst_tau, mut worst_m, mut worst_sec, mut worst_root) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..20 {
        let q = random_q(&p.mimic, &mut rng);
        let qd = random_vec(p.mimic.nq(), &mut rng, 1.0);
        let qdd = random_vec(p.mimic.nq(), &mut rng, 2.0);
        let qf = &p.g * &q + &p.g0;
        let (qdf, qddf) = (&p.g * &qd, &p.g * &qdd);
        let lm = rnea(&p.mimic, &mut p.dm, &q, &qd, &qdd, &gravity()).clone();
        let lf = rnea(&p.free, &mut p.df, &qf, &qdf, &qddf, &gravity()).clone();
        let tau_expect = p.g.transpose() * &lf.tau;
        let tm = DMatrix::from_column_slice(p.mimic.nq(), 1, lm.tau.as_slice());
        let te = DMatrix::from_column_slice(p.mimic.nq(), 1, tau_expect.as_slice());
        worst_tau = worst_tau.max(rel_err(&tm, &te));
        for (a, b) in lm.sections.iter().zip(&lf.sections) {
            let d = (a.to_vector() - b.to_vector()).abs().max();
            worst_sec = worst_sec.max(d / (1.0 + b.to_vector().abs().max()));
        }
        worst_root = worst_root.max((lm.root - lf.root).abs().max() / (1.0 + lf.root.abs().max()));
        let mm = crba(&p.mimic, &mut p.dm, &q).clone();
        let mf = crba(&p.free, &mut p.df, &qf).clone();
        worst_m = worst_m.max(rel_err(&mm, &(p.g.transpose() * &mf * &p.g)));
        assert!((&mm - mm.transpose()).abs().max() < 1e-14, "M symmetric");
    }
    eprintln!(
        "mimic_arm: τ {worst_tau:.1e}, M {worst_m:.1e}, sections {worst_sec:.1e}, root {worst_root:.1e}"
    );
    assert!(worst_tau < 1e-12, "τ vs Gᵀ τ_full: {worst_tau:e}");
    assert!(worst_m < 1e-12, "M vs Gᵀ M_full G: {worst_m:e}");
    assert!(worst_sec < 1e-12, "section wrenches: {worst_sec:e}");
    assert!(worst_root < 1e-12, "root wrench: {worst_root:e}");
}

#[test]
fn mass_matrix_and_nonlinear_terms_give_rnea_on_the_mimic_model() {
    let p = pair();
    let m = &p.mimic;
    let mut data = Data::new(m);
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut worst = 0.0_f64;
    for _ in 0..20 {
        let q = random_q(m, &mut rng);
        let qd = random_vec(m.nq(), &mut rng, 1.5);
        let qdd = random_vec(m.nq(), &mut rng, 3.0);
        let tau = rnea(m, &mut data, &q, &qd, &qdd, &gravity()).tau.clone();
        let h = nonlinear_effects(m, &mut data, &q, &qd, &gravity());
        let mm = crba(m, &mut data, &q).clone();
        let lhs = &mm * &qdd + h;
        let e = (&lhs - &tau).abs().max() / (1.0 + tau.abs().max());
        worst = worst.max(e);
        // Kinetic energy ½ q̇ᵀ M q̇ is positive: M positive definite.
        assert!(mm.clone().cholesky().is_some(), "M positive definite");
    }
    eprintln!("mimic_arm: M q̈ + h vs RNEA {worst:.1e}");
    assert!(worst < 1e-12, "M q̈ + h vs RNEA: {worst:e}");
}

#[test]
fn jacobian_matches_central_differences_and_the_frame_motion() {
    let p = pair();
    let m = &p.mimic;
    let mut data = Data::new(m);
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let h = 1e-6;
    let (mut worst_fd, mut worst_v, mut worst_a) = (0.0_f64, 0.0_f64, 0.0_f64);
    for name in ["tool", "finger_r", "aux_link", "slider"] {
        let f = m.frame_id(name).expect("frame");
        for _ in 0..5 {
            let q = random_q(m, &mut rng);
            let j = frame_jacobian(m, &mut data, &q, f, ReferenceFrame::Base);
            for k in 0..m.nq() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[k] += h;
                qm[k] -= h;
                forward_kinematics(m, &mut data, &qp);
                let pp = frame_pose_by_id(m, &data, f);
                forward_kinematics(m, &mut data, &qm);
                let pm = frame_pose_by_id(m, &data, f);
                let v = (pp.translation.vector - pm.translation.vector) / (2.0 * h);
                let w = (pp.rotation * pm.rotation.inverse()).scaled_axis() / (2.0 * h);
                for r in 0..3 {
                    worst_fd = worst_fd.max((j[(r, k)] - w[r]).abs());
                    worst_fd = worst_fd.max((j[(3 + r, k)] - v[r]).abs());
                }
            }
            // Spatial velocity of the frame = J q̇; its classical
            // acceleration against the difference of J q̇ along q(t).
            let qd = random_vec(m.nq(), &mut rng, 1.0);
            let qdd = random_vec(m.nq(), &mut rng, 1.0);
            forward_motion(m, &mut data, &q, &qd, &qdd);
            let vel = frame_velocity(m, &data, f);
            let jqd = &j * &qd;
            worst_v = worst_v.max((vel - jqd).abs().max());
            let (w_dot, p_dd) = frame_classical_acceleration(m, &data, f);
            let dt = 1e-6;
            let at = |t: f64, data: &mut Data| {
                let qt = &q + &qd * t + &qdd * (0.5 * t * t);
                let qdt = &qd + &qdd * t;
                frame_jacobian(m, data, &qt, f, ReferenceFrame::Base) * qdt
            };
            let acc = (at(dt, &mut data) - at(-dt, &mut data)) / (2.0 * dt);
            for r in 0..3 {
                worst_a = worst_a.max((acc[r] - w_dot[r]).abs());
                worst_a = worst_a.max((acc[3 + r] - p_dd[r]).abs());
            }
            // Path derivatives are the same quantities with q′, q″.
            let (p1, p2, w1, w2) = frame_path_derivatives(m, &mut data, f, &q, &qd, &qdd);
            assert!((p1 - jqd.fixed_rows::<3>(3)).abs().max() < 1e-12);
            assert!((w1 - jqd.fixed_rows::<3>(0)).abs().max() < 1e-12);
            assert!((p2 - p_dd).abs().max() < 1e-12 && (w2 - w_dot).abs().max() < 1e-12);
        }
    }
    eprintln!(
        "mimic_arm: J vs central differences {worst_fd:.1e}, velocity {worst_v:.1e}, acceleration {worst_a:.1e}"
    );
    assert!(worst_fd < 1e-7, "J vs central differences: {worst_fd:e}");
    assert!(worst_v < 1e-12, "frame velocity vs J q̇: {worst_v:e}");
    assert!(
        worst_a < 1e-6,
        "frame acceleration vs d(J q̇)/dt: {worst_a:e}"
    );
}
