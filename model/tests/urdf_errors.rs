//! Every strict-conversion error: the variant, and that the message names
//! the file and the offending element.

use std::path::PathBuf;

use popup_model::robot::{load_robot, Model, RobotError, Sidecar, SourceFiles};

const URDF: &str = r#"<robot name="small">
  <link name="base_link"/>
  <link name="l1">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="a" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="b" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <parent link="l1"/>
    <child link="l2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="tip_mount" type="fixed">
    <origin xyz="0.1 0 0"/>
    <parent link="l2"/>
    <child link="tip"/>
  </joint>
</robot>"#;

const SIDECAR: &str = r#"
[robot]
name = "small"
damping_beta = 0.05

[[joint]]
name = "a"
rated_torque = 5.0
peak_torque = 10.0
gear_ratio = 50.0
max_acceleration = 2.0

[[joint]]
name = "b"
rated_torque = 5.0
peak_torque = 10.0
gear_ratio = 50.0
max_acceleration = 2.0

[[inflatable]]
link = "l1"
radius = 0.05
thickness = 0.0005
free_length = 0.4
axis = [1.0, 0.0, 0.0]
root = [0.0, 0.0, 0.0]
e_x = 400e6
e_theta = 400e6
nu_xtheta = 0.2
shear_modulus = 166.7e6
density = 1400.0
nominal_pressure = 60000.0
"#;

fn files() -> SourceFiles {
    SourceFiles {
        urdf: PathBuf::from("small.urdf"),
        sidecar: PathBuf::from("small.toml"),
    }
}

fn convert(urdf: &str, sidecar: &str) -> Result<Model, RobotError> {
    let robot = urdf_rs::read_from_string(urdf).expect("test URDF is well-formed XML");
    let sc = Sidecar::from_toml_str(sidecar, &files().sidecar)?;
    Model::from_parts(&robot, &sc, &files())
}

fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "test edit: `{from}` not in text");
    text.replacen(from, to, 1)
}

/// The message names the file and every listed element.
fn assert_names(err: &RobotError, file: &str, elements: &[&str]) {
    let msg = err.to_string();
    assert!(
        msg.contains(file),
        "message `{msg}` should name file {file}"
    );
    for e in elements {
        assert!(msg.contains(e), "message `{msg}` should name `{e}`");
    }
}

#[test]
fn baseline_converts() {
    let m = convert(URDF, SIDECAR).expect("baseline is valid");
    assert_eq!(m.joint_names(), vec!["a", "b"]);
    assert_eq!(m.sections()[0].name, "l1_root");
    assert_eq!(m.nbodies(), 4);
}

#[test]
fn joint_order_is_urdf_document_order() {
    // Joint `b` listed before `a`: q[0] is `b` although `a` is proximal.
    let a_start = URDF.find("<joint name=\"a\"").expect("a");
    let b_start = URDF.find("<joint name=\"b\"").expect("b");
    let a = &URDF[a_start..b_start];
    let swapped = URDF.replacen(a, "", 1).replacen(
        "<joint name=\"tip_mount\"",
        &format!("{a}<joint name=\"tip_mount\""),
        1,
    );
    let m = convert(&swapped, SIDECAR).expect("valid");
    assert_eq!(m.joint_names(), vec!["b", "a"]);
    assert_eq!(m.joint_index("a"), Some(1));
    assert_eq!(m.bodies()[1].name, "l1");
}

#[test]
fn floating_joint_is_unsupported() {
    let u = edit(
        URDF,
        r#"name="b" type="revolute""#,
        r#"name="b" type="floating""#,
    );
    let err = convert(&u, SIDECAR).expect_err("floating");
    assert!(
        matches!(&err, RobotError::UnsupportedJointType { joint, found, .. } if joint == "b" && found == "floating")
    );
    assert_names(&err, "small.urdf", &["`b`", "floating", "revolute"]);
}

#[test]
fn planar_joint_is_unsupported() {
    let u = edit(
        URDF,
        r#"name="a" type="revolute""#,
        r#"name="a" type="planar""#,
    );
    let err = convert(&u, SIDECAR).expect_err("planar");
    assert!(matches!(&err, RobotError::UnsupportedJointType { joint, .. } if joint == "a"));
    assert_names(&err, "small.urdf", &["`a`", "planar"]);
}

/// `b` mimics `<mimic .../>` (its attributes given), the sidecar without `b`.
fn with_mimic(attributes: &str) -> (String, String) {
    let u = edit(
        URDF,
        r#"<axis xyz="0 1 0"/>"#,
        &format!(r#"<axis xyz="0 1 0"/><mimic {attributes}/>"#),
    );
    let start = SIDECAR.find("[[joint]]\nname = \"b\"").expect("b entry");
    let end = SIDECAR.find("[[inflatable]]").expect("inflatable");
    (u, format!("{}{}", &SIDECAR[..start], &SIDECAR[end..]))
}

#[test]
fn mimic_joint_follows_its_master_and_narrows_its_limits() {
    let (u, s) = with_mimic(r#"joint="a" multiplier="2" offset="0.1""#);
    let m = convert(&u, &s).expect("a mimic joint converts");
    assert_eq!(m.joint_names(), vec!["a"]);
    let l2 = &m.bodies()[m.body_index("l2").expect("l2")].joint;
    let mimic = l2.mimic.clone().expect("mimic");
    assert_eq!(
        (mimic.master.as_str(), mimic.multiplier, mimic.offset),
        ("a", 2.0, 0.1)
    );
    assert_eq!(l2.q_index, Some(0));
    assert_eq!(l2.position(&[0.3]), Some(2.0 * 0.3 + 0.1));
    // b ∈ [−1, 1] ⇒ a ∈ [−0.55, 0.45]; |ḃ| ≤ 1 ⇒ |ȧ| ≤ 0.5.
    let a = &m.joints()[0];
    assert!((a.lower + 0.55).abs() < 1e-15 && (a.upper - 0.45).abs() < 1e-15);
    assert_eq!(a.velocity, 0.5);
    // A mimic joint needs no <limit>.
    let at = u.find(r#"<joint name="b""#).expect("b");
    let (head, tail) = u.split_at(at);
    let tail = tail.replacen(
        r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#,
        "",
        1,
    );
    let u2 = format!("{head}{tail}");
    let m = convert(&u2, &s).expect("mimic without <limit>");
    assert_eq!((m.joints()[0].lower, m.joints()[0].upper), (-1.0, 1.0));
    assert_eq!(m.joints()[0].velocity, 1.0);
}

#[test]
fn sidecar_entry_for_a_mimic_joint_is_rejected() {
    let (u, _) = with_mimic(r#"joint="a""#);
    let err = convert(&u, SIDECAR).expect_err("entry for mimic");
    assert!(
        matches!(&err, RobotError::MimicEntry { joint, master, .. } if joint == "b" && master == "a")
    );
    assert_names(&err, "small.toml", &["\"b\"", "mimic", "`a`"]);
}

#[test]
fn mimic_of_an_unknown_joint_is_rejected() {
    let (u, s) = with_mimic(r#"joint="ghost""#);
    let err = convert(&u, &s).expect_err("unknown master");
    assert!(
        matches!(&err, RobotError::MimicUnknownJoint { joint, master, .. } if joint == "b" && master == "ghost")
    );
    assert_names(&err, "small.urdf", &["`b`", "ghost", "<mimic"]);
}

#[test]
fn mimic_of_a_fixed_joint_is_rejected() {
    let (u, s) = with_mimic(r#"joint="tip_mount""#);
    let err = convert(&u, &s).expect_err("fixed master");
    assert!(
        matches!(&err, RobotError::MimicNotActuated { joint, master, .. } if joint == "b" && master == "tip_mount")
    );
    assert_names(&err, "small.urdf", &["`b`", "`tip_mount`", "fixed"]);
}

#[test]
fn mimic_on_a_fixed_joint_is_rejected() {
    let u = edit(
        URDF,
        r#"<child link="tip"/>"#,
        r#"<child link="tip"/><mimic joint="a"/>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("mimic on fixed");
    assert!(matches!(&err, RobotError::MimicOnFixed { joint, .. } if joint == "tip_mount"));
    assert_names(&err, "small.urdf", &["`tip_mount`", "fixed", "<mimic>"]);
}

#[test]
fn mimic_cycle_is_rejected() {
    let (u, s) = with_mimic(r#"joint="a""#);
    let u = edit(
        &u,
        r#"<axis xyz="0 0 1"/>"#,
        r#"<axis xyz="0 0 1"/><mimic joint="b"/>"#,
    );
    let err = convert(&u, &s).expect_err("cycle");
    assert!(matches!(&err, RobotError::MimicCycle { chain, .. } if chain == &["a", "b", "a"]));
    assert_names(&err, "small.urdf", &["`a`", "a -> b -> a", "loops"]);
    // A joint that mimics itself.
    let (u, s) = with_mimic(r#"joint="b""#);
    let err = convert(&u, &s).expect_err("self");
    assert!(matches!(&err, RobotError::MimicCycle { joint, .. } if joint == "b"));
}

#[test]
fn mimic_with_non_finite_or_zero_coupling_is_rejected() {
    for (attrs, field) in [
        (r#"joint="a" multiplier="NaN""#, "multiplier"),
        (r#"joint="a" offset="inf""#, "offset"),
    ] {
        let (u, s) = with_mimic(attrs);
        let err = convert(&u, &s).expect_err("non-finite");
        assert!(
            matches!(&err, RobotError::NonFinite { element, field: f, .. } if element == "joint \"b\" <mimic>" && f == field),
            "{err}"
        );
        assert_names(&err, "small.urdf", &["\"b\"", "<mimic>", field, "finite"]);
    }
    let (u, s) = with_mimic(r#"joint="a" multiplier="0""#);
    let err = convert(&u, &s).expect_err("zero");
    assert!(
        matches!(&err, RobotError::MimicMultiplier { joint, value, .. } if joint == "b" && *value == 0.0)
    );
    assert_names(&err, "small.urdf", &["`b`", "multiplier", "non-zero"]);
}

#[test]
fn mimic_limits_that_leave_the_master_no_range_are_rejected() {
    let (u, s) = with_mimic(r#"joint="a" offset="5""#);
    let err = convert(&u, &s).expect_err("no overlap");
    assert!(
        matches!(&err, RobotError::MimicLimits { joint, master, .. } if joint == "b" && master == "a")
    );
    assert_names(&err, "small.urdf", &["`b`", "`a`", "[-6, -4]"]);
}

#[test]
fn missing_parent_link() {
    let u = edit(URDF, r#"<parent link="l1"/>"#, r#"<parent link="ghost"/>"#);
    let err = convert(&u, SIDECAR).expect_err("missing parent");
    assert!(
        matches!(&err, RobotError::MissingLink { joint, role: "parent", link, .. } if joint == "b" && link == "ghost")
    );
    assert_names(&err, "small.urdf", &["`b`", "ghost", "parent"]);
}

#[test]
fn cycle_is_rejected() {
    let u = edit(
        URDF,
        "</robot>",
        r#"<link name="c1"/><link name="c2"/>
  <joint name="x1" type="fixed"><parent link="c1"/><child link="c2"/></joint>
  <joint name="x2" type="fixed"><parent link="c2"/><child link="c1"/></joint>
</robot>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("cycle");
    assert!(matches!(&err, RobotError::Cycle { link, .. } if link == "c1"));
    assert_names(&err, "small.urdf", &["c1", "cycle"]);
}

#[test]
fn multiple_roots_are_rejected() {
    let u = edit(URDF, "</robot>", r#"<link name="stray"/></robot>"#);
    let err = convert(&u, SIDECAR).expect_err("two roots");
    assert!(matches!(&err, RobotError::MultipleRoots { roots, .. } if roots.len() == 2));
    assert_names(&err, "small.urdf", &["base_link", "stray"]);
}

#[test]
fn link_with_two_parents_is_rejected() {
    let u = edit(
        URDF,
        "</robot>",
        r#"<joint name="extra" type="fixed"><parent link="base_link"/><child link="l2"/></joint></robot>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("two parents");
    assert!(matches!(&err, RobotError::MultipleParents { link, .. } if link == "l2"));
    assert_names(&err, "small.urdf", &["l2", "extra", "`b`"]);
}

#[test]
fn duplicate_link_name_is_rejected() {
    let u = edit(
        URDF,
        r#"<link name="tip"/>"#,
        r#"<link name="tip"/><link name="tip"/>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("duplicate");
    assert!(matches!(&err, RobotError::DuplicateName { kind: "link", name, .. } if name == "tip"));
    assert_names(&err, "small.urdf", &["tip"]);
}

#[test]
fn missing_limit_element_is_rejected() {
    let u = edit(
        URDF,
        r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="tip_mount""#,
        r#"</joint>
  <joint name="tip_mount""#,
    );
    let err = convert(&u, SIDECAR).expect_err("no limit");
    assert!(
        matches!(&err, RobotError::InvalidLimit { joint, field: "effort", .. } if joint == "b")
    );
    assert_names(&err, "small.urdf", &["`b`", "effort", "> 0"]);
}

#[test]
fn non_positive_velocity_limit_is_rejected() {
    let u = edit(
        URDF,
        r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#,
        r#"<limit lower="-1" upper="1" effort="10" velocity="0"/>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("zero velocity");
    assert!(
        matches!(&err, RobotError::InvalidLimit { joint, field: "velocity", .. } if joint == "a")
    );
    assert_names(&err, "small.urdf", &["`a`", "velocity"]);
}

#[test]
fn negative_effort_limit_is_rejected() {
    let u = edit(
        URDF,
        r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#,
        r#"<limit lower="-1" upper="1" effort="-3" velocity="1"/>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("negative effort");
    assert!(
        matches!(&err, RobotError::InvalidLimit { field: "effort", value, .. } if *value == -3.0)
    );
    assert_names(&err, "small.urdf", &["`a`", "effort"]);
}

#[test]
fn lower_not_below_upper_is_rejected() {
    let u = edit(
        URDF,
        r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#,
        r#"<limit lower="1" upper="1" effort="10" velocity="1"/>"#,
    );
    let err = convert(&u, SIDECAR).expect_err("lower == upper");
    assert!(matches!(
        &err,
        RobotError::InvalidLimit { field: "upper", .. }
    ));
    assert_names(&err, "small.urdf", &["`a`", "upper > lower"]);
}

#[test]
fn zero_axis_is_rejected() {
    let u = edit(URDF, r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    let err = convert(&u, SIDECAR).expect_err("zero axis");
    assert!(matches!(&err, RobotError::InvalidAxis { joint, .. } if joint == "b"));
    assert_names(&err, "small.urdf", &["`b`", "non-zero"]);
}

#[test]
fn negative_mass_is_rejected() {
    let u = edit(URDF, r#"<mass value="0.5"/>"#, r#"<mass value="-0.5"/>"#);
    let err = convert(&u, SIDECAR).expect_err("negative mass");
    assert!(matches!(&err, RobotError::InvalidInertia { link, .. } if link == "l2"));
    assert_names(&err, "small.urdf", &["`l2`", "negative"]);
}

#[test]
fn indefinite_inertia_is_rejected() {
    let u = edit(
        URDF,
        r#"ixx="0.001" ixy="0" ixz="0" iyy="0.001""#,
        r#"ixx="0.001" ixy="0.005" ixz="0" iyy="0.001""#,
    );
    let err = convert(&u, SIDECAR).expect_err("indefinite");
    assert!(
        matches!(&err, RobotError::InvalidInertia { link, reason, .. } if link == "l2" && reason.contains("semi-definite"))
    );
    assert_names(&err, "small.urdf", &["`l2`", "positive semi-definite"]);
}

#[test]
fn triangle_inequality_violation_is_rejected() {
    let u = edit(
        URDF,
        r#"ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001""#,
        r#"ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.003""#,
    );
    let err = convert(&u, SIDECAR).expect_err("triangle");
    assert!(
        matches!(&err, RobotError::InvalidInertia { reason, .. } if reason.contains("triangle"))
    );
    assert_names(&err, "small.urdf", &["`l2`", "triangle inequality"]);
}

#[test]
fn nan_in_urdf_origin_is_rejected() {
    let u = edit(
        URDF,
        r#"<origin xyz="0.4 0 0""#,
        r#"<origin xyz="0.4 NaN 0""#,
    );
    let err = convert(&u, SIDECAR).expect_err("NaN");
    assert!(
        matches!(&err, RobotError::NonFinite { element, field, .. } if element.contains("\"b\"") && field == "xyz[1]")
    );
    assert_names(
        &err,
        "small.urdf",
        &["joint \"b\" <origin>", "xyz[1]", "finite"],
    );
}

#[test]
fn nan_in_urdf_mass_is_rejected() {
    let u = edit(URDF, r#"<mass value="0.5"/>"#, r#"<mass value="NaN"/>"#);
    let err = convert(&u, SIDECAR).expect_err("NaN");
    assert!(matches!(&err, RobotError::NonFinite { field, .. } if field == "mass"));
    assert_names(&err, "small.urdf", &["link \"l2\"", "mass"]);
}

#[test]
fn nan_in_sidecar_is_rejected() {
    let s = edit(SIDECAR, "radius = 0.05", "radius = nan");
    let err = convert(URDF, &s).expect_err("NaN");
    assert!(matches!(&err, RobotError::NonFinite { field, .. } if field == "radius"));
    assert_names(&err, "small.toml", &["inflatable", "l1", "radius"]);
}

#[test]
fn sidecar_naming_unknown_link_is_rejected() {
    let s = edit(SIDECAR, r#"link = "l1""#, r#"link = "l9""#);
    let err = convert(URDF, &s).expect_err("unknown link");
    assert!(matches!(&err, RobotError::UnknownLink { link, .. } if link == "l9"));
    assert_names(&err, "small.toml", &["inflatable.link", "l9"]);
}

#[test]
fn sidecar_naming_unknown_joint_is_rejected() {
    let s = edit(SIDECAR, r#"name = "b""#, r#"name = "zz""#);
    let err = convert(URDF, &s).expect_err("unknown joint");
    assert!(matches!(&err, RobotError::UnknownJoint { joint, .. } if joint == "zz"));
    assert_names(&err, "small.toml", &["zz"]);
}

#[test]
fn sidecar_naming_fixed_joint_is_rejected() {
    let s = edit(SIDECAR, r#"name = "b""#, r#"name = "tip_mount""#);
    let err = convert(URDF, &s).expect_err("fixed joint");
    assert!(matches!(&err, RobotError::NotActuated { joint, .. } if joint == "tip_mount"));
    assert_names(&err, "small.toml", &["tip_mount", "fixed"]);
}

#[test]
fn a_joint_the_sidecar_does_not_list_drives_with_its_urdf_effort() {
    let start = SIDECAR.find("[[joint]]\nname = \"b\"").expect("b entry");
    let end = SIDECAR.find("[[inflatable]]").expect("inflatable");
    let s = format!("{}{}", &SIDECAR[..start], &SIDECAR[end..]);
    let model = convert(URDF, &s).expect("b from the URDF");
    let b = &model.joints()[model.joint_index("b").unwrap()];
    assert_eq!(b.actuator.peak_torque, b.effort);
    assert_eq!(b.actuator.max_acceleration, None);
    let a = &model.joints()[model.joint_index("a").unwrap()];
    assert!(a.actuator.max_acceleration.is_some());
    // Its effort is then a torque limit, within the sidecar's bounds.
    let b_limit = r#"<axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>"#;
    let tiny = edit(
        URDF,
        b_limit,
        &b_limit.replace("effort=\"10\"", "effort=\"1e-9\""),
    );
    let err = convert(&tiny, &s).expect_err("1e-9 N*m drive");
    assert!(
        matches!(&err, RobotError::InvalidLimit { joint, field: "effort", .. } if joint == "b")
    );
    assert_names(&err, "small.urdf", &["`b`", "effort", "sidecar"]);
}

#[test]
fn sidecar_duplicate_joint_is_rejected() {
    let s = edit(SIDECAR, r#"name = "b""#, r#"name = "a""#);
    let err = convert(URDF, &s).expect_err("duplicate");
    assert!(matches!(&err, RobotError::DuplicateEntry { key: "joint", name, .. } if name == "a"));
    assert_names(&err, "small.toml", &["`a`", "twice"]);
}

#[test]
fn sidecar_unknown_key_is_rejected() {
    let s = edit(
        SIDECAR,
        "gear_ratio = 50.0",
        "gear_ratio = 50.0\ngear_ration = 3.0",
    );
    let err = convert(URDF, &s).expect_err("unknown key");
    assert!(matches!(&err, RobotError::SidecarParse { .. }));
    assert_names(&err, "small.toml", &["gear_ration"]);
}

#[test]
fn sidecar_out_of_range_value_is_rejected() {
    let s = edit(SIDECAR, "thickness = 0.0005", "thickness = -0.0005");
    let err = convert(URDF, &s).expect_err("negative thickness");
    assert!(
        matches!(&err, RobotError::InvalidValue { key, .. } if key == "inflatable.l1.thickness")
    );
    assert_names(&err, "small.toml", &["inflatable.l1.thickness", "> 0"]);
}

#[test]
fn sidecar_section_beyond_free_length_is_rejected() {
    let s = format!("{SIDECAR}\n[[inflatable.section]]\nname = \"far\"\noffset = 0.9\n");
    let err = convert(URDF, &s).expect_err("offset");
    assert!(matches!(&err, RobotError::InvalidValue { .. }));
    assert_names(&err, "small.toml", &["far", "offset"]);
}

#[test]
fn section_whose_proximal_wall_outweighs_the_link_is_rejected() {
    // Wall line density 2π·0.05·0.0005·ρ; with ρ = 1e6 kg/m³ the wall up to
    // 0.3 m weighs 47 kg > the 1 kg link.
    let s = edit(SIDECAR, "density = 1400.0", "density = 1.0e6");
    let s = format!("{s}\n[[inflatable.section]]\nname = \"heavy\"\noffset = 0.3\n");
    let err = convert(URDF, &s).expect_err("heavy wall");
    assert!(matches!(&err, RobotError::InvalidValue { key, .. } if key.contains("heavy")));
    assert_names(
        &err,
        "small.toml",
        &["inflatable.l1.section.heavy.offset", "link mass"],
    );
}

#[test]
fn section_name_clashing_with_link_is_rejected() {
    let s = format!("{SIDECAR}\n[[inflatable.section]]\nname = \"tip\"\noffset = 0.1\n");
    let err = convert(URDF, &s).expect_err("clash");
    assert!(matches!(&err, RobotError::DuplicateName { kind: "frame", name, .. } if name == "tip"));
    assert_names(&err, "small.toml", &["tip"]);
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("popup-model-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn load_robot_reads_sidecar_beside_urdf() {
    let dir = temp_dir("ok");
    std::fs::write(dir.join("small.urdf"), URDF).expect("write");
    std::fs::write(dir.join("small.toml"), SIDECAR).expect("write");
    let m = load_robot(dir.join("small.urdf")).expect("loads");
    assert_eq!(m.name(), "small");
    // Errors name the real files.
    std::fs::write(
        dir.join("small.toml"),
        edit(SIDECAR, r#"link = "l1""#, r#"link = "l7""#),
    )
    .expect("write");
    let err = load_robot(dir.join("small.urdf")).expect_err("bad sidecar");
    assert_names(&err, &dir.join("small.toml").display().to_string(), &["l7"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn load_robot_without_sidecar_is_a_rigid_robot_driven_by_its_urdf_efforts() {
    let dir = temp_dir("nosidecar");
    std::fs::write(dir.join("lonely.urdf"), URDF).expect("write");
    let model = load_robot(dir.join("lonely.urdf")).expect("no sidecar: rigid");
    assert!(model.inflatables().is_empty());
    let urdf = urdf_rs::read_from_string(URDF).unwrap();
    for j in model.joints() {
        let u = urdf.joints.iter().find(|u| u.name == j.name).unwrap();
        assert_eq!(j.actuator.rated_torque, u.limit.effort);
        assert_eq!(j.actuator.peak_torque, u.limit.effort);
        assert_eq!(j.actuator.gear_ratio, 1.0);
        assert_eq!(j.actuator.max_acceleration, None);
    }
    // A missing URDF is an I/O error naming it.
    let err = load_robot(dir.join("absent.urdf")).expect_err("no urdf");
    assert!(matches!(&err, RobotError::Io { .. }));
    assert_names(&err, &dir.join("absent.urdf").display().to_string(), &[]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_urdf_file_names_the_file() {
    let dir = temp_dir("malformed");
    std::fs::write(
        dir.join("bad.urdf"),
        edit(URDF, r#"type="revolute""#, r#"type="hinge""#),
    )
    .expect("write");
    std::fs::write(dir.join("bad.toml"), SIDECAR).expect("write");
    let err = load_robot(dir.join("bad.urdf")).expect_err("bad type");
    assert!(matches!(&err, RobotError::UrdfParse { .. }));
    assert_names(&err, &dir.join("bad.urdf").display().to_string(), &[]);
    std::fs::remove_dir_all(&dir).ok();
}

/// issue 13: degenerate or out-of-range collision/visual geometry is refused at
/// load, naming the link and the dimension (it used to reach parry's EPA).
#[test]
fn degenerate_geometry_is_rejected_naming_the_link() {
    let with = |geometry: &str| {
        edit(
            URDF,
            "<link name=\"l2\">",
            &format!(
                "<link name=\"l2\">\n    <collision>\n      <origin xyz=\"0 0 0\"/>\n      <geometry>{geometry}</geometry>\n    </collision>"
            ),
        )
    };
    assert!(convert(&with("<box size=\"0.1 0.1 0.1\"/>"), SIDECAR).is_ok());
    for (geometry, field) in [
        ("<box size=\"0.1 1e-300 0.1\"/>", "<box size>[1]"),
        ("<box size=\"0.1 0.1 1e308\"/>", "<box size>[2]"),
        (
            "<cylinder radius=\"0\" length=\"0.2\"/>",
            "<cylinder radius>",
        ),
        (
            "<cylinder radius=\"0.05\" length=\"-1\"/>",
            "<cylinder length>",
        ),
        ("<sphere radius=\"5e-324\"/>", "<sphere radius>"),
    ] {
        let err = convert(&with(geometry), SIDECAR).unwrap_err();
        assert!(
            matches!(err, RobotError::InvalidGeometry { .. }),
            "{geometry}: {err}"
        );
        assert_names(&err, "small.urdf", &["link \"l2\" <collision>", field]);
    }
    let far = edit(
        &with("<box size=\"0.1 0.1 0.1\"/>"),
        "<origin xyz=\"0 0 0\"/>",
        "<origin xyz=\"0 9.2e18 0\"/>",
    );
    let err = convert(&far, SIDECAR).unwrap_err();
    assert_names(
        &err,
        "small.urdf",
        &["<collision> <origin>", "xyz[1]", "[-1e3, 1e3]"],
    );
    // A joint origin at 9.2e18 m (the Cartesian path asked for 4 GiB of steps).
    let far = edit(
        URDF,
        "<origin xyz=\"0.4 0 0\"",
        "<origin xyz=\"0.4 0 9.2e18\"",
    );
    let err = convert(&far, SIDECAR).unwrap_err();
    assert_names(
        &err,
        "small.urdf",
        &["joint \"b\" <origin>", "xyz[2]", "[-1e3, 1e3]"],
    );
}

/// issue 13: a stiffness table with decreasing pressures was accepted; an
/// inflatable root at 9.2e18 m too.
#[test]
fn stiffness_table_pressures_must_increase() {
    let table = "nominal_pressure = 60000.0\nstiffness_table = [\n  { pressure = 20000.0, stiffness = 1.0, damping = 0.1 },\n  { pressure = 10000.0, stiffness = 2.0, damping = 0.1 },\n]\n";
    let sc = edit(SIDECAR, "nominal_pressure = 60000.0\n", table);
    let err = convert(URDF, &sc).unwrap_err();
    assert_names(
        &err,
        "small.toml",
        &["inflatable.l1.stiffness_table.pressure", "increasing"],
    );
    let sc = edit(
        SIDECAR,
        "root = [0.0, 0.0, 0.0]",
        "root = [0.0, 9.2e18, 0.0]",
    );
    let err = convert(URDF, &sc).unwrap_err();
    assert_names(
        &err,
        "small.toml",
        &["inflatable.l1.root[1]", "[-1e3, 1e3]"],
    );
}

/// issue 13 (mutation campaign seed 3, case 308): a rated torque of 1e-9 N·m
/// planned for more than 20 s; drive data out of range is refused at load.
#[test]
fn drive_data_out_of_range_is_rejected() {
    for (from, to, key) in [
        (
            "rated_torque = 5.0",
            "rated_torque = 1e-9",
            "joint.a.rated_torque",
        ),
        (
            "peak_torque = 10.0",
            "peak_torque = 1e300",
            "joint.a.peak_torque",
        ),
        (
            "gear_ratio = 50.0",
            "gear_ratio = 1e12",
            "joint.a.gear_ratio",
        ),
        (
            "max_acceleration = 2.0",
            "max_acceleration = 1e-300",
            "joint.a.max_acceleration",
        ),
    ] {
        let err = convert(URDF, &edit(SIDECAR, from, to)).unwrap_err();
        assert_names(&err, "small.toml", &[key]);
    }
}
