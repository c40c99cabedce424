//! A checked walk over a parsed TOML document.
//!
//! Every value read is addressed by its key path (`shaft[3].outer_diameter`); every problem is
//! recorded with that path, the value as written, what was expected and the file line, and the
//! walk goes on so that one load reports all problems. Keys that no reader asked for are
//! reported as unknown, with the closest valid key suggested.

use std::cell::RefCell;
use std::ops::Range;
use std::path::{Path, PathBuf};

use toml_edit::{Item, TableLike, Value};

use crate::error::ModelError;
use crate::plausible::Issue;
use crate::units::{parse_quantity, Dim};
use crate::warning::Warning;

/// The source text and the problems found so far.
pub struct Ctx<'s> {
    src: &'s str,
    errors: RefCell<Vec<ModelError>>,
    warnings: RefCell<Vec<Warning>>,
    /// Directory that relative file names in the document are resolved against (the model
    /// file's own directory); `None`: the working directory.
    base_dir: Option<PathBuf>,
}

impl<'s> Ctx<'s> {
    pub fn new(src: &'s str) -> Self {
        Ctx { src, errors: RefCell::new(Vec::new()), warnings: RefCell::new(Vec::new()), base_dir: None }
    }

    /// Resolves relative file names against `dir`.
    pub fn with_base_dir(mut self, dir: Option<&Path>) -> Self {
        self.base_dir = dir.map(Path::to_path_buf);
        self
    }

    /// A file name of the document as a path: relative names against the base directory.
    pub fn resolve_path(&self, name: &str) -> PathBuf {
        match &self.base_dir {
            Some(d) if Path::new(name).is_relative() => d.join(name),
            _ => PathBuf::from(name),
        }
    }

    /// 1-based (line, column) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.src.len());
        let before = &self.src[..offset];
        let line = before.matches('\n').count() + 1;
        let col = before.rfind('\n').map(|p| offset - p).unwrap_or(offset + 1);
        (line, col)
    }

    /// Records a problem.
    pub fn error(&self, path: &str, span: Option<Range<usize>>, value: Option<String>, expected: impl Into<String>) {
        let line = span.map(|s| self.line_col(s.start));
        self.errors.borrow_mut().push(ModelError { path: path.to_string(), value, expected: expected.into(), line });
    }

    /// The text of a span as written in the file.
    fn text(&self, span: &Option<Range<usize>>) -> Option<String> {
        span.as_ref().and_then(|s| self.src.get(s.clone())).map(|t| t.trim().to_string())
    }

    pub fn has_errors(&self) -> bool {
        !self.errors.borrow().is_empty()
    }

    /// Number of problems recorded so far.
    pub fn error_count(&self) -> usize {
        self.errors.borrow().len()
    }

    pub fn into_errors(self) -> Vec<ModelError> {
        self.errors.into_inner()
    }

    /// Records a warning (a value possible but doubtful).
    pub fn warn(&self, w: Warning) {
        self.warnings.borrow_mut().push(w);
    }

    /// The warnings recorded so far, taken out.
    pub fn take_warnings(&self) -> Vec<Warning> {
        std::mem::take(&mut *self.warnings.borrow_mut())
    }
}

/// A TOML value, wherever it sits (a table entry or an array element).
#[derive(Clone, Copy)]
enum Raw<'a> {
    Item(&'a Item),
    Value(&'a Value),
}

/// A value at a known key path.
#[derive(Clone)]
pub struct Field<'a> {
    ctx: &'a Ctx<'a>,
    pub path: String,
    raw: Raw<'a>,
}

impl<'a> Field<'a> {
    fn span(&self) -> Option<Range<usize>> {
        match self.raw {
            Raw::Item(i) => i.span(),
            Raw::Value(v) => v.span(),
        }
    }

    fn value(&self) -> Option<&'a Value> {
        match self.raw {
            Raw::Item(i) => i.as_value(),
            Raw::Value(v) => Some(v),
        }
    }

    /// The value as written in the file (for messages).
    pub fn written(&self) -> String {
        self.ctx.text(&self.span()).unwrap_or_else(|| match self.value() {
            Some(v) => v.to_string().trim().to_string(),
            None => "(a table)".to_string(),
        })
    }

    /// Records a problem with this value.
    pub fn error(&self, expected: impl Into<String>) {
        self.ctx.error(&self.path, self.span(), Some(self.written()), expected);
    }

    /// Records a warning about this value: `code` and a sentence, with the value as written.
    pub fn warn(&self, code: &'static str, message: impl Into<String>) {
        let message = format!("{} (written {})", message.into(), self.written());
        self.ctx.warn(Warning::at(code, self.path.clone(), message));
    }

    /// A file name given by this (string) value, resolved like every file name of the document
    /// ([`Ctx::resolve_path`]).
    pub fn path_value(&self) -> Option<PathBuf> {
        self.string().map(|s| self.ctx.resolve_path(s))
    }

    /// A quantity of dimension `dim`: a bare number (SI) or a string with units.
    pub fn quantity(&self, dim: Dim) -> Option<f64> {
        let expected = || {
            format!(
                "expected {} such as {} (a number in {} or a string with units)",
                dim.describe(),
                dim.example(),
                dim.si_unit()
            )
        };
        match self.value() {
            Some(Value::Float(f)) => {
                let v = *f.value();
                if v.is_finite() {
                    Some(v)
                } else {
                    self.error(format!("{} (not a finite number)", expected()));
                    None
                }
            }
            Some(Value::Integer(i)) => Some(*i.value() as f64),
            Some(Value::String(s)) => match parse_quantity(s.value(), dim) {
                Ok(v) => Some(v),
                Err(e) => {
                    self.error(format!("{}; {e}", expected()));
                    None
                }
            },
            _ => {
                self.error(expected());
                None
            }
        }
    }

    /// A quantity that must be strictly positive.
    pub fn positive(&self, dim: Dim) -> Option<f64> {
        let v = self.quantity(dim)?;
        if v > 0.0 {
            Some(v)
        } else {
            self.error(format!(
                "expected a positive {}",
                dim.describe().trim_start_matches("a ").trim_start_matches("an ")
            ));
            None
        }
    }

    /// A quantity that must not be negative.
    pub fn non_negative(&self, dim: Dim) -> Option<f64> {
        let v = self.quantity(dim)?;
        if v >= 0.0 {
            Some(v)
        } else {
            self.error(format!("expected {} that is not negative", dim.describe()));
            None
        }
    }

    /// Whether the value is an array (records nothing).
    pub fn is_array(&self) -> bool {
        matches!(self.value(), Some(Value::Array(_)))
    }

    /// Whether the value is a string (records nothing).
    pub fn is_str(&self) -> bool {
        matches!(self.value(), Some(Value::String(_)))
    }

    pub fn string(&self) -> Option<&'a str> {
        match self.value() {
            Some(Value::String(s)) => Some(s.value().as_str()),
            _ => {
                self.error("expected a string");
                None
            }
        }
    }

    /// One of a fixed set of words.
    pub fn choice<T: Copy>(&self, options: &[(&str, T)]) -> Option<T> {
        let names: Vec<String> = options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
        let s = match self.value() {
            Some(Value::String(s)) => s.value().as_str(),
            _ => {
                self.error(format!("expected one of {}", names.join(", ")));
                return None;
            }
        };
        match options.iter().find(|(n, _)| *n == s) {
            Some((_, t)) => Some(*t),
            None => {
                self.error(format!("expected one of {}", names.join(", ")));
                None
            }
        }
    }

    pub fn bool(&self) -> Option<bool> {
        match self.value() {
            Some(Value::Boolean(b)) => Some(*b.value()),
            _ => {
                self.error("expected true or false");
                None
            }
        }
    }

    /// A non-negative integer (an index or a count).
    pub fn index(&self) -> Option<usize> {
        match self.value() {
            Some(Value::Integer(i)) if *i.value() >= 0 => Some(*i.value() as usize),
            _ => {
                self.error("expected a non-negative integer");
                None
            }
        }
    }

    /// The elements of an array value.
    pub fn array(&self) -> Option<Vec<Field<'a>>> {
        match self.value() {
            Some(Value::Array(a)) => Some(
                a.iter()
                    .enumerate()
                    .map(|(i, v)| Field { ctx: self.ctx, path: format!("{}[{i}]", self.path), raw: Raw::Value(v) })
                    .collect(),
            ),
            _ => {
                self.error("expected an array");
                None
            }
        }
    }

    /// An array of quantities; `None` if it is not one (errors recorded per element).
    pub fn quantities(&self, dim: Dim) -> Option<Vec<f64>> {
        let items = self.array()?;
        let vals: Vec<Option<f64>> = items.iter().map(|f| f.quantity(dim)).collect();
        vals.into_iter().collect()
    }

    /// A quantity, or an array of quantities.
    pub fn quantity_or_list(&self, dim: Dim) -> Option<Vec<f64>> {
        match self.value() {
            Some(Value::Array(_)) => self.quantities(dim),
            _ => self.quantity(dim).map(|v| vec![v]),
        }
    }

    /// Whether the value is a table (records nothing).
    pub fn is_table(&self) -> bool {
        match self.raw {
            Raw::Item(i) => i.as_table_like().is_some(),
            Raw::Value(v) => matches!(v, Value::InlineTable(_)),
        }
    }

    /// A table (`[name]` or inline `{ ... }`).
    pub fn table(&self) -> Option<Table<'a>> {
        let t: Option<&'a dyn TableLike> = match self.raw {
            Raw::Item(i) => i.as_table_like(),
            Raw::Value(Value::InlineTable(t)) => Some(t),
            Raw::Value(_) => None,
        };
        match t {
            Some(t) => Some(Table {
                ctx: self.ctx,
                path: self.path.clone(),
                t,
                span: self.span(),
                asked: RefCell::new(Vec::new()),
            }),
            None => {
                self.error("expected a table");
                None
            }
        }
    }

    /// An array of tables (`[[name]]` or `name = [{...}, {...}]`).
    pub fn tables(&self) -> Option<Vec<Table<'a>>> {
        match self.raw {
            Raw::Item(Item::ArrayOfTables(a)) => Some(
                a.iter()
                    .enumerate()
                    .map(|(i, t)| Table {
                        ctx: self.ctx,
                        path: format!("{}[{i}]", self.path),
                        t,
                        span: t.span(),
                        asked: RefCell::new(Vec::new()),
                    })
                    .collect(),
            ),
            _ => {
                if matches!(self.value(), Some(Value::Array(_))) {
                    let items = self.array()?;
                    let tables: Vec<Option<Table<'a>>> = items.iter().map(|f| f.table()).collect();
                    tables.into_iter().collect()
                } else {
                    self.error(format!("expected an array of tables (write [[{}]] before each entry)", self.path));
                    None
                }
            }
        }
    }
}

/// A table at a known key path, recording which keys were asked for.
pub struct Table<'a> {
    ctx: &'a Ctx<'a>,
    pub path: String,
    t: &'a dyn TableLike,
    span: Option<Range<usize>>,
    asked: RefCell<Vec<&'static str>>,
}

impl<'a> Table<'a> {
    /// A root table.
    pub fn root(ctx: &'a Ctx<'a>, t: &'a dyn TableLike) -> Self {
        Table { ctx, path: String::new(), t, span: None, asked: RefCell::new(Vec::new()) }
    }

    fn child_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// The value at `key`, if present.
    pub fn get(&self, key: &'static str) -> Option<Field<'a>> {
        self.asked.borrow_mut().push(key);
        self.t.get(key).map(|i| Field { ctx: self.ctx, path: self.child_path(key), raw: Raw::Item(i) })
    }

    /// Whether `key` is present (counts as asked for).
    pub fn has(&self, key: &'static str) -> bool {
        self.get(key).is_some()
    }

    /// The value at `key`, recording a problem if it is missing.
    pub fn require(&self, key: &'static str, expected: &str) -> Option<Field<'a>> {
        let f = self.get(key);
        if f.is_none() {
            self.missing(key, expected);
        }
        f
    }

    /// The `name` strings of the entries of the array of tables at `key`, read without
    /// recording anything (references to an entry that failed to read for another reason
    /// are then not reported as unknown names).
    pub fn entry_names(&self, key: &str) -> Vec<String> {
        let name = |t: &dyn TableLike| t.get("name").and_then(|i| i.as_str()).map(str::to_string);
        match self.t.get(key) {
            Some(Item::ArrayOfTables(a)) => a.iter().filter_map(|t| name(t)).collect(),
            Some(Item::Value(Value::Array(a))) => {
                a.iter().filter_map(|v| v.as_inline_table()).filter_map(|t| name(t)).collect()
            }
            _ => Vec::new(),
        }
    }

    /// Records that `key` is missing.
    pub fn missing(&self, key: &str, expected: &str) {
        self.ctx.error(&self.child_path(key), self.span.clone(), None, format!("missing; expected {expected}"));
    }

    /// Records a problem with the table as a whole.
    pub fn error(&self, expected: impl Into<String>) {
        self.ctx.error(&self.path, self.span.clone(), None, expected);
    }

    /// Records a problem with the value at `key`.
    pub fn key_error(&self, key: &'static str, expected: impl Into<String>) {
        match self.get(key) {
            Some(f) => f.error(expected),
            None => self.ctx.error(&self.child_path(key), self.span.clone(), None, expected),
        }
    }

    /// Records a warning about the value at `key` (or the key, if absent).
    pub fn key_warning(&self, key: &'static str, code: &'static str, message: impl Into<String>) {
        match self.get(key) {
            Some(f) => f.warn(code, message),
            None => self.ctx.warn(Warning::at(code, self.child_path(key), message)),
        }
    }

    /// Records the issues of a type's `validate()` at their keys (`housing.damping` is the
    /// key `damping` of the sub-table `housing`). Returns whether there was an error.
    pub fn report(&self, issues: Vec<Issue>) -> bool {
        let mut failed = false;
        for issue in issues {
            failed |= !issue.warning;
            match issue.key.split_once('.') {
                Some((table, key)) => match self.get(table).and_then(|f| f.table()) {
                    Some(sub) => sub.report_one(key, issue),
                    None => self.report_one(issue.key, issue),
                },
                None => self.report_one(issue.key, issue),
            }
        }
        failed
    }

    fn report_one(&self, key: &'static str, issue: Issue) {
        if issue.warning {
            self.key_warning(key, crate::warning::codes::NEAR_RANGE_EDGE, issue.message);
        } else {
            self.key_error(key, issue.message);
        }
    }

    /// A quantity at `key`, or `default` when absent.
    pub fn quantity_or(&self, key: &'static str, dim: Dim, default: f64) -> Option<f64> {
        match self.get(key) {
            Some(f) => f.quantity(dim),
            None => Some(default),
        }
    }

    /// A strictly positive quantity at `key`, or `default` when absent.
    pub fn positive_or(&self, key: &'static str, dim: Dim, default: f64) -> Option<f64> {
        match self.get(key) {
            Some(f) => f.positive(dim),
            None => Some(default),
        }
    }

    /// A quantity at `key` that must not be negative, or `default` when absent.
    pub fn non_negative_or(&self, key: &'static str, dim: Dim, default: f64) -> Option<f64> {
        match self.get(key) {
            Some(f) => f.non_negative(dim),
            None => Some(default),
        }
    }

    pub fn bool_or(&self, key: &'static str, default: bool) -> Option<bool> {
        match self.get(key) {
            Some(f) => f.bool(),
            None => Some(default),
        }
    }

    /// For a required key that is missing: a key written in its place, misspelled (`verison`
    /// for `version`), reported at its own line as unknown, with `want` suggested; false if
    /// there is none.
    pub fn misspelled(&self, want: &str, expected: &str) -> bool {
        let best = self
            .t
            .iter()
            .map(|(k, item)| (strsim::jaro_winkler(k, want), k, item))
            .filter(|(s, _, _)| *s > 0.8)
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let Some((_, key, item)) = best else { return false };
        let span = self.t.key(key).and_then(|k| k.span()).or_else(|| item.span());
        self.ctx.error(&self.child_path(key), span, None, format!("unknown key; did you mean `{want}`? ({expected})"));
        true
    }

    /// Reports every key that no reader asked for, with the closest valid key.
    pub fn finish(self) {
        let asked = self.asked.borrow();
        for (key, item) in self.t.iter() {
            if asked.contains(&key) {
                continue;
            }
            let best = asked
                .iter()
                .map(|k| (strsim::jaro_winkler(key, k), *k))
                .filter(|(s, _)| *s > 0.7)
                .max_by(|a, b| a.0.total_cmp(&b.0));
            let mut valid: Vec<&str> = asked.clone();
            valid.sort();
            valid.dedup();
            let msg = match best {
                Some((_, k)) => format!("unknown key; did you mean `{k}`?"),
                None => format!("unknown key; valid keys here: {}", valid.join(", ")),
            };
            let span = self.t.key(key).and_then(|k| k.span()).or_else(|| item.span());
            self.ctx.error(&self.child_path(key), span, None, msg);
        }
    }
}
