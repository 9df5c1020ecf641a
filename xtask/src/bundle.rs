//! The web build, made here rather than by a bundler: cargo builds the app's two binaries for
//! wasm32, wasm-bindgen's own library (`wasm-bindgen-cli-support`, the code behind the
//! `wasm-bindgen` command) writes their JavaScript glue, npm's wasm-opt shrinks them in
//! release, and the page's other files are copied beside them.
//!
//! Why not trunk and the `wasm-bindgen` command: both had to be built with `cargo install` on
//! every fresh machine (trunk about 25 minutes on 2 cores, wasm-bindgen-cli with its test runner
//! 10–15 more), more than half of a clean CI run, for four steps this file does in ~150 lines.
//! The library is pinned to the `wasm-bindgen` version in Cargo.lock (`xtask/Cargo.toml`), as
//! its wasm format demands; a mismatch is refused by the library with both versions named.

use std::path::{Path, PathBuf};
use std::process::Command;

use wasm_bindgen_cli_support::Bindgen;

use crate::{run, Result};

/// The app's package, whose binaries the page loads.
const APP_PACKAGE: &str = "pickmilp-app";

/// How a binary's JavaScript glue is loaded.
#[derive(Clone, Copy)]
enum Glue {
    /// An ES module the page imports (`web/index.html`'s script).
    Module,
    /// A classic script for a Web Worker, with a `NAME_loader.js` the app starts the worker
    /// from (`solve/runner.rs`, `WORKER_SCRIPT`): workers created by URL load classic scripts.
    WorkerScript,
}

/// The binaries of the page: the app, and the solve worker.
const BINARIES: &[(&str, Glue)] = &[
    ("pickmilp-app", Glue::Module),
    ("pickmilp-worker", Glue::WorkerScript),
];

/// Files copied into the build as they are: (source, name in the build).
const FILES: &[(&str, &str)] = &[
    ("web/index.html", "index.html"),
    // HiGHS compiled to WebAssembly, which the worker loads (`solve/worker.rs`, HIGHS_SCRIPT).
    ("web/node_modules/highs/build/highs.js", "highs.js"),
    ("web/node_modules/highs/build/highs.wasm", "highs.wasm"),
    // The JS API's types, for pages that embed the app (docs/js-api.md).
    ("web/pickmilp.d.ts", "pickmilp.d.ts"),
    // The formats' JSON Schemas (generated from the core's types: `pickmilp schema`).
    (
        "docs/schemas/pickmilp-scene-1.schema.json",
        "pickmilp-scene-1.schema.json",
    ),
    (
        "docs/schemas/pickmilp-plan-1.schema.json",
        "pickmilp-plan-1.schema.json",
    ),
];

/// Folders copied into the build with everything in them: (source, name in the build).
const FOLDERS: &[(&str, &str)] = &[("examples", "examples")];

/// wasm-opt's optimisation level in release: `-O2` halves the app's size at a fraction of
/// `-O3`/`-O4`'s time.
const WASM_OPT_LEVEL: &str = "-O2";

/// Builds the web app into `dist` (optimised and wasm-opt'ed with `release`). The files are
/// written to `DIST.partial` first and moved into place at the end, so a failed build leaves
/// the previous one whole.
pub fn build(release: bool, dist: &str) -> Result {
    let mut args = vec![
        "build",
        "--target",
        "wasm32-unknown-unknown",
        "-p",
        APP_PACKAGE,
    ];
    for (name, _) in BINARIES {
        args.extend(["--bin", name]);
    }
    if release {
        args.push("--release");
    }
    run("cargo", &args)?;

    let partial = PathBuf::from(format!("{dist}.partial"));
    if partial.exists() {
        std::fs::remove_dir_all(&partial)
            .map_err(|e| format!("cannot remove {}: {e}", partial.display()))?;
    }
    create_dir(&partial)?;
    let wasm_dir = target_dir()
        .join("wasm32-unknown-unknown")
        .join(if release { "release" } else { "debug" });
    for &(name, glue) in BINARIES {
        bindgen(&wasm_dir.join(format!("{name}.wasm")), name, glue, &partial)?;
        if release {
            wasm_opt(&partial.join(format!("{name}_bg.wasm")))?;
        }
    }
    for (source, name) in FILES {
        copy_file(Path::new(source), &partial.join(name))?;
    }
    for (source, name) in FOLDERS {
        copy_folder(Path::new(source), &partial.join(name))?;
    }
    if Path::new(dist).exists() {
        std::fs::remove_dir_all(dist).map_err(|e| format!("cannot remove {dist}: {e}"))?;
    }
    std::fs::rename(&partial, dist)
        .map_err(|e| format!("cannot move {} to {dist}: {e}", partial.display()))?;
    eprintln!("xtask: the web build is in {dist}/");
    Ok(())
}

/// Cargo's target folder: `CARGO_TARGET_DIR` if set, else `target/`.
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| PathBuf::from("target"), PathBuf::from)
}

/// wasm-bindgen with the `wasm-bindgen` command's defaults and no TypeScript files: writes
/// `NAME.js` and `NAME_bg.wasm` (and `NAME_loader.js` for a worker) into `out`.
fn bindgen(wasm: &Path, name: &str, glue: Glue, out: &Path) -> Result {
    eprintln!("+ wasm-bindgen {} -> {}", wasm.display(), out.display());
    let mut bindgen = Bindgen::new();
    bindgen.input_path(wasm).out_name(name).typescript(false);
    match glue {
        Glue::Module => bindgen.web(true),
        Glue::WorkerScript => bindgen.no_modules(true),
    }
    .and_then(|b| b.generate(out))
    .map_err(|e| format!("wasm-bindgen on {}: {e:#}", wasm.display()))?;
    if let Glue::WorkerScript = glue {
        let loader = format!(r#"importScripts("./{name}.js");wasm_bindgen("./{name}_bg.wasm");"#);
        let path = out.join(format!("{name}_loader.js"));
        std::fs::write(&path, loader)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(())
}

/// npm's wasm-opt (binaryen, `web/package.json`) on `wasm`, in place. Debian's older
/// wasm-opt breaks the app.
fn wasm_opt(wasm: &Path) -> Result {
    let tool = Path::new("web/node_modules/.bin/wasm-opt");
    let optimised = wasm.with_extension("opt.wasm");
    let (input, output) = (wasm.to_string_lossy(), optimised.to_string_lossy());
    eprintln!("+ wasm-opt {WASM_OPT_LEVEL} {input}");
    let status = Command::new(tool)
        .args([WASM_OPT_LEVEL, "--output", &output, &input])
        .status()
        .map_err(|e| format!("cannot run {}: {e}", tool.display()))?;
    if !status.success() {
        return Err(format!("wasm-opt on {input} failed ({status})"));
    }
    std::fs::rename(&optimised, wasm).map_err(|e| format!("cannot move {output}: {e}"))
}

fn create_dir(path: &Path) -> Result {
    std::fs::create_dir_all(path).map_err(|e| format!("cannot create {}: {e}", path.display()))
}

fn copy_file(source: &Path, dest: &Path) -> Result {
    std::fs::copy(source, dest).map(drop).map_err(|e| {
        format!(
            "cannot copy {} to {}: {e}",
            source.display(),
            dest.display()
        )
    })
}

fn copy_folder(source: &Path, dest: &Path) -> Result {
    create_dir(dest)?;
    let entries =
        std::fs::read_dir(source).map_err(|e| format!("cannot read {}: {e}", source.display()))?;
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot read {}: {e}", source.display()))?;
        let path = entry.path();
        let target = dest.join(entry.file_name());
        if path.is_dir() {
            copy_folder(&path, &target)?;
        } else {
            copy_file(&path, &target)?;
        }
    }
    Ok(())
}
