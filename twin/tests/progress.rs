//! Progress as a log sees it: with stderr piped (not a terminal), `twin` writes a few plain
//! progress lines there (the count against the total, the pace, the time left) and stdout
//! holds the results alone, as it did before progress was shown.

mod common;

use common::{run_report, temp_files, twin};

/// The lines of `stderr` that report progress of `what`.
fn progress_lines<'a>(stderr: &'a str, what: &str) -> Vec<&'a str> {
    let prefix = format!("{what}: ");
    stderr
        .lines()
        .filter(|line| line.starts_with(&prefix))
        .collect()
}

#[test]
fn a_campaign_in_a_log_tells_its_progress_on_stderr_and_its_tally_alone_on_stdout() {
    let dir = temp_files(&[]);
    let out = dir.path().join("smoke").display().to_string();
    let outcome = twin([
        "campaign",
        "run",
        "campaigns/smoke.toml",
        "--out",
        &out,
        "--jobs",
        "2",
    ]);
    println!("stdout:\n{}stderr:\n{}", outcome.stdout, outcome.stderr);
    assert!(outcome.success, "{}", outcome.stderr);
    assert_eq!(
        outcome.stdout, "shard 0/1: 8 runs, 8 done, 0 skipped (done before), 0 failed\n",
        "the tally alone on stdout"
    );
    let lines = progress_lines(&outcome.stderr, "campaign smoke");
    println!("{} progress lines", lines.len());
    assert!(
        (1..=12).contains(&lines.len()),
        "{} progress lines for 8 runs",
        lines.len()
    );
    let last = lines.last().copied().unwrap_or_default();
    assert!(
        last.starts_with("campaign smoke: 8/8 runs in ") && last.contains(" runs/s"),
        "{last}"
    );
    for going in &lines[..lines.len() - 1] {
        assert!(
            going.contains(" left"),
            "a line before the end says the time left: {going}"
        );
    }
}

#[test]
fn a_run_in_a_log_counts_its_scans_against_the_plan_on_stderr() {
    // A sensing run (the valley's sweeps) and a driving run (the corridor's drive).
    for name in ["valley", "corridor"] {
        let dir = temp_files(&[]);
        let out = dir.path().join(name);
        let scenario = format!("scenarios/{name}.toml");
        let outcome = twin(["run", &scenario, "--out", &out.display().to_string()]);
        println!("stdout:\n{}stderr:\n{}", outcome.stdout, outcome.stderr);
        assert!(outcome.success, "{}", outcome.stderr);
        let what = format!("run {name}");
        assert!(
            progress_lines(&outcome.stdout, &what).is_empty(),
            "no progress on stdout"
        );
        assert!(
            outcome
                .stdout
                .lines()
                .last()
                .is_some_and(|line| line.starts_with("wrote ")),
            "stdout ends as before: {}",
            outcome.stdout
        );
        let scans = run_report(&out).header().scans;
        let lines = progress_lines(&outcome.stderr, &what);
        let end = format!("{what}: {scans}/{scans} scans in ");
        println!("{name}: {scans} scans; {} progress lines", lines.len());
        assert!(
            !lines.is_empty() && lines.len() <= 12,
            "{} progress lines",
            lines.len()
        );
        assert!(
            lines.last().is_some_and(|line| line.starts_with(&end)),
            "{lines:?} ends with {end:?}"
        );
    }
}
