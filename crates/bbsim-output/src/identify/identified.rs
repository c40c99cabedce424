//! What an identification found: the rows of its table, its JSON fields, the model-file keys
//! it sets, its plots and warnings; its `--json` document and `identified.toml`.

use serde_json::Value;

use crate::plot::LinePlot;

/// One row of the printed table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// What it is, e.g. "radial clearance".
    pub quantity: String,
    /// The value with its unit, e.g. "291.3 µm".
    pub value: String,
    /// One standard deviation with its unit, or empty.
    pub uncertainty: String,
}

impl Row {
    pub fn new(quantity: impl Into<String>, value: impl Into<String>, uncertainty: impl Into<String>) -> Row {
        Row { quantity: quantity.into(), value: value.into(), uncertainty: uncertainty.into() }
    }
}

/// One model-file key the identification sets.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelKey {
    /// Its path, as for `--set`: `backup_bearings[0].clearance`.
    pub key: String,
    /// Its value as TOML: `"291.3 um"`, `0.21`, `[{ order = 1, amplitude = "3 um" }]`.
    pub value: String,
    /// Where it came from, for the comment above it: "circle fit of rec.csv, 1 200 points,
    /// ±0.4 µm (1σ)".
    pub comment: String,
}

/// What an identification found.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The identification, e.g. "clearance" (the JSON's `what`, the files' stem).
    pub what: &'static str,
    pub rows: Vec<Row>,
    /// The JSON document's fields (an object), without `what`, `warnings` and `keys`.
    pub json: Value,
    pub keys: Vec<ModelKey>,
    /// The plots, each with its file stem (`clearance_fit` → clearance_fit.png, .svg).
    pub plots: Vec<(String, LinePlot)>,
    pub warnings: Vec<String>,
}

impl Identified {
    /// The `--json` document: the fields, `what`, `warnings` and `keys` (path → TOML value).
    pub fn json_document(&self) -> Value {
        let mut doc = match &self.json {
            Value::Object(m) => m.clone(),
            other => {
                let mut m = serde_json::Map::new();
                m.insert("result".into(), other.clone());
                m
            }
        };
        doc.insert("what".into(), Value::from(self.what));
        doc.insert("warnings".into(), Value::from(self.warnings.clone()));
        let keys: serde_json::Map<String, Value> =
            self.keys.iter().map(|k| (k.key.clone(), Value::from(k.value.clone()))).collect();
        doc.insert("keys".into(), Value::Object(keys));
        Value::Object(doc)
    }

    /// identified.toml: each key under a comment saying where it came from.
    pub fn fragment_text(&self) -> String {
        let mut s = format!(
            "# bbsim identify {}: model-file keys from measurements (apply with --apply MODEL --out NEW.toml,\n\
             # or --set KEY=VALUE for each)\n",
            self.what
        );
        for w in &self.warnings {
            s += &format!("# warning: {w}\n");
        }
        for k in &self.keys {
            for line in k.comment.lines() {
                s += &format!("# {line}\n");
            }
            s += &format!("# {} = {}\n", k.key, k.value);
            s += &format!("{}\n", dotted_assignment(&k.key, &k.value));
        }
        s
    }
}

/// `a[0].b = v` is not TOML; the fragment spells a key path as a comment and the assignment in
/// `--set` form below it, commented when it has an index (apply it with --apply or --set).
fn dotted_assignment(key: &str, value: &str) -> String {
    if key.contains('[') {
        format!("#   --set '{key}={value}'")
    } else {
        format!("{key} = {value}")
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn sample() -> Identified {
        Identified {
            what: "clearance",
            rows: vec![Row::new("radial clearance", "291.3 µm", "0.4 µm"), Row::new("points", "1200", "")],
            json: serde_json::json!({ "radius_m": 291.3e-6 }),
            keys: vec![
                ModelKey {
                    key: "backup_bearings[0].clearance".into(),
                    value: "\"291.3 um\"".into(),
                    comment: "circle fit of rec.csv".into(),
                },
                ModelKey { key: "name".into(), value: "\"fitted\"".into(), comment: "a test".into() },
            ],
            plots: Vec::new(),
            warnings: vec!["few points".into()],
        }
    }

    #[test]
    fn the_fragment_says_where_each_key_came_from() {
        let f = sample().fragment_text();
        assert!(f.contains("# circle fit of rec.csv\n# backup_bearings[0].clearance = \"291.3 um\"\n"), "{f}");
        assert!(f.contains("\nname = \"fitted\"\n"), "{f}");
        assert!(f.contains("# warning: few points\n"), "{f}");
        // the fragment is TOML (the indexed keys are comments)
        f.parse::<toml::Table>().unwrap();
    }

    #[test]
    fn the_json_document_has_what_warnings_and_keys() {
        let d = sample().json_document();
        assert_eq!(d["what"], "clearance");
        assert_eq!(d["radius_m"], 291.3e-6);
        assert_eq!(d["warnings"][0], "few points");
        assert_eq!(d["keys"]["backup_bearings[0].clearance"], "\"291.3 um\"");
    }
}
