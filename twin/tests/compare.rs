//! `twin compare` against hand calculations: each rig's coverage of a wall ahead of the
//! robot worked out from its beams' geometry alone, and the nodding rig's standoff at the
//! valley from the sight line over the border.

mod common;

use std::collections::HashMap;

use crawler_robot::devices::ScanGeometry;
use crawler_twin::compare::{Comparison, LoadedRig, Rig, compare, stand_at};
use crawler_twin::{Experiment, NoiseMode};
use nalgebra::{Point3, Vector3};

use common::root;

/// The wall's front face, m.
const WALL_X_M: f64 = 1.6;
/// The judged part of it: |y| and z range, m.
const REGION_HALF_Y_M: f64 = 1.0;
const REGION_Z_M: (f64, f64) = (0.05, 1.0);
/// The wall's half width (its face's grid is laid from its edge), m.
const WALL_HALF_Y_M: f64 = 1.2;

const WALL: &str = r#"
name = "wall"
[robot]
urdf = "../urdf/crawler.urdf"
arm_deg = [-60.0, 120.0, -60.0]

[[scene.box]]
name = "wall"
size_m = [0.2, 2.4, 1.2]
center_m = [1.7, 0.0, 0.6]

[[sensing.sweep]]
kind = "vertical"
x_m = 0.12
heights_above_top_mm = [50.0, 100.0, 150.0, 200.0, 250.0, 300.0]

[compare]
region_m = { min = [1.59, -1.0, 0.05], max = [1.61, 1.0, 1.0] }
standoff = { face = "wall:-x", border = "wall:-x", max_backing_mm = 0.0 }
"#;

fn wall() -> Experiment {
    Experiment::from_toml_str(WALL, root().join("scenarios").join("wall.toml"))
        .unwrap_or_else(|err| panic!("{err}"))
        .with_noise(NoiseMode::None)
}

fn run(experiment: &Experiment, rigs: &[Rig]) -> Comparison {
    compare(experiment, rigs, &mut (), &()).unwrap_or_else(|err| panic!("{err}"))
}

/// Where each beam of each planned scan meets the wall plane, by the ray's own equation
/// (no ray casting): the URG-04LX's steps 44..=725 at 2 pi / 1024 from step 384, the range
/// rounded to whole millimetres as the device reports it, beams that meet the ground first
/// or miss the wall dropped.
fn hand_hits(experiment: &Experiment, rig: Rig) -> Vec<(f64, f64)> {
    let loaded = experiment.loaded();
    let border = crawler_sim::scenario::FaceRef::try_from("wall:-x".to_owned()).expect("face");
    let stand = stand_at(loaded, Some(&border), 0.0).unwrap_or_else(|err| panic!("{err}"));
    let model = LoadedRig::load(rig, loaded).unwrap_or_else(|err| panic!("{err}"));
    let (plan, unreachable) = model
        .plan(loaded, &stand.tilt())
        .unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(unreachable, 0);
    let geometry = ScanGeometry::URG_04LX;
    let mut hits = Vec::new();
    for scan in &plan {
        let pose = stand.world_from_base * scan.base_from_laser;
        let origin = pose.translation.vector;
        for step in geometry.first_step..=geometry.last_step {
            let angle = (f64::from(step) - 384.0) * std::f64::consts::TAU / 1024.0;
            let direction = pose.rotation * Vector3::new(angle.cos(), angle.sin(), 0.0);
            if direction.x <= 1e-9 {
                continue;
            }
            let to_wall_m = (WALL_X_M - origin.x) / direction.x;
            let to_ground_m = if direction.z < 0.0 {
                -origin.z / direction.z
            } else {
                f64::INFINITY
            };
            let range_m = (to_wall_m * 1e3).round() * 1e-3;
            let hit = origin + direction * range_m;
            if to_ground_m < to_wall_m || hit.y.abs() > WALL_HALF_Y_M || hit.z > 1.2 {
                continue;
            }
            hits.push((hit.y, hit.z));
        }
    }
    hits
}

/// The fraction of the wall's judged grid (cell centres 10 mm apart from its edge) with a
/// hit within 10 mm (the in-wall distance; the hits lie in the wall plane).
fn hand_coverage(hits: &[(f64, f64)]) -> (f64, usize) {
    let cell = |c: f64| (c / 0.01).floor() as i64;
    let mut buckets: HashMap<(i64, i64), Vec<(f64, f64)>> = HashMap::new();
    for &(y, z) in hits {
        buckets.entry((cell(y), cell(z))).or_default().push((y, z));
    }
    let (mut covered, mut total) = (0, 0);
    for i in 0..240 {
        let y = -WALL_HALF_Y_M + 0.005 + 0.01 * f64::from(i);
        if y.abs() > REGION_HALF_Y_M {
            continue;
        }
        for j in 0..120 {
            let z = 0.005 + 0.01 * f64::from(j);
            if !(REGION_Z_M.0..=REGION_Z_M.1).contains(&z) {
                continue;
            }
            total += 1;
            let near = (-1..=1).any(|di| {
                (-1..=1).any(|dj| {
                    buckets
                        .get(&(cell(y) + di, cell(z) + dj))
                        .is_some_and(|b| b.iter().any(|(hy, hz)| (hy - y).hypot(hz - z) <= 0.01))
                })
            });
            covered += usize::from(near);
        }
    }
    (covered as f64 / total as f64, total)
}

#[test]
fn each_rigs_coverage_of_a_wall_is_the_hand_calculated() {
    let experiment = wall();
    let comparison = run(&experiment, &Rig::ALL);
    for result in &comparison.rigs {
        let face = result
            .coverage
            .faces
            .iter()
            .find(|f| f.face == "wall:-x")
            .expect("the wall is judged");
        let (expected, grid_points) = hand_coverage(&hand_hits(&experiment, result.rig));
        println!(
            "{}: covered {:.4}, hand {:.4} of {grid_points} grid points",
            result.rig.name(),
            face.covered,
            expected
        );
        assert!(
            (face.area_m2 - grid_points as f64 * 1e-4).abs() < 1e-9,
            "{}: area {} m2 for {grid_points} grid points",
            result.rig.name(),
            face.area_m2
        );
        assert!(
            (face.covered - expected).abs() <= 0.002,
            "{}: covered {:.4}, the hand calculation {expected:.4}",
            result.rig.name(),
            face.covered
        );
    }
}

#[test]
fn the_nodding_rig_loses_the_valley_floor_where_its_sight_line_over_the_border_says() {
    let experiment = Experiment::load(root().join("scenarios/valley.toml"))
        .unwrap_or_else(|err| panic!("{err}"))
        .with_noise(NoiseMode::None);
    let comparison = run(&experiment, &[Rig::Arm, Rig::Nodding]);
    let loaded = experiment.loaded();
    let border =
        crawler_sim::scenario::FaceRef::try_from("near_block:+x".to_owned()).expect("face");
    let stand = stand_at(loaded, Some(&border), 0.0).unwrap_or_else(|err| panic!("{err}"));
    // The pivot is over the body's front edge: its sight line over the border (x 0.25 m,
    // 0.61 m up) reaches the floor 0.61 / h beyond it per metre back, h the pivot's height
    // over the border; the floor ends at the far wall, x 0.57 m.
    let pivot = stand.world_from_base * Point3::new(0.2, 0.0, 0.23);
    let height_m = pivot.z - 0.61;
    let limit_mm = (0.57 - 0.25) * height_m / 0.61 * 1e3;
    let nodding = &comparison.rigs[1];
    let standoff = nodding
        .standoff_mm
        .expect("the nodding rig sees the floor at first");
    println!(
        "nodding standoff {standoff:.1} mm (hand limit {limit_mm:.1} mm, 25 mm steps); arm {:?}",
        comparison.rigs[0].standoff_mm
    );
    assert!(
        standoff <= limit_mm && standoff > limit_mm - 25.0 - 5.0,
        "standoff {standoff:.1} mm against the sight-line limit {limit_mm:.1} mm"
    );
    let arm = comparison.rigs[0]
        .standoff_mm
        .expect("the arm sees the floor");
    assert!(
        arm >= standoff + 150.0,
        "arm {arm:.0} mm, nodding {standoff:.0} mm"
    );
}

/// The planned arm as a rig: on the valley it chooses its views of the judged region as it
/// goes, within its budget of the rig's time; its coverage grows with its scans to what
/// the comparison reports, and it takes no part in the standoff search. A scenario
/// without a `[planner]` cannot have it.
#[test]
fn the_planned_arm_is_a_rig_whose_coverage_is_followed_in_time() {
    let valley = Experiment::load(root().join("scenarios/valley.toml"))
        .map(|experiment| experiment.with_noise(NoiseMode::None))
        .unwrap_or_else(|err| panic!("{err}"));
    let comparison = run(&valley, &[Rig::Arm, Rig::Planned]);
    let (arm, planned) = (&comparison.rigs[0], &comparison.rigs[1]);
    println!("{}", comparison.table());
    assert_eq!(planned.rig, Rig::Planned);
    assert!(!planned.standoff_searched && arm.standoff_searched);
    assert_eq!(planned.standoff_trace.len(), 1);
    assert!(planned.scans > 10, "{} scans", planned.scans);
    let budget_s = valley
        .scenario()
        .planner
        .as_ref()
        .expect("[planner]")
        .budget_s;
    assert!(planned.scan_time_s <= budget_s, "{} s", planned.scan_time_s);
    for rig in [arm, planned] {
        assert_eq!(rig.coverage_by_time.len(), rig.scans);
        for pair in rig.coverage_by_time.windows(2) {
            assert!(
                pair[0][0] < pair[1][0] && pair[0][1] <= pair[1][1],
                "{pair:?}"
            );
        }
        let last = rig.coverage_by_time.last().expect("scans")[1];
        assert!(
            (last - rig.coverage.scene.covered).abs() < 1e-9,
            "{:?}: {last} against {}",
            rig.rig,
            rig.coverage.scene.covered
        );
        assert!((rig.covered_by(rig.scan_time_s) - last).abs() < 1e-9);
    }
    assert!(comparison.table().contains("at equal time"));
    assert!(planned.ended.is_some() && arm.ended.is_none());
    let views = planned
        .planned_views
        .as_ref()
        .expect("the planned arm's views");
    assert_eq!(views.views.len(), planned.scans);
    assert_eq!(Some(&views.ended), planned.ended.as_ref());
    assert!(arm.planned_views.is_none());
    // Its region of interest is the judged one: it covers the valley floor better than
    // the paper's sweep does.
    let floor = |rig: &crawler_twin::compare::RigResult| {
        rig.coverage
            .faces
            .iter()
            .find(|face| face.face == "ground")
            .map_or(0.0, |face| face.covered)
    };
    assert!(
        floor(planned) > floor(arm),
        "{} against {}",
        floor(planned),
        floor(arm)
    );

    // The valley without its [planner] table (and the planner's sub-tables).
    let path = root().join("scenarios/valley.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|err| panic!("{err}"));
    let mut in_planner = false;
    let unplanned: String = text
        .lines()
        .filter(|line| {
            if line.starts_with('[') {
                in_planner = line.trim_start_matches('[').starts_with("planner");
            }
            !in_planner
        })
        .map(|line| format!("{line}\n"))
        .collect();
    let unplanned =
        Experiment::from_toml_str(&unplanned, &path).unwrap_or_else(|err| panic!("{err}"));
    assert!(unplanned.scenario().planner.is_none());
    let err = compare(&unplanned, &[Rig::Planned], &mut (), &()).expect_err("no [planner]");
    assert!(err.to_string().contains("[planner]"), "{err}");
}

/// A scene with no border and faces on no plane: the rubble pile's rocks are judged on
/// their triangles beside its boxes and the floor, every rig at the robot's stand (no
/// standoff). The rotating rigs see more of the pile than the paper's 0..40 deg sweep
/// (measured, seed 0: arm 17.5 %, nodding 31.1 %; the rocks judged: 9 of 10, 0.10 m²).
#[test]
fn rubble_rocks_are_judged_on_their_triangles_without_a_standoff() {
    let rubble = Experiment::load(root().join("scenarios/rubble.toml"))
        .unwrap_or_else(|err| panic!("{err}"));
    let comparison = run(&rubble, &[Rig::Arm, Rig::Nodding]);
    println!("{}", comparison.table());
    assert!(comparison.standoff_face.is_none() && comparison.border.is_none());
    assert!(comparison.table().contains("no standoff"));
    let (arm, nodding) = (&comparison.rigs[0], &comparison.rigs[1]);
    for rig in [arm, nodding] {
        assert!(rig.standoff_trace.is_empty() && !rig.standoff_searched);
        assert_eq!(rig.border_distance_mm, None);
    }
    let rocks: Vec<_> = nodding
        .coverage
        .faces
        .iter()
        .filter(|face| face.face.contains("_rock"))
        .collect();
    let rock_area_m2: f64 = rocks.iter().map(|face| face.area_m2).sum();
    println!("{} rocks judged, {rock_area_m2:.3} m2", rocks.len());
    assert!(
        rocks.len() >= 5 && rock_area_m2 > 0.05,
        "{} rocks, {rock_area_m2} m2",
        rocks.len()
    );
    assert!(
        rocks.iter().any(|face| face.covered > 0.2),
        "no rock seen: {rocks:?}"
    );
    let (a, n) = (arm.coverage.scene.covered, nodding.coverage.scene.covered);
    assert!(
        n > a && (0.1..0.25).contains(&a) && (0.2..0.45).contains(&n),
        "arm {a}, nodding {n}"
    );
}
