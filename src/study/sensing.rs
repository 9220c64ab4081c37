//! The seed study of a sensing experiment: each reference point's error summarised beside
//! the paper's, for every way of reading it (planes, the nearest cloud point, the nearest
//! point on each face), with the incidence it is seen at and which reading the paper's
//! matches.

use std::fmt::Write;

use super::Spread;
use super::{calibrated, calibrated_title, seed_range, seeds_from, seeds_task};
use crate::error::{Error, Result};
use crate::experiment::Experiment;
use crate::formats::report::{Reading, ReferenceResult};
use crate::progress::Progress;

/// One way of reading a point, over the seeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReadingStudy {
    /// The reading.
    pub reading: Reading,
    /// Signed distance error, mm (negative: measured short).
    pub signed_error_mm: Option<Spread>,
    /// Error ratio, %.
    pub ratio_pct: Option<Spread>,
    /// Seeds in which this reading was nearest the paper's measured distance.
    pub paper_matches: usize,
}

/// One reference point over the seeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PointStudy {
    /// The paper's letter.
    pub name: String,
    /// The paper's error ratio, %.
    pub paper_ratio_pct: Option<f64>,
    /// The paper's signed error (measured - actual), mm.
    pub paper_signed_error_mm: Option<f64>,
    /// The most grazing of its faces' incidence angles, deg.
    pub incidence_deg: f64,
    /// The face seen at that incidence.
    pub grazing_face: Option<String>,
    /// The reading on the most grazing face with a reading, seed by seed (the report's
    /// `grazing_face_reading`).
    pub grazing: Option<ReadingStudy>,
    /// Error ratio by the plane fit, %.
    pub planes_ratio_pct: Option<Spread>,
    /// Error ratio of the point read off the cloud, %.
    pub cloud_ratio_pct: Option<Spread>,
    /// Signed distance error by the plane fit, mm (negative: measured short).
    pub planes_signed_error_mm: Option<Spread>,
    /// Every reading: planes, the cloud point, each face's, in that order.
    pub readings: Vec<ReadingStudy>,
    /// Seeds in which it was measured.
    pub measured_in: usize,
}

/// The study of one experiment.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SeedStudy {
    /// The scenario's name.
    pub scenario: String,
    /// Its error profile.
    pub profile: String,
    /// The first seed run.
    pub first_seed: u64,
    /// Seeds run: `first_seed..first_seed + seeds`.
    pub seeds: u64,
    /// The sensing scenario each seed's robot was calibrated on first, if any.
    pub calibrated_on: Option<String>,
    /// Each point, in the scenario's order.
    pub points: Vec<PointStudy>,
    /// Each run's largest error ratio by the plane fit, %.
    pub max_ratio_pct: Option<Spread>,
    /// Each run's mean error ratio by the plane fit, %.
    pub mean_ratio_pct: Option<Spread>,
    /// Each run's largest error ratio read off the cloud, %.
    pub cloud_max_ratio_pct: Option<Spread>,
    /// Each run's mean error ratio read off the cloud, %.
    pub cloud_mean_ratio_pct: Option<Spread>,
    /// Each run's largest error ratio read on each point's most grazing face, %.
    pub grazing_max_ratio_pct: Option<Spread>,
    /// Each run's mean error ratio read on each point's most grazing face, %.
    pub grazing_mean_ratio_pct: Option<Spread>,
    /// The paper's largest error ratio, %.
    pub paper_max_ratio_pct: Option<f64>,
    /// The paper's mean error ratio, %.
    pub paper_mean_ratio_pct: Option<f64>,
    /// For each seed, the point that came out worst by the plane fit.
    pub worst_point_by_seed: Vec<String>,
}

/// One reading's values over the seeds, as they come.
#[derive(Debug, Clone, Default)]
struct Collected {
    signed_mm: Vec<f64>,
    ratio_pct: Vec<f64>,
    matches: usize,
}

/// One point's readings over the seeds, in the order first seen.
#[derive(Debug, Clone, Default)]
struct PointValues {
    readings: Vec<(Reading, Collected)>,
    grazing: Collected,
    incidence_deg: f64,
    grazing_face: Option<String>,
    measured_in: usize,
}

impl PointValues {
    fn add(&mut self, row: &ReferenceResult) {
        self.measured_in += 1;
        let grazing = row
            .faces
            .iter()
            .zip(&row.incidence_deg)
            .max_by(|a, b| a.1.total_cmp(b.1));
        if let Some((face, incidence)) = grazing {
            self.incidence_deg = *incidence;
            self.grazing_face = Some(face.clone());
        }
        if let Some(reading) = row.grazing_face_reading() {
            let d = &reading.point.distances;
            self.grazing.signed_mm.push(d.signed_error_mm);
            self.grazing.ratio_pct.extend(d.error_ratio_pct);
            let face = Reading::OnFace(reading.face.clone());
            if row.paper_match.as_ref() == Some(&face) {
                self.grazing.matches += 1;
            }
        }
        for reading in row.readings() {
            let Some(distances) = row.distances_of(&reading) else {
                continue;
            };
            let index = match self.readings.iter().position(|(r, _)| *r == reading) {
                Some(index) => index,
                None => {
                    self.readings.push((reading.clone(), Collected::default()));
                    self.readings.len() - 1
                }
            };
            let collected = &mut self.readings[index].1;
            collected.signed_mm.push(distances.signed_error_mm);
            collected.ratio_pct.extend(distances.error_ratio_pct);
            if row.paper_match.as_ref() == Some(&reading) {
                collected.matches += 1;
            }
        }
    }

    fn of(&self, reading: &Reading) -> Option<&Collected> {
        self.readings
            .iter()
            .find(|(r, _)| r == reading)
            .map(|(_, c)| c)
    }
}

/// Runs `experiment` on the twin with `seeds` seeds from its own (`0..seeds` for seed 0) and summarises its reference points.
/// With `calibrate_on`, each seed's robot is calibrated on that sensing experiment first;
/// `progress` is told of each seed as it is done.
pub fn seed_study(
    experiment: &Experiment,
    seeds: u64,
    calibrate_on: Option<&Experiment>,
    progress: &dyn Progress,
) -> Result<SeedStudy> {
    if seeds == 0 {
        return Err(Error::setting("--seeds", "at least one seed"));
    }
    let scenario = experiment.scenario();
    let names: Vec<String> = scenario.reference.iter().map(|r| r.name.clone()).collect();
    let mut per_point: Vec<PointValues> = vec![PointValues::default(); names.len()];
    let (mut maxes, mut means, mut cloud_maxes, mut cloud_means) = (vec![], vec![], vec![], vec![]);
    let (mut grazing_maxes, mut grazing_means) = (vec![], vec![]);
    let mut worst = Vec::new();
    let mut paper = (None, None);
    let first_seed = experiment.seed();
    let seed_range = seed_range(first_seed, seeds)?;
    let mut task = seeds_task(progress, experiment, seeds);
    for seed in seed_range {
        let outcome = calibrated::seeded(experiment, seed, calibrate_on)?.run_twin()?;
        let report = outcome
            .report
            .as_sensing()
            .ok_or_else(|| Error::setting("scenario", "a seed study needs a sensing scenario"))?;
        let s = &report.summary;
        maxes.extend(s.max_error_ratio_pct);
        means.extend(s.mean_error_ratio_pct);
        cloud_maxes.extend(s.cloud_point_max_error_ratio_pct);
        cloud_means.extend(s.cloud_point_mean_error_ratio_pct);
        grazing_maxes.extend(s.grazing_face_max_error_ratio_pct);
        grazing_means.extend(s.grazing_face_mean_error_ratio_pct);
        paper = (s.paper_max_error_ratio_pct, s.paper_mean_error_ratio_pct);
        let mut worst_here = (String::new(), f64::NEG_INFINITY);
        for row in &report.reference_points {
            let Some(index) = names.iter().position(|n| *n == row.row.name) else {
                continue;
            };
            per_point[index].add(row);
            if let Some(ratio) = row.row.distances.error_ratio_pct
                && ratio > worst_here.1
            {
                worst_here = (row.row.name.clone(), ratio);
            }
        }
        worst.push(worst_here.0);
        task.advance();
    }
    drop(task);
    let points = names
        .iter()
        .zip(&per_point)
        .zip(&scenario.reference)
        .map(|((name, values), spec)| {
            let spread_of = |reading: &Reading, ratio: bool| {
                values
                    .of(reading)
                    .and_then(|c| Spread::of(if ratio { &c.ratio_pct } else { &c.signed_mm }))
            };
            PointStudy {
                name: name.clone(),
                paper_ratio_pct: spec.paper.map(|p| p.error_ratio_pct),
                paper_signed_error_mm: spec.paper.map(|p| p.measured_mm - p.actual_mm),
                incidence_deg: values.incidence_deg,
                grazing_face: values.grazing_face.clone(),
                grazing: (!values.grazing.signed_mm.is_empty()).then(|| ReadingStudy {
                    reading: Reading::OnFace("the most grazing face read".into()),
                    signed_error_mm: Spread::of(&values.grazing.signed_mm),
                    ratio_pct: Spread::of(&values.grazing.ratio_pct),
                    paper_matches: values.grazing.matches,
                }),
                planes_ratio_pct: spread_of(&Reading::Planes, true),
                cloud_ratio_pct: spread_of(&Reading::CloudPoint, true),
                planes_signed_error_mm: spread_of(&Reading::Planes, false),
                readings: values
                    .readings
                    .iter()
                    .map(|(reading, c)| ReadingStudy {
                        reading: reading.clone(),
                        signed_error_mm: Spread::of(&c.signed_mm),
                        ratio_pct: Spread::of(&c.ratio_pct),
                        paper_matches: c.matches,
                    })
                    .collect(),
                measured_in: values.measured_in,
            }
        })
        .collect();
    Ok(SeedStudy {
        scenario: scenario.name.clone(),
        profile: scenario.profile.name.to_string(),
        first_seed,
        seeds,
        calibrated_on: calibrate_on.map(|c| c.scenario_file().to_owned()),
        points,
        max_ratio_pct: Spread::of(&maxes),
        mean_ratio_pct: Spread::of(&means),
        cloud_max_ratio_pct: Spread::of(&cloud_maxes),
        cloud_mean_ratio_pct: Spread::of(&cloud_means),
        grazing_max_ratio_pct: Spread::of(&grazing_maxes),
        grazing_mean_ratio_pct: Spread::of(&grazing_means),
        paper_max_ratio_pct: paper.0,
        paper_mean_ratio_pct: paper.1,
        worst_point_by_seed: worst,
    })
}

fn spread(value: Option<Spread>) -> String {
    value.map_or_else(|| "        -        ".to_owned(), |s| s.cell(2))
}

fn signed(value: Option<Spread>) -> String {
    value.map_or_else(
        || "-".to_owned(),
        |s| format!("{:6.1} ({:5.1}..{:5.1})", s.mean, s.p5, s.p95),
    )
}

impl PointStudy {
    /// This point's study of `reading`.
    pub fn reading(&self, reading: &Reading) -> Option<&ReadingStudy> {
        self.readings.iter().find(|r| r.reading == *reading)
    }
}

impl SeedStudy {
    /// The study as tables: each point's ratio mean (5..95 %) beside the paper's, then each
    /// reading's signed error beside the paper's and how often the paper's matched it.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} over {} seeds{}, profile {}{}: error ratio %, mean (5..95 %)\n\
             point  incidence deg  planes                 cloud                  grazing face           paper\n",
            self.scenario,
            self.seeds,
            seeds_from(self.first_seed),
            self.profile,
            calibrated_title(self.calibrated_on.as_deref())
        );
        for p in &self.points {
            if p.measured_in == 0 {
                let _ = writeln!(out, "{:<6} not measured in any seed", p.name);
                continue;
            }
            let _ = writeln!(
                out,
                "{:<6} {:13.0}  {}  {}  {}  {}",
                p.name,
                p.incidence_deg,
                spread(p.planes_ratio_pct),
                spread(p.cloud_ratio_pct),
                spread(p.grazing.as_ref().and_then(|r| r.ratio_pct)),
                p.paper_ratio_pct
                    .map_or("-".to_owned(), |r| format!("{r:.1}"))
            );
        }
        let paper = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.2}"));
        let _ = writeln!(
            out,
            "max ratio:  planes {}  cloud {}  grazing face {}  paper {}",
            spread(self.max_ratio_pct),
            spread(self.cloud_max_ratio_pct),
            spread(self.grazing_max_ratio_pct),
            paper(self.paper_max_ratio_pct)
        );
        let _ = writeln!(
            out,
            "mean ratio: planes {}  cloud {}  grazing face {}  paper {}",
            spread(self.mean_ratio_pct),
            spread(self.cloud_mean_ratio_pct),
            spread(self.grazing_mean_ratio_pct),
            paper(self.paper_mean_ratio_pct)
        );
        let _ = writeln!(
            out,
            "signed error mm, mean (5..95 %), by reading; [n] seeds in which the paper's \
             measured distance was nearest that reading"
        );
        for p in &self.points {
            let paper = p
                .paper_signed_error_mm
                .map_or("-".to_owned(), |e| format!("{e:.1}"));
            let _ = writeln!(out, "{:<6} paper {paper}", p.name);
            for r in &p.readings {
                let _ = writeln!(
                    out,
                    "         {:<28} {:<24} [{}]",
                    r.reading.to_string(),
                    signed(r.signed_error_mm),
                    r.paper_matches,
                );
            }
            if let Some(r) = &p.grazing {
                let _ = writeln!(
                    out,
                    "         {:<28} {:<24} [{}]",
                    "on the most grazing face",
                    signed(r.signed_error_mm),
                    r.paper_matches,
                );
            }
        }
        let mut counts: Vec<(String, usize)> = Vec::new();
        for name in &self.worst_point_by_seed {
            match counts.iter_mut().find(|(n, _)| n == name) {
                Some((_, count)) => *count += 1,
                None => counts.push((name.clone(), 1)),
            }
        }
        counts.sort_by_key(|c| std::cmp::Reverse(c.1));
        let worst: Vec<String> = counts.iter().map(|(n, c)| format!("{n} {c}x")).collect();
        let _ = writeln!(out, "worst point per seed (planes): {}", worst.join(", "));
        out
    }
}
