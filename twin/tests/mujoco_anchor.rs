//! The MuJoCo anchor (`scripts/mujoco_anchor.py`) builds MuJoCo's model of the robot from
//! the URDF and the scenario files, and fills in what a scenario leaves out with the
//! twin's defaults, written out in the script. CI has no MuJoCo to run it, so these tests
//! hold the script's copies of those defaults to the twin's own.

mod common;

use common::{inline_scenario, root};
use crawler_robot::devices::ScanGeometry;
use crawler_robot::kinematics::ServoResponse;
use crawler_sim::TrackSide;
use crawler_sim::scenario::PhysicsConfig;

fn script() -> String {
    std::fs::read_to_string(root().join("scripts/mujoco_anchor.py"))
        .expect("scripts/mujoco_anchor.py")
}

/// The numbers of the Python literal `name = <number>` or the entry `"name": <value>`,
/// with lists read as their elements.
fn values(text: &str, name: &str) -> Vec<f64> {
    let line = text
        .lines()
        .map(str::trim)
        .find(|line| {
            line.starts_with(&format!("{name} = ")) || line.starts_with(&format!("\"{name}\": "))
        })
        .unwrap_or_else(|| panic!("the script has no {name}"));
    let value = line
        .split_once(['=', ':'])
        .map(|(_, value)| value)
        .unwrap_or_default();
    value
        .trim()
        .trim_end_matches(',')
        .trim_matches(['[', ']'])
        .split(',')
        .map(|v| {
            v.trim()
                .replace('_', "")
                .parse::<f64>()
                .unwrap_or_else(|err| panic!("{name}: '{v}' is not a number: {err}"))
        })
        .collect()
}

/// The body of the Python dict literal `name = { ... }`.
fn dict_body<'a>(text: &'a str, name: &str) -> &'a str {
    let start = text
        .find(&format!("{name} = {{"))
        .unwrap_or_else(|| panic!("the script has no {name}"));
    let body = &text[start..];
    &body[..body.find("\n}").unwrap_or(body.len())]
}

#[test]
fn the_anchors_physics_defaults_are_the_twins() {
    let script = script();
    let text = dict_body(&script, "TWIN_PHYSICS_DEFAULTS");
    let twin = PhysicsConfig::default();
    let expected = [
        ("time_step_s", vec![twin.time_step_s]),
        ("gravity_z_mps2", vec![twin.gravity_z_mps2]),
        ("track_friction", vec![twin.track_friction]),
        ("body_friction", vec![twin.body_friction]),
        ("track_max_speed_mps", vec![twin.track_max_speed_mps]),
        (
            "track_acceleration_mps2",
            vec![twin.track_acceleration_mps2],
        ),
        (
            "track_ground_speed_error",
            twin.track_ground_speed_error.to_vec(),
        ),
        (
            "servo_stiffness_per_rad",
            vec![twin.servo_stiffness_per_rad],
        ),
        ("servo_damping_s", vec![twin.servo_damping_s]),
        ("servo_response_s", vec![twin.servo_response_s]),
    ];
    for (name, twin_value) in expected {
        let anchor = values(text, name);
        println!("{name}: anchor {anchor:?}, twin {twin_value:?}");
        assert_eq!(anchor, twin_value, "{name}");
    }
}

#[test]
fn the_anchors_scene_and_laser_defaults_are_the_twins() {
    let text = script();
    let scenario = inline_scenario(
        "name = \"defaults\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n\
         [[scene.box]]\nname = \"b\"\nsize_m = [1.0, 1.0, 1.0]\ncenter_m = [2.0, 0.0, 0.5]\n",
    );
    let friction = values(&text, "TWIN_SCENE_FRICTION");
    println!(
        "scene friction: anchor {friction:?}, twin ground {}, box {}",
        scenario.scene.ground.friction, scenario.scene.boxes[0].friction
    );
    assert_eq!(friction, [scenario.scene.ground.friction]);
    assert_eq!(friction, [scenario.scene.boxes[0].friction]);
    let urg = ScanGeometry::URG_04LX;
    let [first, last, front, per_turn] = [
        urg.first_step,
        urg.last_step,
        urg.front_step,
        urg.steps_per_turn,
    ]
    .map(f64::from);
    let steps = [
        ("URG_FIRST_STEP", first),
        ("URG_LAST_STEP", last),
        ("URG_FRONT_STEP", front),
        ("URG_STEPS_PER_TURN", per_turn),
        ("URG_SWEEP_NS", urg.scan_period.as_nanos() as f64),
    ];
    let line = text
        .lines()
        .find(|line| line.starts_with("URG_FIRST_STEP, "))
        .expect("the URG's steps in one line");
    let numbers: Vec<f64> = line
        .split_once('=')
        .map(|(_, v)| v)
        .unwrap_or_default()
        .split(',')
        .map(|v| v.trim().parse().expect("a step"))
        .collect();
    println!("the URG's steps: anchor {numbers:?}, twin {steps:?}");
    assert_eq!(numbers, [first, last, front, per_turn]);
    assert_eq!(values(&text, "URG_SWEEP_NS"), [steps[4].1]);
    for side in [TrackSide::Left, TrackSide::Right] {
        assert!(
            text.contains(&format!("\"{}\"", side.link_name())),
            "the script does not drive {} as a track",
            side.link_name()
        );
    }
}

/// The script moves MuJoCo's servo setpoints by its own copy of the twin's servo law
/// (`servo_error_after`): run by python3 over errors, steps and time constants, it gives the
/// twin's `ServoResponse::error_after` to rounding.
#[test]
fn the_anchors_servo_law_is_the_twins() {
    let script = script();
    let start = script
        .find("def servo_error_after(")
        .expect("the script has servo_error_after");
    let body = &script[start..];
    let function = &body[..body.find("\n\n\n").unwrap_or(body.len())];
    let cases: Vec<(f64, f64, f64, f64)> = [0.0, 0.01, 0.02, 0.1]
        .into_iter()
        .flat_map(|tau| {
            [-1.0, -0.05, 0.0, 0.02, 0.3, 2.0]
                .into_iter()
                .flat_map(move |error| {
                    [0.001, 0.008, 0.05, 0.3]
                        .into_iter()
                        .map(move |dt| (error, dt, 5.2, tau))
                })
        })
        .collect();
    let calls: Vec<String> = cases
        .iter()
        .map(|(e, dt, v, tau)| {
            format!("print(repr(servo_error_after({e:?}, {dt:?}, {v:?}, {tau:?})))")
        })
        .collect();
    let program = format!("import math\n{function}\n{}\n", calls.join("\n"));
    let output = std::process::Command::new("python3")
        .args(["-c", &program])
        .output()
        .expect("python3 runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let anchor: Vec<f64> = String::from_utf8_lossy(&output.stdout)
        .lines()
        .map(|line| line.trim().parse().expect("a number"))
        .collect();
    assert_eq!(anchor.len(), cases.len());
    let mut worst: f64 = 0.0;
    for ((error, dt, speed, tau), anchor) in cases.iter().zip(&anchor) {
        let twin = ServoResponse::new(*tau).error_after(*error, *dt, *speed);
        worst = worst.max((twin - anchor).abs());
    }
    println!(
        "largest difference over {} cases: {worst:e} rad",
        cases.len()
    );
    assert!(
        worst < 1e-12,
        "the script's servo law is {worst} rad off the twin's"
    );
}
