//! Plausible ranges of physical parameters: outside the range no machine has such a value
//! (an error, usually a unit slip); outside the typical band it is possible but unusual (a
//! warning). Each range lives beside the field it bounds, as an associated constant of its
//! type (`Material::YOUNGS_MODULUS`, `BackupBearing::STIFFNESS`), with the reason for its
//! limits.

/// The range of one parameter, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plausible {
    /// What the value is, for messages ("Young's modulus").
    pub what: &'static str,
    /// Unit the messages use, and its size in SI units (`"GPa"`, 1e9).
    pub unit: (&'static str, f64),
    /// Smallest and largest plausible value, SI: outside is an error.
    pub min: f64,
    pub max: f64,
    /// Typical band, SI: outside it (inside [min, max]) is a warning.
    pub typical: (f64, f64),
}

/// One problem with one parameter, by its key relative to the parameter's table.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    /// Key of the value, relative to its table (`"stiffness"`, `"housing.damping"`).
    pub key: &'static str,
    /// Whether it is only a warning (the value is possible but unusual).
    pub warning: bool,
    /// What was expected, or why the value is doubtful.
    pub message: String,
}

impl Issue {
    /// An error at `key`.
    pub fn error(key: &'static str, message: impl Into<String>) -> Self {
        Issue { key, warning: false, message: message.into() }
    }
}

impl Plausible {
    fn show(&self, v: f64) -> String {
        match self.unit.0 {
            "" => crate::units::short(v / self.unit.1),
            unit => format!("{} {unit}", crate::units::short(v / self.unit.1)),
        }
    }

    /// The issue of value `v` at `key`, if any: NaN, or outside [min, max], is an error;
    /// outside the typical band a warning.
    pub fn check(&self, key: &'static str, v: f64) -> Option<Issue> {
        let band = format!("{} to {}", self.show(self.typical.0), self.show(self.typical.1));
        if !(v >= self.min && v <= self.max) {
            return Some(Issue::error(
                key,
                format!(
                    "expected {} from {} to {} (typically {band}); {} is outside what any machine has (a unit slip?)",
                    self.what,
                    self.show(self.min),
                    self.show(self.max),
                    if v.is_nan() { "NaN".to_string() } else { self.show(v) }
                ),
            ));
        }
        if v < self.typical.0 || v > self.typical.1 {
            return Some(Issue {
                key,
                warning: true,
                message: format!("{} {} is unusual: typically {band}", self.what, self.show(v)),
            });
        }
        None
    }
}
