//! Summary figures: the numbers and classes a run (or a measured record) is judged by, each
//! under one name everywhere — summary.json, a sweep's result columns and heat-map axes, a
//! calibration's drop observations, report.html, `bbsim check` and Python.
//!
//! A figure is declared once, as a [`Figure`] constant beside the code that computes it (its
//! key, unit, meaning and how a page shows it), and written into a [`Figures`] list by the
//! one function that fills it, for every run alike: a figure a run cannot compute (no
//! contact, no RDQ parameters) is written with no value, so that the names of a model's
//! figures are known before any run and cannot drift from the values (the idea of
//! [`Channels`](crate::simulation::Channels), for the summary).
//!
//! Names: a run's own figures go by their key (`final_speed_rpm`); a part's by the part's name
//! and the key (`bb1_vval`, `amb1_peak_force_n`). summary.json lists a part's figures under its
//! key inside the part's object (`bearings[0].vval`).

use std::fmt;

/// A figure's declaration: its key, unit and meaning, and how a page shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figure {
    /// The key within its owner, with its SI unit as a suffix: `vval`, `peak_contact_force_n`.
    pub key: &'static str,
    /// The SI unit of the value ("" for none, "class" for a class name).
    pub unit: &'static str,
    /// What it is, for a page and `bbsim check`, with its thesis equation where it has one.
    pub label: &'static str,
    /// How a page shows it: the value times `scale`, in `shown_unit`, to `decimals` places.
    pub scale: f64,
    pub shown_unit: &'static str,
    pub decimals: usize,
}

impl Figure {
    /// A number in its SI unit, shown to `decimals` places.
    pub const fn number(key: &'static str, unit: &'static str, label: &'static str, decimals: usize) -> Self {
        Figure { key, unit, label, scale: 1.0, shown_unit: unit, decimals }
    }

    /// A class name (a key such as `"rocking"` or `"zone_b"`).
    pub const fn class(key: &'static str, label: &'static str) -> Self {
        Figure { key, unit: "class", label, scale: 1.0, shown_unit: "", decimals: 0 }
    }

    /// The same figure shown as `scale` × its value in `unit` (µm for m, % for a fraction).
    pub const fn shown(self, scale: f64, unit: &'static str, decimals: usize) -> Self {
        Figure { scale, shown_unit: unit, decimals, ..self }
    }

    /// Whether its values are class names.
    pub fn is_class(&self) -> bool {
        self.unit == "class"
    }
}

/// A figure's value: a number, a class name, or none (not computed in this run).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Class(String),
    None,
}

/// Who a figure belongs to.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Owner {
    /// The run (or the record) as a whole.
    Run,
    /// A part of the model: its group in summary.json (`"bearings"`, `"ambs"`) and its name.
    Part { group: &'static str, name: String },
}

impl Owner {
    /// A backup bearing.
    pub fn bearing(name: &str) -> Self {
        Owner::Part { group: "bearings", name: name.to_string() }
    }

    /// An AMB.
    pub fn amb(name: &str) -> Self {
        Owner::Part { group: "ambs", name: name.to_string() }
    }

    /// The part's name (`None` for the run).
    pub fn name(&self) -> Option<&str> {
        match self {
            Owner::Run => None,
            Owner::Part { name, .. } => Some(name),
        }
    }
}

/// One figure of a run: whose, which, and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub owner: Owner,
    pub figure: Figure,
    pub value: Value,
}

impl Entry {
    /// Its name: the key for the run's own figures, `<part>_<key>` for a part's.
    pub fn name(&self) -> String {
        match &self.owner {
            Owner::Run => self.figure.key.to_string(),
            Owner::Part { name, .. } => format!("{name}_{}", self.figure.key),
        }
    }

    /// The number, if it is one.
    pub fn number(&self) -> Option<f64> {
        match self.value {
            Value::Number(v) => Some(v),
            _ => None,
        }
    }
}

/// The figures of a run in the order they were written, each owner's together.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figures {
    owner: Option<Owner>,
    entries: Vec<Entry>,
}

impl Figures {
    pub fn new() -> Self {
        Figures::default()
    }

    /// The figures that follow belong to `owner`.
    pub fn owner(&mut self, owner: Owner) {
        self.owner = Some(owner);
    }

    fn push(&mut self, figure: Figure, value: Value) {
        let owner = self.owner.clone().unwrap_or(Owner::Run);
        self.entries.push(Entry { owner, figure, value });
    }

    /// A number. One that is not finite is kept as it is, for the checks that look for one
    /// (the files write it as null).
    pub fn number(&mut self, f: &Figure, v: Option<f64>) {
        self.push(*f, v.map_or(Value::None, Value::Number));
    }

    /// A class name.
    pub fn class(&mut self, f: &Figure, v: Option<&str>) {
        self.push(*f, v.map_or(Value::None, |s| Value::Class(s.to_string())));
    }

    /// Appends `other`'s figures of `owner`.
    pub fn extend_owned(&mut self, other: &Figures, owner: &Owner) {
        self.entries.extend(other.of(owner).cloned());
    }

    pub fn iter(&self) -> impl Iterator<Item = &Entry> {
        self.entries.iter()
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The figures of `owner`.
    pub fn of<'a>(&'a self, owner: &'a Owner) -> impl Iterator<Item = &'a Entry> + 'a {
        self.entries.iter().filter(move |e| &e.owner == owner)
    }

    /// The figure named `name` (`bb1_vval`, `final_speed_rpm`).
    pub fn get(&self, name: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| match &e.owner {
            Owner::Run => e.figure.key == name,
            Owner::Part { name: part, .. } => {
                name.strip_prefix(part.as_str()).and_then(|r| r.strip_prefix('_')) == Some(e.figure.key)
            }
        })
    }

    /// The number named `name`, if the run has one.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.get(name).and_then(Entry::number)
    }

    /// The number `key` of part `part` (`("bb1", "vval")`).
    pub fn part_value(&self, part: &str, key: &str) -> Option<f64> {
        self.entries.iter().find(|e| e.owner.name() == Some(part) && e.figure.key == key).and_then(Entry::number)
    }

    /// Every name, in order.
    pub fn names(&self) -> Vec<String> {
        self.entries.iter().map(Entry::name).collect()
    }

    /// The owners, in the order they first appear.
    pub fn owners(&self) -> Vec<&Owner> {
        let mut out: Vec<&Owner> = Vec::new();
        for e in &self.entries {
            if !out.contains(&&e.owner) {
                out.push(&e.owner);
            }
        }
        out
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Number(v) => write!(f, "{v}"),
            Value::Class(s) => f.write_str(s),
            Value::None => f.write_str("—"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Figure = Figure::number("peak_n", "N", "peak", 0);
    const C: Figure = Figure::class("kind", "kind");

    #[test]
    fn names_owners_and_lookup() {
        let mut f = Figures::new();
        f.number(&Figure::number("simulated_s", "s", "simulated", 3), Some(1.0));
        f.owner(Owner::bearing("bb1"));
        f.number(&A, Some(5.0));
        f.class(&C, Some("rocking"));
        f.owner(Owner::bearing("bb1_x"));
        f.number(&A, None);
        assert_eq!(f.names(), ["simulated_s", "bb1_peak_n", "bb1_kind", "bb1_x_peak_n"]);
        assert_eq!(f.value("bb1_peak_n"), Some(5.0));
        assert_eq!(f.get("bb1_x_peak_n").unwrap().value, Value::None);
        assert_eq!(f.get("bb1_kind").unwrap().value, Value::Class("rocking".into()));
        assert_eq!(f.part_value("bb1", "peak_n"), Some(5.0));
        assert_eq!(f.owners().len(), 3);
        assert!(f.get("bb2_peak_n").is_none());
    }
}
