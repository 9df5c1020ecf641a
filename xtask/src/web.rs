//! The web build's tools and commands: trunk and wasm-bindgen-cli at pinned versions (built
//! with `cargo install`, never downloaded at run time), wasm-opt and playwright-core from npm
//! (`web/package-lock.json`), and the browser end-to-end test on Debian's Chromium.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{has_program, output, run, Result};

/// trunk's version: 0.22 needs a newer rustc than the workspace's.
const TRUNK_VERSION: &str = "0.21.14";

/// Where trunk writes the debug build the end-to-end test loads.
pub const E2E_DIST: &str = "target/web-e2e";
/// Where the end-to-end test writes its screenshots.
pub const E2E_OUT: &str = "target/e2e";

fn cargo_bin() -> PathBuf {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .unwrap_or_else(|| PathBuf::from(".cargo"))
        .join("bin")
}

/// `PATH` with npm's and cargo's tool directories first, so trunk finds the pinned
/// wasm-bindgen and npm's wasm-opt (Debian's wasm-opt breaks the app).
fn tool_path() -> String {
    let npm_bin = std::fs::canonicalize("web/node_modules/.bin")
        .unwrap_or_else(|_| PathBuf::from("web/node_modules/.bin"));
    let mut paths = vec![npm_bin, cargo_bin()];
    if let Some(p) = std::env::var_os("PATH") {
        paths.extend(std::env::split_paths(&p));
    }
    std::env::join_paths(paths)
        .map(|p| p.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The version of `package` in Cargo.lock.
fn locked_version(package: &str) -> Result<String> {
    let lock = std::fs::read_to_string("Cargo.lock")
        .map_err(|e| format!("cannot read Cargo.lock: {e}"))?;
    let needle = format!("name = \"{package}\"\nversion = \"");
    let start = lock
        .find(&needle)
        .ok_or_else(|| format!("{package} is not in Cargo.lock"))?
        + needle.len();
    let end = lock[start..].find('"').ok_or("malformed Cargo.lock")? + start;
    Ok(lock[start..end].to_owned())
}

/// Whether `program --version` (looked up on the tool path) reports `version`.
fn has_version(program: &str, version: &str) -> bool {
    Command::new(program)
        .arg("--version")
        .env("PATH", tool_path())
        .output()
        .is_ok_and(|o| {
            String::from_utf8_lossy(&o.stdout)
                .split_whitespace()
                .any(|w| w == version)
        })
}

/// Installs trunk, wasm-bindgen-cli and the npm packages when they are missing.
pub fn setup() -> Result {
    if !has_version("trunk", TRUNK_VERSION) {
        eprintln!("xtask: installing trunk {TRUNK_VERSION} (once; 15-35 minutes on 2 cores)");
        run(
            "cargo",
            &["install", "trunk", "--version", TRUNK_VERSION, "--locked"],
        )?;
    }
    let bindgen = locked_version("wasm-bindgen")?;
    if !has_version("wasm-bindgen", &bindgen) {
        eprintln!("xtask: installing wasm-bindgen-cli {bindgen}, the version in Cargo.lock (once; 10-15 minutes)");
        // With --locked it fails to resolve on this toolchain; the version pin is what matters.
        run(
            "cargo",
            &[
                "install",
                "wasm-bindgen-cli",
                "--version",
                &bindgen,
                "--force",
            ],
        )?;
    }
    let installed = [
        "web/node_modules/.bin/wasm-opt",
        "web/node_modules/playwright-core",
        "web/node_modules/pngjs",
        "web/node_modules/highs/build/highs.wasm",
    ]
    .iter()
    .all(|p| Path::new(p).exists());
    if !installed {
        if !has_program("npm") {
            return Err("npm is missing; run: sudo apt-get install -y npm".into());
        }
        run("npm", &["ci", "--prefix", "web", "--no-audit", "--no-fund"])?;
    }
    Ok(())
}

fn trunk(args: &[&str]) -> Result {
    eprintln!("+ trunk {}", args.join(" "));
    let status = Command::new("trunk")
        .args(args)
        .env("PATH", tool_path())
        .status()
        .map_err(|e| format!("cannot run trunk: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`trunk {}` failed ({status})", args.join(" ")))
    }
}

/// Builds the web app into `dist` (optimised and wasm-opt'ed with `release`).
pub fn build(release: bool, dist: &str) -> Result {
    let mut args = vec![
        "build",
        "--offline",
        "--config",
        "trunk.toml",
        "--dist",
        dist,
    ];
    if release {
        args.push("--release");
    }
    trunk(&args)
}

/// Builds the release web app and serves it on http://127.0.0.1:8080, rebuilding on changes.
pub fn serve() -> Result {
    eprintln!(
        "xtask: building the web app; open http://127.0.0.1:8080 when trunk says it is serving"
    );
    trunk(&["serve", "--offline", "--config", "trunk.toml", "--release"])
}

/// The browser end-to-end test on the build in `dist`; `corpus` files are loaded through
/// `window.pickmilp.loadScene` too.
pub fn e2e(dist: &str, corpus: &[String]) -> Result {
    if !has_program("chromium") {
        return Err("chromium is missing; run: sudo apt-get install -y chromium".into());
    }
    // The browser test compares the Compare view's numbers with the CLI's. The `test` profile
    // is the one `cargo test --workspace` has just built it with (same `target/debug/`), so in
    // `cargo xtask test` this builds nothing; a dev build would compile HiGHS once more.
    run(
        "cargo",
        &[
            "build",
            "--quiet",
            "--profile",
            "test",
            "-p",
            "pickmilp-cli",
        ],
    )?;
    let mut args = vec!["web/e2e/app.test.mjs", dist, E2E_OUT];
    args.extend(corpus.iter().map(String::as_str));
    eprintln!("+ node {}", args.join(" "));
    let status = Command::new("node")
        .args(&args)
        .env("PICKMILP_CLI", "target/debug/pickmilp")
        .status()
        .map_err(|e| format!("cannot run node: {e}"))?;
    if !status.success() {
        return Err(format!("the browser test failed ({status})"));
    }
    let shots = output("ls", &[E2E_OUT]).unwrap_or_default();
    eprintln!(
        "e2e: screenshots in {E2E_OUT}: {}",
        shots.split_whitespace().collect::<Vec<_>>().join(" ")
    );
    Ok(())
}
