//! What the real profile predicts of the paper's robot, judged against Tables I and II
//! (which no parameter is fitted to): the seed study of the valley and the cave, read the
//! way the analysis of Table I suggests (each point on its most grazing face), within
//! 0.5..2x the paper's largest and mean error ratios, and the valley's points short as the
//! paper's all are. A change to the error model that moves the prediction out of the
//! paper's band fails here.

mod common;

use common::assert_within;
use crawler_twin::Experiment;
use crawler_twin::formats::report::Reading;
use crawler_twin::study::{SeedStudy, seed_study};

/// Seeds per study: 8 of the 16 that `twin study` runs by default (measured: valley max
/// 6.99 and mean 2.75 %, cave 6.88 and 3.32 %, over 16).
const SEEDS: u64 = 8;

fn study(scenario: &str) -> SeedStudy {
    let experiment =
        Experiment::load(common::root().join(scenario)).unwrap_or_else(|err| panic!("{err}"));
    let study = seed_study(&experiment, SEEDS, None, &()).unwrap_or_else(|err| panic!("{err}"));
    println!("{}", study.table());
    study
}

fn assert_in_the_papers_band(study: &SeedStudy) {
    let max = study.grazing_max_ratio_pct.expect("a max").mean;
    let mean = study.grazing_mean_ratio_pct.expect("a mean").mean;
    let paper_max = study.paper_max_ratio_pct.expect("the paper's max");
    let paper_mean = study.paper_mean_ratio_pct.expect("the paper's mean");
    assert_within(
        &format!("{}: max ratio / paper's", study.scenario),
        max / paper_max,
        0.5,
        2.0,
    );
    assert_within(
        &format!("{}: mean ratio / paper's", study.scenario),
        mean / paper_mean,
        0.5,
        2.0,
    );
}

#[test]
fn the_valley_is_predicted_within_the_papers_band_and_short_at_every_point() {
    let valley = study("scenarios/valley.toml");
    assert_in_the_papers_band(&valley);
    for point in &valley.points {
        let planes = point
            .reading(&Reading::Planes)
            .and_then(|r| r.signed_error_mm)
            .unwrap_or_else(|| panic!("point {} has no plane fit", point.name));
        assert_within(
            &format!("valley {} by planes: mean signed error, mm", point.name),
            planes.mean,
            -80.0,
            -2.0,
        );
        let grazing = point.grazing.as_ref().and_then(|r| r.signed_error_mm);
        let grazing_mm = grazing.map_or(f64::NAN, |s| s.mean);
        assert_within(
            &format!(
                "valley {} on its most grazing face: mean signed error, mm",
                point.name
            ),
            grazing_mm,
            -80.0,
            0.0,
        );
    }
}

#[test]
fn the_cave_is_predicted_within_the_papers_band() {
    assert_in_the_papers_band(&study("scenarios/cave.toml"));
}
