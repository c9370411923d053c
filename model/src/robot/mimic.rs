//! URDF `<mimic>` joints: resolving the couplings and what they imply for
//! their masters' limits.
//!
//! Rules (every violation is a [`RobotError`] naming the file and joint):
//!
//! - `<mimic joint="J" multiplier="m" offset="o"/>` makes the joint's
//!   position `m · q_J + o` (URDF defaults `m = 1`, `o = 0`); `m` and `o`
//!   finite, `m ≠ 0` (a constant joint is a fixed joint).
//! - `J` must be a joint of the URDF; the mimic joint itself must not be
//!   fixed. If `J` is itself a mimic, the chain is followed to its end (an
//!   independent joint), composing the couplings; a chain that loops back is
//!   rejected. The joint at the end must be actuated (not fixed).
//! - Kinds may differ: any of revolute, continuous and prismatic may mimic
//!   any other (`m` then carries the unit, e.g. m/rad).
//! - A mimic joint has no coordinate, no sidecar `[[joint]]` entry (one is
//!   rejected: its drive is its master's) and needs no `<limit>`. If it has
//!   one, its position range `lower < upper` (a non-continuous joint) and
//!   its `velocity > 0` narrow the master's limits so that following the
//!   master keeps the mimic within its own: `q_J ∈ (range − o)/m` and
//!   `|q̇_J| ≤ v/|m|`. `lower = upper` (the parser's value of an absent
//!   `<limit>`) and `velocity = 0` mean no limit; `effort` is not used (the
//!   master's effort bounds the coordinate's generalized force, which
//!   includes what it transmits to its mimics).

use std::collections::HashMap;
use std::path::Path;

use super::check::finite;
use super::error::RobotError;
use super::model::{ActuatedJoint, JointKind};

/// A resolved coupling: the URDF joint index of the independent master and
/// the composed `position = multiplier · q_master + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Coupling {
    pub master: usize,
    pub multiplier: f64,
    pub offset: f64,
}

/// The direct `<mimic>` of joint `j`, checked: (master joint index, m, o).
fn direct(
    file: &Path,
    j: &urdf_rs::Joint,
    kind: JointKind,
    joint_index: &HashMap<&str, usize>,
) -> Result<Option<(usize, f64, f64)>, RobotError> {
    let Some(m) = &j.mimic else {
        return Ok(None);
    };
    let el = format!("joint \"{}\" <mimic>", j.name);
    let multiplier = m.multiplier.unwrap_or(1.0);
    let offset = m.offset.unwrap_or(0.0);
    finite(file, &el, "multiplier", multiplier)?;
    finite(file, &el, "offset", offset)?;
    if kind == JointKind::Fixed {
        return Err(RobotError::MimicOnFixed {
            file: file.to_path_buf(),
            joint: j.name.clone(),
        });
    }
    if multiplier == 0.0 {
        return Err(RobotError::MimicMultiplier {
            file: file.to_path_buf(),
            joint: j.name.clone(),
            value: multiplier,
        });
    }
    let Some(&master) = joint_index.get(m.joint.as_str()) else {
        return Err(RobotError::MimicUnknownJoint {
            file: file.to_path_buf(),
            joint: j.name.clone(),
            master: m.joint.clone(),
        });
    };
    Ok(Some((master, multiplier, offset)))
}

/// The coupling of every URDF joint (`None`: not a mimic), chains resolved
/// to their independent master. `kinds` and `joint_index` (name → index)
/// are per URDF joint, in document order.
pub(crate) fn resolve(
    file: &Path,
    joints: &[urdf_rs::Joint],
    kinds: &[JointKind],
    joint_index: &HashMap<&str, usize>,
) -> Result<Vec<Option<Coupling>>, RobotError> {
    let direct: Vec<Option<(usize, f64, f64)>> = joints
        .iter()
        .zip(kinds)
        .map(|(j, &k)| direct(file, j, k, joint_index))
        .collect::<Result<_, _>>()?;
    let mut out = vec![None; joints.len()];
    for (ji, d) in direct.iter().enumerate() {
        let Some((first, m0, o0)) = *d else {
            continue;
        };
        let (mut master, mut multiplier, mut offset) = (first, m0, o0);
        let mut chain = vec![ji, first];
        while let Some((next, m, o)) = direct[master] {
            // position = multiplier·(m·q + o) + offset
            offset += multiplier * o;
            multiplier *= m;
            master = next;
            let looped = chain.contains(&next);
            chain.push(next);
            if looped {
                return Err(RobotError::MimicCycle {
                    file: file.to_path_buf(),
                    joint: joints[ji].name.clone(),
                    chain: chain.iter().map(|&c| joints[c].name.clone()).collect(),
                });
            }
        }
        if kinds[master] == JointKind::Fixed {
            return Err(RobotError::MimicNotActuated {
                file: file.to_path_buf(),
                joint: joints[ji].name.clone(),
                master: joints[master].name.clone(),
            });
        }
        if !(multiplier.is_finite() && multiplier != 0.0 && offset.is_finite()) {
            return Err(RobotError::MimicMultiplier {
                file: file.to_path_buf(),
                joint: joints[ji].name.clone(),
                value: if offset.is_finite() {
                    multiplier
                } else {
                    offset
                },
            });
        }
        out[ji] = Some(Coupling {
            master,
            multiplier,
            offset,
        });
    }
    Ok(out)
}

/// Narrow `master`'s position and velocity limits by the `<limit>` of the
/// mimic joint `j` (of kind `kind`, coupled by `c`); see the module rules.
pub(crate) fn narrow_master_limits(
    file: &Path,
    j: &urdf_rs::Joint,
    kind: JointKind,
    c: &Coupling,
    master: &mut ActuatedJoint,
) -> Result<(), RobotError> {
    let el = format!("joint \"{}\" <limit>", j.name);
    let l = &j.limit;
    let bad = |field: &'static str, value: f64, expected: &'static str| RobotError::InvalidLimit {
        file: file.to_path_buf(),
        joint: j.name.clone(),
        field,
        value,
        expected,
    };
    if kind != JointKind::Continuous {
        finite(file, &el, "lower", l.lower)?;
        finite(file, &el, "upper", l.upper)?;
        if l.lower > l.upper {
            return Err(bad(
                "upper",
                l.upper,
                "upper >= lower (a mimic joint may omit <limit>; lower = upper means no position limit)",
            ));
        }
        if l.lower < l.upper {
            let a = (l.lower - c.offset) / c.multiplier;
            let b = (l.upper - c.offset) / c.multiplier;
            let lower = master.lower.max(a.min(b));
            let upper = master.upper.min(a.max(b));
            if lower >= upper {
                return Err(RobotError::MimicLimits {
                    file: file.to_path_buf(),
                    joint: j.name.clone(),
                    master: master.name.clone(),
                    lower: a.min(b),
                    upper: a.max(b),
                });
            }
            master.lower = lower;
            master.upper = upper;
        }
    }
    finite(file, &el, "velocity", l.velocity)?;
    if l.velocity < 0.0 {
        return Err(bad(
            "velocity",
            l.velocity,
            "velocity >= 0 (0: no velocity limit of its own)",
        ));
    }
    if l.velocity > 0.0 {
        master.velocity = master.velocity.min(l.velocity / c.multiplier.abs());
    }
    Ok(())
}
