//! A Python with the ROS 2 bag readers for the tests: `TWIN_TEST_PYTHON` if set, else a
//! virtual environment under `target/` made once from `twin/tests/ros2/requirements.txt`
//! (python3's venv and pip from PyPI; made again when the requirements change).

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use super::root;

/// The Python to run the bag checks with; panics saying what is missing.
pub fn ros2_python() -> PathBuf {
    static PYTHON: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    PYTHON
        .get_or_init(prepare)
        .clone()
        .unwrap_or_else(|err| panic!("{err}"))
}

fn prepare() -> Result<PathBuf, String> {
    if let Some(python) = std::env::var_os("TWIN_TEST_PYTHON") {
        return Ok(PathBuf::from(python));
    }
    let requirements_path = root().join("twin/tests/ros2/requirements.txt");
    let requirements = std::fs::read_to_string(&requirements_path)
        .map_err(|err| format!("{}: {err}", requirements_path.display()))?;
    let venv = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("ros2-python");
    let python = venv.join("bin/python");
    let stamp = venv.join("installed-requirements.txt");
    if std::fs::read_to_string(&stamp).is_ok_and(|installed| installed == requirements) {
        return Ok(python);
    }
    let run = |command: &mut Command, what: &str| -> Result<(), String> {
        let output = command
            .output()
            .map_err(|err| format!("{what}: {err} (the ROS 2 bag test needs python3 with venv; or set TWIN_TEST_PYTHON to a Python with {})", requirements_path.display()))?;
        if output.status.success() {
            Ok(())
        } else {
            Err(format!(
                "{what} failed (the ROS 2 bag test installs its readers from PyPI; or set \
                 TWIN_TEST_PYTHON to a Python with {}):\n{}{}",
                requirements_path.display(),
                String::from_utf8_lossy(&output.stdout),
                String::from_utf8_lossy(&output.stderr)
            ))
        }
    };
    let _ = std::fs::remove_dir_all(&venv);
    run(
        Command::new("python3").args(["-m", "venv"]).arg(&venv),
        "python3 -m venv",
    )?;
    run(
        Command::new(&python)
            .args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--disable-pip-version-check",
                "-r",
            ])
            .arg(&requirements_path),
        "pip install -r twin/tests/ros2/requirements.txt",
    )?;
    std::fs::write(&stamp, requirements).map_err(|err| format!("{}: {err}", stamp.display()))?;
    Ok(python)
}
