//! The coverage map and the view gain on scenes cast by hand: a wall, and a step whose top
//! face a level scan in front of it cannot see.

use std::ops::ControlFlow;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::voxel_walk::Grid;
use super::*;
use crate::devices::ScanGeometry;
use crate::kinematics::ArmJoints;

/// Boxes (min, max corners) the hand-cast scans hit.
type Scene = [([f64; 3], [f64; 3])];

/// Where a ray from `origin` along the unit `direction` first meets a box of `scene`
/// within `max_m`.
fn cast(scene: &Scene, origin: &Point3<f64>, direction: &Vector3<f64>, max_m: f64) -> Option<f64> {
    scene
        .iter()
        .filter_map(|(low, high)| {
            let (mut t_in, mut t_out) = (0.0_f64, max_m);
            for axis in 0..3 {
                if direction[axis].abs() < 1e-12 {
                    if origin[axis] < low[axis] || origin[axis] > high[axis] {
                        return None;
                    }
                    continue;
                }
                let a = (low[axis] - origin[axis]) / direction[axis];
                let b = (high[axis] - origin[axis]) / direction[axis];
                t_in = t_in.max(a.min(b));
                t_out = t_out.min(a.max(b));
            }
            (t_in <= t_out && t_in > 0.0).then_some(t_in)
        })
        .min_by(f64::total_cmp)
}

/// The beams a URG-04LX scan from `map_from_laser` would give in `scene`.
fn scan(scene: &Scene, map_from_laser: &Isometry3<f64>) -> Vec<Beam> {
    let geometry = ScanGeometry::URG_04LX;
    let origin = map_from_laser * Point3::origin();
    (geometry.first_step..=geometry.last_step)
        .map(|step| {
            let angle = geometry.angle_rad(step);
            let in_laser = Vector3::new(angle.cos(), angle.sin(), 0.0);
            let direction = map_from_laser.rotation * in_laser;
            match cast(scene, &origin, &direction, 5.6) {
                Some(range) => Beam::Return(Point3::from(in_laser * range)),
                None => Beam::NothingWithinRange(in_laser),
            }
        })
        .collect()
}

/// The laser at `position` pitched `pitch_deg` nose down, looking along +x.
fn laser_at(position: [f64; 3], pitch_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(position)),
        UnitQuaternion::from_euler_angles(0.0, pitch_deg.to_radians(), 0.0),
    )
}

fn view(map_from_laser: Isometry3<f64>) -> PlanarView {
    PlanarView {
        map_from_laser,
        geometry: ScanGeometry::URG_04LX,
        step_stride: 1,
    }
}

/// The crawler's description, from its URDF.
fn crawler() -> crate::description::RobotDescription {
    crate::description::RobotDescription::from_str(
        include_str!("../../../urdf/crawler.urdf"),
        "crawler.urdf",
    )
    .unwrap_or_else(|err| panic!("{err}"))
}

/// The crawler's arm, from its URDF.
fn crawler_arm() -> crate::kinematics::ArmModel {
    crate::kinematics::ArmModel::from_description(&crawler()).unwrap_or_else(|err| panic!("{err}"))
}

/// The crawler's body, its arm keeping 30 mm from measured surfaces.
fn crawler_body() -> RobotBody {
    RobotBody::new(&crawler(), &crawler_arm(), 0.03)
}

/// Laser poses in base_link for the planner: 140, 240 and 340 mm ahead, at each of
/// `above_top_mm` over the upper surface (at `top_m`), level to 60 deg nose down in 15 deg
/// steps.
fn arm_targets(top_m: f64, above_top_mm: &[f64]) -> Vec<crate::kinematics::PlanarPose> {
    let mut targets = Vec::new();
    for x_m in [0.14, 0.24, 0.34] {
        for above_mm in above_top_mm {
            for pitch_deg in [0.0, 15.0, 30.0, 45.0, 60.0_f64] {
                targets.push(crate::kinematics::PlanarPose::new(
                    x_m,
                    top_m + above_mm * 1e-3,
                    pitch_deg.to_radians(),
                ));
            }
        }
    }
    targets
}

#[test]
fn a_ray_crosses_every_voxel_on_its_way_in_order() {
    let grid = Grid {
        origin_m: Point3::origin(),
        voxel_m: 0.1,
        dims: [10, 10, 10],
    };
    let mut seen = Vec::new();
    grid.walk(
        &Point3::new(-0.5, 0.05, 0.05),
        &Vector3::x(),
        2.0,
        |voxel, _| -> ControlFlow<()> {
            seen.push(voxel);
            ControlFlow::Continue(())
        },
    );
    assert_eq!(seen, (0..10).map(|i| [i, 0, 0]).collect::<Vec<_>>());
    // A diagonal in the plane steps one axis at a time, never skipping a voxel.
    let mut diagonal = Vec::new();
    let direction = Vector3::new(1.0, 1.0, 0.0).normalize();
    grid.walk(
        &Point3::new(0.01, 0.02, 0.05),
        &direction,
        0.5,
        |voxel, _| -> ControlFlow<()> {
            diagonal.push(voxel);
            ControlFlow::Continue(())
        },
    );
    for pair in diagonal.windows(2) {
        let steps: usize = (0..3)
            .map(|axis| pair[0][axis].abs_diff(pair[1][axis]))
            .sum();
        assert_eq!(steps, 1, "{diagonal:?}");
    }
    // A segment that misses the grid visits nothing.
    assert_eq!(
        grid.walk(&Point3::new(-1.0, 2.0, 0.5), &Vector3::x(), 5.0, |_, _| {
            ControlFlow::Break(())
        }),
        None
    );
}

#[test]
fn a_scan_frees_the_space_before_a_wall_and_measures_the_wall_by_range_and_incidence() {
    let region = Region {
        min_m: [0.0, -1.0, -0.1],
        max_m: [2.0, 1.0, 0.1],
    };
    let mut map = CoverageMap::new(region, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    let wall: &Scene = &[([1.0, -1.0, -0.5], [1.1, 1.0, 0.5])];
    let laser = laser_at([0.0, 0.0, 0.0], 0.0);
    map.insert(&laser, scan(wall, &laser));
    assert_eq!(
        map.state_at(&Point3::new(0.5, 0.0, 0.0)),
        Some(VoxelState::Free)
    );
    assert_eq!(
        map.state_at(&Point3::new(1.005, 0.0, 0.0)),
        Some(VoxelState::Measured)
    );
    assert_eq!(
        map.state_at(&Point3::new(1.5, 0.0, 0.0)),
        Some(VoxelState::Unknown)
    );
    assert_eq!(
        map.state_at(&Point3::new(0.5, 0.0, 0.09)),
        Some(VoxelState::Unknown)
    );
    // Met normally at 1 m the wall is measured at the datasheet's accuracy (quality 1);
    // 0.5 m to the side, at 27 deg, and 1 m to the side, at 45 deg, worse.
    let quality = |y_m: f64| {
        let voxel = map
            .grid()
            .voxel_of(&Point3::new(1.005, y_m, 0.0))
            .expect("inside");
        map.cell(voxel).1
    };
    let (straight, side, far_side) = (quality(0.0), quality(0.5), quality(0.95));
    println!("quality straight {straight:.3}, at 27 deg {side:.3}, at 44 deg {far_side:.3}");
    assert!(straight > 0.95, "{straight}");
    assert!(
        side < straight && far_side < side,
        "{straight} {side} {far_side}"
    );
}

#[test]
fn a_beam_grazing_a_floor_leaves_the_floor_it_passed_over_unseen() {
    // A floor whose top lies mid-layer (z = 10 mm); scans looking straight down measure a
    // patch of it from x = 0.6 m on (so the map knows its normal there). A scan from
    // 0.1 m up, pitched to meet the floor at 0.61 m, runs within the floor's layer for its
    // last 68 mm: the floor under that stretch was not seen, so it stays unknown; the air
    // the beam crossed higher up is free.
    let region = Region {
        min_m: [0.0, -0.3, -0.1],
        max_m: [1.0, 0.3, 0.2],
    };
    let floor: &Scene = &[([-1.0, -2.0, -0.1], [3.0, 2.0, 0.01])];
    let mut map = CoverageMap::new(region, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    for index in 0..6 {
        let above = laser_at([0.61 + 0.02 * index as f64, 0.0, 0.3], 90.0);
        map.insert(&above, scan(floor, &above));
    }
    let grazing_deg = (0.09_f64 / 0.61).atan().to_degrees();
    let grazing = laser_at([0.0, 0.0, 0.1], grazing_deg);
    map.insert(&grazing, scan(floor, &grazing));
    let state = |x_m: f64, z_m: f64| map.state_at(&Point3::new(x_m, 0.0, z_m));
    println!(
        "floor layer at 0.55 / 0.57 / 0.59 m: {:?} {:?} {:?}; above it at 0.45 m: {:?}",
        state(0.55, 0.01),
        state(0.57, 0.01),
        state(0.59, 0.01),
        state(0.45, 0.03)
    );
    for x_m in [0.55, 0.57, 0.59] {
        assert_eq!(
            state(x_m, 0.01),
            Some(VoxelState::Unknown),
            "floor at {x_m} m"
        );
    }
    assert_eq!(state(0.45, 0.03), Some(VoxelState::Free));
    assert_eq!(state(0.61, 0.01), Some(VoxelState::Measured));
}

#[test]
fn a_view_over_the_edge_of_a_step_gains_what_a_level_scan_before_it_cannot() {
    // A step 0.3 m high from x = 0.6 m; the robot's level scan at 0.15 m sees its front
    // face only. Again from there it adds nothing; pitched 35 deg down from 0.5 m above
    // the floor, 0.3 m before the edge, it sees the step's top.
    let region = Region {
        min_m: [0.0, -0.6, 0.0],
        max_m: [1.6, 0.6, 0.6],
    };
    let step: &Scene = &[
        ([0.6, -2.0, -0.1], [3.0, 2.0, 0.3]),
        ([-1.0, -2.0, -0.2], [3.0, 2.0, 0.0]),
    ];
    let mut map = CoverageMap::new(region, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    let level = laser_at([0.1, 0.0, 0.15], 0.0);
    map.insert(&level, scan(step, &level));
    let again = map.gain_of(&view(level), &region);
    let over = map.gain_of(&view(laser_at([0.3, 0.0, 0.5], 35.0)), &region);
    println!("again {again:?}\nover the edge {over:?}");
    assert!(again.total() < 1.0, "{again:?}");
    assert!(over.unknown_voxels > 100.0, "{over:?}");
    assert!(
        over.total() > 50.0 * again.total().max(0.1),
        "{over:?} against {again:?}"
    );
    // Seen from over the edge, the top is measured and the same view gains little more.
    let top = laser_at([0.3, 0.0, 0.5], 35.0);
    let before = map.counts();
    map.insert(&top, scan(step, &top));
    let after = map.counts();
    assert!(
        after.measured > before.measured + 100,
        "{before:?} -> {after:?}"
    );
    let repeat = map.gain_of(&view(top), &region);
    assert!(
        repeat.total() < 0.1 * over.total(),
        "{repeat:?} against {over:?}"
    );
}

#[test]
fn a_region_too_fine_for_a_map_is_an_error_naming_the_sizes() {
    let region = Region {
        min_m: [0.0; 3],
        max_m: [10.0, 10.0, 10.0],
    };
    let err = CoverageMap::new(region, 0.001, MeasurementQuality::default())
        .err()
        .map(|err| err.to_string())
        .unwrap_or_default();
    assert!(err.contains("voxels") && err.contains("0.001"), "{err}");
    let flat = Region {
        min_m: [0.0; 3],
        max_m: [1.0, 1.0, 0.0],
    };
    let err = CoverageMap::new(flat, 0.02, MeasurementQuality::default())
        .err()
        .map(|err| err.to_string())
        .unwrap_or_default();
    assert!(err.contains("min_m[2]"), "{err}");
}

#[test]
fn the_sensor_model_prefers_close_normal_readings_and_expects_no_grazing_far_return() {
    let model = MeasurementQuality::default();
    assert!((model.of(0.5, 0.0) - 1.0).abs() < 1e-12);
    assert!(model.of(2.0, 0.0) < model.of(1.0, 0.0));
    assert!(model.of(0.5, 60.0) < model.of(0.5, 20.0));
    assert!((model.incidence_bias_m(30.0) - 0.5 * (0.0103 + 0.0139)).abs() < 1e-12);
    assert_eq!(model.of(1.0, 80.0), 0.0);
    assert!(model.of(0.5, 80.0) > 0.0);
    assert_eq!(model.of(6.0, 0.0), 0.0);
}

#[test]
fn views_are_ranked_by_gain_per_second_and_the_pose_just_scanned_from_is_worth_nothing() {
    // The crawler's arm (base_link = map frame) before a step 150 mm above its upper
    // surface, 0.55 m ahead, the region of interest the space over the step. After a
    // level scan 50 mm above the upper surface, the same pose gains nothing; the views
    // come best first by gain per second, each costing its slowest joint's travel at the
    // servo's rated speed, the settling and the scan.
    let arm = crawler_arm();
    let top_m = arm.body_top_height_m();
    let step_top_m = top_m + 0.15;
    let step: &Scene = &[
        ([0.55, -2.0, -0.2], [3.0, 2.0, step_top_m]),
        ([-1.0, -2.0, -0.3], [3.0, 2.0, -0.1]),
    ];
    let region = Region {
        min_m: [0.3, -0.5, -0.1],
        max_m: [1.5, 0.5, step_top_m + 0.2],
    };
    let mut map = CoverageMap::new(region, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    let start = arm
        .solve_flat_at_height(0.05, 0.14, 0.0)
        .unwrap_or_else(|err| panic!("{err}"));
    let level = arm.base_from_laser(start);
    map.insert(&level, scan(step, &level));
    let targets = arm_targets(top_m, &[50.0, 150.0, 250.0, 350.0]);
    let cost = ViewCost::default();
    let body = crawler_body();
    let search = ViewSearch {
        interest: &region,
        arm: &arm,
        body: &body,
        map_from_base: Isometry3::identity(),
        targets: &targets,
        sweeps: SweepConfig::default(),
        facing: &[],
    };
    let scored = map.score_views(&search, start, &cost, 2);
    assert!(
        scored.len() > 20,
        "{} of {} reachable",
        scored.len(),
        targets.len()
    );
    for pair in scored.windows(2) {
        assert!(pair[0].rate() >= pair[1].rate(), "{pair:?}");
    }
    let limits = arm.joint_limits();
    for view in &scored {
        let travel_s = (0..3)
            .map(|i| {
                (view.joints.to_array()[i] - start.to_array()[i]).abs() / limits[i].velocity_radps
            })
            .fold(0.0, f64::max);
        let expected_s = travel_s + cost.settle_s + cost.scan_s;
        assert!(
            (view.cost.as_secs_f64() - expected_s).abs() < 1e-6,
            "{view:?}"
        );
    }
    let again = scored
        .iter()
        .find(|view| view.joints.max_abs_diff(start) < 1e-6)
        .expect("the start pose is among the targets");
    println!(
        "best {:?}
again {again:?}",
        scored[0]
    );
    assert!(again.gain.total() < 1.0, "{again:?}");
    assert!(scored[0].gain.total() > 50.0, "{:?}", scored[0]);
}

#[test]
fn the_surface_prior_expects_level_surfaces_met_from_above_and_walls_met_level() {
    let prior = SurfacePrior::default();
    let quality = MeasurementQuality::default();
    let down = prior.expected_quality(&quality, 0.5, &Vector3::new(0.0, 0.0, -1.0));
    let level = prior.expected_quality(&quality, 0.5, &Vector3::x());
    let slant = prior.expected_quality(&quality, 0.5, &Vector3::new(1.0, 0.0, -1.0).normalize());
    println!("straight down {down:.3}, level {level:.3}, 45 deg down {slant:.3}");
    // Straight down: the level half met normally, the walls grazed.
    assert!((down - 0.5).abs() < 1e-9, "{down}");
    // Level: the level half grazed, the walls met at every azimuth.
    assert!(level > 0.2 && level < 0.5, "{level}");
    assert!(slant > level, "{slant} {level}");
    // The chance a voxel holds a surface grows with its size.
    assert!(prior.chance_in(0.02) < prior.chance_in(0.05));
    assert!((prior.chance_in(0.5) - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
}

/// The planner's views of the trench of the next tests, with `sweeps`: what it took, why
/// it stopped, and the trench as its map has it then.
/// The trench's ground level, base_link, m: 0.6 m ahead, 0.4 m wide, 0.3 m deep.
const TRENCH_GROUND_M: f64 = -0.05;

/// The trench's boxes.
const TRENCH: &Scene = &[
    (
        [-1.0, -2.0, TRENCH_GROUND_M - 0.5],
        [0.6, 2.0, TRENCH_GROUND_M],
    ),
    (
        [1.0, -2.0, TRENCH_GROUND_M - 0.5],
        [3.0, 2.0, TRENCH_GROUND_M],
    ),
    (
        [-1.0, -2.0, TRENCH_GROUND_M - 0.5],
        [3.0, 2.0, TRENCH_GROUND_M - 0.3],
    ),
];

/// A robot before the trench after its first scan (the laser 50 mm over its upper surface
/// at the shoulder, pitched 30 deg down): the map of its surroundings, the arm's joints
/// there, and the poses the planner chooses among.
fn before_the_trench() -> (CoverageMap, ArmJoints, Vec<crate::kinematics::PlanarPose>) {
    let arm = crawler_arm();
    let top_m = arm.body_top_height_m();
    let surroundings = Region {
        min_m: [0.0, -0.6, TRENCH_GROUND_M - 0.34],
        max_m: [1.6, 0.6, top_m + 0.5],
    };
    let mut map = CoverageMap::new(surroundings, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    let first = arm
        .solve(crate::kinematics::PlanarPose::new(
            0.14,
            top_m + 0.05,
            30f64.to_radians(),
        ))
        .unwrap_or_else(|err| panic!("{err}"));
    let first_view = arm.base_from_laser(first);
    map.insert(&first_view, scan(TRENCH, &first_view));
    let targets = arm_targets(top_m, &[50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0]);
    (map, first, targets)
}

/// The planner's views of `interest` in the trench, from `first` over `map`, for 20 s.
fn trench_planned(
    map: &mut CoverageMap,
    first: ArmJoints,
    targets: &[crate::kinematics::PlanarPose],
    interest: &Region,
    sweeps: SweepConfig,
    facing: &[FacingPoint],
) -> (Vec<TakenView>, ViewsEnded) {
    let arm = crawler_arm();
    let budget = ViewBudget {
        budget: std::time::Duration::from_secs(20),
        min_gain_per_s: 1.0,
        cost: ViewCost::default(),
        step_stride: 2,
    };
    let body = crawler_body();
    let search = ViewSearch {
        interest,
        arm: &arm,
        body: &body,
        map_from_base: Isometry3::identity(),
        targets,
        sweeps,
        facing,
    };
    map.take_views(
        &search,
        first,
        &budget,
        |view| -> Result<_, std::convert::Infallible> {
            let laser = arm.base_from_laser(view.joints);
            Ok((laser, scan(TRENCH, &laser), view.cost))
        },
        |_, _| {},
    )
    .unwrap_or_else(|never| match never {})
}

fn trench_views(sweeps: SweepConfig) -> (Vec<TakenView>, ViewsEnded, CoverageCounts) {
    let interest = Region {
        min_m: [0.6, -0.4, TRENCH_GROUND_M - 0.3],
        max_m: [1.0, 0.4, TRENCH_GROUND_M],
    };
    let (mut map, first, targets) = before_the_trench();
    assert_eq!(map.counts_in(&interest).measured, 0, "the trench is unseen");
    let (taken, ended) = trench_planned(&mut map, first, &targets, &interest, sweeps, &[]);
    let counts = map.counts_in(&interest);
    (taken, ended, counts)
}

#[test]
fn the_planner_looks_into_a_trench_within_a_few_views_and_stops_when_nothing_is_left_to_gain() {
    // The valley of the paper in small: a trench 0.4 m wide and 0.3 m deep across the
    // robot's way, 0.6 m ahead, is the region of interest; the map covers the robot's
    // surroundings. The robot's first scan, low and pitched 30 deg down, met the ground
    // just short of the trench. No level view can see into it; the planner, knowing only
    // its scans, finds views that do, and stops once the best left is worth under 1
    // measured surface a second, within a 20 s budget. It expects unseen ground to let its
    // beams pass (the surface prior's 0.5 m mean free path), so its first views may still
    // meet the ground short of the trench (measured: 3.1 surfaces of the trench from view
    // 0, none from view 1, 25.4 from view 2; 19 views, stopped at 0.07 a second). Single
    // scans only here: sweeps are the next test's.
    let (taken, ended, counts) = trench_views(SweepConfig::NONE);
    let top_m = crawler_arm().body_top_height_m();
    for (index, view) in taken.iter().enumerate() {
        println!(
            "view {index}: x {:.2} m, {:.0} mm above the upper surface, pitch {:.0} deg: \
             expected {:.1}, got {:.1} in {:.2} s",
            view.view.target.x_m,
            (view.view.target.z_m - top_m) * 1e3,
            view.view.target.pitch_rad.to_degrees(),
            view.view.gain.total(),
            view.actual_gain,
            view.view.cost.as_secs_f64()
        );
    }
    println!("ended {ended:?}; trench {counts:?}");
    let spent: f64 = taken.iter().map(|view| view.view.cost.as_secs_f64()).sum();
    assert!(spent <= 20.0, "{spent} s");
    let first_measuring = taken
        .iter()
        .position(|view| view.actual_gain > 10.0)
        .expect("a view into the trench");
    assert!(
        first_measuring < 6,
        "the trench first measured by view {first_measuring}"
    );
    assert!(counts.measured > 100, "{counts:?}");
    assert!(
        matches!(ended, ViewsEnded::GainTooLow { best_gain_per_s } if best_gain_per_s < 1.0),
        "{ended:?}"
    );
    for view in &taken {
        assert!(view.view.target.pitch_rad > 0.1, "a level view: {view:?}");
    }
}

#[test]
fn sweeps_through_the_best_views_measure_more_of_the_trench_in_the_same_time() {
    // The same trench, the planner free to sweep: tilting or lifting the sensor in small
    // steps through its best views costs a small move and a scan a step, not a new
    // approach each, and measures more within the 20 s (measured: 326 voxels, quality
    // 204.8, against 188 and 119.4 with single scans; the budget is spent with views still
    // worth taking).
    let (single, _, single_counts) = trench_views(SweepConfig::NONE);
    let (swept, _, swept_counts) = trench_views(SweepConfig::default());
    println!("single scans: {single_counts:?}; with sweeps: {swept_counts:?}");
    let spent: f64 = swept.iter().map(|view| view.view.cost.as_secs_f64()).sum();
    assert!(spent <= 20.0, "{spent} s");
    assert!(
        swept_counts.quality_sum > 1.2 * single_counts.quality_sum,
        "quality {:.1} with sweeps, {:.1} without",
        swept_counts.quality_sum,
        single_counts.quality_sum
    );
    // Sweeps were taken, each a run of scans of one action stepping one coordinate.
    let sweeps: Vec<&[TakenView]> = swept
        .chunk_by(|a, b| a.action == b.action)
        .filter(|scans| scans.len() > 1)
        .collect();
    assert!(!sweeps.is_empty(), "no sweep taken: {swept:?}");
    for scans in sweeps {
        let kind = scans[0].kind;
        for pair in scans.windows(2) {
            let (a, b) = (pair[0].view.target, pair[1].view.target);
            let moved = match kind {
                ActionKind::TiltSweep => a.x_m == b.x_m && a.z_m == b.z_m,
                ActionKind::Lift => a.x_m == b.x_m && a.pitch_rad == b.pitch_rad,
                ActionKind::Facing => a.x_m == b.x_m,
                ActionKind::View => false,
            };
            assert!(moved && pair[1].kind == kind, "{kind}: {a:?} then {b:?}");
        }
    }
    assert!(single.iter().all(|view| view.kind == ActionKind::View));
}

#[test]
fn the_arm_keeps_clear_of_its_body_and_of_what_it_measured() {
    // The crawler's laser 50 mm over its upper surface at the shoulder: level it clears the
    // body; pitched 30 deg down its case dips into it. A wall measured 60 mm beyond a
    // level laser 250 mm ahead stops the arm there (inside the 30 mm clearance of the
    // laser's case), but not 150 mm short of it; and a move that would carry the laser
    // through the wall to a clear pose beyond is refused on its way.
    let arm = crawler_arm();
    let body = crawler_body();
    let top_m = arm.body_top_height_m();
    let empty = CoverageMap::new(
        Region {
            min_m: [-0.3, -0.5, -0.3],
            max_m: [1.0, 0.5, 1.0],
        },
        0.02,
        MeasurementQuality::default(),
    )
    .unwrap_or_else(|err| panic!("{err}"));
    let solve = |x_m: f64, above_m: f64, pitch_deg: f64| {
        arm.solve(crate::kinematics::PlanarPose::new(
            x_m,
            top_m + above_m,
            pitch_deg.to_radians(),
        ))
        .unwrap_or_else(|err| panic!("{err}"))
    };
    let here = Isometry3::identity();
    let level_low = solve(0.14, 0.05, 0.0);
    assert_eq!(body.contact_at(level_low, &empty, &here), None);
    let dipped = body.contact_at(solve(0.14, 0.05, 30.0), &empty, &here);
    assert!(
        matches!(&dipped, Some(ArmContact::Body { link, .. }) if link == "laser"),
        "{dipped:?}"
    );

    // A wall across the way at x = 0.31 m, from the ground to high above the arm.
    let mut map = empty.clone();
    let wall: &Scene = &[([0.31, -1.0, -0.3], [0.5, 1.0, 1.0])];
    for height_m in [0.05, 0.15, 0.25] {
        let laser = arm.base_from_laser(solve(0.14, height_m, 0.0));
        map.insert(&laser, scan(wall, &laser));
    }
    let near = solve(0.25, 0.15, 0.0);
    let short = solve(0.14, 0.15, 0.0);
    let near_contact = body.contact_at(near, &map, &here);
    println!("near the wall: {near_contact:?}");
    assert!(
        matches!(near_contact, Some(ArmContact::Measured { .. })),
        "{near_contact:?}"
    );
    assert_eq!(body.contact_at(short, &map, &here), None);
    assert!(
        body.contact_on_move(&arm, level_low, short, &map, &here)
            .is_none()
    );
    assert!(
        body.contact_on_move(&arm, short, near, &map, &here)
            .is_some()
    );
}

#[test]
fn the_planner_first_looks_back_under_an_edge_at_the_face_no_other_view_can_see() {
    // The robot stands 0.3 m short of a drop of 0.4 m; the region of interest is the drop's
    // face, which faces away from the robot. Its scans so far (level, and pitched 60 deg
    // down) measured the ground up to the edge. By hand: the face is seen only from beyond
    // the edge looking back under the sensor (pitch over 90 deg); a level view passes over
    // it, a view down or ahead meets the ground short of the edge or the floor beyond it.
    // Among 112 poses, 48 of them looking back, the planner's first view of the region is
    // one of those beyond the edge looking back, and it measures the face. Before it the
    // arm may not go there: no beam has seen the space beyond the edge below the level
    // scan, so the planner first takes views that see it (clearing views, measured: two,
    // which see nothing of the face).
    let arm = crawler_arm();
    let body = crawler_body();
    let top_m = arm.body_top_height_m();
    let edge_x_m = 0.3;
    let drop: &Scene = &[
        ([-1.0, -2.0, -0.5], [edge_x_m, 2.0, 0.0]),
        ([-1.0, -2.0, -0.8], [3.0, 2.0, -0.4]),
    ];
    let surroundings = Region {
        min_m: [-0.2, -0.8, -0.5],
        max_m: [1.4, 0.8, top_m + 0.6],
    };
    let face = Region {
        min_m: [edge_x_m - 0.04, -0.4, -0.38],
        max_m: [edge_x_m + 0.02, 0.4, -0.02],
    };
    let mut map = CoverageMap::new(surroundings, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    let pose = |x_m: f64, above_m: f64, pitch_deg: f64| {
        crate::kinematics::PlanarPose::new(x_m, top_m + above_m, f64::to_radians(pitch_deg))
    };
    let mut at = ArmJoints::default();
    for first in [pose(0.14, 0.05, 0.0), pose(0.14, 0.05, 60.0)] {
        at = arm.solve(first).unwrap_or_else(|err| panic!("{err}"));
        let laser = arm.base_from_laser(at);
        map.insert(&laser, scan(drop, &laser));
    }
    assert_eq!(map.counts_in(&face).measured, 0, "the face is unseen");
    let mut targets = Vec::new();
    for x_m in [0.14, 0.24, 0.34, 0.44] {
        for above_m in [0.05, 0.15, 0.25, 0.35] {
            for pitch_deg in [0.0, 30.0, 60.0, 90.0, 105.0, 120.0, 135.0] {
                targets.push(pose(x_m, above_m, pitch_deg));
            }
        }
    }
    let search = ViewSearch {
        interest: &face,
        arm: &arm,
        body: &body,
        map_from_base: Isometry3::identity(),
        targets: &targets,
        sweeps: SweepConfig::default(),
        facing: &[],
    };
    let budget = ViewBudget {
        budget: std::time::Duration::from_secs(3),
        min_gain_per_s: 1.0,
        cost: ViewCost::default(),
        step_stride: 2,
    };
    let (taken, ended) = map
        .take_views(
            &search,
            at,
            &budget,
            |view| -> Result<_, std::convert::Infallible> {
                let laser = arm.base_from_laser(view.joints);
                Ok((laser, scan(drop, &laser), view.cost))
            },
            |_, _| {},
        )
        .unwrap_or_else(|never| match never {});
    for view in &taken {
        println!(
            "x {:.2} m, {:.0} mm above, pitch {:.0} deg: expected {:.1}, got {:.1}{}",
            view.view.target.x_m,
            (view.view.target.z_m - top_m) * 1e3,
            view.view.target.pitch_rad.to_degrees(),
            view.view.gain.total(),
            view.actual_gain,
            if view.clearing { " (clearing)" } else { "" }
        );
    }
    println!("ended: {ended}; face {:?}", map.counts_in(&face));
    let clearing = taken.iter().take_while(|view| view.clearing).count();
    assert!(clearing <= 3, "{clearing} clearing views first");
    for view in &taken[..clearing] {
        assert!(
            view.actual_gain.abs() < 1e-9,
            "a clearing view measured the face: {view:?}"
        );
    }
    let first = taken.get(clearing).expect("a view of the region");
    assert!(!first.clearing);
    assert!(
        first.view.target.x_m > edge_x_m && first.view.target.pitch_rad > 90f64.to_radians(),
        "first view of the region {:?}",
        first.view.target
    );
    assert!(first.actual_gain > 10.0, "{first:?}");
}

#[test]
fn level_surfaces_are_expected_in_the_layers_where_the_robot_s_beams_ended() {
    // A floor 0.3 m under a scan origin, the scan pitched 45 deg down: its beams cross the
    // air above the floor and end on it. Where they ended (the floor's layer) the planner
    // expects more level surfaces than before any beam; in the layers they crossed and
    // never ended in, fewer, down to the vertical half of the prior that layers cannot
    // tell (measured: floor layer 0.117, air 0.020, the prior 0.039 at 20 mm).
    let floor: &Scene = &[([-2.0, -2.0, -1.0], [2.0, 2.0, -0.3])];
    let region = Region {
        min_m: [-1.0, -1.0, -0.5],
        max_m: [1.0, 1.0, 0.3],
    };
    let mut map = CoverageMap::new(region, 0.02, MeasurementQuality::default())
        .unwrap_or_else(|err| panic!("{err}"));
    let prior = map.surface_prior().chance_in(0.02);
    let voxel = |z_m: f64| {
        map.grid()
            .voxel_of(&Point3::new(0.9, 0.9, z_m))
            .expect("in the map")
    };
    let (floor_voxel, air_voxel) = (voxel(-0.31), voxel(-0.1));
    assert!(
        (map.surface_chance(air_voxel) - prior).abs() < 1e-12,
        "before any beam"
    );
    let laser = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 45f64.to_radians(), 0.0),
    );
    map.insert(&laser, scan(floor, &laser));
    let (on_floor, in_air) = (
        map.surface_chance(floor_voxel),
        map.surface_chance(air_voxel),
    );
    println!("floor layer {on_floor:.3}, air {in_air:.3}, prior {prior:.3}");
    let vertical = (1.0 - map.surface_prior().level_fraction) * prior;
    assert!(
        on_floor > 2.0 * prior,
        "floor layer {on_floor}, prior {prior}"
    );
    assert!(
        in_air < 0.6 * prior && in_air >= vertical,
        "air {in_air}, prior {prior}, its vertical part {vertical}"
    );
}

#[test]
fn the_same_views_are_chosen_on_every_run() {
    // Gains summed in a fixed order: the planner's choices do not depend on a hash seed.
    let first = trench_views(SweepConfig::default());
    let second = trench_views(SweepConfig::default());
    assert_eq!(first.0, second.0);
    assert_eq!(first.2, second.2);
}

/// The trench, the region of interest its floor's near half, its far wall's foot named
/// as a facing point (on the wall, normal towards the robot) when `facing` is set: the
/// views taken, how well the point is read after them, and the best reading of it any
/// facing pose the arm reaches would give in the true scene.
fn trench_facing_views(facing: bool) -> (Vec<TakenView>, f64, f64) {
    let arm = crawler_arm();
    let interest = Region {
        min_m: [0.6, -0.4, TRENCH_GROUND_M - 0.32],
        max_m: [0.8, 0.4, TRENCH_GROUND_M - 0.28],
    };
    let point = FacingPoint {
        point_m: [0.995, 0.0, TRENCH_GROUND_M - 0.27],
        normal: Some([-1.0, 0.0, 0.0]),
        weight: 100.0,
    };
    let (mut map, first, targets) = before_the_trench();
    // The best any facing pose could do: its beam to the point meets the true scene
    // within a voxel of it.
    let quality = MeasurementQuality::default();
    let best_possible = facing_poses(&[point], &targets, &Isometry3::identity())
        .into_iter()
        .filter_map(|pose| {
            let joints = arm.solve(pose).ok()?;
            let origin = arm.base_from_laser(joints) * Point3::origin();
            let to_point = point.point() - origin;
            let range_m = cast(TRENCH, &origin, &to_point.normalize(), 5.6)?;
            ((range_m - to_point.norm()).abs() < 0.02).then(|| {
                let cos = to_point.normalize().x.abs();
                quality.of(range_m, cos.acos().to_degrees())
            })
        })
        .fold(0.0, f64::max);
    let points = if facing { vec![point] } else { Vec::new() };
    let sweeps = SweepConfig::default();
    let (taken, _) = trench_planned(&mut map, first, &targets, &interest, sweeps, &points);
    (taken, map.facing_quality(&point), best_possible)
}

#[test]
fn a_named_point_is_read_about_as_well_as_any_pose_that_faces_it_could() {
    // The region of interest is the near half of a trench's floor; the point to read is
    // the foot of its far wall, outside the region. Facing it, the planner reads it within
    // the estimate's margin (0.05) of the best reading any pose facing it from the arm's
    // scan origins gives in the true scene; without it, only as its views of the floor
    // happen to cross it.
    let (faced, facing_quality, best_possible) = trench_facing_views(true);
    let (plain, plain_quality, _) = trench_facing_views(false);
    for view in &faced {
        println!(
            "{} {}: x {:.2} z {:.2} pitch {:.1}: expected {:.1} (facing {:.1}), got {:.1}",
            view.kind,
            view.action,
            view.view.target.x_m,
            view.view.target.z_m,
            view.view.target.pitch_rad.to_degrees(),
            view.view.gain.total(),
            view.view.gain.facing_gain,
            view.actual_gain
        );
    }
    println!(
        "the point read at quality {facing_quality:.3} in {} scans facing it, {plain_quality:.3} \
         in {} not; the best facing pose gives {best_possible:.3}",
        faced.len(),
        plain.len()
    );
    assert!(
        faced.iter().any(|view| view.view.gain.facing_gain > 0.0),
        "no view was expected to read the point better"
    );
    assert!(
        facing_quality >= best_possible - 0.05,
        "{facing_quality:.3} against the best {best_possible:.3}"
    );
    assert!(
        facing_quality > plain_quality + 0.05,
        "{facing_quality:.3} against {plain_quality:.3}"
    );
}
