//! Scenes from mesh files, height maps and rubble, run through `twin run` as a user runs
//! them: the cloud measured against the true surfaces (the report's `surface_error`),
//! every element seen, and the rubble pile reproduced bit for bit.

mod common;

use std::path::Path;

use common::{assert_within, report_without_wall_time, scenario, sensing_report, twin};
use crawler_robot::cloud::{PointCloud, read_ply};
use crawler_sim::SceneDistance;
use crawler_sim::scenario::{Ground, Scene};
use crawler_twin::formats::report::{SensingReport, SurfaceError};

/// What a run wrote: its report and its cloud (map frame: the robot starts level at the
/// world origin here, so the map frame is the world's within the start's settling).
struct Run {
    report: SensingReport,
    cloud: PointCloud,
}

fn run(name: &str, args: &[&str], out: &Path) -> Run {
    let file = format!("scenarios/{name}.toml");
    let out_text = out.to_str().expect("utf-8 path");
    let outcome = twin([&["run", file.as_str(), "--out", out_text], args].concat());
    assert!(outcome.success, "twin run {file}: {}", outcome.stderr);
    println!("{}", outcome.stdout);
    let report = sensing_report(out);
    let cloud = read_ply(std::fs::File::open(out.join("cloud.ply")).expect("cloud.ply"))
        .expect("a PLY cloud");
    Run { report, cloud }
}

/// The cloud against the true surfaces: `figure` of the report's `surface_error`, mm.
fn surface_mm(run: &Run, figure: fn(&SurfaceError) -> f64) -> f64 {
    let error = run.report.surface_error.as_ref();
    error
        .map(figure)
        .unwrap_or_else(|| panic!("no surface_error in {}", run.report.table()))
}

/// Points of the cloud within `within_m` of the surface of the scene element `name` (a
/// mesh or a height map) alone.
fn points_on(run: &Run, scene: &Scene, name: &str, within_m: f64) -> usize {
    let alone = Scene {
        ground: Ground {
            enabled: false,
            ..Ground::default()
        },
        meshes: scene
            .meshes
            .iter()
            .filter(|m| m.name == name)
            .cloned()
            .collect(),
        heightmaps: scene
            .heightmaps
            .iter()
            .filter(|h| h.name == name)
            .cloned()
            .collect(),
        ..Scene::default()
    };
    let distance = SceneDistance::from_scene(&alone);
    run.cloud
        .iter()
        .filter(|p| distance.distance_to_surface_m(&p.position_m) <= within_m)
        .count()
}

#[test]
fn a_mesh_scene_is_measured_within_the_sensor_noise_of_its_true_surfaces() {
    let out = tempfile::tempdir().expect("temporary folder");
    let run = run("meshes", &["--seed", "0"], out.path());
    // The URG-04LX's noise (the measured repeatability) on 0.5..1 m ranges: measured rms
    // 2.7 mm, p95 5.2 mm.
    assert_within(
        "meshes: surface rms mm",
        surface_mm(&run, |e| e.rms_mm),
        0.0,
        10.0,
    );
    assert_within(
        "meshes: surface p95 mm",
        surface_mm(&run, |e| e.p95_mm),
        0.0,
        20.0,
    );
    // The block's edges, from planes fitted to the OBJ groups' points (measured 0.3, 6.5
    // and 0.2 mm; b's top face is seen at a grazing 79 deg by a few scan lines, and with
    // exact ranges b comes out 6.4 mm off: the bound is for the fit of that face, not the
    // noise).
    let references = &run.report.reference_points;
    assert_eq!(references.len(), 3, "{}", run.report.table());
    for point in references {
        let name = point.row.name.as_str();
        let error_mm = point.row.distances.error_mm;
        let bound_mm = if name == "b" { 8.0 } else { 3.0 };
        assert_within(
            &format!("meshes: edge {name} error mm"),
            error_mm,
            0.0,
            bound_mm,
        );
    }
}

#[test]
fn exact_ranges_put_every_point_of_a_mesh_scene_on_a_true_surface() {
    let out = tempfile::tempdir().expect("temporary folder");
    let run = run("meshes", &["--noise", "none"], out.path());
    // Ranges are whole millimetres: every point within half of one of a surface
    // (measured max 0.5 mm, rms 0.2 mm).
    assert_within(
        "meshes exact: surface max mm",
        surface_mm(&run, |e| e.max_mm),
        0.0,
        1.0,
    );
    let scene = scenario("meshes").scene;
    // Each file's mesh (OBJ, STL, and the dark PLY within the dark range at its incidence,
    // dark_max_range_m x sqrt(cos i): measured 62 points) is seen.
    for (name, least) in [("block", 1000), ("wedge", 100), ("pyramid", 40)] {
        let count = points_on(&run, &scene, name, 0.002) as f64;
        assert_within(
            &format!("points on mesh '{name}'"),
            count,
            least as f64,
            1e6,
        );
    }
}

#[test]
fn a_height_map_scene_is_measured_within_the_sensor_noise_of_its_true_surfaces() {
    let out = tempfile::tempdir().expect("temporary folder");
    let run = run("terrain", &["--seed", "0"], out.path());
    // Measured rms 4.7 mm, p95 9.2 mm.
    assert_within(
        "terrain: surface rms mm",
        surface_mm(&run, |e| e.rms_mm),
        0.0,
        10.0,
    );
    assert_within(
        "terrain: surface p95 mm",
        surface_mm(&run, |e| e.p95_mm),
        0.0,
        20.0,
    );
    let exact_out = tempfile::tempdir().expect("temporary folder");
    let exact = self::run("terrain", &["--noise", "none"], exact_out.path());
    assert_within(
        "terrain exact: surface max mm",
        surface_mm(&exact, |e| e.max_mm),
        0.0,
        1.0,
    );
    let scene = scenario("terrain").scene;
    for (name, least) in [("mounds", 1000), ("ramp", 50)] {
        let count = points_on(&exact, &scene, name, 0.002) as f64;
        assert_within(
            &format!("points on height map '{name}'"),
            count,
            least as f64,
            1e6,
        );
    }
    // The mounds' crest is in the cloud: points 10..12 cm up, off the ground (measured 21,
    // the crest seen from the front at the sweep's 2 deg steps).
    let crest = exact.cloud.iter().filter(|p| p.position_m.z > 0.10).count() as f64;
    assert_within("terrain: points above 10 cm", crest, 10.0, 1e6);
}

#[test]
fn the_rubble_run_sees_the_pile_and_repeats_bit_for_bit() {
    let (first, second) = (
        tempfile::tempdir().expect("temporary folder"),
        tempfile::tempdir().expect("temporary folder"),
    );
    let run_a = run("rubble", &["--seed", "3"], first.path());
    let _run_b = run("rubble", &["--seed", "3"], second.path());
    assert_eq!(
        report_without_wall_time(first.path()),
        report_without_wall_time(second.path()),
        "the same seed must give the same pile and the same report"
    );
    assert_within(
        "rubble: surface rms mm",
        surface_mm(&run_a, |e| e.rms_mm),
        0.0,
        10.0,
    );
    assert_within(
        "rubble: surface p95 mm",
        surface_mm(&run_a, |e| e.p95_mm),
        0.0,
        20.0,
    );
    let scene = scenario("rubble").scene;
    assert_eq!(scene.rubble_piles.len(), 1);
    let pile = scene.rubble_piles[0];
    // Frozen at rest: what still moves is a contact's jitter (measured 0.0037 m/s, the
    // same pile after 5 s of settling as after 3).
    assert_within(
        "rubble: residual speed m/s",
        pile.residual_speed_mps,
        0.0,
        0.02,
    );
    // Piled, not spread: pieces rest on others (measured 11 of 24, the top at 0.29 m,
    // every piece within 0.42 m of the footprint's centre).
    assert_within(
        "rubble: pieces resting on others",
        pile.stacked as f64,
        5.0,
        24.0,
    );
    assert_within("rubble: pile top z m", pile.top_z_m, 0.2, 0.6);
    assert_within("rubble: reach m", pile.reach_m, 0.0, 0.6);
    let on_pile = run_a.cloud.iter().filter(|p| p.position_m.z > 0.02).count() as f64;
    assert_within(
        "rubble: points 2 cm or more above the floor",
        on_pile,
        500.0,
        1e6,
    );
}
