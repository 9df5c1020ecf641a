//! `cargo xtask python`: the Python package built into a wheel by maturin, installed into a
//! virtual environment of its own, and tested there as a user would use it (pytest over the
//! installed wheel, the package's doctests, its type stubs checked against the built module
//! by `mypy.stubtest`, the package type-checked with `mypy --strict`).
//!
//! Why the dev profile: `cargo test --workspace` has just built every dependency (HiGHS
//! included) with the settings the dev profile shares with the test profile, so the wheel costs
//! the core, PyO3 and the module only. A user's wheel is built with `--release` (the package's
//! README says how).

use std::path::Path;

use crate::{has_program, run, Result};

/// The package's crate.
const MANIFEST: &str = "crates/pickmilp-py/Cargo.toml";
/// The pinned build and test tools (maturin, pytest, mypy, matplotlib for the example).
const REQUIREMENTS: &str = "crates/pickmilp-py/requirements-dev.txt";
/// The virtual environment the tools and the wheel are installed into.
const VENV: &str = "target/python/venv";
/// Where the wheel is written.
const WHEELS: &str = "target/python/wheels";
/// The package's tests.
const TESTS: &str = "crates/pickmilp-py/tests";

/// Builds the wheel, installs it and runs the package's tests.
pub fn test() -> Result {
    let python = setup()?;
    let bin = |tool: &str| format!("{VENV}/bin/{tool}");
    if Path::new(WHEELS).exists() {
        std::fs::remove_dir_all(WHEELS).map_err(|e| format!("cannot remove {WHEELS}: {e}"))?;
    }
    run(
        &bin("maturin"),
        &[
            "build",
            "--manifest-path",
            MANIFEST,
            "--profile",
            "dev",
            // A manylinux wheel, audited by maturin against the policy (the libraries the module
            // links and their symbol versions: glibc 2.35, libstdc++ of gcc 12); maturin refuses
            // the tag when the module needs more.
            "--compatibility",
            "manylinux_2_35",
            "--interpreter",
            &python,
            "--out",
            WHEELS,
        ],
    )?;
    let wheel = std::fs::read_dir(WHEELS)
        .map_err(|e| format!("cannot read {WHEELS}: {e}"))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .ok_or_else(|| format!("maturin wrote no wheel into {WHEELS}"))?;
    let wheel = wheel.to_string_lossy().into_owned();
    pip_install(&python, &["--force-reinstall", "--no-deps", &wheel])?;
    // The tests import the installed wheel: the source folder is not on their path.
    run(&python, &["-m", "pytest", "--quiet", TESTS])?;
    run(
        &python,
        &[
            "-m",
            "pytest",
            "--quiet",
            "--doctest-modules",
            "--pyargs",
            "pickmilp",
        ],
    )?;
    run(&python, &["-m", "mypy.stubtest", "pickmilp._native"])?;
    run(
        &python,
        &["-m", "mypy", "--strict", "--package", "pickmilp"],
    )?;
    Ok(())
}

/// The virtual environment with the pinned tools; its interpreter's path.
fn setup() -> Result<String> {
    let python = format!("{VENV}/bin/python");
    if !Path::new(&python).exists() {
        if !has_program("python3") {
            return Err("python3 is missing; run: sudo apt-get install -y python3-venv".into());
        }
        run("python3", &["-m", "venv", VENV]).map_err(|e| {
            format!("{e}; Debian's Python needs: sudo apt-get install -y python3-venv")
        })?;
    }
    // pip compares the pins with what is installed and downloads only what changed.
    pip_install(&python, &["--requirement", REQUIREMENTS])?;
    Ok(python)
}

/// `pip install ARGS` with the environment's interpreter, quietly.
fn pip_install(python: &str, args: &[&str]) -> Result {
    let mut all = vec![
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ];
    all.extend(args);
    run(python, &all)
}
