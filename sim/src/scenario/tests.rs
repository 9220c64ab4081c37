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
fn a_bad_value_is_a_config_error_with_its_field_value_and_range() {
    let text = format!("{MINIMAL}\n[sensors.lrf]\nnoise_scale = -1\n");
    let Err(ScenarioError::Invalid { path, error }) =
        Scenario::from_toml_str(&text, &inline_source())
    else {
        panic!("expected ScenarioError::Invalid");
    };
    assert_eq!(path, inline_source());
    assert_eq!(error.field, "sensors.lrf.noise_scale");
    assert_eq!(error.value, "-1");
    assert_eq!(error.expected, "a value in the allowed range [0, 100]");
    let text = format!("{MINIMAL}\n[profile.lrf]\nwarmup_drift_pp_mm = 600.0\n");
    let Err(ScenarioError::Invalid { error, .. }) =
        Scenario::from_toml_str(&text, &inline_source())
    else {
        panic!("expected ScenarioError::Invalid");
    };
    assert_eq!(
        (error.field.as_str(), error.value.as_str()),
        ("profile.lrf.warmup_drift_pp_mm", "600")
    );
    let message = error_of(&text);
    assert!(
        message.ends_with(
            "inline.toml: field profile.lrf.warmup_drift_pp_mm = 600: expected a value in the \
             allowed range [0, 500]"
        ),
        "{message}"
    );
}

#[test]
fn a_relation_between_fields_names_the_other_field_in_what_is_expected() {
    let text = format!(
        "{MINIMAL}\n[mapping.drive]\nspeed_mps = 0.2\ndistance_m = 1.0\nsensor_x_m = 0.3\n\
         low_above_top_mm = 300.0\nhigh_above_top_mm = 200.0\nperiod_s = 4.0\n"
    );
    let Err(ScenarioError::Invalid { error, .. }) =
        Scenario::from_toml_str(&text, &inline_source())
    else {
        panic!("expected ScenarioError::Invalid");
    };
    assert_eq!(error.field, "mapping.drive.low_above_top_mm");
    assert_eq!(error.value, "300");
    assert_eq!(
        error.expected,
        "a finite height below high_above_top_mm (200), mm"
    );
}

#[test]
fn a_minimal_scenario_takes_every_default() {
    let scenario = Scenario::from_toml_str(MINIMAL, &inline_source()).expect("valid");
    assert!(scenario.scene.ground.enabled);
    assert_eq!(scenario.physics.time_step_s, 0.008);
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

/// One step down from a platform: its tread 80 mm below, its riser facing away.
const ONE_STEP_DOWN: &str = r#"
[[scene.box]]
name = "platform"
size_m = [1.0, 1.0, 0.16]
center_m = [-0.5, 0.0, 0.08]

[[scene.box]]
name = "step1"
size_m = [0.08, 1.0, 0.08]
center_m = [0.04, 0.0, 0.04]

[stairs]
treads = ["platform:+z", "step1:+z", "ground"]
risers = ["platform:+x", "step1:+x"]
run_mm = 80.0
"#;

#[test]
fn stairs_are_checked_against_the_scene_with_the_sign_of_their_direction() {
    let going_down = format!("{MINIMAL}{ONE_STEP_DOWN}rise_mm = -80.0\n");
    let scenario = Scenario::from_toml_str(&going_down, &inline_source()).expect("valid");
    assert_eq!(scenario.stairs.map(|s| s.rise_mm), Some(-80.0));
    // Declared as going up: the step named, with its measured rise and the sign's meaning.
    let message = error_of(&format!("{MINIMAL}{ONE_STEP_DOWN}rise_mm = 80.0\n"));
    assert!(message.contains("stairs.rise_mm"), "{message}");
    assert!(message.contains("step 1 rises -80.0 mm"), "{message}");
    assert!(message.contains("negative rise"), "{message}");
    // A run the faces do not give.
    let message = error_of(
        &format!("{MINIMAL}{ONE_STEP_DOWN}rise_mm = -80.0\n")
            .replace("run_mm = 80.0", "run_mm = 90.0"),
    );
    assert!(message.contains("step 1 runs 80.0 mm"), "{message}");
    // One riser per step.
    let message = error_of(
        &format!("{MINIMAL}{ONE_STEP_DOWN}rise_mm = -80.0\n").replace(", \"step1:+x\"]", "]"),
    );
    assert!(message.contains("1 risers for 3 treads"), "{message}");
}

#[test]
fn a_compare_table_is_checked_against_the_scene() {
    let with = |table: &str| {
        format!(
            "{MINIMAL}\n[[scene.box]]\nname = \"wall\"\nsize_m = [0.2, 1.0, 1.0]\ncenter_m = [1.0, 0.0, 0.5]\n{table}"
        )
    };
    let good = with(
        "[compare]\nregion_m = { min = [0.8, -1.0, 0.0], max = [1.2, 1.0, 1.0] }\n\
         standoff = { face = \"wall:-x\", border = \"wall:-x\" }\n",
    );
    let scenario = Scenario::from_toml_str(&good, &inline_source()).expect("valid");
    let spec = scenario.compare.expect("a compare table");
    assert_eq!(
        spec.standoff
            .as_ref()
            .map(|s| (s.step_mm, s.max_backing_mm)),
        Some((25.0, 1000.0))
    );
    let no_border =
        with("[compare]\nregion_m = { min = [0.8, -1.0, 0.0], max = [1.2, 1.0, 1.0] }\n");
    let scenario = Scenario::from_toml_str(&no_border, &inline_source()).expect("valid");
    assert_eq!(scenario.compare.expect("a compare table").standoff, None);
    let inverted = error_of(&with(
        "[compare]\nregion_m = { min = [1.2, -1.0, 0.0], max = [0.8, 1.0, 1.0] }\n\
         standoff = { face = \"wall:-x\", border = \"wall:-x\" }\n",
    ));
    assert!(
        inverted.contains("compare.region_m") && inverted.contains("below"),
        "{inverted}"
    );
    let unknown = error_of(&with(
        "[compare]\nregion_m = { min = [0.8, -1.0, 0.0], max = [1.2, 1.0, 1.0] }\n\
         standoff = { face = \"door:-x\", border = \"wall:-x\" }\n",
    ));
    assert!(
        unknown.contains("compare.standoff.face") && unknown.contains("door"),
        "{unknown}"
    );
    let step = error_of(&with(
        "[compare]\nregion_m = { min = [0.8, -1.0, 0.0], max = [1.2, 1.0, 1.0] }\n\
         standoff = { face = \"wall:-x\", border = \"wall:-x\", step_mm = 0.0 }\n",
    ));
    assert!(step.contains("compare.standoff.step_mm"), "{step}");
}

#[test]
fn a_planned_scenario_needs_its_planner_table_and_each_value_is_named() {
    let auto = r#"
name = "planned"
plan = "auto"

[robot]
urdf = "../urdf/crawler.urdf"
"#;
    let err = error_of(auto);
    assert!(
        err.contains("field plan") && err.contains("[planner]"),
        "{err}"
    );
    let planner = "\n[planner]\nregion = { min_m = [0.2, -0.5, -0.6], max_m = [0.6, 0.5, 0.0] }\n";
    let planned = Scenario::from_toml_str(
        &format!("{auto}{planner}budget_s = 9.8\n"),
        &inline_source(),
    )
    .unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(planned.plan, PlanKind::Auto);
    let config = planned.planner.expect("the planner");
    assert_eq!(
        config.targets,
        crawler_robot::planner::TargetGrid::default()
    );
    assert_eq!(config.voxel_m, 0.02);
    let err = error_of(&format!("{auto}{planner}budget_s = -1\n"));
    assert!(err.contains("planner.budget_s"), "{err}");
    let err = error_of(&format!(
        "{auto}{planner}budget_s = 5\ntargets = {{ pitch_deg = {{ from = 0, to = 90, step = 0 }} }}\n"
    ));
    assert!(err.contains("planner.targets.pitch_deg.step"), "{err}");
    // What a targets table leaves out keeps the default's.
    let partial = Scenario::from_toml_str(
        &format!("{auto}{planner}budget_s = 5\ntargets = {{ pitch_deg = {{ to = 135.0 }} }}\n"),
        &inline_source(),
    )
    .unwrap_or_else(|err| panic!("{err}"));
    let targets = partial.planner.expect("the planner").targets;
    let default = crawler_robot::planner::TargetGrid::default();
    assert_eq!(targets.pitch_deg.to, 135.0);
    assert_eq!(targets.pitch_deg.from, default.pitch_deg.from);
    assert_eq!(targets.pitch_deg.step, default.pitch_deg.step);
    assert_eq!(targets.x_mm, default.x_mm);
    let err = error_of(&format!(
        "{auto}{planner}budget_s = 5\ntargets = {{ pitch_deg = {{ last = 135.0 }} }}\n"
    ));
    assert!(err.contains("last"), "{err}");
    let err = error_of(&format!(
        "{auto}\n[planner]\nregion = {{ min_m = [0.6, -0.5, -0.6], max_m = [0.2, 0.5, 0.0] }}\nbudget_s = 5\n"
    ));
    assert!(err.contains("planner.region.min_m[0]"), "{err}");
    // The second of two facing points is bad: its index and field are named.
    let facing = |bad: &str| {
        error_of(&format!(
            "{auto}{planner}budget_s = 5\n[[planner.facing]]\npoint_m = [0.5, 0.0, -0.5]\n\
             [[planner.facing]]\npoint_m = [0.5, 0.1, -0.5]\n{bad}\n"
        ))
    };
    let err = facing("normal = [0.0, 0.0, 0.0]");
    assert!(err.contains("planner.facing[1].normal"), "{err}");
    let err = facing("weight = -1.0");
    assert!(err.contains("planner.facing[1].weight"), "{err}");
    // A sweep's step must be positive, its span not negative; a span of 0 builds none.
    let sweeps = |table: &str| {
        Scenario::from_toml_str(
            &format!("{auto}{planner}budget_s = 5\nsweeps = {{ {table} }}\n"),
            &inline_source(),
        )
    };
    for (table, field) in [
        ("tilt_step_deg = 0.0", "planner.sweeps.tilt_step_deg"),
        (
            "fine_tilt_step_deg = -0.5",
            "planner.sweeps.fine_tilt_step_deg",
        ),
        (
            "fine_tilt_span_deg = -5.0",
            "planner.sweeps.fine_tilt_span_deg",
        ),
    ] {
        let err = sweeps(table).map(|_| ()).expect_err(table).to_string();
        assert!(err.contains(field), "{table}: {err}");
    }
    let fine_off = sweeps("fine_tilt_span_deg = 0.0").unwrap_or_else(|err| panic!("{err}"));
    let config = fine_off.planner.expect("the planner");
    assert_eq!(config.sweeps.fine_tilt_span_deg, 0.0);
}
