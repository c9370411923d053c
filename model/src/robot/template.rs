//! A commented sidecar template for a URDF (`popup sidecar init`): what the
//! URDF says, filled in; what it cannot say, named and commented out.

use std::fmt::Write as _;

/// The sidecar text for `urdf` (written as `<stem>.toml` beside it). It
/// parses as it is: every actuated joint gets a `[[joint]]` entry whose
/// torques are the URDF efforts, with `max_acceleration` and the drive data
/// left for the user; each link gets a commented `[[inflatable]]` block
/// naming the keys a tube needs (urdf/SIDECAR.md has every key).
pub fn sidecar_template(urdf: &urdf_rs::Robot, urdf_file: &str) -> String {
    use urdf_rs::JointType as T;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Sidecar of {urdf_file}: what a URDF cannot say (every key: urdf/SIDECAR.md).\n\
         # Written by `popup sidecar init`. Values below are the URDF's where it has them;\n\
         # edit the rest. A robot needs no sidecar at all unless it has inflatable links\n\
         # or drive data to add.\n"
    );
    let _ = writeln!(
        s,
        "[robot]\nname = {:?}\n# s, Rayleigh damping D = beta*K of the inflatable links (0: none).\ndamping_beta = 0.0\n",
        urdf.name
    );
    for j in &urdf.joints {
        if !matches!(j.joint_type, T::Revolute | T::Continuous | T::Prismatic) || j.mimic.is_some()
        {
            continue;
        }
        let (torque, accel) = if j.joint_type == T::Prismatic {
            ("N", "m/s^2")
        } else {
            ("N*m", "rad/s^2")
        };
        let effort = if j.limit.effort > 0.0 {
            j.limit.effort
        } else {
            1.0
        };
        let _ = writeln!(
            s,
            "[[joint]]\nname = {:?}\n\
             rated_torque = {effort:?}    # {torque}, continuous (URDF effort)\n\
             peak_torque = {effort:?}     # {torque}, peak (URDF effort)\n\
             gear_ratio = 1.0\n\
             # max_acceleration = 1.0     # {accel}: not in the URDF; or limits.joint.acceleration / --amax\n\
             # rotor_inertia = 0.0        # kg*m^2 on the motor side (the verifier's servo sizes on it)\n",
            j.name
        );
    }
    for l in &urdf.links {
        let _ = writeln!(
            s,
            "# An inflatable link {0:?}: uncomment and fill in (SI units).\n\
             # [[inflatable]]\n\
             # link = {0:?}\n\
             # radius = 0.085           # m, mid-surface\n\
             # thickness = 0.0005       # m, wall\n\
             # free_length = 0.6        # m, between the clamped ends\n\
             # axis = [1.0, 0.0, 0.0]   # tube axis in the link frame\n\
             # root = [0.0, 0.0, 0.0]   # clamped root face in the link frame, m\n\
             # e_x = 400e6              # Pa, axial modulus\n\
             # e_theta = 400e6          # Pa, hoop modulus\n\
             # nu_xtheta = 0.2          # -, Poisson ratio\n\
             # shear_modulus = 167e6    # Pa\n\
             # density = 1400.0         # kg/m^3 of the wall\n\
             # nominal_pressure = 60000.0  # Pa, design pressure\n",
            l.name
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Model, Sidecar, SourceFiles};

    #[test]
    fn the_template_parses_and_gives_the_urdf_efforts() {
        let urdf = urdf_rs::read_file(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/popup_space7.urdf"),
        )
        .unwrap();
        let text = sidecar_template(&urdf, "popup_space7.urdf");
        let sc = Sidecar::from_toml_str(&text, std::path::Path::new("t.toml")).unwrap();
        assert!(sc.inflatables.is_empty());
        let model = Model::from_parts(&urdf, &sc, &SourceFiles::in_memory()).unwrap();
        assert_eq!(sc.joints.len(), model.nq());
        for j in model.joints() {
            assert_eq!(j.actuator.rated_torque, j.effort);
            assert_eq!(j.actuator.max_acceleration, None);
        }
        // Every link has its commented [[inflatable]] block.
        for l in &urdf.links {
            assert!(
                text.contains(&format!("# link = {:?}", l.name)),
                "{}",
                l.name
            );
        }
    }
}
