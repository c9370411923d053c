//! Length of the kinematic chain between two frames: the lever arm of the
//! fully extended arm.

use nalgebra::Point3;

use crate::robot::{FrameId, Model};

/// Length of the kinematic chain from frame `from` to frame `to` (a descendant of
/// `from`'s body), m: the sum of the distances between successive joint origins
/// on the way, starting at `from` and ending at `to`.
///
/// Each of these distances is fixed within one body, so the sum does not depend on
/// `q`; it is the distance between the two frames when every joint between them
/// lines the links up (the fully extended arm, where a force at `to` perpendicular
/// to the arm has its largest moment at `from`). `None` if `to` is not distal of
/// `from`.
pub fn chain_length(model: &Model, from: FrameId, to: FrameId) -> Option<f64> {
    let bodies = model.bodies();
    let from_frame = model.frame(from);
    let to_frame = model.frame(to);
    // Walk up from `to`'s body, collecting (body, point in that body's frame).
    let mut points = vec![Point3::from(to_frame.placement.translation.vector)];
    let mut body = to_frame.body;
    let mut length = 0.0;
    while body != from_frame.body {
        let parent = bodies[body].parent?;
        // The child's origin seen in the parent frame is the joint origin.
        let origin = Point3::from(bodies[body].joint.origin.translation.vector);
        let last = points.pop().unwrap_or(Point3::origin());
        length += nalgebra::distance(&last, &Point3::origin());
        points.push(origin);
        body = parent;
    }
    let last = points.pop().unwrap_or(Point3::origin());
    length += nalgebra::distance(
        &last,
        &Point3::from(from_frame.placement.translation.vector),
    );
    Some(length)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{forward_kinematics, frame_pose_by_id};
    use crate::robot::{load_robot, Data};
    use nalgebra::DVector;

    /// The chain length is an upper bound on the frame distance that the
    /// stretched pose attains (space arm: q = 0 is fully stretched).
    #[test]
    fn space_arm_chain_length_is_the_stretched_distance() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/popup_space7.urdf");
        let model = load_robot(urdf).unwrap();
        let from = model.frame_id("link1_root").unwrap();
        let to = model.frame_id("ee").unwrap();
        let l = chain_length(&model, from, to).unwrap();
        let mut data = Data::new(&model);
        let dist = |q: &DVector<f64>, data: &mut Data| {
            forward_kinematics(&model, data, q);
            (frame_pose_by_id(&model, data, to).translation.vector
                - frame_pose_by_id(&model, data, from).translation.vector)
                .norm()
        };
        let stretched = dist(&DVector::zeros(model.nq()), &mut data);
        assert!(
            (stretched - l).abs() < 1e-9,
            "stretched {stretched} vs chain {l}"
        );
        let bent = dist(&DVector::from_element(model.nq(), 0.3), &mut data);
        assert!(bent < l - 1e-3);
        // Not distal: the reverse direction has no chain.
        assert!(chain_length(&model, to, from).is_none());
    }
}
