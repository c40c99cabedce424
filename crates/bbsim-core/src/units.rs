//! Physical quantities written as strings with units (`"30 mm"`, `"211 GPa"`, `"5000 rpm"`).
//!
//! A quantity is a number followed by a unit expression: unit symbols with optional SI prefixes,
//! joined by `*`, `·` or a space (product) and `/` (quotient, binding the next symbol only), each
//! with an optional integer power (`m^3`, `m3`, `m²`). Everything is converted to SI. The radian is
//! dimensionless; cycle-counting units (`Hz`, `rpm`, `r/min`, `rev`) are converted to radians when
//! the expected quantity is an angle or an angular speed, and counted as plain cycles otherwise
//! (`"10 kHz"` as a sampling rate is 1e4 1/s, as a spin speed 2π·1e4 rad/s).
//!
//! Temperatures are in kelvin. `°C` (`degC`, `℃`) and `°F` (`degF`) are affine: a quantity
//! that is a temperature ([`Dim::TEMPERATURE`]) written in one of them alone is shifted,
//! T = (t + 273.15) K or (t + 459.67)·5/9 K; anywhere else (a temperature difference, or in
//! a product or quotient such as `W/°C`) they are intervals, 1 °C = 1 K and 1 °F = 5/9 K.

use std::fmt;

/// 0 °C in kelvin.
pub const ZERO_CELSIUS: f64 = 273.15;

/// Dimension exponents over (length, mass, time, current, temperature).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dim {
    pub length: i8,
    pub mass: i8,
    pub time: i8,
    pub current: i8,
    pub temperature: i8,
    /// True for angles and angular speeds: cycles count 2π rad.
    pub angular: bool,
    /// True for an absolute temperature: `°C` and `°F` alone are shifted to kelvin.
    pub absolute: bool,
}

const fn dim(length: i8, mass: i8, time: i8, current: i8) -> Dim {
    Dim { length, mass, time, current, temperature: 0, angular: false, absolute: false }
}

/// Per kelvin: `dim(…)` with temperature exponent −1.
const fn per_kelvin(d: Dim) -> Dim {
    Dim { temperature: -1, ..d }
}

impl Dim {
    pub const NONE: Dim = dim(0, 0, 0, 0);
    pub const LENGTH: Dim = dim(1, 0, 0, 0);
    pub const AREA: Dim = dim(2, 0, 0, 0);
    pub const MASS: Dim = dim(0, 1, 0, 0);
    pub const TIME: Dim = dim(0, 0, 1, 0);
    pub const FREQUENCY: Dim = dim(0, 0, -1, 0);
    pub const ANGLE: Dim = Dim { angular: true, ..Dim::NONE };
    pub const ANGULAR_SPEED: Dim = Dim { angular: true, ..Dim::FREQUENCY };
    pub const PRESSURE: Dim = dim(-1, 1, -2, 0);
    pub const DENSITY: Dim = dim(-3, 1, 0, 0);
    pub const FORCE: Dim = dim(1, 1, -2, 0);
    pub const TORQUE: Dim = dim(2, 1, -2, 0);
    pub const STIFFNESS: Dim = dim(0, 1, -2, 0);
    pub const DAMPING: Dim = dim(0, 1, -1, 0);
    pub const INERTIA: Dim = dim(2, 1, 0, 0);
    /// Unbalance m·e.
    pub const MASS_LENGTH: Dim = dim(1, 1, 0, 0);
    pub const ACCELERATION: Dim = dim(1, 0, -2, 0);
    pub const CURRENT: Dim = dim(0, 0, 0, 1);
    /// Torque per angle (a rotational spring), N·m/rad.
    pub const ROTARY_STIFFNESS: Dim = Dim { angular: true, ..dim(2, 1, -2, 0) };
    /// Torque per angular speed (viscous drag coefficient), N·m·s/rad.
    pub const ROTARY_DAMPING: Dim = Dim { angular: true, ..dim(2, 1, -1, 0) };
    /// Power, W.
    pub const POWER: Dim = dim(2, 1, -3, 0);
    /// A temperature, K (`"25 °C"` is 298.15 K).
    pub const TEMPERATURE: Dim = Dim { temperature: 1, absolute: true, ..Dim::NONE };
    /// A temperature difference, K (`"10 °C"` is 10 K).
    pub const TEMPERATURE_DIFFERENCE: Dim = Dim { temperature: 1, ..Dim::NONE };
    /// A heat capacity, J/K.
    pub const HEAT_CAPACITY: Dim = per_kelvin(dim(2, 1, -2, 0));
    /// A thermal conductance, W/K.
    pub const THERMAL_CONDUCTANCE: Dim = per_kelvin(dim(2, 1, -3, 0));
    /// A film (heat transfer) coefficient, W/(m²·K).
    pub const FILM_COEFFICIENT: Dim = per_kelvin(dim(0, 1, -3, 0));
    /// A thermal expansion coefficient, 1/K.
    pub const EXPANSION: Dim = per_kelvin(Dim::NONE);

    fn same_exponents(&self, o: &Dim) -> bool {
        self.length == o.length
            && self.mass == o.mass
            && self.time == o.time
            && self.current == o.current
            && self.temperature == o.temperature
    }

    // Saturating: absurd powers (`"3 W^100"`) must give a dimension error, not an overflow panic.
    fn pow(self, p: i8) -> Dim {
        Dim {
            temperature: self.temperature.saturating_mul(p),
            ..dim(
                self.length.saturating_mul(p),
                self.mass.saturating_mul(p),
                self.time.saturating_mul(p),
                self.current.saturating_mul(p),
            )
        }
    }

    fn mul(self, o: Dim) -> Dim {
        Dim {
            temperature: self.temperature.saturating_add(o.temperature),
            ..dim(
                self.length.saturating_add(o.length),
                self.mass.saturating_add(o.mass),
                self.time.saturating_add(o.time),
                self.current.saturating_add(o.current),
            )
        }
    }

    /// A human name of the quantity, for error messages.
    pub fn describe(&self) -> &'static str {
        let table: [(Dim, &str); 25] = [
            (Dim::NONE, if self.angular { "an angle" } else { "a plain number" }),
            (Dim::LENGTH, "a length"),
            (Dim::AREA, "an area"),
            (Dim::MASS, "a mass"),
            (Dim::TIME, "a time"),
            (Dim::FREQUENCY, if self.angular { "an angular speed" } else { "a frequency" }),
            (Dim::PRESSURE, "a pressure or modulus"),
            (Dim::DENSITY, "a density"),
            (Dim::FORCE, "a force"),
            (Dim::TORQUE, if self.angular { "a torque per angle (rotational stiffness)" } else { "a torque" }),
            (Dim::STIFFNESS, "a stiffness"),
            (Dim::DAMPING, "a damping coefficient"),
            (Dim::INERTIA, "a moment of inertia"),
            (Dim::MASS_LENGTH, "an unbalance (mass times length)"),
            (Dim::ACCELERATION, "an acceleration"),
            (Dim::CURRENT, "a current"),
            (dim(-2, 0, 0, 0), "an inverse area"),
            (dim(0, 0, -2, 0), "an angular acceleration"),
            (Dim::ROTARY_DAMPING, "a torque per angular speed"),
            (Dim::POWER, "a power"),
            (Dim::TEMPERATURE, if self.absolute { "a temperature" } else { "a temperature difference" }),
            (Dim::HEAT_CAPACITY, "a heat capacity"),
            (Dim::THERMAL_CONDUCTANCE, "a thermal conductance"),
            (Dim::FILM_COEFFICIENT, "a film coefficient"),
            (Dim::EXPANSION, "an expansion coefficient (per kelvin)"),
        ];
        table.iter().find(|(d, _)| d.same_exponents(self)).map(|(_, s)| *s).unwrap_or("a quantity")
    }

    /// An example of a valid value, for error messages.
    pub fn example(&self) -> &'static str {
        let table: [(Dim, &str); 22] = [
            (Dim::NONE, if self.angular { "\"30 deg\"" } else { "0.3" }),
            (Dim::LENGTH, "\"30 mm\""),
            (Dim::AREA, "\"1e-4 m^2\""),
            (Dim::MASS, "\"1.2 kg\""),
            (Dim::TIME, "\"1 s\""),
            (Dim::FREQUENCY, if self.angular { "\"5000 rpm\"" } else { "\"10 kHz\"" }),
            (Dim::PRESSURE, "\"211 GPa\""),
            (Dim::DENSITY, "\"7810 kg/m^3\""),
            (Dim::FORCE, "\"100 N\""),
            (Dim::TORQUE, if self.angular { "\"2e5 N*m/rad\"" } else { "\"0.1 N*m\"" }),
            (Dim::STIFFNESS, "\"1e7 N/m\""),
            (Dim::DAMPING, "\"500 N*s/m\""),
            (Dim::INERTIA, "\"0.01 kg*m^2\""),
            (Dim::MASS_LENGTH, "\"163 g*mm\""),
            (Dim::ACCELERATION, "\"9.81 m/s^2\""),
            (Dim::ROTARY_DAMPING, "\"1e-6 N*m*s/rad\""),
            (Dim::POWER, "\"150 W\""),
            (Dim::TEMPERATURE, if self.absolute { "\"25 °C\"" } else { "\"10 K\"" }),
            (Dim::HEAT_CAPACITY, "\"460 J/K\""),
            (Dim::THERMAL_CONDUCTANCE, "\"2.5 W/K\""),
            (Dim::FILM_COEFFICIENT, "\"15 W/m^2/K\""),
            (Dim::EXPANSION, "\"1.2e-5 1/K\""),
        ];
        table.iter().find(|(d, _)| d.same_exponents(self)).map(|(_, s)| *s).unwrap_or("a number in SI units")
    }

    /// The SI unit, for messages and column names.
    pub fn si_unit(&self) -> String {
        if self.same_exponents(&Dim::FREQUENCY) && self.angular {
            return "rad/s".into();
        }
        if self.same_exponents(&Dim::NONE) {
            return if self.angular { "rad".into() } else { "1".into() };
        }
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (e, s) in [(self.mass, "kg"), (self.length, "m"), (self.time, "s"), (self.current, "A"), (self.temperature, "K")] {
            let part = |p: i8| if p == 1 { s.to_string() } else { format!("{s}^{p}") };
            if e > 0 {
                num.push(part(e));
            } else if e < 0 {
                den.push(part(-e));
            }
        }
        let n = if num.is_empty() { "1".to_string() } else { num.join("*") };
        if den.is_empty() {
            n
        } else {
            format!("{n}/{}", den.join("/"))
        }
    }
}

/// Why a quantity string could not be read.
#[derive(Debug, Clone, PartialEq)]
pub enum UnitError {
    /// The text does not start with a number.
    NoNumber,
    /// A unit symbol is not known.
    UnknownUnit(String),
    /// The unit is known but measures something else.
    WrongDimension { found: &'static str },
    /// The number is NaN or infinite.
    NotFinite,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::NoNumber => write!(f, "it does not start with a number"),
            UnitError::UnknownUnit(u) => write!(f, "unknown unit `{u}`"),
            UnitError::WrongDimension { found } => write!(f, "its unit measures {found}"),
            UnitError::NotFinite => write!(f, "it is not a finite number"),
        }
    }
}

/// A unit symbol: SI factor, dimension, and whether it counts cycles (`Hz`, `rpm`).
struct Unit {
    factor: f64,
    dim: Dim,
    cycles: bool,
    /// For an affine temperature unit, the kelvin at its zero (273.15 for °C).
    zero: f64,
}

/// Symbols that take SI prefixes.
const PREFIXABLE: &[(&str, f64, Dim)] = &[
    ("m", 1.0, Dim::LENGTH),
    ("g", 1e-3, Dim::MASS),
    ("s", 1.0, Dim::TIME),
    ("N", 1.0, Dim::FORCE),
    ("Pa", 1.0, Dim::PRESSURE),
    ("A", 1.0, Dim::CURRENT),
    ("J", 1.0, Dim::TORQUE),
    ("W", 1.0, dim(2, 1, -3, 0)),
    ("V", 1.0, dim(2, 1, -3, -1)),
    ("H", 1.0, dim(2, 1, -2, -2)),
    ("Ohm", 1.0, dim(2, 1, -3, -2)),
    ("T", 1.0, dim(0, 1, -2, -1)),
    ("Wb", 1.0, dim(2, 1, -2, -1)),
];

/// Symbols without prefixes (checked first, so `min` is a minute, not a milli-inch).
fn plain_unit(sym: &str) -> Option<Unit> {
    use std::f64::consts::PI;
    let u = |factor: f64, dim: Dim| Some(Unit { factor, dim, cycles: false, zero: 0.0 });
    let c = |factor: f64, dim: Dim| Some(Unit { factor, dim, cycles: true, zero: 0.0 });
    let affine = |factor: f64, zero: f64| Some(Unit { factor, dim: Dim::TEMPERATURE_DIFFERENCE, cycles: false, zero });
    match sym {
        "rad" => u(1.0, Dim::NONE),
        "deg" | "°" => u(PI / 180.0, Dim::NONE),
        "rev" | "r" | "cycle" => c(1.0, Dim::NONE),
        "rpm" => c(1.0 / 60.0, Dim::FREQUENCY),
        "min" => u(60.0, Dim::TIME),
        "h" => u(3600.0, Dim::TIME),
        "Hz" => c(1.0, Dim::FREQUENCY),
        "kHz" => c(1e3, Dim::FREQUENCY),
        "MHz" => c(1e6, Dim::FREQUENCY),
        "t" => u(1000.0, Dim::MASS),
        "bar" => u(1e5, Dim::PRESSURE),
        "in" => u(0.0254, Dim::LENGTH),
        "ft" => u(0.3048, Dim::LENGTH),
        "lb" => u(0.45359237, Dim::MASS),
        "lbf" => u(4.4482216152605, Dim::FORCE),
        "psi" => u(6894.757293168, Dim::PRESSURE),
        "%" => u(0.01, Dim::NONE),
        "K" => u(1.0, Dim::TEMPERATURE_DIFFERENCE),
        "°C" | "degC" | "℃" => affine(1.0, ZERO_CELSIUS),
        "°F" | "degF" => affine(5.0 / 9.0, 459.67 * 5.0 / 9.0),
        _ => None,
    }
}

fn lookup_unit(sym: &str) -> Option<Unit> {
    if let Some(u) = plain_unit(sym) {
        return Some(u);
    }
    for &(s, f, d) in PREFIXABLE {
        if sym == s {
            return Some(Unit { factor: f, dim: d, cycles: false, zero: 0.0 });
        }
    }
    const PREFIXES: &[(&str, f64)] = &[
        ("G", 1e9),
        ("M", 1e6),
        ("k", 1e3),
        ("c", 1e-2),
        ("m", 1e-3),
        ("u", 1e-6),
        ("µ", 1e-6),
        ("μ", 1e-6),
        ("n", 1e-9),
    ];
    for &(p, pf) in PREFIXES {
        if let Some(rest) = sym.strip_prefix(p) {
            for &(s, f, d) in PREFIXABLE {
                if rest == s {
                    return Some(Unit { factor: pf * f, dim: d, cycles: false, zero: 0.0 });
                }
            }
        }
    }
    None
}

/// Splits a unit term like `m^3`, `m3`, `m²` into symbol and power.
fn split_power(term: &str) -> (&str, Option<i8>) {
    if let Some((s, p)) = term.split_once('^') {
        return (s, p.trim().parse().ok().or(Some(i8::MIN)));
    }
    for (sup, p) in [("²", 2), ("³", 3), ("⁴", 4)] {
        if let Some(s) = term.strip_suffix(sup) {
            return (s, Some(p));
        }
    }
    // Trailing digits: `m3`, `s2` (but not a plain symbol).
    let digits = term.bytes().rev().take_while(|b| b.is_ascii_digit()).count();
    if digits > 0 && digits < term.len() {
        let (s, p) = term.split_at(term.len() - digits);
        return (s, p.parse().ok());
    }
    (term, None)
}

/// Parses a unit expression into its SI factor for the expected dimension, and the SI value of
/// its zero (0 but for one affine temperature unit alone, power 1: `°C` → 273.15 K).
fn parse_unit_expr(expr: &str, expected: Dim) -> Result<(f64, Dim, f64), UnitError> {
    use std::f64::consts::PI;
    let mut factor = 1.0;
    let mut total = Dim::NONE;
    let mut terms: Vec<(f64, i8)> = Vec::new(); // each term's zero and power
    // r/min is a common way to write rpm; normalise it before splitting at '/'.
    let expr = expr.replace("r/min", "rpm").replace("rev/min", "rpm").replace("**", "^");
    let mut sign: i8 = 1;
    let mut token = String::new();
    let mut flush = |token: &mut String, sign: i8, factor: &mut f64, total: &mut Dim| -> Result<(), UnitError> {
        if token.is_empty() {
            return Ok(());
        }
        let (sym, p) = split_power(token);
        let p = p.unwrap_or(1);
        if p == i8::MIN {
            return Err(UnitError::UnknownUnit(token.clone()));
        }
        let unit = if sym == "1" {
            Unit { factor: 1.0, dim: Dim::NONE, cycles: false, zero: 0.0 }
        } else {
            lookup_unit(sym).ok_or_else(|| UnitError::UnknownUnit(sym.to_string()))?
        };
        let cycle = if unit.cycles && expected.angular { 2.0 * PI } else { 1.0 };
        let e = p * sign;
        terms.push((unit.zero, e));
        *factor *= (unit.factor * cycle).powi(e as i32);
        *total = total.mul(unit.dim.pow(e));
        token.clear();
        Ok(())
    };
    for ch in expr.chars() {
        match ch {
            // A separator ends a symbol; a product after a quotient is a factor again
            // (left to right: N/m*s = N*s/m). Blanks around '/' are ignored.
            '*' | '·' => {
                flush(&mut token, sign, &mut factor, &mut total)?;
                sign = 1;
            }
            ' ' | '\t' => {
                if !token.is_empty() {
                    flush(&mut token, sign, &mut factor, &mut total)?;
                    sign = 1;
                }
            }
            '/' => {
                flush(&mut token, sign, &mut factor, &mut total)?;
                sign = -1;
            }
            _ => token.push(ch),
        }
    }
    flush(&mut token, sign, &mut factor, &mut total)?;
    let zero = match terms[..] {
        [(zero, 1)] => zero,
        _ => 0.0,
    };
    Ok((factor, total, zero))
}

/// Parses `"30 mm"` (or `"30mm"`, `"-9.81 m/s^2"`, `"0.3"`) as a quantity of dimension `expected`,
/// returning its value in SI units.
pub fn parse_quantity(text: &str, expected: Dim) -> Result<f64, UnitError> {
    let s = text.trim();
    let end = number_prefix_len(s);
    if end == 0 {
        return Err(UnitError::NoNumber);
    }
    let number: f64 = s[..end].parse().map_err(|_| UnitError::NoNumber)?;
    if !number.is_finite() {
        return Err(UnitError::NotFinite);
    }
    let unit = s[end..].trim();
    if unit.is_empty() {
        return Ok(number);
    }
    let (factor, d, zero) = parse_unit_expr(unit, expected)?;
    if !d.same_exponents(&expected) {
        let found = Dim { angular: expected.angular, absolute: expected.absolute, ..d };
        return Err(UnitError::WrongDimension { found: found.describe() });
    }
    // an affine unit alone shifts an absolute temperature; it is an interval anywhere else
    let v = number * factor + if expected.absolute { zero } else { 0.0 };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(UnitError::NotFinite)
    }
}

/// Length of the leading floating-point literal of `s` (sign, digits, point, exponent).
/// The unit a column name states, as a factor to SI: a suffix `_m`, `_mm`, `_um`, `_deg`, `_s`,
/// `_ms` … (bbsim's own names), or a unit in brackets, `x [um]`, `t (ms)`. `None` if it states
/// none (or one of another dimension), or an affine temperature unit (°C, °F), which takes
/// [`column_unit`].
pub fn column_unit_factor(name: &str, dim: Dim) -> Option<f64> {
    column_unit(name, dim).filter(|c| c.offset == 0.0).map(|c| c.factor)
}

/// The unit a column name states, as a conversion to SI ([`column_unit_factor`]'s names, and a
/// temperature's suffix `_c`, `_k`, `_f` for °C, K and °F: `bb1_race_temp_c`, `T [degF]`).
pub fn column_unit(name: &str, dim: Dim) -> Option<Conversion> {
    let unit = column_unit_text(name)?;
    let unit = match unit.as_str() {
        "um" | "µm" => "um",
        "c" | "C" if dim.temperature != 0 => "°C",
        "k" if dim.temperature != 0 => "K",
        "f" | "F" if dim.temperature != 0 => "°F",
        u => u,
    };
    let at = |v: f64| parse_quantity(&format!("{v} {unit}"), dim).ok();
    let (zero, one) = (at(0.0)?, at(1.0)?);
    Some(Conversion { factor: one - zero, offset: zero })
}

/// A quantity in a unit over a fractional power of a length, as a Hertzian law's constants
/// are: `"1e10 N/m^1.5"`, `"3e5 N/mm^1.5"`, `"1e9 N*s/m^2.5"` (`m**1.5` too). The numerator
/// has dimension `numerator`, the denominator is a length to the power `power` (checked: a
/// `"1e10 N/m"` for n = 1.5 is refused); the value in SI units. A bare number is SI.
pub fn parse_power_law(text: &str, numerator: Dim, power: f64) -> Result<f64, String> {
    let t = text.trim();
    let n = number_prefix_len(t);
    let value: f64 = t[..n].replace('_', "").parse().map_err(|_| "no number".to_string())?;
    let unit = t[n..].trim();
    if unit.is_empty() {
        return Ok(value);
    }
    let (num, den) = unit.rsplit_once('/').ok_or_else(|| format!("`{unit}` is not a unit over a length to the power {power}"))?;
    let (length, p) = match den.split_once("**").or_else(|| den.split_once('^')) {
        Some((l, p)) => (l.trim(), p.trim().parse::<f64>().map_err(|_| format!("`{p}` is not a power"))?),
        None => (den.trim(), 1.0),
    };
    if (p - power).abs() > 1e-9 {
        return Err(format!("the unit's length is to the power {p}, where the law's exponent asks for {power}"));
    }
    let l = parse_quantity(&format!("1 {length}"), Dim::LENGTH).map_err(|e| format!("`{length}`: {e}"))?;
    let f = parse_quantity(&format!("1 {}", num.trim()), numerator).map_err(|e| format!("`{}`: {e}", num.trim()))?;
    Ok(value * f / l.powf(p))
}

/// The unit text a column name states, if any: the text in its last brackets (`x [um]`,
/// `t (ms)`), else the part after its last underscore (`x_um`), whatever it measures.
pub fn column_unit_text(name: &str) -> Option<String> {
    let bracket = name
        .rfind(['[', '('])
        .and_then(|i| name[i + 1..].find([']', ')']).map(|j| name[i + 1..i + 1 + j].trim().to_string()));
    match bracket {
        Some(u) => Some(u),
        None => name.rsplit_once('_').map(|(_, u)| u.to_string()),
    }
}

/// A unit's conversion to SI: SI = value·`factor` + `offset` (the offset is 0 but for an affine
/// temperature: 273.15 K for °C).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conversion {
    pub factor: f64,
    pub offset: f64,
}

impl Conversion {
    /// `v` in SI units.
    pub fn si(&self, v: f64) -> f64 {
        v * self.factor + self.offset
    }
}

fn number_prefix_len(s: &str) -> usize {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let start_digits = i;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'_') {
        i += 1;
    }
    if i == start_digits {
        return 0;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let k = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > k {
            i = j;
        }
    }
    i
}

/// rad/s per rpm.
pub const RPM: f64 = std::f64::consts::PI / 30.0;

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    #[test]
    fn common_quantities() {
        assert!(close(parse_quantity("30 mm", Dim::LENGTH).unwrap(), 0.03));
        assert!(close(parse_quantity("290 µm", Dim::LENGTH).unwrap(), 290e-6));
        assert!(close(parse_quantity("290 um", Dim::LENGTH).unwrap(), 290e-6));
        assert!(close(parse_quantity("211 GPa", Dim::PRESSURE).unwrap(), 211e9));
        assert!(close(parse_quantity("7810 kg/m^3", Dim::DENSITY).unwrap(), 7810.0));
        assert!(close(parse_quantity("7.81 g/cm3", Dim::DENSITY).unwrap(), 7810.0));
        assert!(close(parse_quantity("163 g*mm", Dim::MASS_LENGTH).unwrap(), 163e-6));
        assert!(close(parse_quantity("5e7 N/m", Dim::STIFFNESS).unwrap(), 5e7));
        assert!(close(parse_quantity("500 N*s/m", Dim::DAMPING).unwrap(), 500.0));
        assert!(close(parse_quantity("500 N s/m", Dim::DAMPING).unwrap(), 500.0));
        assert!(close(parse_quantity("-9.81 m/s^2", Dim::ACCELERATION).unwrap(), -9.81));
        assert!(close(parse_quantity("0.01 kg*m²", Dim::INERTIA).unwrap(), 0.01));
        assert!(close(parse_quantity("2 N/mm", Dim::STIFFNESS).unwrap(), 2000.0));
        assert!(close(parse_quantity("1.5", Dim::LENGTH).unwrap(), 1.5));
        assert!(close(parse_quantity("7810 kg / m^3", Dim::DENSITY).unwrap(), 7810.0));
        assert!(close(parse_quantity("7810 kg/m**3", Dim::DENSITY).unwrap(), 7810.0));
    }

    #[test]
    fn speeds_and_cycles() {
        use std::f64::consts::PI;
        assert!(close(parse_quantity("5000 rpm", Dim::ANGULAR_SPEED).unwrap(), 5000.0 * PI / 30.0));
        assert!(close(parse_quantity("4119 r/min", Dim::ANGULAR_SPEED).unwrap(), 4119.0 * PI / 30.0));
        assert!(close(parse_quantity("500 rad/s", Dim::ANGULAR_SPEED).unwrap(), 500.0));
        assert!(close(parse_quantity("50 Hz", Dim::ANGULAR_SPEED).unwrap(), 100.0 * PI));
        assert!(close(parse_quantity("10 kHz", Dim::FREQUENCY).unwrap(), 1e4));
        assert!(close(parse_quantity("90 deg", Dim::ANGLE).unwrap(), PI / 2.0));
        assert!(close(parse_quantity("1 rev", Dim::ANGLE).unwrap(), 2.0 * PI));
    }

    /// Column names state their unit; a temperature's is affine: 20 °C is 293.15 K, not 20 × a
    /// factor, and °F's zero and step both differ.
    #[test]
    fn column_units_convert_temperatures_with_their_zero() {
        let t = |name: &str, v: f64| column_unit(name, Dim::TEMPERATURE).map(|c| c.si(v));
        assert!(close(t("bb1_race_temp_c", 20.0).unwrap(), 293.15) && close(t("T [°C]", 20.0).unwrap(), 293.15));
        assert!(close(t("race_temp_k", 300.0).unwrap(), 300.0) && close(t("T (K)", 300.0).unwrap(), 300.0));
        assert!(close(t("race_temp_f", 212.0).unwrap(), 373.15) && close(t("T [degF]", 32.0).unwrap(), 273.15));
        assert_eq!(t("race_temp", 1.0), None);
        // a factor alone cannot say °C: the factor form refuses it, keeps kelvin and lengths
        assert_eq!(column_unit_factor("bb1_race_temp_c", Dim::TEMPERATURE), None);
        assert_eq!(column_unit_factor("race_temp_k", Dim::TEMPERATURE), Some(1.0));
        assert!(close(column_unit_factor("x_um", Dim::LENGTH).unwrap(), 1e-6));
        // `_c` is a temperature's suffix only where a temperature is asked for
        assert_eq!(column_unit("speed_c", Dim::LENGTH), None);
    }

    /// A Hertzian law's constants: a length to a fractional power, the power checked.
    #[test]
    fn power_law_units() {
        let k = |s: &str| parse_power_law(s, Dim::FORCE, 1.5);
        assert!(close(k("1e10 N/m^1.5").unwrap(), 1e10) && close(k("1e10 N/m**1.5").unwrap(), 1e10));
        assert!(close(k("1 N/mm^1.5").unwrap(), 1e-3f64.powf(-1.5)) && close(k("2e10").unwrap(), 2e10));
        assert!(close(k("3 kN/m^1.5").unwrap(), 3e3));
        assert!(k("1e10 N/m").unwrap_err().contains("power 1"));
        assert!(k("1e10 kg/m^1.5").is_err());
        let lambda = parse_power_law("1e9 N*s/m^2.5", Dim { time: -1, ..Dim::FORCE }, 2.5).unwrap();
        assert!(close(lambda, 1e9));
    }

    #[test]
    fn errors() {
        assert_eq!(parse_quantity("mm", Dim::LENGTH), Err(UnitError::NoNumber));
        assert_eq!(parse_quantity("3 furlong", Dim::LENGTH), Err(UnitError::UnknownUnit("furlong".into())));
        assert_eq!(parse_quantity("3 kg", Dim::LENGTH), Err(UnitError::WrongDimension { found: "a mass" }));
    }

    /// °C and °F are shifted only where the quantity is a temperature and the unit stands
    /// alone; as differences and inside derived units they are intervals. Exact to round-off
    /// (1e-12 relative: one addition and one multiplication).
    #[test]
    fn temperatures() {
        let t = |s: &str| parse_quantity(s, Dim::TEMPERATURE).unwrap();
        let dt = |s: &str| parse_quantity(s, Dim::TEMPERATURE_DIFFERENCE).unwrap();
        assert!(close(t("25 °C"), 298.15) && close(t("25 degC"), 298.15) && close(t("25 ℃"), 298.15));
        assert!(t("-273.15 °C").abs() < 1e-12 && close(t("300 K"), 300.0) && close(t("300"), 300.0));
        assert!(close(t("32 °F"), 273.15) && close(t("212 degF"), 373.15));
        assert!(close(dt("10 °C"), 10.0) && close(dt("10 K"), 10.0) && close(dt("9 °F"), 5.0));
        // derived units: intervals
        assert!(close(parse_quantity("2.5 W/°C", Dim::THERMAL_CONDUCTANCE).unwrap(), 2.5));
        assert!(close(parse_quantity("460 J/K", Dim::HEAT_CAPACITY).unwrap(), 460.0));
        assert!(close(parse_quantity("15 W/m^2/K", Dim::FILM_COEFFICIENT).unwrap(), 15.0));
        assert!(close(parse_quantity("1.2e-5 1/°C", Dim::EXPANSION).unwrap(), 1.2e-5));
        assert!(close(parse_quantity("1e-5 1/°F", Dim::EXPANSION).unwrap(), 1.8e-5));
        assert!(close(parse_quantity("150 W", Dim::POWER).unwrap(), 150.0));
        // the messages
        assert_eq!(parse_quantity("25 s", Dim::TEMPERATURE), Err(UnitError::WrongDimension { found: "a time" }));
        assert_eq!(parse_quantity("25 °C", Dim::LENGTH), Err(UnitError::WrongDimension { found: "a temperature difference" }));
        assert_eq!(Dim::TEMPERATURE.describe(), "a temperature");
        assert_eq!(Dim::TEMPERATURE.example(), "\"25 °C\"");
        assert_eq!(Dim::EXPANSION.si_unit(), "1/K");
        assert_eq!(Dim::FILM_COEFFICIENT.si_unit(), "kg/s^3/K");
        // no temperature before: every other dimension is unchanged
        assert_eq!(Dim::LENGTH.temperature, 0);
        assert!(close(parse_quantity("30 mm", Dim::LENGTH).unwrap(), 0.03));
    }
}

/// A number for messages: four significant digits at most, trailing zeros dropped, no "-0"
/// (`1e40`, `2.11e+11` → `2.11e11`, `0.00029` → `0.00029`, `-0.0` → `0`).
pub fn short(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let v = if v == 0.0 { 0.0 } else { v };
    let a = v.abs();
    let trim = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if a == 0.0 {
        return "0".into();
    }
    if (1e-3..1e6).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = trim(format!("{v:.decimals$}"));
        return if s == "-0" { "0".into() } else { s };
    }
    let s = format!("{v:.3e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", trim(m.to_string())),
        None => s,
    }
}
