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
    /// The model text itself is not TOML: the message and the 1-based line and column.
    #[error("{}", match line { Some((l, c)) => format!("line {l}, column {c}: not valid TOML: {message}"), None => format!("not valid TOML: {message}") })]
    Toml { message: String, line: Option<(usize, usize)> },
}

impl OverrideError {
    fn toml(text: &str, e: toml_edit::TomlError) -> Self {
        let line = e.span().map(|s| crate::io::toml_reader::Ctx::new(text).line_col(s.start));
        OverrideError::Toml { message: e.message().trim().to_string(), line }
    }
}

fn parse_doc(text: &str) -> Result<DocumentMut, OverrideError> {
    text.parse().map_err(|e| OverrideError::toml(text, e))
}

/// One path segment: a key and an optional array index. The error says what is wrong with
/// the key (a negative, empty or non-numeric index, a name that is not a key).
fn segments(key: &str) -> Result<Vec<(String, Option<usize>)>, String> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, idx) = match part.find('[') {
            Some(p) => {
                let rest = part[p + 1..]
                    .strip_suffix(']')
                    .ok_or_else(|| format!("`{part}`: an index is written `name[N]`, with one closing `]`"))?;
                let rest = rest.trim();
                let index = match rest.parse::<usize>() {
                    Ok(i) => i,
                    Err(_) if rest.is_empty() => {
                        return Err(format!("`{part}`: the index is empty; give the entry's number, counting from 0"))
                    }
                    Err(_) if rest.bytes().all(|b| b.is_ascii_digit()) => {
                        return Err(format!("`{part}`: the index {rest} is far beyond any model's entries"))
                    }
                    Err(_) => {
                        return Err(format!(
                            "`{part}`: the index `{rest}` is not a whole number from 0 up (entries count from 0; \
                             there is no negative index)"
                        ))
                    }
                };
                (&part[..p], Some(index))
            }
            None => (part, None),
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("`{key}` has an empty key name (two dots, or a dot at an end)"));
        }
        if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(format!("`{name}` is not a key name (letters, digits, `_` and `-`)"));
        }
        out.push((name.to_string(), idx));
    }
    Ok(out)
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
    let doc = parse_doc(text)?;
    let segs = segments(key.trim()).map_err(|message| OverrideError::Path { key: key.trim().to_string(), message })?;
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
    let mut doc = parse_doc(text)?;
    for key in keys {
        let segs =
            segments(key.trim()).map_err(|message| OverrideError::Path { key: key.trim().to_string(), message })?;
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
    let mut doc = parse_doc(text)?;
    for o in overrides {
        let (key, value) = o.split_once('=').ok_or_else(|| OverrideError::Syntax(o.clone()))?;
        let key = key.trim();
        let segs = segments(key).map_err(|message| OverrideError::Path { key: key.to_string(), message })?;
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

    /// A bad index is named as such, not as a missing `=`.
    #[test]
    fn a_bad_index_says_what_is_wrong_with_it() {
        let text = "version = 1\n[[backup_bearings]]\nname = \"bb1\"\n";
        for (set, want) in [
            ("backup_bearings[-1].friction=0.1", "no negative index"),
            ("backup_bearings[a].friction=0.1", "`a` is not a whole number"),
            ("backup_bearings[].friction=0.1", "the index is empty"),
            ("backup_bearings[99999999999999999999].friction=0.1", "far beyond"),
            ("backup_bearings[0.friction=0.1", "one closing `]`"),
        ] {
            let e = apply_overrides(text, &[set.into()]).unwrap_err().to_string();
            assert!(e.contains(want) && !e.contains("KEY=VALUE"), "{set}: {e}");
        }
    }

    /// A TOML syntax error in the model keeps its line and column.
    #[test]
    fn a_toml_error_keeps_its_line() {
        let e = apply_overrides("version = 1\n[event\n", &["event.drop_speed=1".into()]).unwrap_err();
        assert!(matches!(e, OverrideError::Toml { line: Some((2, _)), .. }), "{e:?}");
        assert!(e.to_string().starts_with("line 2, column"), "{e}");
    }
}
