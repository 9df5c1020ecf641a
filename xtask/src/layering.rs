//! `cargo xtask layering`: the module layers of each crate, read from the `crate::` and
//! `super::` paths of its non-test code.
//!
//! Each crate's top-level modules form an ordered list of layers; a module may use its own
//! layer's code and the layers before it, never one after it, so the tree reads as the
//! pipeline it is and no import cycle can form between top-level modules. Modules that share
//! a layer (the CLI's subcommands) may not use each other. Paths through the crate root
//! (`crate::Scene`, a re-export) are refused: they hide which layer a line depends on. Inside
//! a folder, the files (other than its `mod.rs`) may not import each other in a circle.
//!
//! The check is textual, as rerun's layer check is: it reads every `crate::…` and `super::…`
//! path outside `#[cfg(test)]` modules and comments, whether in a `use` line or inline.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One crate's layers, in order: each inner list is one layer of top-level modules.
struct Spec {
    /// The crate's source folder, from the workspace root.
    src: &'static str,
    /// The layers, first to last.
    layers: &'static [&'static [&'static str]],
    /// Modules restricted further: they may use only the modules listed.
    only: &'static [(&'static str, &'static [&'static str])],
    /// Top-level modules outside the layering (test support, compiled only for tests).
    exempt: &'static [&'static str],
}

/// The layers of every crate in the workspace.
const SPECS: &[Spec] = &[
    Spec {
        src: "crates/pickmilp/src",
        layers: &[
            &["geometry"],
            &["scene"],
            &["milp"],
            &["solver"],
            &["plan"],
            &["verify"],
            &["analysis"],
            &["formulation"],
            &["start"],
            &["why"],
            &["pipeline"],
        ],
        // The independent checker reads the scene, the plan and the geometry, nothing of the
        // planner it checks.
        only: &[("verify", &["geometry", "scene", "plan"])],
        exempt: &["test_support"],
    },
    Spec {
        src: "crates/pickmilp-app/src",
        layers: &[
            &["document"],
            &["solve"],
            &["view3d"],
            &["ui"],
            &["app"],
            &["web"],
        ],
        only: &[],
        exempt: &[],
    },
    Spec {
        src: "crates/pickmilp-harness/src",
        layers: &[
            &["adversarial"],
            &["families"],
            &["rearrangement"],
            &["differential"],
        ],
        only: &[],
        exempt: &[],
    },
    Spec {
        src: "crates/pickmilp-cli/src",
        layers: &[
            &["io"],
            &["args"],
            &[
                "solve",
                "check",
                "export",
                "counts",
                "presets",
                "bench",
                "differential",
                "why",
            ],
        ],
        only: &[],
        exempt: &[],
    },
];

/// One `crate::`/`super::` path in a file: the line and the absolute module path it names
/// (its first segments: enough to find the layer and the sibling file).
struct Use {
    line: usize,
    path: Vec<String>,
}

/// Runs the check over every crate; the error lists every offending import.
pub(crate) fn check(root: &Path) -> Result<(), String> {
    let mut problems = Vec::new();
    let mut files = 0;
    for spec in SPECS {
        let src = root.join(spec.src);
        let mut paths = Vec::new();
        collect_rs(&src, &mut paths).map_err(|e| format!("layering: {}: {e}", src.display()))?;
        let mut sibling_edges: BTreeMap<String, BTreeSet<(String, String)>> = BTreeMap::new();
        for path in paths {
            let rel = path.strip_prefix(&src).unwrap_or(&path).to_path_buf();
            let Some(module) = module_path(&rel) else {
                continue;
            };
            let Some(top) = module.first() else {
                continue; // the crate root declares the modules and uses them all
            };
            if spec.exempt.contains(&top.as_str()) {
                continue;
            }
            files += 1;
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("layering: {}: {e}", path.display()))?;
            for used in uses(&strip_tests_and_comments(&text), &module) {
                let at = format!("{}/{}:{}", spec.src, rel.display(), used.line);
                match judge(spec, top, &used.path) {
                    Ok(()) => {}
                    Err(why) => problems.push(format!("{at}: {why}")),
                }
                // Sibling files of one folder (not its mod.rs).
                if module.len() == 2 && used.path.len() >= 2 && used.path[0] == *top {
                    let (from, to) = (&module[1], &used.path[1]);
                    if from != to {
                        sibling_edges
                            .entry(top.clone())
                            .or_default()
                            .insert((from.clone(), to.clone()));
                    }
                }
            }
        }
        for (folder, edges) in &sibling_edges {
            if let Some(cycle) = find_cycle(edges) {
                problems.push(format!(
                    "{}/{folder}/: the files import each other in a circle: {}",
                    spec.src,
                    cycle.join(" → ")
                ));
            }
        }
    }
    if problems.is_empty() {
        eprintln!(
            "layering: {files} modules in {} crates keep their layers",
            SPECS.len()
        );
        Ok(())
    } else {
        Err(format!(
            "layering: {} imports break the layers:\n  {}",
            problems.len(),
            problems.join("\n  ")
        ))
    }
}

/// Whether top-level module `from` may use `path` (absolute, from the crate root).
fn judge(spec: &Spec, from: &str, path: &[String]) -> Result<(), String> {
    let Some(to) = path.first() else {
        return Err("uses the crate root itself".into());
    };
    if to == from || spec.exempt.contains(&to.as_str()) {
        return Ok(());
    }
    let layer_of = |m: &str| spec.layers.iter().position(|l| l.contains(&m));
    let (Some(from_layer), Some(to_layer)) = (layer_of(from), layer_of(to)) else {
        return Err(if layer_of(from).is_none() {
            format!("module `{from}` is in no layer: add it to xtask/src/layering.rs")
        } else {
            format!(
                "uses `crate::{to}`, which is no module (a re-export of the crate root?): name the module that defines it"
            )
        });
    };
    if let Some((_, allowed)) = spec.only.iter().find(|(m, _)| *m == from) {
        if !allowed.contains(&to.as_str()) {
            return Err(format!(
                "`{from}` uses `crate::{to}`, but may use only {}",
                allowed.join(", ")
            ));
        }
    }
    if to_layer < from_layer {
        Ok(())
    } else if to_layer == from_layer {
        Err(format!(
            "`{from}` uses `crate::{to}`: modules of one layer may not use each other"
        ))
    } else {
        let before: Vec<&str> = spec.layers[..from_layer]
            .iter()
            .flat_map(|l| l.iter())
            .copied()
            .collect();
        Err(format!(
            "`{from}` uses `crate::{to}`, which comes after it: {}",
            if before.is_empty() {
                "the first layer may use no other module".to_string()
            } else {
                format!(
                    "a layer may use only the layers before it ({})",
                    before.join(", ")
                )
            }
        ))
    }
}

/// Every `.rs` file under `dir`, sorted.
pub(crate) fn collect_rs(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(std::fs::DirEntry::path);
    for entry in entries {
        let path = entry.path();
        if path.is_dir() {
            collect_rs(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// The module path of a source file relative to `src`: `a/b.rs` → `[a, b]`, `a/mod.rs` →
/// `[a]`, the crate root → `[]`; `None` for other crate roots (`bin/`).
fn module_path(rel: &Path) -> Option<Vec<String>> {
    let parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.first().is_some_and(|p| p == "bin") {
        return None;
    }
    let mut module: Vec<String> = parts;
    let file = module.pop()?;
    match file.as_str() {
        "lib.rs" | "main.rs" if module.is_empty() => {}
        "mod.rs" => {}
        other => module.push(other.trim_end_matches(".rs").to_string()),
    }
    Some(module)
}

/// The text with `#[cfg(test)]` items and comments blanked out (newlines kept, so that line
/// numbers still match).
fn strip_tests_and_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        // Comments (doc links name paths that are not imports); a `//` inside a string only
        // loses the rest of that string, which holds no path either.
        let code = line.find("//").map_or(line, |i| &line[..i]);
        out.push_str(code);
        out.push('\n');
    }
    let mut result = String::with_capacity(out.len());
    let mut rest = out.as_str();
    while let Some(i) = rest.find("#[cfg(test)]") {
        result.push_str(&rest[..i]);
        let after = &rest[i..];
        // Skip the item: up to its `;` or its matching closing brace.
        let mut depth = 0usize;
        let mut end = after.len();
        for (k, c) in after.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                ';' if depth == 0 => {
                    end = k + 1;
                    break;
                }
                _ => {}
            }
        }
        result.extend(after[..end].chars().filter(|c| *c == '\n'));
        rest = &after[end..];
    }
    result.push_str(rest);
    result
}

/// Every `crate::` and `super::` path in `code`, made absolute from `module` (the file's
/// module path: `super` drops its last segment).
fn uses(code: &str, module: &[String]) -> Vec<Use> {
    let mut found = Vec::new();
    let bytes = code.as_bytes();
    let mut i = 0;
    while i < code.len() {
        let rest = &code[i..];
        let boundary = i == 0 || !is_ident(bytes[i - 1]);
        let (base, skip) = if boundary && rest.starts_with("crate::") {
            (Some(Vec::new()), "crate::".len())
        } else if boundary && rest.starts_with("super::") {
            let mut supers = 0;
            let mut k = 0;
            while rest[k..].starts_with("super::") {
                supers += 1;
                k += "super::".len();
            }
            let parent = module
                .len()
                .checked_sub(supers)
                .map(|d| module[..d].to_vec());
            (parent, k)
        } else {
            i += rest.chars().next().map_or(1, char::len_utf8);
            continue;
        };
        let line = code[..i].matches('\n').count() + 1;
        let tail = &code[i + skip..];
        if let Some(base) = base {
            for segments in first_segments(tail) {
                let mut path = base.clone();
                path.extend(segments);
                found.push(Use { line, path });
            }
        }
        i += skip;
    }
    found
}

/// The first two segments of each path that starts `tail`: `a::b::c` → `[[a, b]]`,
/// `{a::x, b}` → `[[a, x], [b]]`, `*` → `[]` (a glob names no module of its own).
fn first_segments(tail: &str) -> Vec<Vec<String>> {
    let trimmed = tail.trim_start();
    if let Some(group) = trimmed.strip_prefix('{') {
        let mut depth = 0usize;
        let mut items = Vec::new();
        let mut current = String::new();
        for c in group.chars() {
            match c {
                '{' => {
                    depth += 1;
                    current.push(c);
                }
                '}' if depth == 0 => break,
                '}' => {
                    depth -= 1;
                    current.push(c);
                }
                ',' if depth == 0 => items.push(std::mem::take(&mut current)),
                _ => current.push(c),
            }
        }
        items.push(current);
        items
            .iter()
            .filter_map(|item| {
                let segments = path_segments(item.trim());
                (!segments.is_empty()).then_some(segments)
            })
            .collect()
    } else {
        let segments = path_segments(trimmed);
        if segments.is_empty() {
            Vec::new()
        } else {
            vec![segments]
        }
    }
}

/// Up to two leading identifiers of a path (`self` ends it).
fn path_segments(text: &str) -> Vec<String> {
    let mut segments = Vec::new();
    let mut rest = text;
    while segments.len() < 2 {
        let end = rest
            .bytes()
            .position(|b| !is_ident(b))
            .unwrap_or(rest.len());
        if end == 0 {
            break;
        }
        let ident = &rest[..end];
        if ident == "self" {
            break;
        }
        segments.push(ident.to_string());
        match rest[end..].strip_prefix("::") {
            Some(next) => rest = next,
            None => break,
        }
    }
    segments
}

fn is_ident(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// A cycle in a directed graph given by its edges, as the list of its nodes.
fn find_cycle(edges: &BTreeSet<(String, String)>) -> Option<Vec<String>> {
    let nodes: BTreeSet<&String> = edges.iter().flat_map(|(a, b)| [a, b]).collect();
    // 0 unvisited, 1 on the stack, 2 done.
    let mut state: BTreeMap<&String, u8> = nodes.iter().map(|n| (*n, 0)).collect();
    fn visit<'a>(
        node: &'a String,
        edges: &'a BTreeSet<(String, String)>,
        state: &mut BTreeMap<&'a String, u8>,
        stack: &mut Vec<&'a String>,
    ) -> Option<Vec<String>> {
        state.insert(node, 1);
        stack.push(node);
        for (_, next) in edges.iter().filter(|(a, _)| a == node) {
            match state.get(next).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|n| *n == next).unwrap_or(0);
                    let mut cycle: Vec<String> =
                        stack[start..].iter().map(|n| (*n).clone()).collect();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, edges, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(node, 2);
        None
    }
    for node in nodes {
        if state.get(node) == Some(&0) {
            if let Some(c) = visit(node, edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paths(code: &str, module: &[&str]) -> Vec<Vec<String>> {
        let module: Vec<String> = module.iter().map(|s| s.to_string()).collect();
        uses(&strip_tests_and_comments(code), &module)
            .into_iter()
            .map(|u| u.path)
            .collect()
    }

    #[test]
    fn reads_grouped_nested_and_super_paths() {
        let code = "use crate::{scene::Scene, plan::{self, Plan}};\nuse super::super::milp::Row;\nlet x = crate::geometry::Aabb::new();\n";
        assert_eq!(
            paths(code, &["analysis", "reach"]),
            vec![
                vec!["scene".to_string(), "Scene".to_string()],
                vec!["plan".to_string()],
                vec!["milp".to_string(), "Row".to_string()],
                vec!["geometry".to_string(), "Aabb".to_string()],
            ]
        );
    }

    #[test]
    fn ignores_comments_and_test_modules() {
        let code = "/// See [`crate::pipeline`].\nfn f() {}\n#[cfg(test)]\nmod tests {\n    use crate::pipeline::solve;\n}\n";
        assert!(paths(code, &["geometry"]).is_empty());
    }

    #[test]
    fn refuses_a_later_layer_a_peer_and_the_root() {
        let core = &SPECS[0];
        let p = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert!(judge(core, "formulation", &p(&["analysis", "bounds"])).is_ok());
        assert!(judge(core, "analysis", &p(&["formulation", "x"])).is_err());
        assert!(judge(core, "verify", &p(&["solver", "x"])).is_err());
        assert!(judge(core, "pipeline", &p(&["Scene"])).is_err());
        let cli = &SPECS[2];
        assert!(judge(cli, "bench", &p(&["solve", "x"])).is_err());
    }

    #[test]
    fn finds_a_cycle_among_siblings() {
        let e = |v: &[(&str, &str)]| -> BTreeSet<(String, String)> {
            v.iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect()
        };
        assert!(find_cycle(&e(&[("a", "b"), ("b", "c")])).is_none());
        assert_eq!(
            find_cycle(&e(&[("a", "b"), ("b", "c"), ("c", "a")])).map(|c| c.len()),
            Some(4)
        );
    }
}
