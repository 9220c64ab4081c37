use super::*;

const CRAWLER: &str = include_str!("../../../urdf/crawler.urdf");

fn error_of(text: &str) -> String {
    match RobotDescription::from_str(text, "test.urdf") {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(err) => err.to_string(),
    }
}

#[test]
fn the_crawler_urdf_is_valid() {
    let description = RobotDescription::from_str(CRAWLER, "crawler.urdf").expect("valid URDF");
    assert_eq!(description.root_link(), "base_link");
    let chain = description
        .chain("base_link", "laser")
        .expect("laser below base_link");
    let names: Vec<&str> = chain.iter().map(|joint| joint.name.as_str()).collect();
    assert_eq!(names, ["shoulder_pitch", "elbow_pitch", "wrist_pitch"]);
}

#[test]
fn a_missing_link_is_named_with_its_joint_and_line() {
    let text = CRAWLER.replace(r#"<child link="forearm"/>"#, r#"<child link="fore_arm"/>"#);
    let message = error_of(&text);
    assert!(message.contains("elbow_pitch"), "{message}");
    assert!(message.contains("'fore_arm'"), "{message}");
    let line = CRAWLER
        .lines()
        .position(|line| line.contains(r#"<joint name="elbow_pitch""#))
        .map(|index| index + 1)
        .expect("elbow line");
    assert!(
        message.starts_with(&format!("test.urdf:{line}:")),
        "{message}"
    );
}

#[test]
fn a_revolute_joint_without_limits_is_rejected() {
    let text = CRAWLER.replace(
        r#"<limit lower="-2.9671" upper="2.9671" effort="2.5" velocity="5.2"/>"#,
        "",
    );
    let message = error_of(&text);
    assert!(
        message.contains("revolute joint 'elbow_pitch'"),
        "{message}"
    );
    assert!(message.contains("no <limit>"), "{message}");
}

#[test]
fn an_unsupported_joint_type_is_rejected() {
    let text = CRAWLER.replace(
        r#"<joint name="wrist_pitch" type="revolute">"#,
        r#"<joint name="wrist_pitch" type="planar">"#,
    );
    let message = error_of(&text);
    assert!(message.contains("'wrist_pitch'"), "{message}");
    assert!(message.contains("'planar'"), "{message}");
}

#[test]
fn malformed_xml_names_the_file() {
    let message = error_of("<robot name='x'><link name='a'></robot>");
    assert!(
        message.starts_with("test.urdf: not a valid URDF"),
        "{message}"
    );
}

#[test]
fn an_unphysical_inertia_is_rejected() {
    let text = CRAWLER.replace(
        r#"<inertia ixx="0.00009867" ixy="0" ixz="0" iyy="0.00009867" iyz="0" izz="0.00006667"/>"#,
        r#"<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>"#,
    );
    let message = error_of(&text);
    assert!(message.contains("link 'laser'"), "{message}");
    assert!(message.contains("not physical"), "{message}");
}
