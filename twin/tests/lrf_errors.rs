//! The URG-04LX's systematic range errors and surfaces on the twin, each switched on alone
//! in front of a wall: a reading moves by what the measured table or the stated
//! calculation predicts, and nothing else moves it.

mod common;

use common::assert_within;
use common::wall::{
    GEOMETRY, facing_wall, facing_wall_with, range_to_plane_x_mm, raw_at, scan, step_at_deg,
    world_from_laser,
};
use crawler_robot::devices::Clock;
use crawler_sim::NoiseMode;
use crawler_sim::lrf::LrfErrorCode;
use crawler_sim::profile::measured_04lx::{
    DISTANCE_SLOPE_MM_PER_M, LOSS_RANGE_AT_80_DEG_M, incidence_bias_m,
};
use crawler_sim::scenario::Surface;

/// For the beams at `angles_deg` off the front: (angle, exact range mm, reading mm), one
/// noiseless scan of a matte wall `distance_m` ahead with `profile` switched on.
fn readings(distance_m: f64, profile: &str, angles_deg: &[f64]) -> Vec<(f64, f64, u16)> {
    let (mut robot, face_x_m) =
        facing_wall_with(distance_m, Surface::Matte, profile, 3, NoiseMode::None);
    let scan = scan(&mut robot);
    let pose = world_from_laser(&robot);
    angles_deg
        .iter()
        .map(|&angle_deg| {
            let step = step_at_deg(angle_deg);
            let exact_mm = range_to_plane_x_mm(&pose, step, face_x_m);
            let incidence_deg = (pose.translation.x - face_x_m).abs() * 1e3 / exact_mm;
            (
                incidence_deg.acos().to_degrees(),
                exact_mm,
                raw_at(&scan, step),
            )
        })
        .collect()
}

#[test]
fn the_incidence_bias_alone_moves_each_reading_by_the_measured_table() {
    // Up to 75 deg at 0.3 m (1.16 m away) and 70 deg at 0.6 m (1.75 m): returns the table
    // keeps (the next test covers those it loses).
    let profile = "[profile]\nincidence_bias = true\n";
    for (distance_m, angles_deg) in [
        (0.3, [0.0, 20.0, -40.0, 55.0, -70.0, 75.0]),
        (0.6, [0.0, -20.0, 40.0, -55.0, 62.0, -70.0]),
    ] {
        for (incidence_deg, exact_mm, raw) in readings(distance_m, profile, &angles_deg) {
            let predicted_mm = incidence_bias_m(exact_mm * 1e-3, incidence_deg) * 1e3;
            let moved_mm = f64::from(raw) - exact_mm;
            println!(
                "wall {distance_m} m, incidence {incidence_deg:.1} deg at {exact_mm:.0} mm: \
                 moved {moved_mm:.1} mm, the table {predicted_mm:.1} mm"
            );
            assert_within(
                &format!("reading minus exact minus the table at {incidence_deg:.1} deg, mm"),
                moved_mm - predicted_mm,
                -1.0,
                1.0,
            );
        }
    }
}

#[test]
fn the_incidence_bias_loses_the_returns_the_table_lost_and_no_others() {
    // cos(i) / r^2 = cos(80 deg) / (1.42 m)^2 bounds the returns above 60 deg: a wall
    // 0.3 m ahead is seen at incidence a at 0.3 / cos(a) m, so the returns end at
    // cos(a)^3 = 0.3^2 cos(80 deg) / 1.42^2, a = 77.5 deg (1.39 m). The grazing limit is
    // raised to 85 deg, so that the losses show on both sides out to it.
    let (mut robot, face_x_m) = facing_wall_with(
        0.3,
        Surface::Matte,
        "[profile]\nincidence_bias = true\n[sensors.lrf]\ngrazing_limit_deg = 85.0\n",
        3,
        NoiseMode::None,
    );
    let scan = scan(&mut robot);
    let pose = world_from_laser(&robot);
    let d_m = face_x_m - pose.translation.x;
    let threshold = 80f64.to_radians().cos() / LOSS_RANGE_AT_80_DEG_M.powi(2);
    let (mut lost, mut kept_high) = (0, 0);
    for step in GEOMETRY.first_step..=GEOMETRY.last_step {
        let exact_m = range_to_plane_x_mm(&pose, step, face_x_m) * 1e-3;
        let cos = d_m / exact_m;
        let incidence_deg = cos.acos().to_degrees();
        if !(60.5..84.5).contains(&incidence_deg) {
            continue;
        }
        let raw = raw_at(&scan, step);
        let power = cos / (exact_m * exact_m);
        if power < 0.97 * threshold {
            assert_eq!(
                raw,
                LrfErrorCode::WeakReflection.code(),
                "{incidence_deg:.1} deg"
            );
            lost += 1;
        } else if power > 1.03 * threshold {
            assert!(
                raw >= 20,
                "{incidence_deg:.1} deg at {exact_m:.2} m read {raw}"
            );
            kept_high += 1;
        }
    }
    println!("60..85 deg: {kept_high} beams returned, {lost} lost");
    assert!(
        lost > 30 && kept_high > 50,
        "{lost} lost, {kept_high} returned"
    );
}

#[test]
fn the_distance_bias_alone_moves_a_head_on_reading_by_the_measured_slope() {
    for distance_m in [0.3, 1.0, 1.6] {
        let (_, exact_mm, raw) =
            readings(distance_m, "[profile]\ndistance_bias = true\n", &[0.0])[0];
        let predicted_mm = DISTANCE_SLOPE_MM_PER_M * (exact_mm * 1e-3 - 1.0);
        let moved_mm = f64::from(raw) - exact_mm;
        println!(
            "head-on at {exact_mm:.0} mm: moved {moved_mm:.1} mm, predicted {predicted_mm:.1}"
        );
        assert_within(
            "reading minus exact minus the slope, mm",
            moved_mm - predicted_mm,
            -1.0,
            1.0,
        );
    }
}

#[test]
fn a_unit_offset_alone_moves_every_reading_by_the_drawn_offset() {
    let (mut robot, face_x_m) = facing_wall_with(
        0.8,
        Surface::Matte,
        "[profile]\nunit_offset = true\n",
        5,
        NoiseMode::None,
    );
    let offset_mm = robot.errors().lrf.unit_offset_m * 1e3;
    assert!(offset_mm.abs() <= 3.1 && offset_mm != 0.0, "{offset_mm} mm");
    let scan = scan(&mut robot);
    let pose = world_from_laser(&robot);
    for angle_deg in [-50.0, 0.0, 30.0] {
        let step = step_at_deg(angle_deg);
        let moved_mm = f64::from(raw_at(&scan, step)) - range_to_plane_x_mm(&pose, step, face_x_m);
        println!("{angle_deg} deg: moved {moved_mm:.2} mm, unit offset {offset_mm:.2} mm");
        assert_within(
            "moved minus the offset, mm",
            moved_mm - offset_mm,
            -0.6,
            0.6,
        );
    }
}

#[test]
fn the_warmup_drift_alone_settles_with_robot_time_as_drawn() {
    // Switched on a minute's settling (time constant 20 s) from power-on, the offset falls
    // from A e^(-t / 20 s): measured on the front beam at 1 s and 41 s of robot time.
    let profile = "[profile]\nwarmup_drift = true\n[profile.lrf]\nwarmup_settle_min = 1.0\n\
                   warmup_elapsed_min = 0.0\nwarmup_drift_pp_mm = 20.0\n";
    let (mut robot, face_x_m) = facing_wall_with(0.8, Surface::Matte, profile, 2, NoiseMode::None);
    let errors = robot.errors().lrf;
    let front = GEOMETRY.front_step;
    let moved_at = |robot: &mut crawler_sim::SimBackend| {
        let scan = scan(robot);
        let pose = world_from_laser(robot);
        let t_s = scan.stamp.as_secs_f64();
        let moved_mm =
            f64::from(raw_at(&scan, front)) - range_to_plane_x_mm(&pose, front, face_x_m);
        (t_s, moved_mm)
    };
    let early = moved_at(&mut robot);
    common::wait_s(&mut robot, 40.0);
    let late = moved_at(&mut robot);
    for (t_s, moved_mm) in [early, late] {
        let predicted_mm = errors.warmup_offset_m(t_s) * 1e3;
        println!(
            "at {t_s:.1} s: moved {moved_mm:.2} mm, the settling predicts {predicted_mm:.2} mm"
        );
        assert_within(
            "moved minus predicted, mm",
            moved_mm - predicted_mm,
            -0.6,
            0.6,
        );
    }
    // The drawn start (+-10 mm) decays by e^-2 over the 40 s: seed 2 draws one large
    // enough to see it.
    assert!(
        early.1.abs() > 3.0 && late.1.abs() < 0.3 * early.1.abs(),
        "the drift settled: {early:?} -> {late:?} (drawn {errors:?})"
    );
    assert!(robot.now().as_secs_f64() > 40.0);
}

#[test]
fn a_shiny_wall_glares_head_on_and_reads_as_matte_off_its_glare() {
    let (mut robot, face_x_m) = facing_wall(1.0, Surface::Shiny, 0, NoiseMode::None);
    let scan = scan(&mut robot);
    let pose = world_from_laser(&robot);
    for angle_deg in [0.0, 1.5, -2.5] {
        let raw = raw_at(&scan, step_at_deg(angle_deg));
        println!("{angle_deg} deg: {raw}");
        assert_eq!(
            raw,
            LrfErrorCode::StrongReflection.code(),
            "{angle_deg} deg"
        );
    }
    for angle_deg in [10.0, -30.0] {
        let step = step_at_deg(angle_deg);
        let moved_mm = f64::from(raw_at(&scan, step)) - range_to_plane_x_mm(&pose, step, face_x_m);
        assert_within(
            &format!("{angle_deg} deg minus exact, mm"),
            moved_mm,
            -1.0,
            1.0,
        );
    }
}
