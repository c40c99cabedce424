//! A run's [`Figures`] as the files write them: flat by name (a sweep's journal and result
//! columns, Python's `Result.figures`), per owner by key (summary.json's run, bearing and AMB
//! objects), and as the table `bbsim check` prints (name, unit, meaning). One name per figure
//! everywhere; nothing here names a figure.

use bbsim_core::figures::{Entry, Figures, Owner, Value};
use serde_json::{json, Map};

/// A value as JSON: a number, a class name, or null (also for a number that is not finite).
pub fn value_json(v: &Value) -> serde_json::Value {
    match v {
        Value::Number(x) if x.is_finite() => json!(x),
        Value::Class(s) => json!(s),
        Value::Number(_) | Value::None => serde_json::Value::Null,
    }
}

/// Every figure by its name (`bb1_vval`, `final_speed_rpm`).
pub fn flat(f: &Figures) -> Map<String, serde_json::Value> {
    f.iter().map(|e| (e.name(), value_json(&e.value))).collect()
}

/// The figures of `owner` by their keys (`vval`), as summary.json's object of the part holds them.
pub fn of_owner(f: &Figures, owner: &Owner) -> Map<String, serde_json::Value> {
    f.of(owner).map(|e| (e.figure.key.to_string(), value_json(&e.value))).collect()
}

/// The parts of `group` (`"bearings"`, `"ambs"`) in the order they appear, with their names.
pub fn parts<'a>(f: &'a Figures, group: &str) -> Vec<&'a Owner> {
    f.owners().into_iter().filter(|o| matches!(o, Owner::Part { group: g, .. } if *g == group)).collect()
}

/// A figure's value as a page shows it: scaled, to its decimals; "—" for none.
pub fn shown(e: &Entry) -> String {
    match &e.value {
        Value::Number(v) if v.is_finite() => format!("{:.*}", e.figure.decimals, v * e.figure.scale),
        Value::Class(s) => s.replace('_', " "),
        Value::Number(_) | Value::None => "—".into(),
    }
}

/// A figure's label with the unit a page shows it in: "max penetration (µm)".
pub fn shown_label(e: &Entry) -> String {
    match e.figure.shown_unit {
        "" => e.figure.label.to_string(),
        u => format!("{} ({u})", e.figure.label),
    }
}

/// The figures' names, units and meanings, one line each, for `bbsim check`: the run's, then
/// one block for the parts with the same figures (`bb1, bb2 (as bb1_<key>)`).
pub fn describe(f: &Figures) -> String {
    let mut groups: Vec<(Vec<&str>, Vec<&Entry>)> = Vec::new();
    for owner in f.owners() {
        let entries: Vec<&Entry> = f.of(owner).collect();
        let same = |g: &[&Entry]| g.iter().map(|e| e.figure.key).eq(entries.iter().map(|e| e.figure.key));
        match (owner.name(), groups.iter_mut().find(|(names, g)| !names.is_empty() && same(g))) {
            (Some(name), Some((names, _))) => names.push(name),
            (name, _) => groups.push((name.into_iter().collect(), entries)),
        }
    }
    let mut out = String::new();
    for (names, entries) in groups {
        match names.first() {
            None => out.push_str("    run\n"),
            Some(first) => out.push_str(&format!("    {} (as {first}_<key>)\n", names.join(", "))),
        }
        for e in entries {
            let unit = if e.figure.unit.is_empty() { "—" } else { e.figure.unit };
            out.push_str(&format!("      {:<26} {:<6} {}\n", e.figure.key, unit, e.figure.label));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use bbsim_core::figures::Figure;

    const P: Figure = Figure::number("peak_n", "N", "peak force", 0);
    const M: Figure = Figure::number("depth_m", "m", "depth", 2).shown(1e6, "µm", 1);

    #[test]
    fn flat_owner_and_shown() {
        let mut f = Figures::new();
        f.number(&Figure::number("simulated_s", "s", "simulated", 3), Some(1.5));
        for b in ["bb1", "bb2"] {
            f.owner(Owner::bearing(b));
            f.number(&P, Some(10.0));
            f.number(&M, None);
        }
        f.owner(Owner::amb("amb1"));
        f.number(&P, Some(3.0));
        let m = flat(&f);
        assert_eq!(m["bb2_peak_n"], json!(10.0));
        assert_eq!(m["bb1_depth_m"], serde_json::Value::Null);
        assert_eq!(of_owner(&f, &Owner::amb("amb1"))["peak_n"], json!(3.0));
        assert_eq!(parts(&f, "bearings").len(), 2);
        let e = f.get("bb1_depth_m").unwrap();
        assert_eq!((shown(e), shown_label(e)), ("—".to_string(), "depth (µm)".to_string()));
        let d = describe(&f);
        assert!(d.contains("bb1, bb2 (as bb1_<key>)"), "{d}");
        assert!(d.contains("amb1 (as amb1_<key>)"), "{d}");
        assert!(d.contains("peak_n"), "{d}");
    }
}
