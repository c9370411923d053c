//! The deflected arm's kinematics on the thesis' Fig. 4.3 case (Sec. 4.1.2):
//! the prototype with k̄ = 173 N·m/rad on both links (Link v1 tests) and an
//! external load f_e = [0, 10, −15] N on the EE, no gravity, at rest. Each
//! link's PRBM hinge turns by |P M_h| / k̄, M_h the moment of f_e about the
//! hinge (closed form from the rigid geometry), and the EE moves by the
//! composition of both rotations.

use nalgebra::{DVector, Point3, Vector3, Vector6};
use popup_model::dynamics::ExternalWrench;
use popup_model::kinematics::deflected::{deflected_poses, LinkCompliance, LinkLoads};
use popup_model::kinematics::{forward_kinematics, frame_pose_by_id};
use popup_model::robot::{load_robot, Data};
use std::path::Path;

#[test]
fn fig_4_3_load_turns_each_prbm_hinge_by_its_moment_over_k() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/popup_prototype.urdf");
    let model = load_robot(&urdf).unwrap();
    let ee = model.frame_id("ee").unwrap();
    let mut data = Data::new(&model);
    let q = DVector::from_vec(vec![0.3, 60f64.to_radians(), -120f64.to_radians()]);
    let zero = DVector::zeros(3);
    let k = 173.0;
    let hinge = 0.03;
    let comp = vec![
        LinkCompliance::Prbm {
            hinge,
            stiffness: k,
        };
        model.inflatables().len()
    ];
    let f_e = Vector3::new(0.0, 10.0, -15.0);
    // The wrench the environment applies at the EE: the force, no moment.
    let ext = [ExternalWrench {
        frame: ee,
        wrench: Vector6::new(0.0, 0.0, 0.0, f_e.x, f_e.y, f_e.z),
    }];
    let loads = LinkLoads {
        qd: &zero,
        qdd: &zero,
        gravity: &Vector3::zeros(),
        external: &ext,
    };
    let (_, deflected, angles) = deflected_poses(&model, &mut data, &comp, &q, &loads, ee);
    // Closed form on the rigid arm: hinge points and axes of both links.
    forward_kinematics(&model, &mut data, &q);
    let p_ee = frame_pose_by_id(&model, &data, ee).translation.vector;
    for (i, inf) in model.inflatables().iter().enumerate() {
        let pose = data.body_pose[inf.body];
        let axis = pose.rotation * inf.axis.into_inner();
        let h = pose * Point3::from(inf.root + inf.axis.into_inner() * hinge);
        let m = (p_ee - h.coords).cross(&f_e);
        let bending = m - axis * m.dot(&axis);
        let expected = bending.norm() / k;
        assert!(
            (angles[i] - expected).abs() < 1e-9 * (1.0 + expected),
            "link {i}: {} rad vs {expected} rad",
            angles[i]
        );
        assert!(expected > 0.01, "the case loads link {i}: {expected} rad");
    }
    // The EE moves along the load (a soft spring yields to it).
    let moved = deflected.translation.vector - p_ee;
    assert!(moved.norm() > 0.01, "EE moved {} m", moved.norm());
    assert!(
        moved.dot(&f_e) > 0.0,
        "the EE moves with the load, not against it"
    );
}
