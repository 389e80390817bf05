//! The module layers of docs/architecture.md, checked on the source: every `crate::` path (in a
//! `use` or inline) and every `super::`/child path points to the same layer or one below, no
//! two files depend on each other (directly or around a loop), terminal crates stay in the UI,
//! clap stays in the command line, and a long file says why it is long.
//!
//! The layer list is read from docs/architecture.md itself (the block between the
//! `layers:begin` and `layers:end` markers), so the document and the code cannot drift apart.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Layer number of each top-level module, from the document.
fn layers() -> BTreeMap<String, usize> {
    let doc = std::fs::read_to_string(Path::new(ROOT).join("docs/architecture.md")).unwrap();
    let block = doc.split("<!-- layers:begin -->").nth(1).unwrap().split("<!-- layers:end -->").next().unwrap();
    let mut out = BTreeMap::new();
    for line in block.lines() {
        // `| 3 | `engine` | ... |`: the layer number, then the modules in backticks.
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let Some(Ok(layer)) = cells.get(1).map(|c| c.parse::<usize>()) else { continue };
        for module in cells[2].split('`').skip(1).step_by(2) {
            out.insert(module.to_string(), layer);
        }
    }
    assert!(out.len() > 10, "no layer table found in docs/architecture.md: {out:?}");
    out
}

/// A source file and its module path (`src/engine/episode.rs` is `engine::episode`).
#[derive(Clone, Debug)]
struct Source {
    path: PathBuf,
    module: Vec<String>,
    /// Lines with comments and string contents removed, numbered from 1.
    code: Vec<(usize, String)>,
    /// Child modules declared with `mod x;`.
    children: BTreeSet<String>,
    lines: usize,
    text: String,
}

fn sources() -> Vec<Source> {
    let mut out = Vec::new();
    let mut stack = vec![Path::new(ROOT).join("src")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(read_source(path));
            }
        }
    }
    out.sort_by(|a, b| a.path.cmp(&b.path));
    out
}

fn read_source(path: PathBuf) -> Source {
    let text = std::fs::read_to_string(&path).unwrap();
    let rel = path.strip_prefix(Path::new(ROOT).join("src")).unwrap();
    let mut module: Vec<String> = rel.iter().map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
    if matches!(module.last().map(String::as_str), Some("mod" | "lib" | "main")) {
        module.pop();
    }
    // A `use` that spans lines is read as one line, numbered by its first.
    let mut code: Vec<(usize, String)> = Vec::new();
    let mut open_use = false;
    for (i, l) in text.lines().enumerate() {
        let l = strip(l);
        if open_use && let Some(last) = code.last_mut() {
            last.1.push(' ');
            last.1.push_str(l.trim());
        } else {
            let t = l.trim_start();
            open_use = t.starts_with("use ") || t.starts_with("pub use ") || t.starts_with("pub(crate) use ");
            code.push((i + 1, l.clone()));
        }
        if l.contains(';') {
            open_use = false;
        }
    }
    let children = code
        .iter()
        .filter_map(|(_, l)| {
            let l = l.trim().trim_start_matches("pub ").trim_start_matches("pub(crate) ");
            l.strip_prefix("mod ").and_then(|rest| rest.strip_suffix(';')).map(str::to_string)
        })
        .collect();
    Source { lines: text.lines().count(), path, module, code, children, text }
}

/// A line without its comment and without the contents of string literals.
fn strip(line: &str) -> String {
    let mut out = String::new();
    let mut in_string = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if in_string => {
                chars.next();
            }
            '"' => {
                in_string = !in_string;
                out.push('"');
            }
            '/' if !in_string && chars.peek() == Some(&'/') => break,
            _ if in_string => {}
            _ => out.push(c),
        }
    }
    out
}

/// Every path a line names: `crate::a::b`, `super::a`, `self::a`, or `child::a`, as module
/// segments relative to the crate root. Braced groups (`use crate::{a, b::c}`) give one path each.
fn paths(line: &str, module: &[String], children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes: Vec<char> = line.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let at_word = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_' || bytes[i - 1] == ':');
        if !at_word {
            i += 1;
            continue;
        }
        let rest: String = bytes[i..].iter().collect();
        let (base, skip): (Vec<String>, usize) = if rest.starts_with("crate::") {
            (Vec::new(), 7)
        } else if rest.starts_with("super::") {
            let mut base = module.to_vec();
            let mut skip = 0;
            let mut r = rest.as_str();
            while let Some(next) = r.strip_prefix("super::") {
                base.pop();
                skip += 7;
                r = next;
            }
            (base, skip)
        } else if rest.starts_with("self::") {
            (module.to_vec(), 6)
        } else if let Some(child) = children.iter().find(|c| rest.starts_with(&format!("{c}::"))) {
            let mut base = module.to_vec();
            base.push(child.clone());
            (base, child.len() + 2)
        } else {
            i += 1;
            continue;
        };
        let tail: String = bytes[i + skip..].iter().collect();
        for path in expand(&tail) {
            let mut full = base.clone();
            full.extend(path);
            out.push(full);
        }
        i += skip.max(1);
    }
    out
}

/// `a::b::{c, d::e}` → `[a, b, c]`, `[a, b, d, e]`; stops at the first character that is not
/// part of a path.
fn expand(text: &str) -> Vec<Vec<String>> {
    let mut segments = Vec::new();
    let mut rest = text;
    loop {
        let ident: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        if ident.is_empty() {
            if let Some(group) = rest.strip_prefix('{') {
                let mut depth = 1;
                let end = group
                    .char_indices()
                    .find(|(_, c)| {
                        match c {
                            '{' => depth += 1,
                            '}' => depth -= 1,
                            _ => {}
                        }
                        depth == 0
                    })
                    .map_or(group.len(), |(i, _)| i);
                let mut out = Vec::new();
                let inner = &group[..end];
                let mut depth = 0;
                let mut start = 0;
                for (i, c) in inner.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            out.extend(
                                expand(inner[start..i].trim()).into_iter().map(|p| [segments.clone(), p].concat()),
                            );
                            start = i + 1;
                        }
                        _ => {}
                    }
                }
                out.extend(expand(inner[start..].trim()).into_iter().map(|p| [segments.clone(), p].concat()));
                return out;
            }
            return vec![segments];
        }
        rest = &rest[ident.len()..];
        if ident != "self" {
            segments.push(ident);
        }
        match rest.strip_prefix("::") {
            Some(next) => rest = next,
            None => return vec![segments],
        }
    }
}

/// The file a module path lands in: the longest prefix that is a source file's module.
fn file_of<'a>(path: &[String], by_module: &'a BTreeMap<Vec<String>, usize>) -> Option<&'a usize> {
    (0..=path.len()).rev().find_map(|n| by_module.get(&path[..n]))
}

/// A facade line of a module file: `pub use child::...` re-exports what its children define,
/// which is not a dependency of the module's own code.
fn is_facade(line: &str, children: &BTreeSet<String>) -> bool {
    let l = line.trim();
    let Some(rest) = l.strip_prefix("pub use ").or_else(|| l.strip_prefix("pub(crate) use ")) else { return false };
    children.iter().any(|c| rest.starts_with(&format!("{c}::")))
}

struct Edge {
    from: usize,
    to: usize,
    line: usize,
    text: String,
}

fn edges(sources: &[Source]) -> Vec<Edge> {
    let by_module: BTreeMap<Vec<String>, usize> = sources
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.path.ends_with("main.rs"))
        .map(|(i, s)| (s.module.clone(), i))
        .collect();
    let mut out = Vec::new();
    for (i, s) in sources.iter().enumerate() {
        let mut in_tests = false;
        for (n, line) in &s.code {
            // Unit tests may reach anywhere in their own module.
            if line.trim_start().starts_with("#[cfg(test)]") {
                in_tests = true;
            }
            if in_tests || is_facade(line, &s.children) {
                continue;
            }
            for path in paths(line, &s.module, &s.children) {
                if let Some(&to) = file_of(&path, &by_module)
                    && to != i
                    && !sources[to].module.is_empty()
                {
                    out.push(Edge { from: i, to, line: *n, text: line.trim().to_string() });
                }
            }
        }
    }
    out
}

fn name(s: &Source) -> String {
    s.path.strip_prefix(ROOT).unwrap_or(&s.path).display().to_string()
}

#[test]
fn every_import_points_down_the_layers() {
    let layers = layers();
    let sources = sources();
    let layer_of = |s: &Source| s.module.first().and_then(|m| layers.get(m)).copied();
    let mut wrong = Vec::new();
    for s in &sources {
        if !s.module.is_empty() && layer_of(s).is_none() {
            wrong.push(format!("{}: module `{}` is in no layer of docs/architecture.md", name(s), s.module[0]));
        }
    }
    for e in edges(&sources) {
        let (from, to) = (&sources[e.from], &sources[e.to]);
        if let (Some(a), Some(b)) = (layer_of(from), layer_of(to))
            && b > a
        {
            wrong.push(format!(
                "{}:{}: `{}` (layer {a}) imports `{}` (layer {b}): {}",
                name(from),
                e.line,
                from.module[0],
                to.module[0],
                e.text
            ));
        }
    }
    assert!(wrong.is_empty(), "imports against the layer order:\n{}", wrong.join("\n"));
}

#[test]
fn no_two_files_depend_on_each_other() {
    let sources = sources();
    let edges = edges(&sources);
    let mut next: BTreeMap<usize, BTreeMap<usize, (usize, String)>> = BTreeMap::new();
    for e in &edges {
        next.entry(e.from).or_default().entry(e.to).or_insert((e.line, e.text.clone()));
    }
    // A depth-first search for a back edge; the loop found is printed file by file.
    fn visit(
        at: usize,
        next: &BTreeMap<usize, BTreeMap<usize, (usize, String)>>,
        state: &mut BTreeMap<usize, u8>,
        stack: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        state.insert(at, 1);
        stack.push(at);
        for &to in next.get(&at).map(|m| m.keys().collect::<Vec<_>>()).unwrap_or_default() {
            match state.get(&to) {
                Some(1) => {
                    let start = stack.iter().position(|&f| f == to).unwrap_or(0);
                    return Some(stack[start..].iter().copied().chain([to]).collect());
                }
                Some(_) => {}
                None => {
                    if let Some(cycle) = visit(to, next, state, stack) {
                        return Some(cycle);
                    }
                }
            }
        }
        stack.pop();
        state.insert(at, 2);
        None
    }
    let mut state = BTreeMap::new();
    for start in 0..sources.len() {
        if state.contains_key(&start) {
            continue;
        }
        if let Some(cycle) = visit(start, &next, &mut state, &mut Vec::new()) {
            let steps: Vec<String> = cycle
                .windows(2)
                .map(|w| {
                    let (line, text) = &next[&w[0]][&w[1]];
                    format!("{}:{line} → {}: {text}", name(&sources[w[0]]), name(&sources[w[1]]))
                })
                .collect();
            panic!("files that depend on each other:\n{}", steps.join("\n"));
        }
    }
}

#[test]
fn the_terminal_is_reached_only_from_the_ui_and_clap_only_from_the_command_line() {
    let mut wrong = Vec::new();
    for s in sources() {
        let top = s.module.first().map(String::as_str).unwrap_or("");
        let frame_writer = s.module == ["replay", "frames"];
        for (n, line) in &s.code {
            for (krate, allowed) in [
                ("ratatui", top == "ui" || frame_writer),
                ("crossterm", top == "ui"),
                ("clap", top == "cli" || s.path.ends_with("main.rs")),
            ] {
                let used = line.contains(&format!("{krate}::")) || line.contains(&format!("use {krate}"));
                if used && !allowed {
                    wrong.push(format!("{}:{n}: {krate} outside its layer: {}", name(&s), line.trim()));
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Files longer than this say at their top why they are.
const LONG_FILE: usize = 400;

#[test]
fn a_long_file_says_why_it_is_long() {
    let long: Vec<String> = sources()
        .iter()
        .filter(|s| s.lines > LONG_FILE)
        .filter(|s| !s.text.lines().take(12).any(|l| l.contains("Longer than 400 lines")))
        .map(|s| format!("{} ({} lines)", name(s), s.lines))
        .collect();
    assert!(long.is_empty(), "files over {LONG_FILE} lines without a reason at their top: {long:?}");
}

#[test]
fn the_checker_sees_imports_of_every_form() {
    let children: BTreeSet<String> = ["record".to_string()].into();
    let module = vec!["engine".to_string(), "episode".to_string()];
    let found = paths("use crate::{ids::StateId, memory::{TableKind, WorkingMemory}};", &module, &children);
    assert_eq!(found, vec![vec!["ids", "StateId"], vec!["memory", "TableKind"], vec!["memory", "WorkingMemory"]]);
    let found = paths("let x = super::setup::Setup::new(crate::rng::run_seed(1, 2));", &module, &children);
    assert_eq!(found, vec![vec!["engine", "setup", "Setup", "new"], vec!["rng", "run_seed"]]);
    assert_eq!(
        paths("use record::Counters;", &module, &children),
        vec![vec!["engine", "episode", "record", "Counters"]]
    );
    assert!(paths(&strip("// crate::ui is mentioned in a comment"), &module, &children).is_empty());
    assert!(paths(&strip(r#"let s = "crate::ui";"#), &module, &children).is_empty());
    assert!(is_facade("pub use record::{Counters, LayerEnd};", &children));
}
