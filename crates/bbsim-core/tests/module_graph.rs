//! The core's modules import one another without a circle (issue 24: `model` ↔ `contact` through
//! `model::plausible`, and `simulation`'s system → placed_amb → jacobian → system, were untied).
//! Read from the sources: the top-level modules of `src/` (a file or a folder each), and the
//! files of each folder among themselves. An edge is a path `crate::m…` (or, inside a folder,
//! `super::m…`) outside comments and before the file's `#[cfg(test)]`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type Graph = BTreeMap<String, BTreeSet<String>>;

/// The folders whose files still import one another in a circle, with why that is left: none
/// is named by an issue yet. A folder leaves this list when its circle is untied (the test says
/// so), and no other folder may join it.
const KNOWN_CIRCLES: &[(&str, &str)] = &[(
    "calibrate",
    "spec ↔ observation ↔ coast_down/levitated/record: the study's spec and its observations share types",
)];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The code of a file that the library compiles: comments dropped, the test module cut off.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => &text[..],
    };
    text.lines().map(|l| l.find("//").map_or(l, |i| &l[..i])).collect::<Vec<_>>().join("\n")
}

/// The first names after each `prefix` in `code`: `prefix m`, and each item of `prefix{a, b::c,
/// d::{e, f}}` (a, b, d).
fn first_names(code: &str, prefix: &str) -> BTreeSet<String> {
    let ident = |s: &str| -> String { s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect() };
    let mut out = BTreeSet::new();
    let mut rest = code;
    while let Some(i) = rest.find(prefix) {
        // a whole path's start: not `foo_crate::`, not the second `super::` of `super::super::`
        let before = rest[..i].chars().next_back();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let (mut depth, mut item_start, mut end) = (1usize, 0usize, group.len());
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = k;
                            break;
                        }
                    }
                    ',' if depth == 1 => {
                        out.insert(ident(group[item_start..k].trim_start()));
                        item_start = k + 1;
                    }
                    _ => {}
                }
            }
            out.insert(ident(group[item_start..end].trim_start()));
        } else {
            out.insert(ident(rest));
        }
    }
    out.remove("");
    out.remove("self");
    out
}

/// The `.rs` files under `dir`, recursively.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files.extend(rust_files(&p));
        } else if p.extension().is_some_and(|e| e == "rs") {
            files.push(p);
        }
    }
    files
}

/// The graph of the top-level modules: `src/a.rs` or `src/a/…` is module a.
fn top_level_graph() -> Graph {
    let root = src();
    let mut g = Graph::new();
    for f in rust_files(&root) {
        let rel = f.strip_prefix(&root).unwrap();
        let top = rel.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
        if top == "lib" {
            continue; // the crate root declares every module
        }
        let deps = first_names(&code(&f), "crate::");
        g.entry(top.clone()).or_default().extend(deps.into_iter().filter(|d| *d != top));
    }
    g
}

/// The graph of the files of one folder (`src/<dir>/x.rs` or `x/…` is x; `mod.rs` left out, it
/// declares them): edges through `super::` and `crate::<dir>::`.
fn folder_graph(dir: &str) -> Graph {
    let root = src().join(dir);
    let mut g = Graph::new();
    for f in rust_files(&root) {
        let rel = f.strip_prefix(&root).unwrap();
        let node = rel.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
        if node == "mod" {
            continue;
        }
        let text = code(&f);
        // a file one folder further down reaches the folder's files by super::super:: (its
        // folder's mod.rs by super::)
        let depth = rel.components().count() - usize::from(rel.ends_with("mod.rs"));
        let up = "super::".repeat(depth);
        let mut deps = first_names(&text, &up);
        deps.extend(first_names(&text, &format!("crate::{dir}::")));
        deps.remove("super");
        g.entry(node.clone()).or_default().extend(deps.into_iter().filter(|d| *d != node));
    }
    g
}

/// The edges a → b of `g` that lie on a circle (a is reachable from b).
fn circle_edges(g: &Graph) -> Vec<(String, String)> {
    let reach = |from: &str| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.to_string()];
        while let Some(x) = stack.pop() {
            for y in g.get(&x).into_iter().flatten() {
                if seen.insert(y.clone()) {
                    stack.push(y.clone());
                }
            }
        }
        seen
    };
    let mut out = Vec::new();
    for (a, bs) in g {
        for b in bs {
            if reach(b).contains(a) {
                out.push((a.clone(), b.clone()));
            }
        }
    }
    out
}

#[test]
fn the_parser_reads_paths_and_groups() {
    let text = "use crate::model::x;\nuse crate::{contact::smooth_sign, units::{self, Dim}, error};\nlet a = my_crate::nope;\nuse crate::{\n    linalg,\n};";
    let names: Vec<String> = first_names(text, "crate::").into_iter().collect();
    assert_eq!(names, ["contact", "error", "linalg", "model", "units"]);
    let mut g = Graph::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    assert!(circle_edges(&g).is_empty());
    g.entry("c".into()).or_default().insert("a".into());
    assert_eq!(circle_edges(&g).len(), 3);
}

#[test]
fn the_top_level_modules_import_without_a_circle() {
    let g = top_level_graph();
    // the two that were tangled are read, with the edge that remains
    assert!(g["model"].contains("contact") && g["contact"].contains("plausible"), "{g:?}");
    assert!(g["model"].contains("plausible"), "{g:?}");
    assert_eq!(circle_edges(&g), Vec::<(String, String)>::new(), "{g:#?}");
}

#[test]
fn the_files_of_each_folder_import_without_a_circle() {
    let mut folders: Vec<String> = std::fs::read_dir(src())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .map(|p| p.file_name().unwrap().to_string_lossy().to_string())
        .collect();
    folders.sort();
    assert!(folders.contains(&"simulation".to_string()) && folders.len() >= 8, "{folders:?}");
    let sim = folder_graph("simulation");
    assert!(sim["system"].contains("placed_amb") && sim["jacobian"].contains("system"), "{sim:?}");
    assert!(sim["placed_amb"].contains("forward_difference") && !sim["placed_amb"].contains("jacobian"), "{sim:?}");
    for dir in &folders {
        let circles = circle_edges(&folder_graph(dir));
        match KNOWN_CIRCLES.iter().find(|(d, _)| d == dir) {
            Some((_, why)) => assert!(!circles.is_empty(), "{dir} is untied ({why}): take it off KNOWN_CIRCLES"),
            None => assert!(circles.is_empty(), "{dir}: files import one another in a circle: {circles:?}"),
        }
    }
}
