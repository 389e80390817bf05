//! The module layers of docs/architecture.md, checked on the parsed source (`syn`): every path
//! a module names — in a `use`, inline, inside a macro's tokens (a `macro_rules!` body with its
//! `$crate::`), through an alias of the crate (`use crate as x`, `extern crate self as x`) or a
//! re-export — is resolved to the module it lands in. Between sibling modules (`ui::app` and
//! `ui::view`, `engine` and `metrics`) the dependencies form no loop, no top-level module
//! depends on a higher layer, nothing imports the whole crate (`use crate::*`), terminal crates
//! stay in the UI, clap stays in the command line, and a long file says why it is long. Test
//! modules are checked like any other code.
//!
//! The layer list is read from docs/architecture.md itself (the block between the
//! `layers:begin` and `layers:end` markers), so the document and the code cannot drift apart.
//! The lab's `src/` is scanned and, once it exists, the core crate's `core/src/`: its modules
//! have the same top-level names, so `crate::engine` in either means the module `engine`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};
use syn::visit::{self, Visit};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The source folders scanned: the lab's, and the core crate's when it has been split off.
const SOURCE_DIRS: [&str; 2] = ["src", "core/src"];

/// The names by which the crates' roots are reached from outside them.
const CRATE_NAMES: [&str; 2] = ["cll_lab", "cll_core"];

type Module = Vec<String>;

/// Layer number of each top-level module, from the document.
fn layers() -> BTreeMap<String, usize> {
    let doc = std::fs::read_to_string(Path::new(ROOT).join("docs/architecture.md")).unwrap();
    let block = doc.split("<!-- layers:begin -->").nth(1).unwrap().split("<!-- layers:end -->").next().unwrap();
    let mut out = BTreeMap::new();
    for line in block.lines() {
        // `| 4 | `engine` | ... |`: the layer number, then the modules in backticks.
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let Some(Ok(layer)) = cells.get(1).map(|c| c.parse::<usize>()) else { continue };
        for module in cells[2].split('`').skip(1).step_by(2) {
            out.insert(module.to_string(), layer);
        }
    }
    assert!(out.len() > 10, "no layer table found in docs/architecture.md: {out:?}");
    out
}

/// A source file: its name for messages, its module path (`engine/episode.rs` is
/// `engine::episode`), its text.
struct Source {
    name: String,
    module: Module,
    text: String,
}

impl Source {
    /// `relative` is the path under the crate's `src/`.
    fn new(name: String, relative: &Path, text: String) -> Self {
        let mut module: Module =
            relative.iter().map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
        if matches!(module.last().map(String::as_str), Some("mod" | "lib" | "main")) {
            module.pop();
        }
        Self { name, module, text }
    }

    /// The binary's root: a crate of its own that uses the library from outside.
    fn is_binary(&self) -> bool {
        self.name.ends_with("src/main.rs")
    }

    fn line(&self, n: usize) -> &str {
        self.text.lines().nth(n.saturating_sub(1)).unwrap_or("").trim()
    }
}

fn sources() -> Vec<Source> {
    let mut out = Vec::new();
    for dir in SOURCE_DIRS {
        let base = Path::new(ROOT).join(dir);
        if !base.is_dir() {
            continue;
        }
        let mut stack = vec![base.clone()];
        while let Some(at) = stack.pop() {
            for entry in std::fs::read_dir(&at).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).unwrap();
                    let name = path.strip_prefix(ROOT).unwrap().display().to_string();
                    out.push(Source::new(name, path.strip_prefix(&base).unwrap(), text));
                }
            }
        }
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// A path as written (`super::view::rows`, `$crate::ui::App`, `root::ui`), in the module that
/// wrote it.
#[derive(Clone, Debug)]
struct Written {
    module: Module,
    segments: Vec<String>,
    /// `use a::*`.
    glob: bool,
    source: usize,
    line: usize,
}

/// What a module's code can name without a prefix.
#[derive(Default, Debug)]
struct Namespace {
    children: BTreeSet<String>,
    items: BTreeSet<String>,
    /// `use a::b` binds `b`, `use a::b as c` binds `c`.
    imports: BTreeMap<String, Vec<Written>>,
    globs: Vec<Written>,
}

impl Namespace {
    fn names(&self, name: &str) -> bool {
        self.children.contains(name) || self.items.contains(name) || self.imports.contains_key(name)
    }
}

/// Everything read from the sources: each module's namespace and every path named.
#[derive(Default)]
struct Crate {
    spaces: BTreeMap<Module, Namespace>,
    paths: Vec<Written>,
    /// `extern crate self as x`: `x::` means the crate's root anywhere in it.
    aliases: BTreeSet<String>,
}

/// Reads one file's items into the crate, entering inline modules (`mod tests { … }`).
struct Reader<'a> {
    krate: &'a mut Crate,
    source: usize,
    module: Module,
}

impl Reader<'_> {
    fn space(&mut self) -> &mut Namespace {
        self.krate.spaces.entry(self.module.clone()).or_default()
    }

    fn written(&self, segments: Vec<String>, line: usize) -> Written {
        Written { module: self.module.clone(), segments, glob: false, source: self.source, line }
    }

    fn tokens(&mut self, tokens: TokenStream) {
        let mut found = Vec::new();
        token_paths(tokens, 2, &mut found);
        for (segments, line) in found {
            let path = self.written(segments, line);
            self.krate.paths.push(path);
        }
    }
}

fn line_of(span: proc_macro2::Span) -> usize {
    span.start().line
}

impl<'ast> Visit<'ast> for Reader<'_> {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        let name = match item {
            syn::Item::Const(i) => Some(&i.ident),
            syn::Item::Enum(i) => Some(&i.ident),
            syn::Item::Fn(i) => Some(&i.sig.ident),
            syn::Item::Macro(i) => i.ident.as_ref(),
            syn::Item::Static(i) => Some(&i.ident),
            syn::Item::Struct(i) => Some(&i.ident),
            syn::Item::Trait(i) => Some(&i.ident),
            syn::Item::TraitAlias(i) => Some(&i.ident),
            syn::Item::Type(i) => Some(&i.ident),
            syn::Item::Union(i) => Some(&i.ident),
            _ => None,
        };
        if let Some(name) = name {
            let name = name.to_string();
            self.space().items.insert(name);
        }
        visit::visit_item(self, item);
    }

    fn visit_item_mod(&mut self, item: &'ast syn::ItemMod) {
        let name = item.ident.to_string();
        self.space().children.insert(name.clone());
        for attr in &item.attrs {
            self.visit_attribute(attr);
        }
        if let Some((_, items)) = &item.content {
            self.module.push(name);
            for i in items {
                self.visit_item(i);
            }
            self.module.pop();
        }
    }

    fn visit_item_use(&mut self, item: &'ast syn::ItemUse) {
        let mut flat = Vec::new();
        flatten(&item.tree, Vec::new(), &mut flat);
        for (segments, bound, glob, line) in flat {
            let mut path = self.written(segments, line);
            path.glob = glob;
            self.krate.paths.push(path.clone());
            if glob {
                self.space().globs.push(path);
            } else if let Some(name) = bound.filter(|n| n != "_") {
                self.space().imports.entry(name).or_default().push(path);
            }
        }
    }

    fn visit_item_extern_crate(&mut self, item: &'ast syn::ItemExternCrate) {
        let name = item.ident.to_string();
        let line = line_of(item.ident.span());
        if name == "self" {
            if let Some((_, alias)) = &item.rename {
                self.krate.aliases.insert(alias.to_string());
            }
        } else {
            let path = self.written(vec![name], line);
            self.krate.paths.push(path);
        }
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        // `::ratatui::Frame` names a crate even with one segment after the colons.
        if path.segments.len() >= 2 || path.leading_colon.is_some() {
            let segments = path.segments.iter().map(|s| s.ident.to_string()).collect();
            let written = self.written(segments, line_of(path.segments[0].ident.span()));
            self.krate.paths.push(written);
        }
        visit::visit_path(self, path);
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        // The tokens of `format!(…)`, `vec![…]` and a `macro_rules!` body are not parsed as
        // Rust: the paths in them are found in the tokens.
        self.tokens(mac.tokens.clone());
        visit::visit_macro(self, mac);
    }

    fn visit_attribute(&mut self, attr: &'ast syn::Attribute) {
        if let syn::Meta::List(list) = &attr.meta {
            self.tokens(list.tokens.clone());
        }
        visit::visit_attribute(self, attr);
    }
}

/// A `use` tree as paths: `(segments, the name bound, a glob, line)`.
fn flatten(tree: &syn::UseTree, prefix: Vec<String>, out: &mut Vec<(Vec<String>, Option<String>, bool, usize)>) {
    let with = |ident: &syn::Ident| {
        let mut p = prefix.clone();
        if ident != "self" {
            p.push(ident.to_string());
        }
        p
    };
    match tree {
        syn::UseTree::Path(p) => flatten(&p.tree, with(&p.ident), out),
        syn::UseTree::Name(n) => {
            let segments = with(&n.ident);
            let bound = segments.last().cloned();
            out.push((segments, bound, false, line_of(n.ident.span())));
        }
        syn::UseTree::Rename(r) => {
            out.push((with(&r.ident), Some(r.rename.to_string()), false, line_of(r.ident.span())))
        }
        syn::UseTree::Glob(g) => out.push((prefix, None, true, line_of(g.star_token.spans[0]))),
        syn::UseTree::Group(g) => {
            for t in &g.items {
                flatten(t, prefix.clone(), out);
            }
        }
    }
}

/// `::` at `i`.
fn colons_at(tokens: &[TokenTree], i: usize) -> bool {
    matches!(
        (tokens.get(i), tokens.get(i + 1)),
        (Some(TokenTree::Punct(a)), Some(TokenTree::Punct(b)))
            if a.as_char() == ':' && a.spacing() == Spacing::Joint && b.as_char() == ':'
    )
}

/// The paths of at least `shortest` segments in a token stream: `a::b::c`, `$crate::a::b`,
/// `a::{b, c::d}` (one path per part), in every nested group.
fn token_paths(tokens: TokenStream, shortest: usize, found: &mut Vec<(Vec<String>, usize)>) {
    let tokens: Vec<TokenTree> = tokens.into_iter().collect();
    let mut i = 0;
    while i < tokens.len() {
        let continues = i >= 2 && colons_at(&tokens, i - 2);
        let (mut segments, line, mut at) = match &tokens[i] {
            TokenTree::Punct(p) if p.as_char() == '$' => match tokens.get(i + 1) {
                Some(TokenTree::Ident(id)) if id == "crate" => (vec!["$crate".to_string()], line_of(p.span()), i + 2),
                _ => {
                    // `$name::…`: a path whose start is given at each use.
                    i += 2;
                    continue;
                }
            },
            TokenTree::Ident(id) if !continues => (vec![id.to_string()], line_of(id.span()), i + 1),
            TokenTree::Group(g) => {
                token_paths(g.stream(), shortest, found);
                i += 1;
                continue;
            }
            _ => {
                i += 1;
                continue;
            }
        };
        let mut grouped = false;
        while colons_at(&tokens, at) {
            match tokens.get(at + 2) {
                Some(TokenTree::Ident(id)) => {
                    if id != "self" {
                        segments.push(id.to_string());
                    }
                    at += 3;
                }
                Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => {
                    for part in split_commas(g.stream()) {
                        let mut inner = Vec::new();
                        token_paths(part, 1, &mut inner);
                        for (tail, line) in inner {
                            let tail = tail.into_iter().filter(|s| s != "self");
                            found.push((segments.iter().cloned().chain(tail).collect(), line));
                        }
                    }
                    grouped = true;
                    at += 3;
                    break;
                }
                _ => break,
            }
        }
        if !grouped && segments.len() >= shortest {
            found.push((segments, line));
        }
        i = at;
    }
}

fn split_commas(tokens: TokenStream) -> Vec<TokenStream> {
    let mut parts = vec![Vec::new()];
    for t in tokens {
        match &t {
            TokenTree::Punct(p) if p.as_char() == ',' => parts.push(Vec::new()),
            _ => parts.last_mut().unwrap().push(t),
        }
    }
    parts.into_iter().filter(|p| !p.is_empty()).map(TokenStream::from_iter).collect()
}

/// Bound on following imports through imports (`use super::*` in a child of a module that
/// imports its child).
const DEPTH: usize = 16;

impl Crate {
    fn read(sources: &[Source]) -> Self {
        let mut krate = Crate::default();
        for (n, s) in sources.iter().enumerate() {
            if s.is_binary() {
                continue;
            }
            // A file is a child of the module above it, declared or not.
            for depth in 0..s.module.len() {
                let parent = s.module[..depth].to_vec();
                krate.spaces.entry(parent).or_default().children.insert(s.module[depth].clone());
            }
            let file = syn::parse_file(&s.text).unwrap_or_else(|e| panic!("{}: {e}", s.name));
            let mut reader = Reader { krate: &mut krate, source: n, module: s.module.clone() };
            reader.space();
            reader.visit_file(&file);
        }
        krate
    }

    /// The path from the crate's root, or `None` for a path outside the crate (`std::fmt`, a
    /// local variable's field).
    fn absolute(&self, path: &Written) -> Option<Vec<String>> {
        let first = path.segments.first()?.as_str();
        let rest = || path.segments[1..].to_vec();
        Some(match first {
            "crate" | "$crate" => rest(),
            _ if CRATE_NAMES.contains(&first) || self.aliases.contains(first) => rest(),
            "self" => [path.module.clone(), rest()].concat(),
            "super" => {
                let ups = path.segments.iter().take_while(|s| *s == "super").count();
                let base = path.module[..path.module.len().saturating_sub(ups)].to_vec();
                [base, path.segments[ups..].to_vec()].concat()
            }
            name if self.spaces.get(&path.module).is_some_and(|s| s.names(name)) => {
                [path.module.clone(), path.segments.clone()].concat()
            }
            _ => return None,
        })
    }

    /// The module an absolute path lands in, through imports and re-exports.
    fn resolve(&self, path: &[String], depth: usize) -> Module {
        let mut module = Vec::new();
        for (i, segment) in path.iter().enumerate() {
            let Some(space) = self.spaces.get(&module) else { break };
            if space.children.contains(segment) {
                module.push(segment.clone());
                continue;
            }
            if space.items.contains(segment) || depth >= DEPTH {
                break;
            }
            if let Some(imports) = space.imports.get(segment) {
                for import in imports {
                    if let Some(target) = self.absolute(import) {
                        return self.resolve(&[target, path[i + 1..].to_vec()].concat(), depth + 1);
                    }
                }
                break;
            }
            for glob in &space.globs {
                let Some(target) = self.absolute(glob) else { continue };
                let from = self.resolve(&target, depth + 1);
                if from != module && self.spaces.get(&from).is_some_and(|s| s.names(segment)) {
                    return self.resolve(&[from, path[i..].to_vec()].concat(), depth + 1);
                }
            }
            break;
        }
        module
    }
}

/// A dependency of one module on a sibling, with the first place that makes it.
#[derive(Debug)]
struct Edge {
    from: Module,
    to: Module,
    at: Written,
}

/// The checks' findings, as messages naming the file and line.
#[derive(Default, Debug)]
struct Findings {
    upward: Vec<String>,
    cycle: Option<Vec<String>>,
    whole_crate: Vec<String>,
    outside_layers: Vec<String>,
    crates: Vec<String>,
}

impl Findings {
    fn all(&self) -> Vec<String> {
        let mut out = self.upward.clone();
        out.extend(self.cycle.iter().flatten().cloned());
        out.extend(self.whole_crate.iter().cloned());
        out.extend(self.outside_layers.iter().cloned());
        out.extend(self.crates.iter().cloned());
        out
    }
}

fn show(m: &[String]) -> String {
    if m.is_empty() { "the crate".to_string() } else { m.join("::") }
}

fn at(sources: &[Source], w: &Written) -> String {
    let s = &sources[w.source];
    format!("{}:{}: {}", s.name, w.line, s.line(w.line))
}

fn check(sources: &[Source], layers: &BTreeMap<String, usize>) -> Findings {
    let krate = Crate::read(sources);
    let mut findings = Findings::default();
    let mut edges: BTreeMap<(Module, Module), Written> = BTreeMap::new();
    for path in &krate.paths {
        let Some(absolute) = krate.absolute(path) else { continue };
        let to = krate.resolve(&absolute, 0);
        if path.glob && to.is_empty() {
            findings.whole_crate.push(format!("{}: imports every module of the crate", at(sources, path)));
        }
        let shared = path.module.iter().zip(&to).take_while(|(a, b)| a == b).count();
        if path.module.len() > shared && to.len() > shared {
            let key = (path.module[..=shared].to_vec(), to[..=shared].to_vec());
            edges.entry(key).or_insert_with(|| path.clone());
        }
    }
    let edges: Vec<Edge> = edges.into_iter().map(|((from, to), at)| Edge { from, to, at }).collect();
    let mut unlayered = BTreeSet::new();
    for top in krate.spaces.get(&Vec::new()).map(|s| s.children.clone()).unwrap_or_default() {
        if !layers.contains_key(&top) {
            unlayered.insert(top);
        }
    }
    for top in unlayered {
        findings.outside_layers.push(format!("module `{top}` is in no layer of docs/architecture.md"));
    }
    for e in edges.iter().filter(|e| e.from.len() == 1) {
        if let (Some(a), Some(b)) = (layers.get(&e.from[0]), layers.get(&e.to[0]))
            && b > a
        {
            let s = &sources[e.at.source];
            findings.upward.push(format!(
                "{}:{}: `{}` (layer {a}) depends on `{}` (layer {b}): {}",
                s.name,
                e.at.line,
                e.from[0],
                e.to[0],
                s.line(e.at.line)
            ));
        }
    }
    findings.cycle = cycle(&edges)
        .map(|c| c.iter().map(|e| format!("{} → {}: {}", show(&e.from), show(&e.to), at(sources, &e.at))).collect());
    findings.crates = crates_outside_their_layer(sources, &krate);
    findings
}

/// A loop of dependencies between sibling modules, edge by edge.
fn cycle(edges: &[Edge]) -> Option<Vec<&Edge>> {
    let mut next: BTreeMap<&Module, Vec<&Edge>> = BTreeMap::new();
    for e in edges {
        next.entry(&e.from).or_default().push(e);
    }
    // A depth-first search for an edge back into the path walked.
    fn visit<'a>(
        at: &'a Module,
        next: &BTreeMap<&'a Module, Vec<&'a Edge>>,
        state: &mut BTreeMap<&'a Module, u8>,
        walked: &mut Vec<&'a Edge>,
    ) -> Option<Vec<&'a Edge>> {
        state.insert(at, 1);
        for &e in next.get(at).map(Vec::as_slice).unwrap_or_default() {
            walked.push(e);
            match state.get(&e.to) {
                Some(1) => {
                    let start = walked.iter().position(|w| w.from == e.to).unwrap_or(0);
                    return Some(walked[start..].to_vec());
                }
                Some(_) => {}
                None => {
                    if let Some(found) = visit(&e.to, next, state, walked) {
                        return Some(found);
                    }
                }
            }
            walked.pop();
        }
        state.insert(at, 2);
        None
    }
    let mut state = BTreeMap::new();
    for e in edges {
        if !state.contains_key(&e.from)
            && let Some(found) = visit(&e.from, &next, &mut state, &mut Vec::new())
        {
            return Some(found);
        }
    }
    None
}

/// Terminal crates only in the UI (ratatui also in the frame writer), clap only in the command
/// line and the binary.
fn crates_outside_their_layer(sources: &[Source], krate: &Crate) -> Vec<String> {
    let mut wrong = Vec::new();
    let mut check = |source: usize, module: &[String], first: &str, line: usize| {
        let top = module.first().map(String::as_str).unwrap_or("");
        let allowed = match first {
            "ratatui" => top == "ui" || module.starts_with(&["replay".to_string(), "frames".to_string()]),
            "crossterm" => top == "ui",
            "clap" | "clap_complete" | "clap_mangen" => top == "cli" || sources[source].is_binary(),
            _ => return,
        };
        if !allowed {
            let w = Written { module: module.to_vec(), segments: Vec::new(), glob: false, source, line };
            wrong.push(format!("{}: {first} outside its layer", at(sources, &w)));
        }
    };
    for path in &krate.paths {
        if let Some(first) = path.segments.first()
            && krate.absolute(path).is_none()
        {
            check(path.source, &path.module, first, path.line);
        }
    }
    // The binary is not read into the crate: its paths are checked on their own.
    for (n, s) in sources.iter().enumerate().filter(|(_, s)| s.is_binary()) {
        let mut single = Crate::default();
        let file = syn::parse_file(&s.text).unwrap_or_else(|e| panic!("{}: {e}", s.name));
        Reader { krate: &mut single, source: n, module: Vec::new() }.visit_file(&file);
        for path in &single.paths {
            check(n, &[], &path.segments[0], path.line);
        }
    }
    wrong
}

/// The findings on the lab's own sources, read once for the tests below.
fn findings() -> &'static Findings {
    static FINDINGS: std::sync::OnceLock<Findings> = std::sync::OnceLock::new();
    FINDINGS.get_or_init(|| check(&sources(), &layers()))
}

#[test]
fn every_import_points_down_the_layers() {
    let findings = findings();
    assert!(findings.outside_layers.is_empty(), "{}", findings.outside_layers.join("\n"));
    assert!(findings.whole_crate.is_empty(), "{}", findings.whole_crate.join("\n"));
    assert!(findings.upward.is_empty(), "imports against the layer order:\n{}", findings.upward.join("\n"));
}

#[test]
fn the_built_in_domains_sit_above_the_scenario_types_with_the_domain_trait_below() {
    let layers = layers();
    let at = |m: &str| layers.get(m).copied().unwrap_or_else(|| panic!("`{m}` is not in the layer table"));
    assert!(at("domains") < at("scenario"), "{layers:?}");
    assert!(at("scenario") < at("builtin") && at("builtin") < at("engine"), "{layers:?}");
}

#[test]
fn no_two_modules_depend_on_each_other() {
    if let Some(cycle) = &findings().cycle {
        panic!("modules that depend on each other:\n{}", cycle.join("\n"));
    }
}

#[test]
fn the_terminal_is_reached_only_from_the_ui_and_clap_only_from_the_command_line() {
    let findings = findings();
    assert!(findings.crates.is_empty(), "{}", findings.crates.join("\n"));
}

/// Files longer than this say at their top why they are.
const LONG_FILE: usize = 400;

#[test]
fn a_long_file_says_why_it_is_long() {
    let long: Vec<String> = sources()
        .iter()
        .filter(|s| s.text.lines().count() > LONG_FILE)
        .filter(|s| !s.text.lines().take(12).any(|l| l.contains("Longer than 400 lines")))
        .map(|s| format!("{} ({} lines)", s.name, s.text.lines().count()))
        .collect();
    assert!(long.is_empty(), "files over {LONG_FILE} lines without a reason at their top: {long:?}");
}

// ---------------------------------------------------------------------------------------------
// The checker on small crates, one per form a dependency can take.

/// `engine` (layer 4) under `ui` (layer 7), with `ui::draw` to reach for.
fn case(files: &[(&str, &str)]) -> Findings {
    let layers: BTreeMap<String, usize> =
        [("ids", 0), ("engine", 4), ("ui", 7)].into_iter().map(|(m, l)| (m.to_string(), l)).collect();
    let mut sources = vec![Source::new("src/ui/mod.rs".into(), Path::new("ui/mod.rs"), "pub fn draw() {}".into())];
    for (path, text) in files {
        sources.push(Source::new(format!("src/{path}"), Path::new(path), text.to_string()));
    }
    check(&sources, &layers)
}

/// The engine is caught depending on the UI, at `line` of its file.
fn caught_upward(findings: &Findings, line: usize) {
    assert_eq!(findings.upward.len(), 1, "{findings:?}");
    let found = &findings.upward[0];
    assert!(found.contains(&format!(":{line}: ")), "{found}");
    assert!(found.contains("`engine` (layer 4) depends on `ui` (layer 7)"), "{found}");
}

#[test]
fn the_checker_reads_code_after_a_test_module_and_in_it() {
    let after = "#[cfg(test)]\nmod tests {}\n\npub fn step() {\n    crate::ui::draw();\n}\n";
    caught_upward(&case(&[("engine/mod.rs", after)]), 5);
    let inside = "pub fn step() {}\n\n#[cfg(test)]\nmod tests {\n    use crate::ui::draw;\n}\n";
    caught_upward(&case(&[("engine/mod.rs", inside)]), 5);
}

#[test]
fn the_checker_reads_an_import_built_by_a_macro() {
    let text =
        "macro_rules! bring {\n    ($name:ident) => {\n        use crate::ui::$name;\n    };\n}\nbring!(draw);\n";
    caught_upward(&case(&[("engine/mod.rs", text)]), 3);
}

#[test]
fn the_checker_reads_an_exported_macros_crate_paths() {
    let text = "#[macro_export]\nmacro_rules! show {\n    () => {\n        $crate::ui::draw()\n    };\n}\n";
    caught_upward(&case(&[("engine/mod.rs", text)]), 4);
}

#[test]
fn the_checker_follows_the_crate_under_another_name() {
    let text = "use crate as root;\n\npub fn step() {\n    root::ui::draw();\n}\n";
    let findings = case(&[("engine/mod.rs", text)]);
    assert!(findings.upward.iter().any(|f| f.contains(":4: ") && f.contains("depends on `ui`")), "{findings:?}");
}

#[test]
fn the_checker_follows_the_crate_named_by_extern_crate_self() {
    let lib = "extern crate self as lab;\npub mod engine;\npub mod ui;\n";
    let engine = "pub fn step() {\n    lab::ui::draw();\n}\n";
    caught_upward(&case(&[("lib.rs", lib), ("engine/mod.rs", engine)]), 2);
}

#[test]
fn the_checker_refuses_an_import_of_the_whole_crate() {
    let findings = case(&[("engine/mod.rs", "use crate::*;\n\npub fn step() {\n    draw();\n}\n")]);
    assert_eq!(findings.whole_crate.len(), 1, "{findings:?}");
    assert!(findings.whole_crate[0].contains("src/engine/mod.rs:1: use crate::*;"), "{findings:?}");
}

#[test]
fn the_checker_reads_an_import_over_several_lines() {
    let text = "pub(super) use crate::{\n    ids::Id,\n    ui::draw,\n};\n";
    let findings = case(&[("ids.rs", "pub struct Id;"), ("engine/episode.rs", text)]);
    caught_upward(&findings, 3);
}

#[test]
fn the_checker_finds_a_loop_between_sibling_modules_through_their_files() {
    // No two files import each other: `app::navigate` uses `view`, `view::panel` uses `app`.
    let findings = case(&[
        ("ui/app/mod.rs", "mod navigate;\npub struct App;\n"),
        ("ui/app/navigate.rs", "use crate::ui::view::rows;\n"),
        ("ui/view/mod.rs", "mod panel;\npub fn rows() {}\n"),
        ("ui/view/panel.rs", "use crate::ui::app::App;\n"),
    ]);
    let cycle = findings.cycle.expect("a loop");
    assert_eq!(cycle.len(), 2, "{cycle:?}");
    assert!(cycle.iter().any(|e| e.starts_with("ui::app → ui::view: src/ui/app/navigate.rs:1:")), "{cycle:?}");
    assert!(cycle.iter().any(|e| e.starts_with("ui::view → ui::app: src/ui/view/panel.rs:1:")), "{cycle:?}");
}

#[test]
fn the_checker_passes_imports_down_the_layers_and_within_a_module() {
    let findings = case(&[
        (
            "ids.rs",
            "pub struct Id;\n#[macro_export]\nmacro_rules! id {\n    () => {\n        $crate::ids::Id\n    };\n}\n",
        ),
        ("engine/mod.rs", "mod record;\npub use record::Counters;\nuse crate::ids::{self, Id};\n"),
        (
            "engine/record.rs",
            "use super::super::ids::Id;\npub struct Counters(Id);\n\n#[cfg(test)]\nmod tests {\n    use super::*;\n    use crate::engine::Counters as C;\n}\n",
        ),
        (
            "ui/mod.rs",
            "use crate::engine::Counters;\nuse cll_lab::ids::Id;\npub fn draw() { let _ = format!(\"{:?}\", crate::engine::record::Counters::default()); }\n",
        ),
    ]);
    assert!(findings.all().is_empty(), "{findings:?}");
    // The same engine, once it reaches back up through a re-export, is caught.
    let findings = case(&[("engine/mod.rs", "use crate::Drawn;\n"), ("lib.rs", "pub use ui::draw as Drawn;\n")]);
    caught_upward(&findings, 1);
}
