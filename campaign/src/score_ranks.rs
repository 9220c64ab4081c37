//! Whether a truth-free map score ranks a campaign's maps as their true errors do: per
//! scenario (scores of different scenes do not compare), each method's maps over all the
//! scenario's runs and all methods' maps together, Spearman's rank correlation of each
//! score (`mapping.<method>.map_score.*`) with each true error.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use crawler_twin::evaluation::spearman;

/// The scores without truth, as figure suffixes.
const SCORES: [&str; 3] = [
    "map_score.plane_rms_mm",
    "map_score.mean_entropy_nats",
    "map_score.scan_offset_rms_mm",
];
/// The true errors they are ranked against.
const TRUTHS: [&str; 2] = ["map_rms_mm", "ate_rms_mm"];
/// The score and true error a merge's text prints the ranks of.
pub const HEADLINE_SCORE: &str = SCORES[2];
/// ... against this true error.
pub const HEADLINE_TRUTH: &str = TRUTHS[0];
/// The method name of the ranks over all methods' maps together.
pub const ALL_METHODS: &str = "all";

/// One score against one true error over a set of maps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScoreRank {
    /// The scenario file of the runs.
    pub scenario: String,
    /// The method whose maps these are, or `all`.
    pub method: String,
    /// The score (`map_score.plane_rms_mm`).
    pub score: String,
    /// The true error (`map_rms_mm`).
    pub truth: String,
    /// Maps that had both figures.
    pub maps: usize,
    /// Spearman's rank correlation; `None` for fewer than 3 maps or a constant side.
    pub spearman: Option<f64>,
}

/// The ranks of the runs' figures, `runs` holding each done run's scenario file and
/// figures, in the manifest's order.
pub fn score_ranks(runs: &[(String, BTreeMap<String, f64>)]) -> Vec<ScoreRank> {
    let mut by_scenario: BTreeMap<&str, Vec<&BTreeMap<String, f64>>> = BTreeMap::new();
    for (scenario, figures) in runs {
        by_scenario.entry(scenario).or_default().push(figures);
    }
    let mut ranks = Vec::new();
    for (scenario, figures) in by_scenario {
        let methods: BTreeSet<&str> = figures
            .iter()
            .flat_map(|f| f.keys())
            .filter_map(|name| method_of_score(name))
            .collect();
        for score in SCORES {
            for truth in TRUTHS {
                let pairs_of = |method: &str| -> Vec<(f64, f64)> {
                    figures
                        .iter()
                        .filter_map(|f| {
                            Some((
                                *f.get(&format!("mapping.{method}.{score}"))?,
                                *f.get(&format!("mapping.{method}.{truth}"))?,
                            ))
                        })
                        .collect()
                };
                let mut all = Vec::new();
                for &method in &methods {
                    let pairs = pairs_of(method);
                    ranks.push(rank(scenario, method, score, truth, &pairs));
                    all.extend(pairs);
                }
                if methods.len() > 1 {
                    ranks.push(rank(scenario, ALL_METHODS, score, truth, &all));
                }
            }
        }
    }
    ranks
}

/// The method of a `mapping.<method>.map_score.plane_rms_mm` figure.
fn method_of_score(name: &str) -> Option<&str> {
    let rest = name.strip_prefix("mapping.")?;
    let (method, key) = rest.split_once('.')?;
    (key == SCORES[0]).then_some(method)
}

fn rank(scenario: &str, method: &str, score: &str, truth: &str, pairs: &[(f64, f64)]) -> ScoreRank {
    let (scores, truths): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
    ScoreRank {
        scenario: scenario.to_owned(),
        method: method.to_owned(),
        score: score.to_owned(),
        truth: truth.to_owned(),
        maps: pairs.len(),
        spearman: spearman(&scores, &truths),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run of `scenario` whose two methods have these plane RMS and map errors.
    fn run(scenario: &str, good: (f64, f64), bad: (f64, f64)) -> (String, BTreeMap<String, f64>) {
        let mut figures = BTreeMap::new();
        for (method, (score, truth)) in [("good", good), ("bad", bad)] {
            figures.insert(format!("mapping.{method}.map_score.plane_rms_mm"), score);
            figures.insert(format!("mapping.{method}.map_rms_mm"), truth);
        }
        (scenario.to_owned(), figures)
    }

    fn rho(ranks: &[ScoreRank], scenario: &str, method: &str) -> Option<f64> {
        ranks
            .iter()
            .find(|r| {
                r.scenario == scenario
                    && r.method == method
                    && r.score == SCORES[0]
                    && r.truth == TRUTHS[0]
            })
            .and_then(|r| r.spearman)
    }

    #[test]
    fn maps_are_ranked_per_scene_per_method_and_together() {
        let runs = vec![
            run("a", (1.0, 10.0), (5.0, 40.0)),
            run("a", (2.0, 20.0), (4.0, 50.0)),
            run("a", (3.0, 30.0), (6.0, 45.0)),
            // Another scene's scores are on another scale: never pooled with a's.
            run("b", (100.0, 1.0), (300.0, 3.0)),
            run("b", (200.0, 2.0), (100.0, 2.5)),
            run("b", (300.0, 3.0), (200.0, 2.0)),
        ];
        let ranks = score_ranks(&runs);
        assert_eq!(rho(&ranks, "a", "good"), Some(1.0));
        // bad: scores 5 4 6 against errors 40 50 45.
        assert_eq!(rho(&ranks, "a", "bad"), Some(-0.5));
        let together = rho(&ranks, "a", ALL_METHODS).expect("six maps");
        assert!(together > 0.8, "rho {together}");
        assert_eq!(rho(&ranks, "b", "good"), Some(1.0));
        // The entropy is missing: its ranks are there, over no maps, undefined.
        let entropy = ranks
            .iter()
            .find(|r| r.score == SCORES[1] && r.method == "good")
            .expect("listed");
        assert_eq!((entropy.maps, entropy.spearman), (0, None));
    }
}
