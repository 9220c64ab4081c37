use std::path::PathBuf;

use super::*;

/// A path inside `scenarios/`, so `../urdf/crawler.urdf` resolves.
fn inline_source() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/inline.toml")
}

const MINIMAL: &str = r#"
name = "minimal"

[robot]
urdf = "../urdf/crawler.urdf"
"#;

fn error_of(text: &str) -> String {
    match Scenario::from_toml_str(text, &inline_source()) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(err) => err.to_string(),
    }
}

#[test]
fn a_minimal_scenario_takes_every_default() {
    let scenario = Scenario::from_toml_str(MINIMAL, &inline_source()).expect("valid");
    assert!(scenario.scene.ground.enabled);
    assert_eq!(scenario.physics.time_step_s, 0.002);
    assert!(
        scenario.urdf_path().is_file(),
        "{}",
        scenario.urdf_path().display()
    );
}

#[test]
fn invalid_toml_names_file_and_line() {
    let message = error_of("name = \"x\"\n[robot\nurdf = 1\n");
    assert!(message.contains("inline.toml"), "{message}");
    assert!(message.contains("line 2"), "{message}");
}

#[test]
fn an_unknown_field_is_named() {
    let message = error_of(&format!("{MINIMAL}\n[physics]\ntime_stpe_s = 0.001\n"));
    assert!(message.contains("unknown field `time_stpe_s`"), "{message}");
    assert!(message.contains("line 8"), "{message}");
}

#[test]
fn a_missing_field_is_named() {
    let message = error_of("name = \"x\"\n[robot]\nposition_m = [0, 0, 0]\n");
    assert!(message.contains("missing field `urdf`"), "{message}");
}

#[test]
fn a_missing_urdf_is_named_with_its_resolved_path() {
    let message = error_of("name = \"x\"\n[robot]\nurdf = \"../urdf/nope.urdf\"\n");
    assert!(message.contains("field robot.urdf"), "{message}");
    assert!(message.contains("nope.urdf"), "{message}");
    assert!(message.contains("does not exist"), "{message}");
}

#[test]
fn an_out_of_range_value_names_the_field_and_range() {
    let message = error_of(&format!("{MINIMAL}\n[physics]\ntime_step_s = 0.5\n"));
    assert!(message.contains("field physics.time_step_s"), "{message}");
    assert!(message.contains("allowed range"), "{message}");
    let message = error_of(&format!(
        "{MINIMAL}\n[[scene.box]]\nname = \"wall\"\nsize_m = [1, 0, 1]\ncenter_m = [0, 0, 0]\n"
    ));
    assert!(
        message.contains("scene.box[0] ('wall').size_m"),
        "{message}"
    );
}
