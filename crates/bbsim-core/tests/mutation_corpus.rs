//! The mutation corpus (issue 12): examples/thesis_rig.toml mutated the ways a new user breaks
//! a model file — deleted keys, wrong types, non-finite and extreme values, wrong units,
//! duplicated lines, truncation, random bytes — each case with its expected outcome, all read
//! as `bbsim check` reads them (the model file, then the drop's setup) and a sample run for a
//! few milliseconds.
//!
//! Asserted of every case: no panic; an error names the mutated key (a deleted key may also
//! load, from its default; an extreme value may also load, then only with a warning or within
//! its range); what the reader and the setup accept, a short run does not reject at setup and
//! gives no NaN; and a loaded model's warnings carry their key. The corpus is deterministic
//! (SplitMix64 seeds) and takes a few seconds.

use std::panic::{catch_unwind, AssertUnwindSafe};

use bbsim_core::io::parse_model;
use bbsim_core::simulation::{SimError, Simulation};

/// One value line of the file: its key path, the line index and the value as written.
struct Entry {
    path: String,
    line: usize,
    value: String,
}

/// The value lines of a model file with their key paths (`shaft[2].length`): the table
/// headers `[t]` and `[[t]]` (with their running index) before them.
fn entries(text: &str) -> Vec<Entry> {
    let mut out = Vec::new();
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split(" #").next().unwrap_or("").trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
            let n = counts.entry(name.to_string()).or_insert(0);
            table = format!("{name}[{n}]");
            *n += 1;
            continue;
        }
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            table = name.to_string();
            continue;
        }
        if let Some((k, v)) = line.split_once('=') {
            let key = k.trim();
            if key.contains(' ') || key.contains('"') {
                continue;
            }
            let path = if table.is_empty() { key.to_string() } else { format!("{table}.{key}") };
            out.push(Entry { path, line: i, value: v.trim().to_string() });
        }
    }
    out
}

/// What a case must give.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    /// An error whose key path is the mutated key (or inside it).
    ErrorAt,
    /// Either that error, or a model that loads (a default, or a value in its range).
    ErrorAtOrLoads,
    /// Any error or a model; only no panic (truncations and random bytes).
    NoPanic,
}

struct Case {
    name: String,
    text: String,
    key: String,
    expect: Expect,
}

fn replace_line(text: &str, line: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i == line { new.to_string() } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// SplitMix64: the same corpus on every machine.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn corpus(base: &str) -> Vec<Case> {
    let mut cases = Vec::new();
    let lines: Vec<&str> = base.lines().collect();
    for e in entries(base) {
        let key_of = |l: usize| lines[l].split('=').next().unwrap_or("").trim().to_string();
        let k = key_of(e.line);
        let mut push = |what: &str, new_line: Option<String>, expect: Expect| {
            let text = match &new_line {
                Some(l) => replace_line(base, e.line, l),
                None => replace_line(base, e.line, ""),
            };
            cases.push(Case { name: format!("{} {what}", e.path), text, key: e.path.clone(), expect });
        };
        if e.path == "version" {
            push("deleted", None, Expect::ErrorAt);
            push("= 2", Some("version = 2".into()), Expect::ErrorAt);
            continue;
        }
        push("deleted", None, Expect::ErrorAtOrLoads);
        let is_number = e.value.parse::<f64>().is_ok();
        let is_quantity = e.value.starts_with('"')
            && e.value[1..].chars().next().is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '.');
        let is_list = e.value.starts_with('[');
        if is_number || is_quantity {
            push("wrong type", Some(format!("{k} = true")), Expect::ErrorAt);
            for v in ["nan", "inf", "-inf"] {
                push(v, Some(format!("{k} = {v}")), Expect::ErrorAt);
            }
            for v in ["1e300", "-1e300", "0", "-1", "1e-300"] {
                push(v, Some(format!("{k} = {v}")), Expect::ErrorAtOrLoads);
            }
        }
        if is_quantity {
            // a unit of another dimension (a mass for a length, a length for a mass)
            let unit = if e.value.contains("kg") && !e.value.contains("kg*m^2") && !e.value.contains("kg/m") {
                "mm"
            } else {
                "kg"
            };
            let number: String = e.value.trim_matches('"').split_whitespace().next().unwrap_or("1").to_string();
            push("wrong unit", Some(format!("{k} = \"{number} {unit}\"")), Expect::ErrorAt);
            push("unknown unit", Some(format!("{k} = \"{number} furlongs\"")), Expect::ErrorAt);
        }
        if is_list && !e.value.contains('{') {
            push("not a list", Some(format!("{k} = \"a word\"")), Expect::ErrorAt);
            push("empty list", Some(format!("{k} = []")), Expect::ErrorAtOrLoads);
        }
        if e.value.starts_with('"') && !is_quantity {
            push("wrong type", Some(format!("{k} = 3")), Expect::ErrorAt);
        }
        // a duplicated line: TOML itself refuses it, with the line
        let dup = replace_line(base, e.line, &format!("{}\n{}", lines[e.line], lines[e.line]));
        cases.push(Case {
            name: format!("{} duplicated", e.path),
            text: dup,
            key: String::new(),
            expect: Expect::NoPanic,
        });
    }
    // truncations and random bytes
    let mut rng = Rng(0x0b5e_55ed);
    for _ in 0..40 {
        let at = (rng.next() % base.len() as u64) as usize;
        let at = (0..=at).rev().find(|&i| base.is_char_boundary(i)).unwrap_or(0);
        cases.push(Case {
            name: format!("truncated at {at}"),
            text: base[..at].to_string(),
            key: String::new(),
            expect: Expect::NoPanic,
        });
    }
    for _ in 0..40 {
        let mut bytes = base.as_bytes().to_vec();
        for _ in 0..(1 + rng.next() % 8) {
            let at = (rng.next() % bytes.len() as u64) as usize;
            bytes[at] = (rng.next() % 256) as u8;
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        cases.push(Case { name: "random bytes".into(), text, key: String::new(), expect: Expect::NoPanic });
    }
    cases
}

/// The outcome of `check` on a case: the reader's errors, or the setup's error, or a model.
enum Outcome {
    Errors(Vec<bbsim_core::ModelError>),
    Setup(SimError),
    Loaded(Box<bbsim_core::Model>),
}

fn check(text: &str) -> Outcome {
    match parse_model(text, "corpus") {
        Err(e) => Outcome::Errors(e.errors),
        Ok(m) => match m.backup_bearings.is_empty() {
            true => Outcome::Loaded(Box::new(m)),
            false => match Simulation::new(&m) {
                Ok(_) => Outcome::Loaded(Box::new(m)),
                Err(e) => Outcome::Setup(e),
            },
        },
    }
}

#[test]
fn the_mutation_corpus_gives_its_expected_outcomes() {
    let base = bbsim_core::THESIS_RIG_TOML;
    let cases = corpus(base);
    assert!(cases.len() > 800, "{} cases", cases.len());
    let mut failures = Vec::new();
    let mut loaded = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let outcome = match catch_unwind(AssertUnwindSafe(|| check(&c.text))) {
            Ok(o) => o,
            Err(_) => {
                failures.push(format!("{}: panicked", c.name));
                continue;
            }
        };
        // an error names the key: at its path (or inside it), or at a sibling key of the same
        // table whose message names it (a deleted `z` is "`node` missing: … or `z`"; a zero
        // `diametral_inertia` is "a polar inertia at most twice the diametral inertia")
        let (table, leaf) = c.key.rsplit_once('.').unwrap_or(("", c.key.as_str()));
        let names_key = |errs: &[bbsim_core::ModelError]| {
            errs.iter().any(|e| {
                e.path == c.key
                    || e.path.starts_with(&format!("{}.", c.key))
                    || e.path.starts_with(&format!("{}[", c.key))
                    || (e.path.starts_with(table)
                        && (e.expected.contains(leaf) || e.expected.contains(&leaf.replace('_', " "))))
            })
        };
        // deleting a mesh key (`elements`, `length`) moves the nodes: the stations and parts
        // placed by `z` on the old nodes are then rightly refused, there
        let mesh = c.key.starts_with("shaft[") && (leaf == "elements" || leaf == "length");
        let off_mesh = |errs: &[bbsim_core::ModelError]| {
            mesh && errs.iter().all(|e| e.expected.contains("no shaft node at this position"))
        };
        match (&outcome, c.expect) {
            (Outcome::Errors(errs), Expect::ErrorAt | Expect::ErrorAtOrLoads)
                if !names_key(errs) && !off_mesh(errs) =>
            {
                failures.push(format!(
                    "{}: errors without the key: {:?}",
                    c.name,
                    errs.iter().map(|e| e.to_string()).collect::<Vec<_>>()
                ))
            }
            (Outcome::Setup(e), Expect::ErrorAt | Expect::ErrorAtOrLoads) => {
                failures.push(format!("{}: the file was accepted, the setup refused it without a key: {e}", c.name))
            }
            (Outcome::Loaded(_), Expect::ErrorAt) => failures.push(format!("{}: loaded, expected an error", c.name)),
            _ => {}
        }
        if let Outcome::Loaded(m) = outcome {
            for w in &m.warnings {
                if w.key.as_deref().is_none_or(str::is_empty) || w.message.is_empty() {
                    failures.push(format!("{}: a warning without its key: {w:?}", c.name));
                }
            }
            if i % 7 == 0 && !m.backup_bearings.is_empty() {
                loaded.push((c.name.clone(), m));
            }
        }
    }
    // a sample of the accepted models, run for 5 ms past a failure at 1 ms: set up as check
    // said, no NaN in any sample or figure
    assert!(loaded.len() >= 20, "only {} accepted models sampled", loaded.len());
    for (name, mut m) in loaded.into_iter().take(40) {
        m.event.end_time = m.event.end_time.min(0.006);
        if let bbsim_core::model::Failure::AtTime(t) = &mut m.event.failure {
            *t = t.min(0.001);
        }
        let run = catch_unwind(AssertUnwindSafe(|| {
            let mut sim = Simulation::new(&m).map_err(|e| format!("setup: {e}"))?;
            let mut nan = false;
            let r = sim.run_partial(|row| nan |= row.iter().any(|v| v.is_nan()), |_, _| {});
            Ok::<_, String>((nan, r))
        }));
        match run {
            Err(_) => failures.push(format!("{name}: the run panicked")),
            Ok(Err(e)) => failures.push(format!("{name}: check accepted it, the run refused it: {e}")),
            Ok(Ok((nan, (summary, _)))) => {
                // every figure of the run, as the files write them
                let figures = summary.figures();
                if nan || figures.iter().any(|e| e.number().is_some_and(f64::is_nan)) {
                    failures.push(format!("{name}: NaN in the output"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}
