//! The plots as files: both written for every figure, the SVG naming each cell and the
//! unit, the paper's line exactly where a value has one, and bad values still drawn.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::write_plots;
use crate::plots::label::tests::cell;
use crate::summary::{CampaignSummary, CellSummary, FigureSummary};

/// The colour plotters writes the paper's line in.
const PAPER_STROKE: &str = "stroke=\"#228833\"";

/// A folder of its own under the system's temporary folder, removed when dropped (kept
/// with `KEEP_PLOTS` set, to look at the plots).
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("crawler-plots-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        Self(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::env::var_os("KEEP_PLOTS").is_some() {
            return;
        }
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn figure(values: &[f64], paper: Option<f64>) -> FigureSummary {
    FigureSummary::of(&mut values.to_vec(), paper)
}

fn with_figures(mut cell: CellSummary, figures: &[(&str, FigureSummary)]) -> CellSummary {
    cell.figures = figures
        .iter()
        .map(|(name, f)| ((*name).to_owned(), *f))
        .collect::<BTreeMap<_, _>>();
    cell.done = figures.first().map_or(0, |(_, f)| f.count);
    cell
}

/// Two scenes by two profiles; the valley's error ratio has the paper's value.
fn summary() -> CampaignSummary {
    let profile = |name: &str| [("profile.name", toml::Value::String(name.to_owned()))];
    let ratio = "summary.max_error_ratio_pct";
    let cells = vec![
        with_figures(
            cell("/c/../scenarios/valley.toml", &profile("ideal")),
            &[
                (ratio, figure(&[1.0, 1.4, 2.2], Some(7.6))),
                ("scans", figure(&[18.0, 18.0, 18.0], None)),
            ],
        ),
        with_figures(
            cell("/c/../scenarios/valley.toml", &profile("real")),
            &[
                (ratio, figure(&[2.5, 3.0, 4.1], Some(7.6))),
                ("scans", figure(&[18.0, 18.0, 18.0], None)),
            ],
        ),
        with_figures(
            cell("/c/../scenarios/cave.toml", &profile("ideal")),
            &[("sim_time_s", figure(&[36.1], None))],
        ),
    ];
    CampaignSummary {
        campaign: "smoke".to_owned(),
        seed: 1,
        runs: 7,
        done: 7,
        failed: 0,
        missing: Vec::new(),
        cells,
        score_ranks: Vec::new(),
    }
}

/// The text of each `<text>` element of `svg`, trimmed.
fn texts(svg: &str) -> Vec<&str> {
    svg.split("<text")
        .skip(1)
        .filter_map(|element| {
            let (_, rest) = element.split_once('>')?;
            Some(rest.split_once("</text>")?.0.trim())
        })
        .collect()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()))
}

/// The PNG's size and how many of its pixels are not white in rows `rows`.
fn png_ink(path: &Path, rows: std::ops::Range<u32>) -> ((u32, u32), usize) {
    let file = std::fs::File::open(path).expect("the png");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a png");
    let mut rgb = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut rgb).expect("a frame");
    let row = info.line_size;
    let ink = rgb
        .chunks(row)
        .skip(rows.start as usize)
        .take(rows.len())
        .flat_map(|line| line.chunks(3))
        .filter(|px| px.iter().any(|&c| c < 200))
        .count();
    ((info.width, info.height), ink)
}

#[test]
fn every_figure_is_written_as_svg_and_png() {
    let scratch = Scratch::new("both");
    write_plots(&summary(), &scratch.0).expect("plots");
    for name in ["summary.max_error_ratio_pct", "scans", "sim_time_s"] {
        let svg = read(&scratch.0.join(format!("{name}.svg")));
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}: {svg}"
        );
        let ((width, height), ink) = png_ink(&scratch.0.join(format!("{name}.png")), 0..u32::MAX);
        println!(
            "{name}: svg {} bytes, png {width} x {height} px, {ink} px not white",
            svg.len()
        );
        assert!(width >= 640 && height >= 300, "{name}: {width} x {height}");
        assert!(ink > 1000, "{name}: {ink} px drawn");
    }
}

#[test]
fn the_svg_names_each_cells_scenario_and_settings_and_the_unit() {
    let scratch = Scratch::new("names");
    write_plots(&summary(), &scratch.0).expect("plots");
    let svg = read(&scratch.0.join("summary.max_error_ratio_pct.svg"));
    for text in [
        "valley",
        "profile.name=ideal",
        "profile.name=real",
        "noise=default",
        "n=3",
        "max error ratio (%)",
    ] {
        let count = svg.matches(text).count();
        println!("{text:?}: {count} times");
        assert!(count > 0, "{text:?} not in {svg}");
    }
    assert!(!svg.contains("cave"), "the cave has no error ratio: {svg}");
    let time = read(&scratch.0.join("sim_time_s.svg"));
    assert!(
        time.contains("cave") && time.contains("sim time (s)"),
        "{time}"
    );
    assert!(read(&scratch.0.join("scans.svg")).contains("scans (count)"));
}

#[test]
fn the_papers_line_is_drawn_exactly_where_a_paper_value_exists() {
    let scratch = Scratch::new("paper");
    write_plots(&summary(), &scratch.0).expect("plots");
    for (name, paper) in [
        ("summary.max_error_ratio_pct", true),
        ("scans", false),
        ("sim_time_s", false),
    ] {
        let svg = read(&scratch.0.join(format!("{name}.svg")));
        let legend = texts(&svg).iter().filter(|t| **t == "paper").count();
        let dashes = svg.matches(PAPER_STROKE).count();
        println!("{name}: {dashes} dashes of the paper's colour, {legend} legend entries");
        assert_eq!(legend, usize::from(paper), "{name}");
        assert_eq!(dashes > 0, paper, "{name}: {dashes} dashes");
    }
}

#[test]
fn bad_values_still_give_a_plot() {
    let scratch = Scratch::new("bad");
    let mut summary = summary();
    let bad = [
        ("nan", figure(&[f64::NAN, 1.0], None)),
        ("all_nan", figure(&[f64::NAN], Some(f64::NAN))),
        (
            "inf",
            figure(&[f64::INFINITY, f64::NEG_INFINITY, 3.0], Some(2.0)),
        ),
        ("one", figure(&[4.2], None)),
        ("flat", figure(&[0.0, 0.0, 0.0], None)),
        ("huge", figure(&[-f64::MAX, f64::MAX], None)),
        ("tiny", figure(&[1e-300, 3e-300], None)),
        ("offset", figure(&[1e15, 1e15 + 0.125], None)),
    ];
    summary.cells[0].figures = bad.iter().map(|(n, f)| ((*n).to_owned(), *f)).collect();
    write_plots(&summary, &scratch.0).expect("plots of bad values");
    for (name, _) in bad {
        let svg = read(&scratch.0.join(format!("{name}.svg")));
        let note = svg.contains("no finite value") || svg.contains("more than a float holds");
        println!("{name}: {} bytes, note {note}", svg.len());
        assert!(scratch.0.join(format!("{name}.png")).is_file(), "{name}");
        assert_eq!(note, matches!(name, "all_nan" | "huge"), "{name}: {svg}");
        assert_eq!(texts(&svg).contains(&"paper"), name == "inf", "{name}");
    }
}

#[test]
fn many_cells_with_long_settings_are_labelled_upright_each_in_full() {
    let scratch = Scratch::new("upright");
    let mut summary = summary();
    summary.cells = (0..12)
        .map(|i| {
            let settings = [
                (
                    "sensors.lrf.noise_scale",
                    toml::Value::Float(0.25 * f64::from(i)),
                ),
                (
                    "mapping.icp.max_iterations",
                    toml::Value::Integer(10 + i64::from(i)),
                ),
            ];
            with_figures(
                cell("../scenarios/map_score.toml", &settings),
                &[("scans", figure(&[18.0, 20.0], None))],
            )
        })
        .collect();
    write_plots(&summary, &scratch.0).expect("plots");
    let svg = read(&scratch.0.join("scans.svg"));
    let texts = texts(&svg);
    let turned = svg.matches("rotate(270").count();
    println!("{turned} texts turned upright of {}", texts.len());
    assert!(turned >= 12 * 4, "{turned} upright");
    for i in 0..12 {
        let noise = format!(
            "sensors.lrf.noise_scale={}",
            toml::Value::Float(0.25 * f64::from(i))
        );
        assert!(texts.contains(&noise.as_str()), "{noise} not in {texts:?}");
    }
}

#[test]
fn a_campaign_of_more_cells_than_a_plot_draws_is_refused_by_name() {
    let scratch = Scratch::new("many");
    let mut summary = summary();
    let one = summary.cells[0].clone();
    summary.cells = vec![one; 501];
    let err = write_plots(&summary, &scratch.0).expect_err("too many columns");
    println!("{err}");
    assert!(err.to_string().contains("501 cells"), "{err}");
    assert!(!scratch.0.exists(), "nothing written");
}
