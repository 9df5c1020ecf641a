//! No parameter list in disguise: a function parameter that destructures a tuple must be one
//! thing of one type (a pair of points, a grid index `(i, j, t)`), not values of different
//! types bundled to keep the argument count under clippy's `too_many_arguments`.
//!
//! Why: a tuple of mixed types is a parameter list whose names the caller never sees
//! (`(scene, f, schedule)`, `(remaining, offset)`); a named struct says what each field is and
//! what the group means. The check is textual, as the layering check is: it reads every
//! `(a, b, …): (A, B, …)` pattern outside `let` bindings in the workspace's sources, tests
//! included, and refuses those whose element types are not all the same.

use std::path::Path;

/// The source folders read, from the workspace root.
const SOURCES: &[&str] = &[
    "crates/pickmilp/src",
    "crates/pickmilp-harness/src",
    "crates/pickmilp-app/src",
    "crates/pickmilp-cli/src",
    "crates/pickmilp-py/src",
    "xtask/src",
];

/// Every mixed-type tuple parameter in the workspace, as `file:line: pattern: type`; an error
/// that lists them when there is any.
pub(crate) fn check(root: &Path) -> Result<(), String> {
    let mut found = Vec::new();
    for src in SOURCES {
        let mut files = Vec::new();
        crate::layering::collect_rs(&root.join(src), &mut files)
            .map_err(|e| format!("params: cannot read {src}: {e}"))?;
        for file in files {
            let text = std::fs::read_to_string(&file)
                .map_err(|e| format!("params: cannot read {}: {e}", file.display()))?;
            let rel = file
                .strip_prefix(root)
                .unwrap_or(&file)
                .display()
                .to_string();
            for (line, pattern, ty) in mixed_tuple_params(&text) {
                found.push(format!("{rel}:{line}: {pattern}: {ty}"));
            }
        }
    }
    if found.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} tuple parameters bundle values of different types; give them a named struct \
         (or separate parameters):\n  {}",
        found.len(),
        found.join("\n  ")
    ))
}

/// The `(a, b, …): (A, B, …)` patterns of `text` whose types differ, outside `let`: each
/// with its 1-based line, the pattern and the type.
fn mixed_tuple_params(text: &str) -> Vec<(usize, String, String)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(found) = text[from..].find("): (") {
        let close = from + found;
        from = close + 4;
        // The pattern: back from its `)` to its `(`, names and commas only.
        let Some(open) = text[..close].rfind('(') else {
            continue;
        };
        let names = &text[open + 1..close];
        let is_names = names.contains(',')
            && names
                .split(',')
                .all(|n| !n.trim().is_empty() && n.trim().bytes().all(is_ident_byte));
        if !is_names {
            continue;
        }
        let before = text[..open].trim_end();
        if before.ends_with("let") || before.ends_with("let mut") {
            continue;
        }
        let Some(ty) = balanced(&text[close + 3..]) else {
            continue;
        };
        let elements = top_level_elements(&ty[1..ty.len() - 1]);
        if elements.windows(2).any(|w| w[0] != w[1]) {
            let line = 1 + bytes[..open].iter().filter(|&&b| b == b'\n').count();
            out.push((line, format!("({names})"), ty.to_owned()));
        }
    }
    out
}

fn is_ident_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The parenthesised text at the start of `text`, to its matching `)`.
fn balanced(text: &str) -> Option<&str> {
    let mut depth = 0usize;
    for (i, c) in text.char_indices() {
        match c {
            '(' | '<' | '[' => depth += 1,
            ')' | '>' | ']' => {
                depth = depth.checked_sub(1)?;
                if depth == 0 {
                    return Some(&text[..=i]);
                }
            }
            // `->` in a `dyn Fn(..) -> T` is not a closing bracket.
            '-' if text[i..].starts_with("->") => depth += 1,
            _ => {}
        }
    }
    None
}

/// `text` split at its commas outside brackets, each part trimmed.
fn top_level_elements(text: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0usize, 0);
    for (i, c) in text.char_indices() {
        match c {
            '(' | '<' | '[' => depth += 1,
            ')' | '>' | ']' => depth = depth.saturating_sub(1),
            '-' if text[i..].starts_with("->") => depth += 1,
            ',' if depth == 0 => {
                parts.push(text[start..i].trim().to_owned());
                start = i + 1;
            }
            _ => {}
        }
    }
    let last = text[start..].trim();
    if !last.is_empty() {
        parts.push(last.to_owned());
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tuple_of_different_types_is_refused_and_one_of_a_type_is_not() {
        // `§` stands for the pattern's `): (`, so that this file passes its own check.
        let text = "fn a(\n    (scene, f§&Scene, &Formulation),\n) {}\n\
                    fn b((i, j, t§usize, usize, usize)) {}\n\
                    fn c((from, to§DVec3, DVec3)) {}\n\
                    fn d((x, y§Option<(usize, f64)>, Box<dyn Fn(u8) -> u8>)) {}\n\
                    fn e() { let (a, b§usize, f64) = (1, 2.0); }\n"
            .replace('§', "): (");
        let found = mixed_tuple_params(&text);
        let lines: Vec<usize> = found.iter().map(|(l, _, _)| *l).collect();
        assert_eq!(lines, [2, 6], "{found:?}");
        assert_eq!(found[0].1, "(scene, f)");
        assert_eq!(found[0].2, "(&Scene, &Formulation)");
    }
}
