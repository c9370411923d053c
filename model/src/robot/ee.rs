//! Which frame is the end effector when nobody names one.

use super::error::RobotError;
use super::model::{FrameId, Model};

/// The EE frame `name`, or [`default_ee_frame`] when none is named.
pub fn ee_frame_or_default(model: &Model, name: Option<&str>) -> Result<FrameId, RobotError> {
    match name {
        Some(n) => model.require_frame(n),
        None => default_ee_frame(model),
    }
}

/// The EE frame when none is named: the frame `ee` if the robot has one,
/// else the tip of the chain. The tip is the one moving body without moving
/// descendants (the last actuated link); if fixed links hang below it and
/// exactly one of them is a leaf (a `tool0` flange), that leaf. Several
/// moving tips (a gripper's fingers, a tree) are an error listing them: the
/// caller must choose.
pub fn default_ee_frame(model: &Model) -> Result<FrameId, RobotError> {
    if let Some(id) = model.frame_id("ee") {
        return Ok(id);
    }
    let bodies = model.bodies();
    let descends = |b: usize, from: usize| {
        let mut p = bodies[b].parent;
        while let Some(x) = p {
            if x == from {
                return true;
            }
            p = bodies[x].parent;
        }
        false
    };
    let moving: Vec<usize> = (0..bodies.len())
        .filter(|&b| bodies[b].joint.q_index.is_some())
        .collect();
    let tips: Vec<usize> = moving
        .iter()
        .copied()
        .filter(|&b| !moving.iter().any(|&c| descends(c, b)))
        .collect();
    let tip = match tips.as_slice() {
        [one] => *one,
        [] => 0,
        _ => {
            return Err(RobotError::AmbiguousEe {
                robot: model.name().to_string(),
                candidates: tips.iter().map(|&b| bodies[b].name.clone()).collect(),
            })
        }
    };
    let leaves: Vec<usize> = (0..bodies.len())
        .filter(|&b| descends(b, tip) && !bodies.iter().any(|c| c.parent == Some(b)))
        .collect();
    let body = match leaves.as_slice() {
        [one] => *one,
        _ => tip,
    };
    model.require_frame(&bodies[body].name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Model, Sidecar, SourceFiles};

    fn model(urdf: &str) -> Model {
        let robot = urdf_rs::read_from_string(urdf).unwrap();
        Model::from_parts(&robot, &Sidecar::rigid("t"), &SourceFiles::in_memory()).unwrap()
    }

    const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

    fn joint(name: &str, parent: &str, child: &str, kind: &str) -> String {
        let limit = if kind == "fixed" {
            String::new()
        } else {
            r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/>"#.into()
        };
        format!(
            r#"<joint name="{name}" type="{kind}"><origin xyz="0 0 0.1"/><parent link="{parent}"/><child link="{child}"/>{limit}</joint>"#
        )
    }

    #[test]
    fn the_chain_tip_is_the_ee_and_two_tips_are_ambiguous() {
        let links = |names: &[&str]| {
            names
                .iter()
                .map(|n| format!(r#"<link name="{n}">{LINK}</link>"#))
                .collect::<String>()
        };
        let serial = format!(
            r#"<robot name="s">{}{}{}</robot>"#,
            links(&["base", "l1", "tool0"]),
            joint("j1", "base", "l1", "revolute"),
            joint("t", "l1", "tool0", "fixed")
        );
        let m = model(&serial);
        assert_eq!(m.frame(default_ee_frame(&m).unwrap()).name, "tool0");
        // Two fixed leaves below the last moving link (UR's ee_link and
        // tool0), and one at the base: the last moving link.
        let two = format!(
            r#"<robot name="u">{}{}{}{}{}</robot>"#,
            links(&["base", "l1", "tool0", "ee_link", "base_mark"]),
            joint("j1", "base", "l1", "revolute"),
            joint("t", "l1", "tool0", "fixed"),
            joint("e", "l1", "ee_link", "fixed"),
            joint("b", "base", "base_mark", "fixed")
        );
        let m = model(&two);
        assert_eq!(m.frame(default_ee_frame(&m).unwrap()).name, "l1");
        let forked = format!(
            r#"<robot name="f">{}{}{}{}</robot>"#,
            links(&["base", "l1", "left", "right"]),
            joint("j1", "base", "l1", "revolute"),
            joint("a", "l1", "left", "prismatic"),
            joint("b", "l1", "right", "prismatic")
        );
        let m = model(&forked);
        let err = default_ee_frame(&m).unwrap_err().to_string();
        assert!(
            err.contains("left") && err.contains("right") && err.contains("ee_frame"),
            "{err}"
        );
    }
}
