//! The malformed-file corpus: every kind of file a user hands the twin, truncated,
//! garbled, bit-flipped or claiming more than it holds (`twin/tests/data/malformed/`, and a
//! real run's report and scan log damaged here), each met through the command that reads
//! it with a clear error naming the file, where in it, and the field: never a panic, an
//! abort, or an allocation for what the file only claims.

mod common;

use std::path::{Path, PathBuf};

use common::{Outcome, root, run_ok, temp_files, twin};

/// A file of the corpus.
fn corpus(name: &str) -> PathBuf {
    root().join("twin/tests/data/malformed").join(name)
}

/// Asserts that `outcome` (of reading `what`) is a clean refusal naming every one of
/// `parts`, and prints it.
fn assert_refused(outcome: &Outcome, what: &str, parts: &[&str]) {
    let message = &outcome.stderr;
    assert!(!outcome.success, "{what} was taken: {}", outcome.stdout);
    assert!(!message.contains("panicked"), "{what}: {message}");
    assert!(
        outcome.code == Some(1) || outcome.code == Some(3),
        "{what}: exit {:?}, {message}",
        outcome.code
    );
    for part in parts {
        assert!(
            message.contains(part),
            "{what}: expected '{part}' in: {message}"
        );
    }
    println!("{what}: {}", message.lines().next().unwrap_or_default());
}

/// `twin check` on a scenario whose scene holds `element` (TOML of one scene element) in
/// a temporary folder.
fn check_scene(element: &str) -> Outcome {
    let urdf = root().join("urdf/crawler.urdf");
    let scenario = format!(
        "name = \"t\"\n[robot]\nurdf = {:?}\n{element}",
        urdf.display().to_string()
    );
    let dir = temp_files(&[("scenario.toml", &scenario)]);
    twin([
        "check".as_ref(),
        dir.path().join("scenario.toml").as_os_str(),
    ])
}

#[test]
fn mesh_and_height_map_files_are_refused_naming_the_file_and_the_field() {
    let meshes = [
        (
            "ply-4e9-vertices.ply",
            "element 'vertex' declares 4000000000 elements: the file has 1 lines left",
        ),
        (
            "ply-bit-flipped-count.ply",
            "element 'vertex' declares 7 elements: the file has 4 lines left",
        ),
        (
            "ply-truncated.ply",
            "element 'vertex' declares 3 elements: the file has 2 lines left",
        ),
        ("obj-garbled.obj", "not a valid OBJ file"),
        (
            "obj-face-out-of-range.obj",
            "face vertex index out of bounds",
        ),
        (
            "stl-truncated.stl",
            "the binary STL's header counts 1000 triangles (50084 bytes), the file has 134 bytes",
        ),
    ];
    for (file, what) in meshes {
        let path = corpus(file);
        let outcome = check_scene(&format!(
            "[[scene.mesh]]\nname = \"m\"\nfile = {:?}\n",
            path.display().to_string()
        ));
        assert_refused(
            &outcome,
            file,
            &["field scene.mesh[0] ('m').file", file, what],
        );
    }
    let height_maps = [
        ("png-truncated.png", "not a valid PNG file"),
        (
            "png-oversized.png",
            "100000 x 100000 pixels: a height map needs 2 x 2 to 4194304 samples",
        ),
    ];
    for (file, what) in height_maps {
        let path = corpus(file);
        let outcome = check_scene(&format!(
            "[[scene.heightmap]]\nname = \"h\"\npng = {:?}\nsize_x_m = 1.0\nsize_y_m = 1.0\n\
             center_m = [1.0, 0.0, 0.0]\nheight_scale_m = 0.1\n",
            path.display().to_string()
        ));
        assert_refused(
            &outcome,
            file,
            &["field scene.heightmap[0] ('h').png", file, what],
        );
    }
}

#[test]
fn devices_and_calibration_files_are_refused_naming_the_line_and_the_field() {
    let dir = temp_files(&[]);
    // `twin run scenarios/valley.toml`, the file given after `flags`.
    let hardware: &[&str] = &["--backend", "hw", "--hw"];
    let calibration: &[&str] = &["--calibration"];
    let cases = [
        (
            hardware,
            "devices-unknown-key.toml",
            "line 4",
            "unknown field `baudrate`",
        ),
        (
            hardware,
            "devices-bad-type.toml",
            "line 6",
            "counts_per_m = \"many\"",
        ),
        (
            hardware,
            "devices-truncated.toml",
            "line 3",
            "invalid basic string",
        ),
        (
            calibration,
            "calibration-short-array.toml",
            "line 1",
            "invalid length 2, expected an array of length 3",
        ),
        (
            calibration,
            "calibration-bad-type.toml",
            "line 2",
            "shoulder_height_m = \"tall\"",
        ),
    ];
    for (flags, file, line, what) in cases {
        let mut args: Vec<&std::ffi::OsStr> =
            vec!["run".as_ref(), "scenarios/valley.toml".as_ref()];
        args.extend(flags.iter().map(std::ffi::OsStr::new));
        let path = corpus(file);
        args.extend([path.as_os_str(), "--out".as_ref(), dir.path().as_os_str()]);
        let outcome = twin(args);
        assert_refused(&outcome, file, &[file, line, what]);
    }
}

#[test]
fn a_campaign_file_is_refused_or_its_bad_cell_named() {
    let dir = temp_files(&[]);
    let campaign = |file: &str| {
        twin([
            "campaign".as_ref(),
            "run".as_ref(),
            corpus(file).as_os_str(),
            "--out".as_ref(),
            dir.path().join(file).as_os_str(),
        ])
    };
    let truncated = campaign("campaign-truncated.toml");
    assert_eq!(truncated.code, Some(1), "{}", truncated.stderr);
    assert_refused(
        &truncated,
        "campaign-truncated.toml",
        &["campaign-truncated.toml", "line 10", "unclosed array"],
    );
    // A value its field does not take fails that cell's runs, each naming the setting;
    // the other cells run.
    let bad_value = campaign("campaign-bad-value.toml");
    assert_eq!(bad_value.code, Some(3), "{}", bad_value.stderr);
    assert_refused(
        &bad_value,
        "campaign-bad-value.toml",
        &[
            "profile.name: set to \"perfect\"",
            "unknown variant `perfect`",
        ],
    );
    assert!(bad_value.stdout.contains("2 done"), "{}", bad_value.stdout);
}

/// A copy of the run folder `run` in `into`, with `file` in it replaced by what `damage`
/// makes of it.
fn damaged(run: &Path, into: &Path, file: &str, damage: impl Fn(Vec<u8>) -> Vec<u8>) {
    std::fs::create_dir_all(into).expect("folder");
    for name in ["report.json", "scans.jsonl"] {
        let bytes = std::fs::read(run.join(name)).expect("the run's file");
        let bytes = if name == file { damage(bytes) } else { bytes };
        std::fs::write(into.join(name), bytes).expect("written");
    }
}

#[test]
fn a_damaged_run_folder_is_refused_by_replay_naming_the_file_and_the_line() {
    let dir = temp_files(&[]);
    let run = dir.path().join("run");
    run_ok("scenarios/valley.toml", &run, &[]);
    // Cut within a line, 10 bytes into the one half the file is in (a cut at a line's end
    // is a case of its own).
    let cut_in_half = |bytes: Vec<u8>| {
        let line_start = bytes[..bytes.len() / 2]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |newline| newline + 1);
        bytes[..line_start + 10].to_vec()
    };
    // The first three scans' lines only: a log that parses, short of the run.
    let three_lines = |bytes: Vec<u8>| {
        let text = String::from_utf8(bytes).expect("utf-8");
        text.split_inclusive('\n')
            .take(3)
            .collect::<String>()
            .into_bytes()
    };
    // Scan 3 (line 4) one reading short of its steps.
    let short_scan = |bytes: Vec<u8>| {
        let text = String::from_utf8(bytes).expect("utf-8");
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let mut line: serde_json::Value = serde_json::from_str(&lines[3]).expect("json");
        let ranges = line["ranges_mm"].as_array_mut().expect("ranges_mm");
        ranges.pop();
        lines[3] = line.to_string();
        (lines.join("\n") + "\n").into_bytes()
    };
    // A bit flipped in the first line's stamp: a digit becomes a letter.
    let flipped_bit = |mut bytes: Vec<u8>| {
        let key = b"\"first_beam_ns\":";
        let at = bytes
            .windows(key.len())
            .position(|w| w == key)
            .expect("a stamp")
            + key.len();
        bytes[at] ^= 0x40;
        bytes
    };
    type Damage<'a> = &'a dyn Fn(Vec<u8>) -> Vec<u8>;
    let cases: [(&str, &str, Damage<'_>, &[&str]); 5] = [
        (
            "truncated report",
            "report.json",
            &cut_in_half,
            &[
                "report.json",
                "not a run report's header",
                "EOF while parsing",
            ],
        ),
        (
            "truncated scan log",
            "scans.jsonl",
            &cut_in_half,
            &["scans.jsonl:", "not a scan record", "EOF while parsing"],
        ),
        (
            "a scan log cut at a line's end",
            "scans.jsonl",
            &three_lines,
            &["scans.jsonl", "holds 3 scans", "report.json counts 51"],
        ),
        (
            "a scan short of readings",
            "scans.jsonl",
            &short_scan,
            &["scans.jsonl:4", "ranges_mm holds 681 readings for steps"],
        ),
        (
            "a bit flipped in a stamp",
            "scans.jsonl",
            &flipped_bit,
            &["scans.jsonl:1", "not a scan record"],
        ),
    ];
    for (index, (what, file, damage, parts)) in cases.into_iter().enumerate() {
        let copy = dir.path().join(format!("damaged_{index}"));
        damaged(&run, &copy, file, damage);
        let outcome = twin(["replay".as_ref(), copy.as_os_str()]);
        assert_refused(&outcome, what, parts);
    }
}
