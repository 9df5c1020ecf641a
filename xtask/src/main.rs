//! `cargo xtask`: the developer and CI entry points (`serve`, `dist`, `solve`, `test`, `e2e`,
//! `python`, `differential`, `fuzz`, `setup`).
//!
//! `cargo xtask test` runs every check CI runs, in order, and stops at the first failure:
//! it installs what a fresh machine lacks (the wasm32 target, rustfmt and clippy, and as
//! root the Debian packages HiGHS needs to build), then runs fmt, clippy (native and
//! wasm32), the layering check and the tests.

use std::process::{Command, ExitCode};
use std::time::Instant;

mod bundle;
mod layering;
mod params;
mod python;
mod serve;
mod web;

/// Crates the core library must never depend on: it knows no UI.
const FORBIDDEN_IN_CORE: &[&str] = &["egui", "eframe", "wgpu", "winit"];

/// A Debian package the xtask needs, and how to tell it is there ([`is_installed`]): a
/// program on the PATH, or `None` where only the package manager can tell.
struct Package {
    name: &'static str,
    program: Option<&'static str>,
}

/// What building the core needs: cmake builds HiGHS, libclang runs bindgen.
const BUILD_PACKAGES: &[Package] = &[
    Package {
        name: "cmake",
        program: Some("cmake"),
    },
    Package {
        name: "libclang-dev",
        program: None,
    },
];

/// What building the CLI needs besides: its CBC backend links Debian's CBC, found through
/// pkg-config. The web app (`serve`, `dist`) does not.
const CLI_PACKAGES: &[Package] = &[
    Package {
        name: "pkg-config",
        program: Some("pkg-config"),
    },
    Package {
        name: "coinor-libcbc-dev",
        program: None,
    },
];

/// What the web build needs besides: npm fetches wasm-opt and HiGHS in WebAssembly.
const WEB_PACKAGES: &[Package] = &[Package {
    name: "npm",
    program: Some("npm"),
}];

/// What the tests need besides: Mesa's lavapipe renders the app's wgpu tests without a GPU,
/// Chromium runs the browser test, GNU parallel runs the bench's shards in the test of its
/// recipe, Python's venv holds the Python package's tools.
const TEST_PACKAGES: &[Package] = &[
    Package {
        name: "mesa-vulkan-drivers",
        program: None,
    },
    Package {
        name: "chromium",
        program: Some("chromium"),
    },
    Package {
        name: "parallel",
        program: Some("parallel"),
    },
    // `python3 -m venv` for the Python package's tests (`python.rs`).
    Package {
        name: "python3-venv",
        program: None,
    },
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => {
            let started = Instant::now();
            let result = test();
            eprintln!(
                "xtask test: {:.1} min in all",
                started.elapsed().as_secs_f64() / 60.0
            );
            result
        }
        Some("setup") => setup(&[BUILD_PACKAGES, CLI_PACKAGES, WEB_PACKAGES, TEST_PACKAGES]),
        Some("solve") => solve(&args[1..]),
        Some("serve") => setup(&[BUILD_PACKAGES, WEB_PACKAGES])
            .and_then(|()| web::setup())
            .and_then(|()| web::serve()),
        Some("dist") => setup(&[BUILD_PACKAGES, WEB_PACKAGES])
            .and_then(|()| web::setup())
            .and_then(|()| bundle::build(true, "dist")),
        Some("layering") => check_layering(),
        Some("python") => setup(&[BUILD_PACKAGES, TEST_PACKAGES]).and_then(|()| python::test()),
        Some("fuzz") => fuzz(&args[1..]),
        Some("differential") => differential(&args[1..]),
        Some("e2e") => setup(&[BUILD_PACKAGES, CLI_PACKAGES, WEB_PACKAGES, TEST_PACKAGES])
            .and_then(|()| web::setup())
            .and_then(|()| bundle::build(false, web::E2E_DIST))
            .and_then(|()| web::e2e(web::E2E_DIST, &args[1..])),
        _ => {
            eprintln!("usage: cargo xtask <serve|dist|solve|test|python|e2e|differential|layering|fuzz|setup>\n  serve         build the web app and serve it on http://127.0.0.1:8080\n  dist          write the release web build to dist/\n  solve [ARGS]  install what is missing, then `pickmilp solve ARGS` (release build)\n  test          every check CI runs (fmt, clippy native and wasm32, layering, tests, the packaged core, the Python package, browser test)\n  python        build the Python package's wheel, install it in target/python/venv, run its tests
  e2e [FILES]   the browser test alone (FILES: extra scenes to load through the JS API)\n  differential [CASES [SEED [FAMILY]]]\n                the default mode against the model as built on CASES generated scenes\n                (default 1000, seed 1, family mixed; grasp, handover or all; release build);\n                results and disagreements in target/differential/\n  fuzz [SECS]   run each fuzz target for SECS seconds (default 60; nightly + cargo-fuzz)\n  layering      the core knows no UI crate, each crate's modules keep their layers, no\n                tuple parameter bundles values of different types
  setup         install what a fresh machine lacks");
            Err("unknown command".into())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

pub(crate) type Result<T = ()> = std::result::Result<T, String>;

pub(crate) fn run(program: &str, args: &[&str]) -> Result {
    run_with_env(program, args, &[])
}

/// [`run`] with environment variables `env` set for the command.
fn run_with_env(program: &str, args: &[&str], env: &[(&str, &str)]) -> Result {
    let shown: Vec<String> = env.iter().map(|(k, v)| format!("{k}={v:?} ")).collect();
    eprintln!("+ {}{program} {}", shown.concat(), args.join(" "));
    let started = Instant::now();
    let status = Command::new(program)
        .args(args)
        .envs(env.iter().copied())
        .status()
        .map_err(|e| format!("cannot run {program}: {e}"))?;
    // Where a clean run's minutes go: each step's wall time, in CI's log beside the step.
    eprintln!(
        "+ took {:.0} s: {program} {}",
        started.elapsed().as_secs_f64(),
        args.first().copied().unwrap_or_default()
    );
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

pub(crate) fn output(program: &str, args: &[&str]) -> Result<String> {
    let out = Command::new(program)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run {program}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "`{program} {}` failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn is_root() -> bool {
    output("id", &["-u"]).is_ok_and(|s| s.trim() == "0")
}

pub(crate) fn has_program(name: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {name}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Whether a package is there: its program on the PATH (npm may come with another Node.js
/// than Debian's, and must not be installed over it), else dpkg's word where dpkg exists (a
/// library may live under any prefix or LLVM version), else assumed there (the build that
/// needs it names what it lacks).
fn is_installed(package: &Package) -> bool {
    match package.program {
        Some(program) => has_program(program),
        None if has_program("dpkg-query") => {
            output("dpkg-query", &["-W", "-f=${Status}", package.name])
                .is_ok_and(|status| status.trim_end().ends_with(" installed"))
        }
        None => true,
    }
}

/// Installs what is missing of `groups`; says the exact command where it cannot.
fn setup(groups: &[&[Package]]) -> Result {
    let missing: Vec<&str> = groups
        .iter()
        .flat_map(|g| g.iter())
        .filter(|p| !is_installed(p))
        .map(|p| p.name)
        .collect();
    if !missing.is_empty() {
        if is_root() && has_program("apt-get") {
            run("apt-get", &["update", "-qq"])?;
            let mut args = vec!["install", "-y", "-qq"];
            args.extend(&missing);
            run("apt-get", &args)?;
        } else {
            return Err(format!(
                "missing Debian packages; run: sudo apt-get install -y {}",
                missing.join(" ")
            ));
        }
    }
    let targets = output("rustup", &["target", "list", "--installed"])?;
    if !targets
        .lines()
        .any(|l| l.trim() == "wasm32-unknown-unknown")
    {
        run("rustup", &["target", "add", "wasm32-unknown-unknown"])?;
    }
    let components = output("rustup", &["component", "list", "--installed"])?;
    for component in ["rustfmt", "clippy"] {
        if !components.lines().any(|l| l.starts_with(component)) {
            run("rustup", &["component", "add", component])?;
        }
    }
    Ok(())
}

/// The core crate's dependency tree holds no UI crate, and every crate's modules keep their
/// layers (see `layering.rs`), and no tuple parameter bundles values of different types
/// (`params.rs`).
fn check_layering() -> Result {
    check_no_ui_in_core()?;
    let workspace = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("xtask: no workspace folder above xtask/")?;
    layering::check(workspace)?;
    params::check(workspace)
}

/// The core crate's dependency tree must hold no UI crate.
fn check_no_ui_in_core() -> Result {
    let tree = output(
        "cargo",
        &[
            "tree",
            "-p",
            "pickmilp",
            "--edges",
            "normal,build",
            "--prefix",
            "none",
            "--target",
            "all",
        ],
    )?;
    let offending: Vec<&str> = tree
        .lines()
        .filter(|l| {
            let name = l.split_whitespace().next().unwrap_or("");
            FORBIDDEN_IN_CORE.iter().any(|f| {
                name == *f
                    || name.starts_with(&format!("{f}-"))
                    || name.starts_with(&format!("{f}_"))
            })
        })
        .collect();
    if offending.is_empty() {
        eprintln!("layering: the core crate depends on no UI crate");
        Ok(())
    } else {
        Err(format!(
            "layering: the core crate must not depend on {offending:?}"
        ))
    }
}

/// Installs what is missing, then runs `pickmilp solve` with `args` in release (on the bundled
/// default scene when no scene is given).
fn solve(args: &[String]) -> Result {
    setup(&[BUILD_PACKAGES, CLI_PACKAGES])?;
    let mut cmd = vec![
        "run",
        "--release",
        "--quiet",
        "-p",
        "pickmilp-cli",
        "--",
        "solve",
    ];
    cmd.extend(args.iter().map(String::as_str));
    eprintln!("+ cargo {}", cmd.join(" "));
    let status = Command::new("cargo")
        .args(&cmd)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    // Pass pickmilp's exit code through: it is part of its contract (2 invalid input, 3
    // infeasible, 4 no plan in time, 5 failed verification).
    match status.code() {
        Some(0) => Ok(()),
        Some(code) => std::process::exit(code),
        None => Err(format!("pickmilp was stopped ({status})")),
    }
}

/// Runs `pickmilp differential` in release: CASES generated scenes (default 1000) of FAMILY
/// (`mixed`, the default, `grasp`, `handover` or `all`) from SEED (default 1), each solved in
/// the default mode and as built; resumable, with its results and the shrunk disagreements in
/// `target/differential/FAMILY-seed-SEED/`.
fn differential(args: &[String]) -> Result {
    let cases = args.first().map_or("1000", String::as_str);
    let seed = args.get(1).map_or("1", String::as_str);
    let family = args.get(2).map_or("mixed", String::as_str);
    for (name, value) in [("CASES", cases), ("SEED", seed)] {
        if value.parse::<u64>().is_err() {
            return Err(format!(
                "differential: {name} must be a whole number, got {value}"
            ));
        }
    }
    setup(&[BUILD_PACKAGES, CLI_PACKAGES])?;
    let out = format!("target/differential/{family}-seed-{seed}");
    run(
        "cargo",
        &[
            "run",
            "--release",
            "--quiet",
            "-p",
            "pickmilp-cli",
            "--",
            "differential",
            "--cases",
            cases,
            "--seed",
            seed,
            "--family",
            family,
            "--out",
            &out,
        ],
    )
}

/// cargo-fuzz's version, installed with `cargo install` when missing.
const CARGO_FUZZ_VERSION: &str = "0.13.2";
/// The fuzz targets of `fuzz/fuzz_targets/`.
const FUZZ_TARGETS: &[&str] = &["scene", "solve"];

/// Runs every fuzz target for a bounded time, its corpus seeded from the bundled and test
/// scenes. A crash stops with the failing input in `fuzz/artifacts/<target>/`.
fn fuzz(args: &[String]) -> Result {
    let secs: u64 = match args.first() {
        Some(s) => s
            .parse()
            .map_err(|_| format!("fuzz: SECS must be a number of seconds, got {s}"))?,
        None => 60,
    };
    let toolchains = output("rustup", &["toolchain", "list"])?;
    if !toolchains.lines().any(|l| l.starts_with("nightly")) {
        return Err(
            "cargo-fuzz needs a nightly toolchain; run: rustup toolchain install nightly".into(),
        );
    }
    if !has_program("cargo-fuzz") {
        run(
            "cargo",
            &[
                "install",
                "cargo-fuzz",
                "--version",
                CARGO_FUZZ_VERSION,
                "--locked",
            ],
        )?;
    }
    for target in FUZZ_TARGETS {
        let corpus = format!("fuzz/corpus/{target}");
        std::fs::create_dir_all(&corpus).map_err(|e| format!("cannot create {corpus}: {e}"))?;
        for dir in ["crates/pickmilp/scenes", "tests/scenes"] {
            let entries = std::fs::read_dir(dir).map_err(|e| format!("cannot list {dir}: {e}"))?;
            for entry in entries.filter_map(std::result::Result::ok) {
                let path = entry.path();
                if let Some(name) = path.file_name() {
                    let _ = std::fs::copy(&path, std::path::Path::new(&corpus).join(name));
                }
            }
        }
        let max_time = format!("-max_total_time={secs}");
        run(
            "cargo",
            &[
                "+nightly",
                "fuzz",
                "run",
                target,
                &corpus,
                "--",
                &max_time,
                "-timeout=30",
                "-rss_limit_mb=4096",
            ],
        )?;
    }
    Ok(())
}

/// `cargo clippy ARGS -- -D warnings`.
fn clippy(args: &[&str]) -> Result {
    let mut all = vec!["clippy"];
    all.extend(args);
    all.extend(["--", "-D", "warnings"]);
    run("cargo", &all)
}

fn test() -> Result {
    setup(&[BUILD_PACKAGES, CLI_PACKAGES, WEB_PACKAGES, TEST_PACKAGES])?;
    run("cargo", &["fmt", "--all", "--", "--check"])?;
    clippy(&["--workspace", "--all-targets"])?;
    // The core and the app as they are built for the browser.
    clippy(&[
        "-p",
        "pickmilp",
        "--no-default-features",
        "--target",
        "wasm32-unknown-unknown",
    ])?;
    clippy(&[
        "-p",
        "pickmilp-app",
        "--lib",
        "--bins",
        "--target",
        "wasm32-unknown-unknown",
    ])?;
    check_layering()?;
    // The fuzz targets (their own workspace: cargo-fuzz builds them with nightly's
    // sanitizers) compile on stable, so that `cargo xtask fuzz` never meets a stale target;
    // without linking libFuzzer, whose C++ a check does not need.
    run(
        "cargo",
        &[
            "check",
            "--manifest-path",
            "fuzz/Cargo.toml",
            "--bins",
            "--no-default-features",
            "--target-dir",
            "target/fuzz",
        ],
    )?;
    run("cargo", &["test", "--workspace"])?;
    // The microlp-only core, as the browser ships it, natively: its lints and its tests (the
    // unit tests, validation and the verifier; the HiGHS comparisons need HiGHS).
    clippy(&["-p", "pickmilp", "--no-default-features", "--all-targets"])?;
    run(
        "cargo",
        &["test", "-p", "pickmilp", "--no-default-features"],
    )?;
    // The core's documentation as docs.rs builds it (`[package.metadata.docs.rs]`: without
    // HiGHS, whose C++ docs.rs would compile from source): no broken or private link. After
    // the microlp-only tests, whose dependencies it shares; with HiGHS, `-p pickmilp` resolves
    // the build dependencies apart from the workspace's and compiled HiGHS once more (179 s of
    // a clean run here).
    run_with_env(
        "cargo",
        &[
            "doc",
            "-p",
            "pickmilp",
            "--no-deps",
            "--no-default-features",
            "--features",
            "schema",
        ],
        &[("RUSTDOCFLAGS", "-D warnings")],
    )?;
    // The core as crates.io would get it: packaged from its own folder and built from the
    // package (without HiGHS, whose cmake build the tests above have already checked).
    run(
        "cargo",
        &[
            "publish",
            "--dry-run",
            "-p",
            "pickmilp",
            "--no-default-features",
            "--allow-dirty",
        ],
    )?;
    python::test()?;
    web::setup()?;
    bundle::build(false, web::E2E_DIST)?;
    web::e2e(web::E2E_DIST, &[])?;
    Ok(())
}
