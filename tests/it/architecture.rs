//! The architecture invariants of ARCHITECTURE.md that can be checked from the source: the
//! layer rule, no import cycles between modules, the generic runner free of the paper's
//! modules, `unsafe` only in `mujoco`, the binary opening no result files, and no function over
//! 150 lines. Read from the `use crate::…` / `super::…` paths and the text of `src/` (test
//! modules left out: a test may reach anywhere).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The units the rules speak of: the crate's top-level modules, and the generic runner's
/// rooms (`experiment::config`, `::plan`, …) each on its own.
const LAYERS: &[(&str, usize)] = &[
    ("files", 0),
    ("interval", 0),
    ("text", 0),
    ("mujoco", 1),
    ("robot", 2),
    ("primitives", 3),
    ("search", 4),
    ("diversity", 4),
    ("robustness", 4),
    ("learning", 4),
    ("cell", 5),
    ("experiment::progress", 6),
    ("experiment::config", 6),
    ("experiment::plan", 6),
    ("experiment::results", 6),
    ("experiment::log", 6),
    ("experiment::computer", 6),
    ("experiment::schedule", 6),
    ("paper", 7),
    ("ops", 8),
    ("report", 9),
    ("bench", 10),
];

/// What the generic runner (every `experiment::…` unit) never imports.
const PAPER_SPECIFIC: &[&str] = &[
    "cell",
    "learning",
    "diversity",
    "search",
    "robustness",
    "paper",
    "ops",
    "report",
    "bench",
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// `src/experiment/results/folder.rs` → `["experiment", "results", "folder"]`.
fn module_path(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src()).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// The unit a module path belongs to.
fn unit(path: &[String]) -> Option<String> {
    let first = path.first()?;
    if first == "experiment" && path.len() > 1 {
        return Some(format!("experiment::{}", path[1]));
    }
    Some(first.clone())
}

/// The code of a file without its comments and its test module (at the end, by convention).
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| {
            if l.trim_start().starts_with("//") {
                ""
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path a piece of code names from `crate::` or `super::`, as written (with `{…}` groups
/// expanded one level): `crate::robot::Robot`, `super::plan::{Plan, PlannedCell}` gives two.
fn named_paths(code: &str) -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(at) = code[from..].find(start) {
            let i = from + at;
            from = i + start.len();
            let before = code[..i].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let mut j = i;
            while j < bytes.len()
                && (bytes[j].is_ascii_alphanumeric() || bytes[j] == b'_' || bytes[j] == b':')
            {
                j += 1;
            }
            let base: Vec<String> = code[i..j]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(str::to_owned)
                .collect();
            let (kind, rest) = base.split_first().unwrap();
            if j < bytes.len() && bytes[j] == b'{' {
                let end = code[j..].find('}').map_or(code.len(), |k| j + k);
                for item in code[j + 1..end].split(',') {
                    let name = item.trim().split("::").next().unwrap_or("").trim();
                    let name = name.split_whitespace().next().unwrap_or("");
                    if !name.is_empty() && name != "self" && name != "{" {
                        let mut p = rest.to_vec();
                        p.push(name.to_owned());
                        out.push((kind.clone(), p));
                    }
                }
            }
            out.push((kind.clone(), rest.to_vec()));
        }
    }
    out
}

/// The names `experiment/mod.rs` re-exports, by the unit they come from.
fn reexports() -> BTreeMap<String, String> {
    let text = std::fs::read_to_string(src().join("experiment/mod.rs")).unwrap();
    let mut out = BTreeMap::new();
    for part in text.split("pub use ").skip(1) {
        let stmt = part.split(';').next().unwrap_or("");
        let (module, names) = stmt.split_once("::").unwrap_or((stmt, ""));
        let names = names.trim_matches(|c| c == '{' || c == '}' || char::is_whitespace(c));
        for name in names.split(',') {
            let name = name.trim();
            if !name.is_empty() {
                out.insert(name.to_owned(), format!("experiment::{}", module.trim()));
            }
        }
    }
    out
}

/// Unit → the units its code names.
fn edges() -> BTreeMap<String, BTreeSet<String>> {
    let reexported = reexports();
    let rooms: BTreeSet<&str> = LAYERS
        .iter()
        .filter_map(|(u, _)| u.strip_prefix("experiment::"))
        .collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in rust_files(&src()) {
        if file.starts_with(src().join("bin")) || file.ends_with("mujoco/bindings.rs") {
            continue;
        }
        let me = module_path(&file);
        let Some(from) = unit(&me) else { continue };
        let text = std::fs::read_to_string(&file).unwrap();
        for (kind, rest) in named_paths(&code(&text)) {
            let mut full: Vec<String> = if kind == "crate" {
                Vec::new()
            } else {
                me[..me.len().saturating_sub(1)].to_vec()
            };
            let mut rest = rest.as_slice();
            while let Some((first, tail)) = rest.split_first() {
                if first == "super" {
                    full.pop();
                    rest = tail;
                } else {
                    break;
                }
            }
            full.extend(rest.iter().cloned());
            let to = match full.as_slice() {
                [e, name, ..] if e == "experiment" && !rooms.contains(name.as_str()) => {
                    reexported.get(name).cloned()
                }
                _ => unit(&full),
            };
            if let Some(to) = to.filter(|t| *t != from && t != "experiment") {
                edges.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    edges
}

fn layer(unit: &str) -> usize {
    LAYERS
        .iter()
        .find(|(u, _)| *u == unit)
        .unwrap_or_else(|| {
            panic!("unit {unit} is in no layer: add it to LAYERS and ARCHITECTURE.md")
        })
        .1
}

#[test]
fn every_unit_imports_only_its_own_layer_or_those_below() {
    let mut wrong = Vec::new();
    for (from, tos) in edges() {
        for to in tos {
            if layer(&to) > layer(&from) {
                wrong.push(format!(
                    "{from} (layer {}) imports {to} (layer {})",
                    layer(&from),
                    layer(&to)
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "layer rule broken:\n{}", wrong.join("\n"));
}

#[test]
fn the_generic_runner_imports_nothing_of_the_paper() {
    let mut wrong = Vec::new();
    for (from, tos) in edges() {
        if from.starts_with("experiment::") {
            for to in tos.iter().filter(|t| PAPER_SPECIFIC.contains(&t.as_str())) {
                wrong.push(format!("{from} imports {to}"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "the generic runner knows the paper:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn no_import_cycles_between_modules() {
    let edges = edges();
    // Depth-first search; a back edge closes a cycle.
    fn visit(
        v: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
        cycles: &mut Vec<String>,
    ) {
        state.insert(v.to_owned(), 1);
        stack.push(v.to_owned());
        for w in edges.get(v).into_iter().flatten() {
            match state.get(w) {
                Some(1) => {
                    let at = stack.iter().position(|s| s == w).unwrap();
                    cycles.push(format!("{} -> {w}", stack[at..].join(" -> ")));
                }
                None => visit(w, edges, state, stack, cycles),
                _ => {}
            }
        }
        stack.pop();
        state.insert(v.to_owned(), 2);
    }
    let (mut state, mut cycles) = (BTreeMap::new(), Vec::new());
    for v in edges.keys() {
        if !state.contains_key(v) {
            visit(v, &edges, &mut state, &mut Vec::new(), &mut cycles);
        }
    }
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}

#[test]
fn the_checker_sees_the_edges_it_checks() {
    // A checker that parsed nothing would pass every rule: a few edges that must be there.
    let edges = edges();
    for (from, to) in [
        ("robot", "mujoco"),
        ("paper", "cell"),
        ("experiment::schedule", "experiment::results"),
        ("experiment::computer", "experiment::plan"),
        ("ops", "paper"),
    ] {
        assert!(
            edges.get(from).is_some_and(|t| t.contains(to)),
            "{from} -> {to} not found; edges: {edges:?}"
        );
    }
}

#[test]
fn unsafe_code_lives_in_mujoco_only() {
    let mut wrong = Vec::new();
    for file in rust_files(&src()) {
        if file.starts_with(src().join("mujoco")) {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        if code(&text).contains("unsafe ") || code(&text).contains("unsafe{") {
            wrong.push(file.display().to_string());
        }
    }
    assert!(wrong.is_empty(), "unsafe outside src/mujoco: {wrong:?}");
}

#[test]
fn the_binary_parses_and_prints_and_never_reads_result_files() {
    let mut wrong = Vec::new();
    for file in rust_files(&src().join("bin")) {
        let text = std::fs::read_to_string(&file).unwrap();
        for (n, line) in code(&text).lines().enumerate() {
            for call in [
                "fs::read",
                "File::open",
                "read_to_string",
                "serde_json::from_",
            ] {
                if line.contains(call) {
                    wrong.push(format!("{}:{}: {}", file.display(), n + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "the binary reads files itself:\n{}",
        wrong.join("\n")
    );
}

/// Longest a function may be, in lines from its `fn` to its closing brace (ARCHITECTURE.md:
/// split anything longer into named steps).
const LONGEST_FUNCTION: usize = 150;

/// `line` without its string and character literals' contents (a `'{'` or a `"}"` opens or
/// closes nothing); `in_string` carries a string across lines.
fn without_literals(line: &str, in_string: &mut bool) -> String {
    let chars: Vec<char> = line.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if *in_string {
            match c {
                '\\' => i += 1,
                '"' => *in_string = false,
                _ => {}
            }
        } else if c == '"' {
            *in_string = true;
        } else if c == '\'' && chars.get(i + 1) == Some(&'\\') {
            // An escaped character literal: '\n', '\'', '\u{…}'.
            i += 2;
            while i < chars.len() && chars[i] != '\'' {
                i += 1;
            }
        } else if c == '\'' && chars.get(i + 2) == Some(&'\'') {
            i += 2;
        } else {
            out.push(c);
        }
        i += 1;
    }
    out
}

/// Every function of `code` (test modules already cut) with its first line (1-based) and its
/// length in lines: a line whose first word after the visibility is `fn`, to the line that
/// closes the brace it opens (string and character literals skipped).
fn functions(code: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = code.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let words: Vec<&str> = lines[i].split_whitespace().collect();
        let at = words.iter().position(|w| *w == "fn").filter(|&k| {
            words[..k]
                .iter()
                .all(|w| w.starts_with("pub") || ["const", "async", "unsafe", "extern"].contains(w))
        });
        let Some(k) = at else {
            i += 1;
            continue;
        };
        let name = words
            .get(k + 1)
            .map(|w| w.split(['(', '<']).next().unwrap_or_default().to_owned())
            .unwrap_or_default();
        let (mut depth, mut opened, mut j) = (0i64, false, i);
        let mut in_string = false;
        while j < lines.len() {
            for c in without_literals(lines[j], &mut in_string).chars() {
                match c {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if (opened && depth <= 0) || (!opened && lines[j].trim_end().ends_with(';')) {
                break;
            }
            j += 1;
        }
        out.push((name, i + 1, j - i + 1));
        i = j + 1;
    }
    out
}

#[test]
fn every_function_is_at_most_150_lines() {
    let mut long = Vec::new();
    let mut seen = 0;
    for file in rust_files(&src()) {
        if file.ends_with("mujoco/bindings.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (name, line, length) in functions(&code(&text)) {
            seen += 1;
            if length > LONGEST_FUNCTION {
                long.push(format!("{}:{line}: {name}, {length} lines", file.display()));
            }
        }
    }
    assert!(seen > 1000, "the checker found only {seen} functions");
    assert!(
        long.is_empty(),
        "split these into named steps:\n{}",
        long.join("\n")
    );
    // The checker measures what it claims to.
    let sample = "pub fn a() {\n    if x {\n    }\n}\nfn b(\n    y: u8,\n) -> u8 {\n    y\n}\n\
                  fn c() {\n    let s = \"{\";\n    let t = '{';\n    let u = '\\'';\n}\n";
    assert_eq!(
        functions(sample),
        [
            ("a".to_owned(), 1, 4),
            ("b".to_owned(), 5, 5),
            ("c".to_owned(), 10, 5)
        ]
    );
}
