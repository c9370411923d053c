//! Pose goals: IK to a single pose, and the pre-grasp (standoff) pose.

use nalgebra::{DVector, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::cartesian::CartesianPath;
use super::error::PathError;
use super::ik::{check_start, converge, Gradient};
use super::kinematics::Kinematics;
use super::pose_error::PoseError;
use super::settings::IkSettings;

/// A configuration that reaches a pose goal.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseSolution {
    /// Joint configuration (within the limits).
    pub q: DVector<f64>,
    /// DLS iterations used.
    pub iterations: usize,
    /// Remaining EE position error, m.
    pub position_error: f64,
    /// Remaining EE rotation angle, rad.
    pub orientation_error: f64,
}

/// Solve the IK of one `target` pose from `q_start` by the same DLS iterations
/// as the path resolver: each iteration moves by `K·e` with the error clamped
/// to one march step, joints clamped to their limits, and the null-space
/// objective (joint-limit distance + optional `objective`) active.
///
/// Fails with [`PathError::Unreachable`] (no progress for `stall_iterations`)
/// or [`PathError::NotConverged`] (out of `max_iterations`), both with
/// `fraction = 1` and the closest approach.
pub fn solve_pose<K: Kinematics + ?Sized>(
    kin: &K,
    target: &Isometry3<f64>,
    q_start: &DVector<f64>,
    settings: &IkSettings,
    objective: Option<Gradient>,
) -> Result<PoseSolution, PathError> {
    settings.validate()?;
    let finite = target.translation.vector.iter().all(|x| x.is_finite())
        && target.rotation.coords.iter().all(|x| x.is_finite());
    if !finite {
        return Err(PathError::NonFinite {
            what: "target pose",
        });
    }
    let mut q = check_start(kin, q_start)?;
    match converge(
        kin,
        target,
        &mut q,
        settings.max_iterations,
        true,
        settings,
        objective,
    )? {
        Ok(iterations) => {
            let e = PoseError::between(target, &kin.ee_pose(&q));
            Ok(PoseSolution {
                q,
                iterations,
                position_error: e.distance(),
                orientation_error: e.angle,
            })
        }
        Err(f) => Err(f.into_error(1.0, 0.0)),
    }
}

fn checked_normal(normal: &Vector3<f64>) -> Result<Unit<Vector3<f64>>, PathError> {
    let n = normal.norm();
    if !(n.is_finite() && n > 1e-12) {
        return Err(PathError::InvalidArgument {
            name: "normal",
            value: n,
            expected: "a finite, non-zero vector",
        });
    }
    Ok(Unit::new_normalize(*normal))
}

/// Orientation of `grasp` turned by the smallest rotation that makes its
/// z-axis point along `-normal`.
fn aligned_rotation(grasp: &Isometry3<f64>, n: &Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    let z = grasp.rotation * Vector3::z();
    let a = -n.into_inner();
    let turn = UnitQuaternion::rotation_between(&z, &a).unwrap_or_else(|| {
        // z is opposite to the approach direction: half turn about the grasp x-axis
        UnitQuaternion::from_axis_angle(
            &Unit::new_normalize(grasp.rotation * Vector3::x()),
            std::f64::consts::PI,
        )
    });
    turn * grasp.rotation
}

/// Pre-grasp pose for "goal = grasp pose with standoff".
///
/// Convention: the **EE z-axis is the approach axis**, pointing along the
/// approach direction, toward the handle. `normal` is the outward normal of
/// the target at the handle (pointing from the handle toward free space, where
/// the gripper comes from); it need not be unit. The pre-grasp pose is
/// `standoff` metres out along `normal` from the grasp position, with the
/// grasp orientation turned by the smallest rotation that makes its z-axis
/// equal `-normal` (unchanged if the grasp already looks along `-normal`).
/// The final approach is then a pure translation along the EE z-axis
/// ([`approach_line`]).
pub fn approach_pose(
    grasp: &Isometry3<f64>,
    standoff: f64,
    normal: &Vector3<f64>,
) -> Result<Isometry3<f64>, PathError> {
    if !(standoff.is_finite() && standoff >= 0.0) {
        return Err(PathError::InvalidArgument {
            name: "standoff",
            value: standoff,
            expected: "a finite distance >= 0 (m)",
        });
    }
    let n = checked_normal(normal)?;
    let p = grasp.translation.vector + n.into_inner() * standoff;
    Ok(Isometry3::from_parts(
        Translation3::from(p),
        aligned_rotation(grasp, &n),
    ))
}

/// The straight final approach from [`approach_pose`] to the grasp position
/// (with the aligned orientation): a pure translation of `standoff` along the
/// EE z-axis. `standoff` must be > 0.
pub fn approach_line(
    grasp: &Isometry3<f64>,
    standoff: f64,
    normal: &Vector3<f64>,
) -> Result<CartesianPath, PathError> {
    let pre = approach_pose(grasp, standoff, normal)?;
    let end = Isometry3::from_parts(grasp.translation, pre.rotation);
    CartesianPath::line(&pre, &end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approach_pose_stands_off_along_normal_and_looks_at_handle() {
        let grasp = Isometry3::from_parts(
            Translation3::new(1.0, 2.0, 3.0),
            UnitQuaternion::from_euler_angles(0.2, -0.4, 0.9),
        );
        let normal = Vector3::new(0.0, 3.0, 4.0); // |n| = 5
        let pre = approach_pose(&grasp, 0.25, &normal).unwrap();
        let n = normal / 5.0;
        assert!((pre.translation.vector - (grasp.translation.vector + n * 0.25)).norm() < 1e-14);
        let z = pre.rotation * Vector3::z();
        assert!(
            (z + n).norm() < 1e-12,
            "EE z must point toward the handle: {z}"
        );
        // moving along +z by the standoff lands on the grasp point
        let tip = pre * nalgebra::Point3::new(0.0, 0.0, 0.25);
        assert!((tip.coords - grasp.translation.vector).norm() < 1e-12);
    }

    #[test]
    fn aligned_grasp_keeps_its_orientation() {
        // grasp already looking along -x; normal +x
        let r = UnitQuaternion::rotation_between(&Vector3::z(), &-Vector3::x()).unwrap();
        let grasp = Isometry3::from_parts(Translation3::new(0.0, 0.0, 1.0), r);
        let pre = approach_pose(&grasp, 0.1, &Vector3::x()).unwrap();
        assert!(pre.rotation.angle_to(&grasp.rotation) < 1e-12);
        // antiparallel case: z along +normal gets a half turn
        let flipped = Isometry3::from_parts(
            grasp.translation,
            UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::x()).unwrap(),
        );
        let pre2 = approach_pose(&flipped, 0.1, &Vector3::x()).unwrap();
        assert!((pre2.rotation * Vector3::z() + Vector3::x()).norm() < 1e-12);
    }

    #[test]
    fn approach_rejects_bad_arguments() {
        let g = Isometry3::identity();
        assert!(matches!(
            approach_pose(&g, -0.1, &Vector3::z()),
            Err(PathError::InvalidArgument {
                name: "standoff",
                ..
            })
        ));
        assert!(matches!(
            approach_pose(&g, 0.1, &Vector3::zeros()),
            Err(PathError::InvalidArgument { name: "normal", .. })
        ));
        let line = approach_line(&g, 0.2, &Vector3::z()).unwrap();
        assert!((line.position_length() - 0.2).abs() < 1e-14);
        assert!(line.total_angle() < 1e-12);
    }
}
