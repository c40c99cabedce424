//! `--set KEY=VALUE` overrides of a model file by key path (`backup_bearings[0].stiffness`,
//! `event.drop_speed`), applied to the TOML text before it is validated, so an override gets
//! exactly the same checks and messages as the file itself.

use toml_edit::{DocumentMut, Item, TableLike, Value};

/// Why an override cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    #[error("--set {0}: expected KEY=VALUE, e.g. event.drop_speed=\"4119 rpm\"")]
    Syntax(String),
    #[error("--set {key}: {message}")]
    Path { key: String, message: String },
    #[error("the model file is not valid TOML: {0}")]
    Toml(String),
}

/// One path segment: a key and an optional array index.
fn segments(key: &str) -> Option<Vec<(String, Option<usize>)>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, idx) = match part.find('[') {
            Some(p) => {
                let rest = part[p + 1..].strip_suffix(']')?;
                (&part[..p], Some(rest.trim().parse().ok()?))
            }
            None => (part, None),
        };
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return None;
        }
        out.push((name.to_string(), idx));
    }
    Some(out)
}

/// Parses VALUE as a TOML value; anything that is not one is taken as a string
/// (`--set event.drop_speed=4119rpm` works without quotes).
fn parse_value(v: &str) -> Value {
    v.trim().parse::<Value>().unwrap_or_else(|_| Value::from(v.trim()))
}

/// Sets `segs` under `t` to `value`.
fn set_path(t: &mut dyn TableLike, segs: &[(String, Option<usize>)], value: Value) -> Result<(), String> {
    let (name, idx) = &segs[0];
    let rest = &segs[1..];
    if rest.is_empty() && idx.is_none() {
        t.insert(name, Item::Value(value));
        return Ok(());
    }
    if rest.is_empty() {
        return Err("a path must end with a key, not an array element".into());
    }
    match idx {
        None => {
            if t.get(name).is_none() {
                t.insert(name, Item::Table(toml_edit::Table::new()));
            }
            let child = t
                .get_mut(name)
                .and_then(|i| i.as_table_like_mut())
                .ok_or_else(|| format!("`{name}` is a value, not a table"))?;
            set_path(child, rest, value)
        }
        Some(k) => {
            let item = t.get_mut(name).ok_or_else(|| format!("there is no `{name}` array in the model"))?;
            let len =
                item.as_array_of_tables().map(|a| a.len()).or_else(|| item.as_array().map(|a| a.len())).unwrap_or(0);
            let missing = || format!("`{name}[{k}]` does not exist (the model has {len})");
            if let Some(a) = item.as_array_of_tables_mut() {
                let child = a.get_mut(*k).ok_or_else(missing)?;
                return set_path(child, rest, value);
            }
            if let Some(a) = item.as_array_mut() {
                let child = a.get_mut(*k).and_then(|v| v.as_inline_table_mut()).ok_or_else(missing)?;
                return set_path(child, rest, value);
            }
            Err(format!("`{name}` is not an array of tables"))
        }
    }
}

/// The value at a key path of model-file text, as a TOML value (`None` when the file does not
/// set it). Errors for a key that is not a path, or a path through a missing array element.
pub fn read_value(text: &str, key: &str) -> Result<Option<Value>, OverrideError> {
    let doc: DocumentMut =
        text.parse().map_err(|e: toml_edit::TomlError| OverrideError::Toml(e.message().to_string()))?;
    let segs = segments(key.trim()).ok_or_else(|| OverrideError::Syntax(key.to_string()))?;
    get_path(doc.as_table(), &segs).map_err(|message| OverrideError::Path { key: key.trim().to_string(), message })
}

/// The value at `segs` under `t`.
fn get_path(t: &dyn TableLike, segs: &[(String, Option<usize>)]) -> Result<Option<Value>, String> {
    let (name, idx) = &segs[0];
    let rest = &segs[1..];
    let Some(item) = t.get(name) else { return Ok(None) };
    let table: &dyn TableLike = match idx {
        None if rest.is_empty() => return Ok(item.as_value().cloned()),
        None => match item.as_table_like() {
            Some(c) => c,
            None => return Ok(None),
        },
        Some(k) => {
            let el = if let Some(a) = item.as_array_of_tables() {
                a.get(*k).map(|t| t as &dyn TableLike)
            } else {
                item.as_array().and_then(|a| a.get(*k)).and_then(|v| v.as_inline_table()).map(|t| t as &dyn TableLike)
            };
            el.ok_or_else(|| format!("`{name}[{k}]` does not exist in the model"))?
        }
    };
    if rest.is_empty() {
        return Ok(None);
    }
    get_path(table, rest)
}

/// Removes keys (by path) from model-file text; a key that is not there is an error naming it.
pub fn remove_keys(text: &str, keys: &[String]) -> Result<String, OverrideError> {
    let mut doc: DocumentMut =
        text.parse().map_err(|e: toml_edit::TomlError| OverrideError::Toml(e.message().to_string()))?;
    for key in keys {
        let segs = segments(key.trim()).ok_or_else(|| OverrideError::Syntax(key.clone()))?;
        let (last, parents) = segs.split_last().ok_or_else(|| OverrideError::Syntax(key.clone()))?;
        let missing =
            || OverrideError::Path { key: key.trim().to_string(), message: "the model does not set this key".into() };
        let mut t: &mut dyn TableLike = doc.as_table_mut();
        for (name, idx) in parents {
            let item = t.get_mut(name).ok_or_else(missing)?;
            t = match idx {
                None => item.as_table_like_mut().ok_or_else(missing)?,
                Some(k) => {
                    if item.is_array_of_tables() {
                        item.as_array_of_tables_mut()
                            .and_then(|a| a.get_mut(*k))
                            .map(|t| t as &mut dyn TableLike)
                            .ok_or_else(missing)?
                    } else {
                        item.as_array_mut()
                            .and_then(|a| a.get_mut(*k))
                            .and_then(|v| v.as_inline_table_mut())
                            .map(|t| t as &mut dyn TableLike)
                            .ok_or_else(missing)?
                    }
                }
            };
        }
        if last.1.is_some() || t.remove(&last.0).is_none() {
            return Err(missing());
        }
    }
    Ok(doc.to_string())
}

/// Applies `KEY=VALUE` overrides to model-file text. Intermediate tables are created when
/// missing (`event.drop_speed` on a file without `[event]`); array elements must exist.
pub fn apply_overrides(text: &str, overrides: &[String]) -> Result<String, OverrideError> {
    let mut doc: DocumentMut =
        text.parse().map_err(|e: toml_edit::TomlError| OverrideError::Toml(e.message().to_string()))?;
    for o in overrides {
        let (key, value) = o.split_once('=').ok_or_else(|| OverrideError::Syntax(o.clone()))?;
        let segs = segments(key.trim()).ok_or_else(|| OverrideError::Syntax(o.clone()))?;
        set_path(doc.as_table_mut(), &segs, parse_value(value))
            .map_err(|message| OverrideError::Path { key: key.trim().to_string(), message })?;
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remove_and_read_keys() {
        let text = "[event]\nfailure_time = \"1 s\"\nend_time = \"7 s\"\n[[backup_bearings]]\nname = \"bb1\"\nfriction = 0.2\n";
        let t = remove_keys(text, &["event.failure_time".into()]).unwrap();
        assert!(!t.contains("failure_time") && t.contains("end_time"), "{t}");
        assert!(read_value(&t, "event.failure_time").unwrap().is_none());
        assert_eq!(
            read_value(text, "backup_bearings[0].friction").unwrap().map(|v| v.to_string().trim().to_string()),
            Some("0.2".into())
        );
        let t = remove_keys(text, &["backup_bearings[0].friction".into()]).unwrap();
        assert!(!t.contains("friction"), "{t}");
        assert!(remove_keys(text, &["event.nothing".into()]).unwrap_err().to_string().contains("event.nothing"));
        assert!(read_value(text, "backup_bearings[3].friction").is_err());
    }

    #[test]
    fn overrides_by_path() {
        let text = "version = 1\n[[backup_bearings]]\nname = \"bb1\"\nstiffness = 1e7\n";
        let out = apply_overrides(
            text,
            &["backup_bearings[0].stiffness=\"5e7 N/m\"".into(), "event.drop_speed=4119rpm".into()],
        )
        .unwrap();
        assert!(out.contains("stiffness = \"5e7 N/m\""), "{out}");
        assert!(out.contains("[event]") && out.contains("drop_speed = \"4119rpm\""), "{out}");
        let e = apply_overrides(text, &["backup_bearings[3].stiffness=1".into()]).unwrap_err();
        assert!(e.to_string().contains("backup_bearings[3]` does not exist"), "{e}");
        assert!(apply_overrides(text, &["nonsense".into()]).is_err());
        assert!(apply_overrides(text, &["a..b=1".into()]).is_err());
    }
}
