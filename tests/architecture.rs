//! The structure of `src/`, checked: the `use crate::` graph between top-level modules follows
//! the declared layering (so it has no cycles), the files of `experiment/` import one another
//! without cycles, only the binary prints or exits, and files and functions stay short.
//! docs/design.md describes the layers.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The library's top-level modules, lowest layer first. A module may import only from
/// strictly lower layers.
const LAYERS: &[&[&str]] = &[
    &["params", "rng", "angles", "geometry", "draw"],
    &["object"],
    &["grading", "hand", "learn", "vision"],
    &["world"],
    &["haptics", "render"],
    &["cue", "reach"],
    &["scene"],
    &["experiment"],
];

/// Longest file (lines) and function (lines, signature to closing brace).
const MAX_FILE_LINES: usize = 400;
const MAX_FN_LINES: usize = 80;

/// Files over the limits that belong to work in progress elsewhere (`world/`, `vision/`),
/// listed so that they are known; the test fails when one of them is back within the limits
/// (remove it here) and for any other file.
const KNOWN_LONG_FILES: &[&str] = &[];
const KNOWN_LONG_FNS: &[&str] = &[];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// `src/`-relative path with `/` separators.
fn rel(p: &Path) -> String {
    p.strip_prefix(src()).unwrap().to_string_lossy().replace('\\', "/")
}

/// Whether the file belongs to the binary (main.rs and its `cli/` modules).
fn is_binary(rel: &str) -> bool {
    rel == "main.rs" || rel.starts_with("cli/")
}

/// The top-level module a library file belongs to (`None` for lib.rs and the binary).
fn top_module(rel: &str) -> Option<String> {
    if rel == "lib.rs" || is_binary(rel) {
        return None;
    }
    Some(rel.split('/').next().unwrap().trim_end_matches(".rs").to_string())
}

/// The code of a line: without its `//` comment (string literals are not parsed: a `//`
/// inside one only shortens what is scanned).
fn code(line: &str) -> &str {
    line.find("//").map_or(line, |i| &line[..i])
}

/// The names that follow `prefix` in `text`, e.g. `crate::` followed by `hand` or by a
/// group `{hand::X, world}`.
fn names_after(text: &str, prefix: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    let mut rest = text;
    while let Some(i) = rest.find(prefix) {
        rest = &rest[i + prefix.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // Top-level items of the group: split at depth-0 commas.
            let mut depth = 0;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.insert(ident(item.trim()));
                        item.clear();
                        continue;
                    }
                    _ => {}
                }
                item.push(c);
            }
            out.insert(ident(item.trim()));
        } else {
            out.insert(ident(rest));
        }
    }
    out.retain(|s| !s.is_empty() && s != "self");
    out
}

/// The whole file's code (comments dropped), on one line per source line.
fn file_code(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap().lines().map(code).collect::<Vec<_>>().join("\n")
}

fn layer_of(module: &str) -> usize {
    LAYERS
        .iter()
        .position(|l| l.contains(&module))
        .unwrap_or_else(|| panic!("src/{module}: not in LAYERS of tests/architecture.rs; give it a layer"))
}

#[test]
fn modules_import_only_from_lower_layers() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut bad = Vec::new();
    for f in &files {
        let r = rel(f);
        let Some(from) = top_module(&r) else { continue };
        for to in names_after(&file_code(f), "crate::") {
            if to == from {
                continue;
            }
            edges.entry(from.clone()).or_default().insert(to.clone());
            if layer_of(&to) >= layer_of(&from) {
                bad.push(format!("src/{r} imports crate::{to} (layer {} ≥ {})", layer_of(&to), layer_of(&from)));
            }
        }
    }
    assert!(bad.is_empty(), "imports against the layering:\n{}", bad.join("\n"));
    assert!(edges.contains_key("experiment") && edges.contains_key("scene"), "the parser found no imports");
}

/// A cycle in `graph`, as the path around it.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(n) {
            Some(1) => {
                let start = path.iter().position(|p| p == n).unwrap();
                let mut cycle = path[start..].to_vec();
                cycle.push(n.to_string());
                return Some(cycle);
            }
            Some(_) => return None,
            None => {}
        }
        state.insert(n.to_string(), 1);
        path.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, g, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    graph.keys().find_map(|n| visit(n, graph, &mut state, &mut Vec::new()))
}

#[test]
fn the_files_of_each_module_import_one_another_without_cycles() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let mut graphs: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for f in &files {
        let r = rel(f);
        let Some(module) = top_module(&r) else { continue };
        let Some(name) = r.strip_prefix(&format!("{module}/")).map(|n| n.trim_end_matches(".rs").to_string()) else {
            continue;
        };
        if name == "mod" {
            continue;
        }
        let text = file_code(f);
        let mut deps = names_after(&text, "super::");
        deps.extend(names_after(&text, &format!("crate::{module}::")));
        deps.retain(|d| d != &name && src().join(&module).join(format!("{d}.rs")).exists());
        graphs.entry(module).or_default().insert(name, deps);
    }
    assert!(graphs.contains_key("experiment"), "no files found");
    let cycles: Vec<String> = graphs
        .iter()
        .filter_map(|(module, g)| find_cycle(g).map(|c| format!("src/{module}/: {}", c.join(" → "))))
        .collect();
    assert!(cycles.is_empty(), "import cycles between files:\n{}", cycles.join("\n"));
}

#[test]
fn only_the_binary_prints_or_exits() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let forbidden = ["println!", "eprintln!", "print!", "eprint!", "dbg!", "process::exit"];
    let mut bad = Vec::new();
    for f in &files {
        let r = rel(f);
        if is_binary(&r) {
            continue;
        }
        for (i, line) in std::fs::read_to_string(f).unwrap().lines().enumerate() {
            let c = code(line);
            for word in forbidden {
                let at = c.match_indices(word).any(|(j, _)| {
                    // `print!` inside `eprint!`/`println!` is counted under those names.
                    !(word == "print!" && j > 0 && c.as_bytes()[j - 1] == b'e')
                });
                if at {
                    bad.push(format!("src/{r}:{}: {}", i + 1, line.trim()));
                }
            }
        }
    }
    assert!(bad.is_empty(), "printing or exiting below the binary:\n{}", bad.join("\n"));
}

/// Functions longer than [`MAX_FN_LINES`] in `text`, as their names: from a line that
/// declares `fn name` to the line where its braces close (braces in string and character
/// literals are skipped).
fn long_functions(text: &str) -> Vec<(String, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let c = code(lines[i]);
        let Some(at) = c.find("fn ").filter(|&j| j == 0 || !c.as_bytes()[j - 1].is_ascii_alphanumeric()) else {
            i += 1;
            continue;
        };
        let name: String = c[at + 3..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        let (mut depth, mut opened, mut j) = (0i64, false, i);
        // Brackets and parentheses of the signature: a `;` inside them (`[f64; 2]`) does not
        // end a bodiless declaration.
        let mut nested = 0i64;
        'scan: while j < lines.len() {
            let mut in_str = false;
            let mut prev = ' ';
            for ch in code(lines[j]).chars() {
                match ch {
                    '"' if prev != '\\' && prev != '\'' => in_str = !in_str,
                    '{' if !in_str && prev != '\'' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' if !in_str && prev != '\'' => depth -= 1,
                    '(' | '[' if !in_str && prev != '\'' => nested += 1,
                    ')' | ']' if !in_str && prev != '\'' => nested -= 1,
                    ';' if !in_str && !opened && depth == 0 && nested == 0 => break 'scan,
                    _ => {}
                }
                prev = ch;
            }
            if opened && depth <= 0 {
                break;
            }
            j += 1;
        }
        let len = j - i + 1;
        if opened && len > MAX_FN_LINES {
            out.push((name, len));
        }
        i += 1;
    }
    out
}

#[test]
fn files_and_functions_stay_short() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let (mut bad, mut known) = (Vec::new(), Vec::new());
    for f in &files {
        let r = rel(f);
        let text = std::fs::read_to_string(f).unwrap();
        let n = text.lines().count();
        if n > MAX_FILE_LINES {
            if KNOWN_LONG_FILES.contains(&r.as_str()) {
                known.push(r.clone());
            } else {
                bad.push(format!("src/{r}: {n} lines (at most {MAX_FILE_LINES})"));
            }
        }
        for (name, len) in long_functions(&text) {
            let id = format!("{r}: {name}");
            if KNOWN_LONG_FNS.contains(&id.as_str()) {
                known.push(id);
            } else {
                bad.push(format!("src/{id}: {len} lines (at most {MAX_FN_LINES})"));
            }
        }
    }
    assert!(bad.is_empty(), "too long:\n{}", bad.join("\n"));
    let stale: Vec<_> =
        KNOWN_LONG_FILES.iter().chain(KNOWN_LONG_FNS).filter(|k| !known.iter().any(|n| n == *k)).collect();
    assert!(stale.is_empty(), "now within the limits, remove from the known list: {stale:?}");
}

#[test]
fn the_function_length_scan_counts_braces_not_strings() {
    let body = (0..85).map(|_| "    let x = \"}\";\n").collect::<String>();
    let text = format!("fn long() {{\n{body}}}\nfn short() {{ let c = '{{'; }}\n");
    assert_eq!(long_functions(&text), vec![("long".to_string(), 87)]);
    // A `;` inside the signature's brackets does not end it, and a bodiless declaration does.
    let text = format!("trait T {{\n    fn decl(&self);\n}}\nfn arrays(a: [f64; 2]) {{\n{body}}}\n");
    assert_eq!(long_functions(&text), vec![("arrays".to_string(), 87)]);
}

/// Every document a comment cites (a name ending in `.md`) is a file of this repository: in
/// `docs/`, at the root, or at the path written (never outside the repository).
#[test]
fn cited_documents_are_in_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["src", "tests", "benches", "examples"] {
        rust_files(&root.join(dir), &mut files);
    }
    let mut missing = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for word in text.split(|c: char| !(c.is_alphanumeric() || "_-./".contains(c))) {
            let Some(name) = word.strip_suffix(".md").filter(|n| !n.is_empty()) else { continue };
            let path = format!("{name}.md");
            // A path out of the repository (`../…`) is not in it, even where it exists here.
            let inside = !path.split('/').any(|part| part == "..");
            let found = inside && [root.join(&path), root.join("docs").join(&path)].iter().any(|p| p.is_file());
            if !found {
                missing.push(format!("{}: {path}", rel(f)));
            }
        }
    }
    assert!(!files.is_empty());
    assert!(missing.is_empty(), "cited documents not in the repository:\n{}", missing.join("\n"));
}
