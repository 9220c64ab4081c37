//! A regression test of your own against the twin: the paper's cave experiment on the
//! exact twin (the `ideal` error profile) with a noisier range finder, over a few seeds,
//! each reference point held to a bound.
//!
//! Run it with `cargo run --release --example regression_test`; `cargo test --release`
//! runs it too (as the test at the bottom).

use crawler_twin::{Experiment, NoiseMode, ProfileName};

fn main() -> Result<(), crawler_twin::Error> {
    cave_regression()
}

/// Three seeds of the cave with four times the measured range noise (about the datasheet's
/// +-10 mm accuracy drawn as noise), and one run without noise.
fn cave_regression() -> Result<(), crawler_twin::Error> {
    let base = Experiment::load("scenarios/cave.toml")?
        // The pipeline on the exact twin: no servo, calibration or range-bias errors.
        .with_profile(ProfileName::Ideal)?
        // Four times the URG-04LX's measured repeatability (2..4 mm within 1 m).
        .with_field("sensors.lrf.noise_scale", 4.0)?;
    let mut worst_pct: f64 = 0.0;
    for seed in 0..3 {
        let outcome = base.clone().with_seed(seed).run_twin()?;
        let report = outcome
            .report
            .as_sensing()
            .expect("the cave is a sensing run");
        let ratio = report.summary.max_error_ratio_pct.unwrap_or(f64::INFINITY);
        println!(
            "seed {seed}: {} scans, {} of {} reference points, largest error ratio {ratio:.2} %",
            report.header.scans,
            report.summary.reference_points_measured,
            report.summary.reference_points_measured + report.summary.reference_points_excluded,
        );
        assert_eq!(
            report.excluded_reference_points.len(),
            0,
            "every corner is measured"
        );
        worst_pct = worst_pct.max(ratio);
    }
    // The same scenario without noise, for the pipeline alone.
    let exact = base.clone().with_noise(NoiseMode::None).run_twin()?;
    let exact_pct = exact
        .report
        .as_sensing()
        .and_then(|r| r.summary.max_error_ratio_pct)
        .unwrap_or(f64::INFINITY);
    println!("no noise: largest error ratio {exact_pct:.3} %; with noise at most {worst_pct:.2} %");
    assert!(exact_pct < 0.2, "the noise-free pipeline: {exact_pct} %");
    assert!(worst_pct < 5.0, "the paper's bound: {worst_pct} %");
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_cave_holds_the_papers_bound_with_twice_the_noise() -> Result<(), crawler_twin::Error> {
        super::cave_regression()
    }
}
