//! One fitted parameter: the model keys it sets, its start, its bounds and their scale, and the
//! map of its bounded range onto [0, 1] the fit works in.

use crate::sweep::Scale;

/// A fitted parameter. Values are numbers in `unit` (the unit its bounds are written in).
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    /// Model key paths (`bbsim run --set`), all set to the parameter's value.
    pub keys: Vec<String>,
    pub start: f64,
    pub lower: f64,
    pub upper: f64,
    /// The text after the number in `start` and `bounds` (`"N/m"`; empty for a bare number).
    pub unit: String,
    pub scale: Scale,
}

impl Parameter {
    /// The value at `u` ∈ [0, 1] of the bounded range (linear, or log-uniform); the bounds
    /// exactly at the ends, `u` clamped.
    pub fn value(&self, u: f64) -> f64 {
        let u = if u.is_finite() { u.clamp(0.0, 1.0) } else { 0.0 };
        if u == 0.0 {
            return self.lower;
        }
        if u == 1.0 {
            return self.upper;
        }
        if u == self.unit_of(self.start) {
            return self.start; // the start exactly as written
        }
        match self.scale {
            Scale::Linear => self.lower + u * (self.upper - self.lower),
            Scale::Log => self.lower * (self.upper / self.lower).powf(u),
        }
    }

    /// The fraction of the range at value `v` (the inverse of [`Parameter::value`]).
    pub fn unit_of(&self, v: f64) -> f64 {
        let u = match self.scale {
            Scale::Linear => (v - self.lower) / (self.upper - self.lower),
            Scale::Log => (v / self.lower).ln() / (self.upper / self.lower).ln(),
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// dv/du at `u`: the parameter's change per unit of its normalised range.
    pub fn slope(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.upper - self.lower,
            Scale::Log => self.value(u) * (self.upper / self.lower).ln(),
        }
    }

    /// The `KEY=VALUE` overrides of value `v` (a literal that reads back exactly).
    pub fn sets(&self, v: f64) -> Vec<String> {
        let lit = crate::sweep::literal(v, &self.unit);
        self.keys.iter().map(|k| format!("{k}={lit}")).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_exact_at_the_ends_and_inverts() {
        let p = Parameter {
            name: "k".into(),
            keys: vec!["a".into()],
            start: 2e5,
            lower: 1e5,
            upper: 1e6,
            unit: "N/m".into(),
            scale: Scale::Log,
        };
        assert_eq!(p.value(0.0), 1e5);
        assert_eq!(p.value(1.0), 1e6);
        assert!((p.unit_of(p.value(0.3)) - 0.3).abs() < 1e-12);
        assert_eq!(p.sets(2e5), vec!["a=\"200000.0 N/m\"".to_string()]);
        assert_eq!(p.value(f64::NAN), 1e5);
    }
}
