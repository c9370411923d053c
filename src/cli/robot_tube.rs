//! A robot's inflatable link as the subject of `popup size`.

use anyhow::{anyhow, bail, Context, Result};
use popup_model::beam::Tube;
use popup_model::kinematics::chain_length;
use popup_model::robot::load_robot;
use std::path::Path;

/// The tube of link `link` of the robot at `urdf`, with its lever arm to the EE.
pub struct RobotTube {
    pub tube: Tube,
    pub nominal_pressure: f64,
    /// Fully extended chain from the link's first section to the EE frame, m.
    pub lever_arm: f64,
    /// Every inflatable tube of the robot.
    pub all_tubes: Vec<Tube>,
}

pub fn robot_tube(urdf: &Path, link: &str, ee_frame: Option<&str>) -> Result<RobotTube> {
    let model =
        load_robot(urdf).with_context(|| format!("cannot load robot {}", urdf.display()))?;
    let names: Vec<String> = model
        .inflatables()
        .iter()
        .map(|i| model.bodies()[i.body].name.clone())
        .collect();
    if names.is_empty() {
        bail!(
            "{}: --link {link}: the robot has no inflatable links ({}); `popup size --robot` sizes an inflatable link",
            urdf.display(),
            match popup_model::robot::load::has_sidecar(urdf) {
                Some(s) => format!("its sidecar {} lists no [[inflatable]]", s.display()),
                None => "it has no sidecar .toml beside the URDF to list them".to_string(),
            }
        );
    }
    let index = names.iter().position(|n| n == link).ok_or_else(|| {
        anyhow!(
            "{}: --link {link} is not an inflatable link; expected one of: {}",
            urdf.display(),
            names.join(", ")
        )
    })?;
    let infl = &model.inflatables()[index];
    let tube = infl
        .tube()
        .with_context(|| format!("{}: inflatable link {link}", urdf.display()))?;
    let ee = popup_model::robot::ee_frame_or_default(&model, ee_frame).with_context(|| {
        format!(
            "{}: the payload lever arm needs an EE frame (--ee-frame)",
            urdf.display()
        )
    })?;
    let section = infl
        .sections
        .first()
        .copied()
        .ok_or_else(|| anyhow!("{}: inflatable link {link} has no section", urdf.display()))?;
    let from = model
        .require_frame(&model.sections()[section].name)
        .with_context(|| format!("{}: section of {link}", urdf.display()))?;
    let lever_arm = chain_length(&model, from, ee).ok_or_else(|| {
        anyhow!(
            "{}: the `ee` frame is not distal of link {link}",
            urdf.display()
        )
    })?;
    let all_tubes = model
        .inflatables()
        .iter()
        .map(|i| i.tube())
        .collect::<Result<Vec<_>, _>>()
        .with_context(|| format!("{}: inflatable links", urdf.display()))?;
    Ok(RobotTube {
        nominal_pressure: infl.params.nominal_pressure,
        tube,
        lever_arm,
        all_tubes,
    })
}
