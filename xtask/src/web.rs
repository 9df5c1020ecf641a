//! The web build's tools and commands: wasm-opt, HiGHS in WebAssembly and playwright-core from
//! npm (`web/package-lock.json`, never downloaded at run time), the build itself
//! (`bundle.rs`), the local server (`serve.rs`) and the browser end-to-end test on Debian's
//! Chromium.

use std::path::Path;
use std::process::Command;

use crate::{has_program, output, run, Result};

/// Where the debug build the end-to-end test loads is written.
pub const E2E_DIST: &str = "target/web-e2e";
/// Where the end-to-end test writes its screenshots.
pub const E2E_OUT: &str = "target/e2e";

/// Installs the npm packages (wasm-opt, HiGHS in WebAssembly, playwright-core, pngjs) when
/// they are missing.
pub fn setup() -> Result {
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

/// Builds the release web app into `dist/` and serves it on http://127.0.0.1:8080.
pub fn serve() -> Result {
    crate::bundle::build(true, "dist")?;
    crate::serve::serve("dist")
}

/// The browser end-to-end test on the build in `dist`; `corpus` files are loaded through
/// `window.pickmilp.loadScene` too.
pub fn e2e(dist: &str, corpus: &[String]) -> Result {
    if !has_program("chromium") {
        return Err("chromium is missing; run: sudo apt-get install -y chromium".into());
    }
    // The browser test compares the Compare view's numbers with the CLI's: the CLI the
    // workspace's tests are built with (`target/debug/pickmilp`, the test profile). In `cargo
    // xtask test` this builds nothing, as `cargo test --workspace` has just built it; `cargo
    // build -p pickmilp-cli` would resolve other features and compile HiGHS once more.
    run("cargo", &["test", "--workspace", "--no-run", "--quiet"])?;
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
