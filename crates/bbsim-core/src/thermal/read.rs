//! The `thermal` key of a backup bearing in the model file (docs/model-file.md#thermal):
//! `thermal = "thesis"` for the rig's network, or a table whose keys override it.
//!
//! ```toml
//! [backup_bearings.thermal]
//! ambient = "25 °C"                       # and `initial`, by default the ambient
//! journal_share = 0.5                     # and `race_drag_share`
//! capacity = { housing = "900 J/K" }      # journal, rotor, inner_race, balls, outer_race, housing
//! conductance = { housing_frame = "3 W/K" }
//! housing_surface = { area = "0.05 m^2", film = "0 W/m^2/K", emissivity = 0.3 }  # and rotor_surface
//! pair = { bore = "90 mm", outer_diameter = "160 mm", width = "30 mm", pitch_diameter = "125 mm", ball_diameter = "22.225 mm", balls = 15 }  # another pair: its network from its geometry
//! growth = false                          # or { expansion = "1.2e-5 1/K", contact_angle = "25 deg", axial_stiffness = "50 N/um", … }
//! ```

use crate::io::toml_reader::{Field, Table};
use crate::units::Dim;

use super::params::{Node, PairGeometry, Surface, ThermalParams, NODES};

const FORMS: &str = "\"thesis\" (the rig's network, from its bearings' geometry), \"none\", or a table of the keys that differ from it (docs/model-file.md#thermal)";

/// Reads the network of a bearing whose journal has radius `journal_radius` (m) from its
/// `thermal` value `f` into `out` (`None` for `"none"`); false after recording a problem.
pub fn read_thermal(f: &Field<'_>, journal_radius: f64, out: &mut Option<ThermalParams>) -> bool {
    match read(f, journal_radius) {
        Some(p) => {
            *out = p;
            true
        }
        None => false,
    }
}

/// The network (`Some(None)` for none), or `None` after recording a problem.
fn read(f: &Field<'_>, journal_radius: f64) -> Option<Option<ThermalParams>> {
    let rig = ThermalParams::thesis_rig(journal_radius);
    if f.is_str() {
        return match f.choice(&[("thesis", true), ("none", false)])? {
            true => Some(Some(rig)),
            false => Some(None),
        };
    }
    if !f.is_table() {
        f.error(format!("expected {FORMS}"));
        return None;
    }
    let t = f.table()?;
    let mut ok = true;
    // the network of another pair, from its geometry, before the keys that override it
    let mut p = match sub_table(&t, "pair", &mut ok) {
        Some(g) => {
            let mut pair = PairGeometry::thesis_rig(journal_radius);
            let read = read_pair(&g, &mut pair);
            g.finish();
            ok &= read;
            // a geometry that does not hold together derives nothing (the rig's then)
            if read {
                ThermalParams::from_geometry(&pair)
            } else {
                rig
            }
        }
        None => rig,
    };
    ok &= set(&t, "ambient", Dim::TEMPERATURE, &mut p.ambient);
    let mut initial = p.ambient;
    ok &= set(&t, "initial", Dim::TEMPERATURE, &mut initial);
    p.initial = [initial; NODES];
    ok &= set(&t, "journal_share", Dim::NONE, &mut p.journal_share);
    ok &= set(&t, "race_drag_share", Dim::NONE, &mut p.race_drag_share);
    if let Some(c) = sub_table(&t, "capacity", &mut ok) {
        const KEYS: [&str; NODES] = ["journal", "rotor", "inner_race", "balls", "outer_race", "housing"];
        for (node, key) in Node::ALL.iter().zip(KEYS) {
            debug_assert_eq!(node.key(), key);
            ok &= set(&c, key, Dim::HEAT_CAPACITY, &mut p.capacity[*node as usize]);
        }
        c.finish();
    }
    if let Some(c) = sub_table(&t, "conductance", &mut ok) {
        for (key, v) in [
            ("journal_rotor", &mut p.journal_rotor),
            ("rotor_shaft", &mut p.rotor_shaft),
            ("inner_race_balls", &mut p.inner_race_balls),
            ("balls_outer_race", &mut p.balls_outer_race),
            ("outer_race_housing", &mut p.outer_race_housing),
            ("housing_frame", &mut p.housing_frame),
        ] {
            ok &= set(&c, key, Dim::THERMAL_CONDUCTANCE, v);
        }
        c.finish();
    }
    if let Some(f) = t.get("growth") {
        if !f.is_table() {
            match f.bool() {
                Some(on) => p.growth.enabled = on,
                None => ok = false,
            }
        } else if let Some(g) = sub_table(&t, "growth", &mut ok) {
            let growth = &mut p.growth;
            growth.enabled = g.bool_or("enabled", true).unwrap_or_else(|| {
                ok = false;
                true
            });
            ok &= set(&g, "expansion", Dim::EXPANSION, &mut growth.expansion);
            ok &= set(&g, "layer_share", Dim::NONE, &mut growth.layer_share);
            ok &= set(&g, "inner_raceway_radius", Dim::LENGTH, &mut growth.inner_raceway_radius);
            ok &= set(&g, "outer_raceway_radius", Dim::LENGTH, &mut growth.outer_raceway_radius);
            ok &= set(&g, "ball_diameter", Dim::LENGTH, &mut growth.ball_diameter);
            ok &= set(&g, "contact_angle", Dim::ANGLE, &mut growth.contact_angle);
            ok &= set(&g, "axial_stiffness", Dim::STIFFNESS, &mut growth.axial_stiffness);
            g.finish();
        }
    }
    for (key, s) in [("rotor_surface", &mut p.rotor_surface), ("housing_surface", &mut p.housing_surface)] {
        if let Some(c) = sub_table(&t, key, &mut ok) {
            ok &= read_surface(&c, s);
            c.finish();
        }
    }
    // the values that failed to read keep the rig's, so the checks report only the others
    let invalid = t.report(p.validate());
    t.finish();
    (ok && !invalid).then_some(Some(p))
}

/// The `pair` table: the bearing pair's geometry ([`PairGeometry`]), the rig's where not given.
fn read_pair(t: &Table<'_>, g: &mut PairGeometry) -> bool {
    let mut ok = true;
    for (key, field) in [
        ("bore", &mut g.bore),
        ("outer_diameter", &mut g.outer_diameter),
        ("width", &mut g.width),
        ("pitch_diameter", &mut g.pitch_diameter),
        ("ball_diameter", &mut g.ball_diameter),
        ("layer", &mut g.layer),
        ("section_length", &mut g.section_length),
    ] {
        ok &= set(t, key, Dim::LENGTH, field);
    }
    ok &= set(t, "housing_mass", Dim::MASS, &mut g.housing_mass);
    if let Some(f) = t.get("balls") {
        match f.index() {
            Some(n) if (1..=200).contains(&n) => g.balls = n as u32,
            Some(_) => {
                f.error("expected 1 to 200 balls per bearing");
                ok = false;
            }
            None => ok = false,
        }
    }
    let invalid = t.report(g.validate());
    ok && !invalid
}

fn read_surface(t: &Table<'_>, s: &mut Surface) -> bool {
    set(t, "area", Dim::AREA, &mut s.area)
        & set(t, "film", Dim::FILM_COEFFICIENT, &mut s.film)
        & set(t, "emissivity", Dim::NONE, &mut s.emissivity)
}

/// The sub-table at `key`, if given (a problem recorded, and `ok` cleared, if it is not a table).
fn sub_table<'a>(t: &Table<'a>, key: &'static str, ok: &mut bool) -> Option<Table<'a>> {
    let f = t.get(key)?;
    if !f.is_table() {
        f.error("expected a table of keys, e.g. { housing = \"900 J/K\" }");
        *ok = false;
        return None;
    }
    f.table()
}

/// Reads `key` into `field` if given; false after recording a problem.
fn set(t: &Table<'_>, key: &'static str, dim: Dim, field: &mut f64) -> bool {
    match t.get(key).map(|f| f.quantity(dim)) {
        Some(Some(v)) => {
            *field = v;
            true
        }
        Some(None) => false,
        None => true,
    }
}
