//! Profiles: which sources are on, and what a draw gives.

use super::*;

fn real() -> ErrorProfile {
    ErrorProfile {
        name: ProfileName::Real,
        ..ErrorProfile::default()
    }
}

#[test]
fn ideal_draws_nothing_and_real_draws_within_the_tolerances() {
    let ideal = ErrorProfile::default().draw(3);
    assert_eq!(ideal, RobotErrors::none());
    let profile = real();
    let errors = profile.draw(3);
    println!("{errors:?}");
    assert_eq!(errors.sources, ErrorSource::ALL.to_vec());
    for servo in errors.servos {
        assert!((servo.deadband_rad - 0.9_f64.to_radians()).abs() < 1e-12);
        assert!((servo.backlash_rad - 0.62_f64.to_radians()).abs() < 1e-12);
        assert!(servo.zero_offset_rad.abs() <= 0.45_f64.to_radians());
    }
    let k = errors.kinematics;
    assert!(k.link_length_m.iter().all(|l| l.abs() <= 0.5e-3));
    assert!(k.shoulder_height_m.abs() <= 0.2e-3 && k.shoulder_height_m != 0.0);
    assert!(
        k.sensor_mount_rad
            .iter()
            .all(|a| a.abs() <= 0.5_f64.to_radians())
    );
    assert!(errors.lrf.warmup_offset_at_power_on_m.abs() <= 7.5e-3);
    assert!((errors.lrf.warmup_time_constant_s - 1400.0).abs() < 1e-9);
    assert!(errors.lrf.unit_offset_m.abs() <= 3.1e-3 && errors.lrf.unit_offset_m != 0.0);
    assert!(errors.lrf.distance_bias && errors.lrf.incidence_bias);
    assert_eq!(errors.mixed_pixel_divergence_rad, Some(0.01));
    assert!(
        errors
            .accelerometer_misalignment_rad
            .iter()
            .all(|a| a.abs() <= 1f64.to_radians())
    );
    assert_eq!(profile.draw(3), errors, "a seed draws the same robot");
    assert_ne!(profile.draw(4), errors, "another seed another robot");
    let held = ErrorProfile {
        robot_seed: Some(3),
        ..profile.clone()
    };
    assert_eq!(held.draw(4), errors, "a held robot whatever the run's seed");
}

#[test]
fn a_switch_overrides_the_profile_and_leaves_the_other_draws_alone() {
    let all = real().draw(9);
    let without_kinematics = ErrorProfile {
        kinematic_errors: Some(false),
        ..real()
    }
    .draw(9);
    assert_eq!(without_kinematics.kinematics, KinematicErrors::default());
    assert_eq!(without_kinematics.servos, all.servos);
    assert_eq!(without_kinematics.lrf, all.lrf);
    let drift_alone = ErrorProfile {
        warmup_drift: Some(true),
        ..ErrorProfile::default()
    }
    .draw(9);
    assert_eq!(drift_alone.sources, vec![ErrorSource::WarmupDrift]);
    assert_eq!(
        drift_alone.lrf.warmup_offset_at_power_on_m,
        all.lrf.warmup_offset_at_power_on_m
    );
    assert_eq!(drift_alone.lrf.unit_offset_m, 0.0);
    let bias_alone = drift_alone;
    assert_eq!(bias_alone.servos, [ServoErrors::default(); 3]);
}

#[test]
fn names_parse_and_bad_values_are_named() {
    assert_eq!("real".parse::<ProfileName>(), Ok(ProfileName::Real));
    assert!("perfect".parse::<ProfileName>().is_err());
    let mut profile = real();
    profile.servo.deadband_deg = -1.0;
    let err = profile.validate().expect_err("negative");
    assert_eq!(err.field, "profile.servo.deadband_deg");
    assert!(err.to_string().contains("-1"), "{err}");
    assert_eq!(err.value, "-1");
    assert_eq!(err.expected, "a value in the allowed range [0, 20]");
}

#[test]
fn a_settled_units_error_at_normal_incidence_is_within_the_datasheets_accuracy() {
    // The worst unit the defaults allow: the largest offset and the distance term at its
    // largest, against +-10 mm for 60..1000 mm and +-1 % of the range to 4095 mm.
    let params = LrfErrorParams::default();
    let unit_mm = params.unit_offset_limit_mm;
    for range_mm in (60..=4095).step_by(5) {
        let range_m = f64::from(range_mm) * 1e-3;
        let distance_mm = measured_04lx::distance_bias_m(range_m).abs() * 1e3;
        let worst_mm = unit_mm + distance_mm;
        let accuracy_mm = if range_mm <= 1000 {
            10.0
        } else {
            0.01 * f64::from(range_mm)
        };
        assert!(
            worst_mm <= accuracy_mm,
            "at {range_mm} mm a settled unit may be {worst_mm:.2} mm off, the datasheet \
             allows {accuracy_mm:.1}"
        );
    }
}
