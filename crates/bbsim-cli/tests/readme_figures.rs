//! Figures people quote, kept true (issue 26, part 6): every measured figure of README.md cites
//! a row of BENCHMARKS.md's table "Figures quoted in the README", which gives its command, date,
//! machine and median. This file reads the two documents (no network, no run) and checks that:
//!
//! - every citation `[Rn](BENCHMARKS.md#anchor)` names a row of that table, with the anchor
//!   GitHub gives its heading;
//! - the figure quoted just before a citation (the nearest number with a unit before it in the
//!   same sentence, inline code left out) is in that row's "README's figure" cell;
//! - every row is cited at least once;
//! - a sentence that speaks of wall time ("on one core", "on 2 cores", "wall", "faster than",
//!   "× real time", "runs/s") carries a citation, and a code block, where a link cannot render,
//!   quotes no such figure;
//! - the README does not name the workplace-only timer the rows were measured with.

use std::collections::{BTreeMap, BTreeSet};

const HEADING: &str = "## Figures quoted in the README";

/// The name of a timer that exists only in the workplace where the rows were measured, as bytes,
/// so that the repository does not spell it either.
const TIMER: &[u8] = &[102, 97, 114, 109, 45, 98, 101, 110, 99, 104];

/// What makes a sentence a wall-time claim that must cite its row.
const WALL_PHRASES: &[&str] = &["on one core", "on 2 cores", "wall", "faster than", "× real time", "runs/s"];

/// Units a quoted figure ends in (times, rates, ratios, sizes).
const UNITS: &[&str] = &["runs/s", "min", "ms", "µs", "s", "h", "×", "%", "MB", "kB", "GB"];

fn read(name: &str) -> String {
    let path = format!("{}/../../{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// GitHub's anchor of a heading: lower case, letters, digits, spaces and hyphens kept, the rest
/// dropped, spaces turned into hyphens.
fn anchor(heading: &str) -> String {
    heading
        .trim_start_matches('#')
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The table of BENCHMARKS.md's section: its anchor, and each row's id → its figure cell.
fn figure_rows(benchmarks: &str) -> (String, BTreeMap<String, String>) {
    let start = benchmarks
        .lines()
        .position(|l| l.starts_with(HEADING))
        .unwrap_or_else(|| panic!("BENCHMARKS.md has no section {HEADING:?}"));
    let lines: Vec<&str> = benchmarks.lines().collect();
    let heading = lines[start];
    let mut rows = BTreeMap::new();
    for line in lines[start + 1..].iter().take_while(|l| !l.starts_with("## ")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // "| R1 | figure | command | …": cells[0] is the empty text before the first bar
        if cells.len() > 3 && is_id(cells[1]) {
            let old = rows.insert(cells[1].to_string(), normalise(cells[2]));
            assert!(old.is_none(), "BENCHMARKS.md: {} twice in the table", cells[1]);
        }
    }
    assert!(!rows.is_empty(), "BENCHMARKS.md: the section {heading:?} has no rows R1, R2, …");
    (anchor(heading), rows)
}

fn is_id(s: &str) -> bool {
    s.len() > 1 && s.starts_with('R') && s[1..].chars().all(|c| c.is_ascii_digit())
}

fn normalise(s: &str) -> String {
    let s: String = s.chars().map(|c| if c.is_whitespace() { ' ' } else { c }).collect();
    s.split(' ').filter(|w| !w.is_empty()).collect::<Vec<_>>().join(" ")
}

/// A unit of README text a figure and its citation must share.
struct Sentence {
    line: usize,
    text: String,
}

/// The README cut into sentences (prose), rows (tables, each row a sentence; a table counts as
/// one for the wall-time phrases) and code lines.
struct Readme {
    sentences: Vec<Sentence>,
    tables: Vec<Vec<Sentence>>,
    code: Vec<Sentence>,
}

fn split_readme(readme: &str) -> Readme {
    let mut out = Readme { sentences: vec![], tables: vec![], code: vec![] };
    let mut in_code = false;
    let mut paragraph: Vec<(usize, &str)> = vec![];
    let mut table: Vec<Sentence> = vec![];
    let flush = |paragraph: &mut Vec<(usize, &str)>, out: &mut Readme| {
        if paragraph.is_empty() {
            return;
        }
        let line = paragraph[0].0;
        let text = normalise(&paragraph.iter().map(|(_, l)| *l).collect::<Vec<_>>().join(" "));
        for s in sentences(&text) {
            out.sentences.push(Sentence { line, text: s });
        }
        paragraph.clear();
    };
    for (i, l) in readme.lines().enumerate() {
        let n = i + 1;
        if l.trim_start().starts_with("```") {
            flush(&mut paragraph, &mut out);
            in_code = !in_code;
            continue;
        }
        if in_code {
            out.code.push(Sentence { line: n, text: normalise(l) });
            continue;
        }
        if l.starts_with('|') {
            flush(&mut paragraph, &mut out);
            table.push(Sentence { line: n, text: normalise(l) });
            continue;
        }
        if !table.is_empty() {
            out.tables.push(std::mem::take(&mut table));
        }
        let t = l.trim_start();
        if t.is_empty() || t.starts_with('#') || t.starts_with("- ") || t.starts_with("![") {
            flush(&mut paragraph, &mut out);
        }
        if !t.is_empty() {
            paragraph.push((n, l));
        }
        if t.starts_with('#') {
            flush(&mut paragraph, &mut out);
        }
    }
    flush(&mut paragraph, &mut out);
    if !table.is_empty() {
        out.tables.push(table);
    }
    out
}

/// Sentences end at '.', '!' or '?' followed by a space and not inside inline code or a link's
/// target; decimal points are not followed by a space.
fn sentences(text: &str) -> Vec<String> {
    let mut out = vec![];
    let mut current = String::new();
    let mut in_code = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        current.push(c);
        if c == '`' {
            in_code = !in_code;
        }
        if !in_code && matches!(c, '.' | '!' | '?') && chars.peek() == Some(&' ') {
            out.push(std::mem::take(&mut current).trim().to_string());
        }
    }
    if !current.trim().is_empty() {
        out.push(current.trim().to_string());
    }
    out
}

/// The text with inline code spans blanked out (a `--set event.end_time="400 s"` is a model
/// time, not a quoted figure).
fn without_code(text: &str) -> String {
    let mut out = String::new();
    let mut in_code = false;
    for c in text.chars() {
        if c == '`' {
            in_code = !in_code;
            out.push(' ');
        } else {
            out.push(if in_code { ' ' } else { c });
        }
    }
    out
}

/// Every figure of a text: a number (digits, groups of three after a space as in "1 200", a
/// decimal part, a range "0.3–0.4") followed by one of UNITS, in the order they stand.
fn figures(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let mut found = vec![];
    let mut i = 0;
    while i < c.len() {
        let starts =
            c[i].is_ascii_digit() && (i == 0 || !(c[i - 1].is_alphanumeric() || matches!(c[i - 1], '.' | '_' | '-')));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = number_end(&c, i);
        if j + 1 < c.len() && matches!(c[j], '–' | '-') && c[j + 1].is_ascii_digit() {
            j = number_end(&c, j + 1);
        }
        let mut k = j;
        while k < c.len() && c[k] == ' ' {
            k += 1;
        }
        let rest: String = c[k..].iter().collect();
        let unit = UNITS
            .iter()
            .find(|u| rest.starts_with(*u) && rest[u.len()..].chars().next().is_none_or(|n| !n.is_alphanumeric()));
        if let Some(u) = unit {
            let number: String = c[i..j].iter().collect();
            found.push(normalise(&format!("{number} {u}")).replace(" ×", "×"));
            i = k + u.chars().count();
        } else {
            i = j.max(i + 1);
        }
    }
    found
}

fn number_end(c: &[char], mut j: usize) -> usize {
    while j < c.len() && c[j].is_ascii_digit() {
        j += 1;
    }
    // "1 200", "20 001": a space and exactly three digits continue the number
    while j + 3 < c.len()
        && c[j] == ' '
        && c[j + 1..j + 4].iter().all(|d| d.is_ascii_digit())
        && c.get(j + 4).is_none_or(|d| !d.is_ascii_digit())
    {
        j += 4;
    }
    if j + 1 < c.len() && c[j] == '.' && c[j + 1].is_ascii_digit() {
        j += 1;
        while j < c.len() && c[j].is_ascii_digit() {
            j += 1;
        }
    }
    j
}

/// The citations of a text: (byte offset where the link starts, id, anchor).
fn citations(text: &str) -> Vec<(usize, String, String)> {
    let mut out = vec![];
    let needle = "](BENCHMARKS.md#";
    let mut from = 0;
    while let Some(p) = text[from..].find(needle) {
        let at = from + p;
        let open = text[..at].rfind('[');
        let end = text[at + needle.len()..].find(')').map(|e| at + needle.len() + e);
        if let (Some(open), Some(end)) = (open, end) {
            let id = &text[open + 1..at];
            if is_id(id) {
                out.push((open, id.to_string(), text[at + needle.len()..end].to_string()));
            }
        }
        from = at + needle.len();
    }
    out
}

/// The checks of the module comment; a list of what is wrong, empty when all hold.
fn problems(readme: &str, benchmarks: &str) -> Vec<String> {
    let (want_anchor, rows) = figure_rows(benchmarks);
    let parts = split_readme(readme);
    let mut bad = vec![];
    let mut cited = BTreeSet::new();
    let all: Vec<&Sentence> = parts.sentences.iter().chain(parts.tables.iter().flatten()).collect();
    for s in &all {
        for (at, id, anchor) in citations(&s.text) {
            cited.insert(id.clone());
            if anchor != want_anchor {
                bad.push(format!(
                    "README.md:{}: [{id}] links to #{anchor}, the section's anchor is #{want_anchor}",
                    s.line
                ));
            }
            let Some(cell) = rows.get(&id) else {
                bad.push(format!("README.md:{}: [{id}] is not a row of BENCHMARKS.md's table", s.line));
                continue;
            };
            // the figure before this citation, other citations' ids left out
            let before = without_code(&s.text[..at]);
            match figures(&before).last() {
                None => {
                    bad.push(format!("README.md:{}: [{id}] follows no figure in its sentence: {:?}", s.line, s.text))
                }
                Some(f) if !cell.contains(f.as_str()) => bad.push(format!(
                    "README.md:{}: the figure before [{id}] is {f:?}, and {id}'s row quotes {cell:?}",
                    s.line
                )),
                Some(_) => {}
            }
        }
    }
    for id in rows.keys() {
        if !cited.contains(id) {
            bad.push(format!("BENCHMARKS.md: row {id} is cited nowhere in README.md"));
        }
    }
    let timer = std::str::from_utf8(TIMER).unwrap();
    if readme.to_lowercase().contains(timer) {
        bad.push("README.md names the workplace-only timer: quote its rows as whole-process medians".into());
    }
    let wall = |t: &str| {
        let t = t.to_lowercase();
        WALL_PHRASES.iter().find(|p| {
            t.match_indices(*p).any(|(i, m)| {
                // "wall" as a word: not `wall_s` nor "walltime"
                let before = t[..i].chars().next_back();
                let after = t[i + m.len()..].chars().next();
                !(before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                    || after.is_some_and(|c| c.is_alphanumeric() || c == '_'))
            })
        })
    };
    for s in &parts.sentences {
        if let Some(p) = wall(&s.text) {
            if citations(&s.text).is_empty() {
                bad.push(format!("README.md:{}: a sentence with {p:?} and no citation: {:?}", s.line, s.text));
            }
        }
    }
    for t in &parts.tables {
        let text: String = t.iter().map(|s| s.text.as_str()).collect::<Vec<_>>().join(" ");
        if let Some(p) = wall(&text) {
            if citations(&text).is_empty() {
                bad.push(format!("README.md:{}: a table with {p:?} and no citation", t[0].line));
            }
        }
    }
    for s in &parts.code {
        if let Some(p) = wall(&s.text) {
            bad.push(format!(
                "README.md:{}: a code block quotes {p:?}, where no citation can render: {:?}",
                s.line, s.text
            ));
        }
    }
    bad
}

#[test]
fn readme_figures_cite_their_benchmark_rows() {
    let bad = problems(&read("README.md"), &read("BENCHMARKS.md"));
    assert!(bad.is_empty(), "{} problems:\n{}", bad.len(), bad.join("\n"));
}

/// The checks themselves: a figure changed, a citation to a missing row, an uncited row, a
/// wall time without a citation and the timer's name are each found.
#[test]
fn readme_figure_checks_catch_what_they_are_for() {
    let bench = "# B\n\n## Figures quoted in the README (issue 26, part 6)\n\n| id | figure | command |\n|---|---|---|\n| R1 | 0.88 s with `--no-plots` | `bbsim run` |\n| R2 | 6 min 41 s | `bbsim sweep` |\n\n## Next\n";
    let anchor = "figures-quoted-in-the-readme-issue-26-part-6";
    let good = format!(
        "A drop takes 0.88 s with `--no-plots` (`bbsim run --no-plots --out DIR`, [R1](BENCHMARKS.md#{anchor})).\n\
         The study took 6 min 41 s on 2 cores ([R2](BENCHMARKS.md#{anchor})).\n"
    );
    assert_eq!(problems(&good, bench), Vec::<String>::new());
    let cases = [
        (good.replace("0.88 s", "0.80 s"), "the figure before [R1]"),
        (good.replace("[R2]", "[R3]"), "R3] is not a row"),
        (good.replace("[R2]", "[R1]"), "row R2 is cited nowhere"),
        (good.replace("#figures", "#figure"), "links to #figure"),
        (format!("{good}\nIt runs in 3 s on one core.\n"), "no citation"),
        (format!("{good}\n```sh\nbbsim validate   # 19 s of wall time\n```\n"), "a code block"),
        (format!("{good}\nTimed with {}.\n", std::str::from_utf8(TIMER).unwrap()), "timer"),
    ];
    for (readme, want) in cases {
        let bad = problems(&readme, bench);
        assert!(bad.iter().any(|b| b.contains(want)), "{want:?} not among {bad:?} for\n{readme}");
    }
    assert_eq!(
        figures("0.3–0.4 s on one core, 1 200× faster, in 15 s at 30 kHz, 2026-12-25, 3.00 runs/s"),
        ["0.3–0.4 s", "1 200×", "15 s", "3.00 runs/s"]
    );
}
