//! The core's files import one another without a circle (issue 24: `model` ↔ `contact` through
//! `model::plausible`, and `simulation`'s system → placed_amb → jacobian → system, were untied).
//! Read from the sources: every file of `src/` among all the others, and the files of each
//! folder among themselves. An edge is a path `crate::m…` (or, inside a folder,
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

/// The pairs of files that still import each other, found when the check went down to files
/// (the folder check reads `super::Name` re-exported by a mod.rs as no file), with why that is
/// left. The same rule: a pair leaves when untied, and none may join.
const KNOWN_FILE_CIRCLES: &[(&str, &str, &str)] = &[(
    "simulation/recorder",
    "simulation/run",
    "the recorder reads the run's `Simulation` (its system, event and settings) that drives it; untie by handing it those parts",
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

/// A file's node: its path under `src/` without `.rs`, a folder's `mod.rs` the folder itself
/// (`simulation/run`, `thermal/params`, `model`).
fn node_of(rel: &Path) -> String {
    let s = rel.to_string_lossy().replace('\\', "/");
    let s = s.trim_end_matches(".rs");
    s.strip_suffix("/mod").unwrap_or(s).to_string()
}

/// The module segments of every path after `prefix` in `code`: `prefix a::b::c` gives [a, b, c]
/// (up to a group or a name that is not a module path), `prefix{a::b, c}` gives [a, b] and [c].
fn module_paths(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let segments = |s: &str| -> Vec<String> {
        let mut out = Vec::new();
        let mut rest = s.trim_start();
        loop {
            let id: String = rest.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            if id.is_empty() {
                break;
            }
            rest = &rest[id.len()..];
            out.push(id);
            match rest.strip_prefix("::") {
                Some(r) => rest = r,
                None => break,
            }
        }
        out
    };
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find(prefix) {
        let before = rest[..i].chars().next_back();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        match rest.strip_prefix('{') {
            Some(group) => {
                // the first level's items (a nested group ends an item's path)
                let (mut depth, mut start) = (1usize, 0usize);
                for (k, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' | ',' if depth == 1 => {
                            out.push(segments(&group[start..k]));
                            start = k + 1;
                            if c == '}' {
                                break;
                            }
                        }
                        '}' => depth -= 1,
                        _ => {}
                    }
                }
            }
            None => out.push(segments(rest)),
        }
    }
    out.retain(|p| !p.is_empty() && p[0] != "self");
    out
}

/// The graph of every file of the library (lib.rs, which declares them, left out): an edge for
/// each path `crate::a::b::…` or `super::…` to the deepest file or folder it names, and from a
/// folder's `mod.rs` to each of its files it names (`pub use x::Y`). A feature folder such as
/// `thermal/` spans the layers (its parameters below `model`, its sub-model above
/// `simulation`), so files, not top-level modules, are what may not import in a circle.
fn file_graph() -> Graph {
    let root = src();
    let files: Vec<PathBuf> = rust_files(&root).into_iter().filter(|f| f != &root.join("lib.rs")).collect();
    let nodes: BTreeSet<String> = files.iter().map(|f| node_of(f.strip_prefix(&root).unwrap())).collect();
    // per folder, the names its mod.rs re-exports from its files (`pub use run::{Simulation,
    // Stop};`): a path to such a name depends on that file, not on the mod.rs
    let mut reexports: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for f in files.iter().filter(|f| f.ends_with("mod.rs")) {
        let node = node_of(f.strip_prefix(&root).unwrap());
        let text = code(f);
        let map = reexports.entry(node.clone()).or_default();
        for stmt in text.split("pub use ").skip(1) {
            let stmt = &stmt[..stmt.find(';').unwrap_or(stmt.len())];
            let Some((child, names)) = stmt.split_once("::") else { continue };
            let child = format!("{node}/{}", child.trim());
            if !nodes.contains(&child) {
                continue;
            }
            for name in names.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).filter(|n| !n.is_empty()) {
                map.insert(name.to_string(), child.clone());
            }
        }
    }
    let resolve = |segs: &[String]| -> Option<String> {
        let k = (1..=segs.len()).rev().find(|&k| nodes.contains(&segs[..k].join("/")))?;
        let node = segs[..k].join("/");
        match segs.get(k).and_then(|name| reexports.get(&node)?.get(name)) {
            Some(child) => Some(child.clone()),
            None => Some(node),
        }
    };
    let mut g = Graph::new();
    for f in &files {
        let rel = f.strip_prefix(&root).unwrap();
        let node = node_of(rel);
        let text = code(f);
        let mut deps: BTreeSet<String> = module_paths(&text, "crate::").iter().filter_map(|p| resolve(p)).collect();
        // super:: is the module above the file's own (a file a/b/c is the module a::b::c, a
        // folder's mod.rs a/b the module a::b)
        let is_mod = rel.ends_with("mod.rs");
        let here: Vec<String> = node.split('/').map(str::to_string).collect();
        for up in 1..=3 {
            let prefix = "super::".repeat(up);
            let base = here.len().checked_sub(up).map(|k| &here[..k]);
            for p in module_paths(&text, &prefix) {
                if let (Some(base), false) = (base, p[0] == "super") {
                    let full: Vec<String> = base.iter().cloned().chain(p).collect();
                    deps.extend(resolve(&full));
                }
            }
        }
        if is_mod {
            // its own files whose items its code uses: a bare path (`x::f()`), or a name it
            // re-exports used outside the re-export (a `pub use` alone is the folder's
            // namespace, not a use)
            let body: String =
                text.split(';').filter(|s| !s.trim_start().starts_with("pub use ")).collect::<Vec<_>>().join(";");
            for child in nodes.iter().filter(|n| Path::new(n.as_str()).parent() == Some(Path::new(&node))) {
                let name = child.rsplit('/').next().unwrap();
                if !module_paths(&body, &format!("{name}::")).is_empty() {
                    deps.insert(child.clone());
                }
            }
            let word = |w: &str| {
                body.match_indices(w).any(|(i, _)| {
                    let ok = |c: Option<char>| !c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_');
                    ok(body[..i].chars().next_back()) && ok(body[i + w.len()..].chars().next())
                })
            };
            for (name, child) in reexports.get(&node).into_iter().flatten() {
                if word(name) {
                    deps.insert(child.clone());
                }
            }
        }
        g.entry(node.clone()).or_default().extend(deps.into_iter().filter(|d| *d != node));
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
    let paths = module_paths(
        "use crate::simulation::submodel::{A, B};\nuse crate::{thermal::params, units::{self, Dim}, error};",
        "crate::",
    );
    let want: Vec<Vec<&str>> =
        vec![vec!["simulation", "submodel"], vec!["thermal", "params"], vec!["units"], vec!["error"]];
    assert_eq!(paths, want);
    let mut g = Graph::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    assert!(circle_edges(&g).is_empty());
    g.entry("c".into()).or_default().insert("a".into());
    assert_eq!(circle_edges(&g).len(), 3);
}

#[test]
fn the_files_of_the_library_import_without_a_circle() {
    let g = file_graph();
    // the two that were tangled are read, with the edges that remain
    assert!(g["model/backup_bearing"].contains("contact") && g["contact"].contains("plausible"), "{g:?}");
    assert!(g["simulation/system"].contains("simulation/placed_amb"), "{g:?}");
    assert!(g["thermal"].contains("thermal/bearing_thermal"), "a mod.rs reaches the files whose items its code uses");
    assert!(!g["simulation"].contains("simulation/run"), "a re-export alone is not a use");
    // the thermal feature's folder spans the layers without a circle
    assert!(g["model/backup_bearing"].contains("thermal/params"), "{g:?}");
    assert!(g["thermal/bearing_thermal"].contains("simulation/submodel"), "{g:?}");
    assert!(g["simulation/run"].iter().any(|d| d.starts_with("thermal")), "{g:?}");
    let known = |n: &str| KNOWN_CIRCLES.iter().any(|(d, _)| n == *d || n.starts_with(&format!("{d}/")));
    let mut rest = g.clone();
    for (a, b, why) in KNOWN_FILE_CIRCLES {
        let circle = circle_edges(&g).contains(&(a.to_string(), b.to_string()));
        assert!(circle, "{a} ↔ {b} is untied ({why}): take it off KNOWN_FILE_CIRCLES");
        rest.get_mut(*a).unwrap().remove(*b);
    }
    let circles: Vec<_> = circle_edges(&rest).into_iter().filter(|(a, b)| !(known(a) && known(b))).collect();
    assert_eq!(circles, Vec::<(String, String)>::new(), "{g:#?}");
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
