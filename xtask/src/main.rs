//! `cargo xtask`: the developer and CI entry points (`solve`, `test`, `setup`).
//!
//! `cargo xtask test` runs every check CI runs, in order, and stops at the first failure:
//! it installs what a fresh machine lacks (the wasm32 target, rustfmt and clippy, and as
//! root the Debian packages HiGHS needs to build), then runs fmt, clippy (native and
//! wasm32), the layering check and the tests.

use std::process::{Command, ExitCode};

/// Crates the core library must never depend on: it knows no UI.
const FORBIDDEN_IN_CORE: &[&str] = &["egui", "eframe", "wgpu", "winit"];

/// Debian packages the native build needs: cmake builds HiGHS, libclang runs bindgen.
const DEBIAN_PACKAGES: &[(&str, &str)] = &[
    ("cmake", "cmake"),
    ("libclang-dev", "/usr/lib/llvm-14/lib/libclang.so"),
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => test(),
        Some("setup") => setup(),
        Some("solve") => solve(&args[1..]),
        _ => {
            eprintln!("usage: cargo xtask <solve|test|setup>\n  solve [ARGS]  install what is missing, then `pickmilp solve ARGS` (release build)\n  test          every check CI runs (fmt, clippy, wasm32, layering, tests)\n  setup         install what a fresh machine lacks");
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

type Result<T = ()> = std::result::Result<T, String>;

fn run(program: &str, args: &[&str]) -> Result {
    eprintln!("+ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .status()
        .map_err(|e| format!("cannot run {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

fn output(program: &str, args: &[&str]) -> Result<String> {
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

fn has_program(name: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {name}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Installs what is missing; says the exact command where it cannot.
fn setup() -> Result {
    let missing: Vec<&str> = DEBIAN_PACKAGES
        .iter()
        .filter(|(_, probe)| {
            if probe.starts_with('/') {
                !std::path::Path::new(probe).exists()
            } else {
                !has_program(probe)
            }
        })
        .map(|(package, _)| *package)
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

/// The core crate's dependency tree must hold no UI crate.
fn check_layering() -> Result {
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

/// Installs what is missing, then runs `pickmilp solve` with `args` (the README's first
/// command: on the bundled default scene when no scene is given).
fn solve(args: &[String]) -> Result {
    setup()?;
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

fn test() -> Result {
    setup()?;
    run("cargo", &["fmt", "--all", "--", "--check"])?;
    run(
        "cargo",
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ],
    )?;
    run(
        "cargo",
        &[
            "clippy",
            "-p",
            "pickmilp",
            "--no-default-features",
            "--target",
            "wasm32-unknown-unknown",
            "--",
            "-D",
            "warnings",
        ],
    )?;
    check_layering()?;
    run("cargo", &["test", "--workspace"])?;
    Ok(())
}
