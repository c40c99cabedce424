//! Import of rotors saved by ROSS (`ross-rotordynamics`, `Rotor.save("rotor.toml")`).
//!
//! The ROSS file has one table per element, `"<Class>_<tag>"`, in SI units (format and formulas:
//! `tools/ross/ROSS_NOTES.md`). The import writes a bbsim model file (TOML text) so that the
//! result is an ordinary, editable model; everything that cannot be converted is listed by
//! element name in [`RossImport::not_converted`], nothing is dropped silently.
//!
//! Mapping: ShaftElement → `[[shaft]]` (same Timoshenko/Genta–Gugliotta element, same flags and
//! shear coefficient, `axial_force` and `torque` with ROSS's Kaf and Ktq; elements sharing an
//! `n` → `layer = true` on the first, matrices added);
//! CouplingElement → `[[shaft]] type = "coupling"` in its place in the chain (hub masses and
//! inertias, Id = Ip/2 where ROSS has 0, x/y translational and rotational springs and dampers;
//! its axial and torsional kt_z, kr_z, ct_z, cr_z in the notes); an element of another class in
//! the shaft line refuses the rotor;
//! DiskElement → `[[disks]]`; PointMass on a shaft node → `[[point_masses]]`,
//! on an off-shaft node → `[[pedestals]]` (named "node N"), bearings with `n_link` → supports
//! between their two ends;
//! BearingElement, SealElement (and the coefficient tables of BallBearingElement,
//! RollerBearingElement, magnetic bearings) → `[[supports]]` with their tables against speed
//! (ROSS evaluates a 1-D `speed` or `frequency` table at the rotor speed in `run_modal`), or
//! on a speed × frequency grid (`speeds` and `frequencies`, both axes given), PCHIP or linear
//! with ROSS's linear extrapolation, with their added mass (mxx … myy, symmetric); damping as
//! ROSS chooses its C0: rotor `alpha`/`beta` → `[shaft_damping]` (then element and coupling
//! damping are dropped, as ROSS drops them), else the elements' and couplings' own, else `modal_damping_ratio` →
//! `[shaft_damping] type = "modal-supported"` with each lateral mode's ratio from its place in
//! ROSS's combined list of lateral, axial and torsional modes ([`modal_supported`]).
//! ROSS's axial and torsional DOF have no counterpart (bbsim is lateral, 4 DOF per node).

use std::collections::BTreeMap;
use std::fmt::Write;

use toml_edit::{Document, Item, Table, Value};

/// Result of an import.
#[derive(Debug, Clone, PartialEq)]
pub struct RossImport {
    /// The bbsim model file.
    pub model_toml: String,
    /// Elements or properties that were not converted, each with the element name and why.
    pub not_converted: Vec<String>,
    /// Conversions worth knowing about (approximations, ignored cosmetic keys).
    pub notes: Vec<String>,
    /// ROSS version that wrote the file.
    pub ross_version: Option<String>,
}

/// Why a file could not be imported at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RossImportError {
    #[error("not valid TOML: {0}")]
    Toml(String),
    #[error("{element}: {message}")]
    Element { element: String, message: String },
    #[error("the file has no ShaftElement: not a ROSS rotor file")]
    NoShaft,
}

fn err(element: &str, message: impl Into<String>) -> RossImportError {
    RossImportError::Element { element: element.to_string(), message: message.into() }
}

/// Shortest round-trip text of a float (valid TOML).
pub(crate) fn num(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

pub(crate) fn quote(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

struct Elem<'a> {
    key: String,
    class: String,
    table: &'a Table,
}

impl<'a> Elem<'a> {
    /// A shaft element's `material` sub-table.
    fn material(&self) -> Result<Elem<'a>, RossImportError> {
        let table = self
            .table
            .get("material")
            .and_then(Item::as_table)
            .ok_or_else(|| err(&self.key, "missing the `material` sub-table"))?;
        Ok(Elem { key: format!("{}.material", self.key), class: String::new(), table })
    }

    fn f64(&self, key: &str) -> Result<f64, RossImportError> {
        self.opt_f64(key)?.ok_or_else(|| err(&self.key, format!("missing `{key}`")))
    }

    fn opt_f64(&self, key: &str) -> Result<Option<f64>, RossImportError> {
        match self.table.get(key) {
            None => Ok(None),
            Some(i) => match i.as_float().or_else(|| i.as_integer().map(|v| v as f64)) {
                Some(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(err(&self.key, format!("`{key}` is not a finite number"))),
            },
        }
    }

    fn node(&self, key: &str) -> Result<usize, RossImportError> {
        match self.table.get(key).and_then(Item::as_integer) {
            Some(n) if n >= 0 => Ok(n as usize),
            _ => Err(err(&self.key, format!("`{key}` must be a non-negative integer node number"))),
        }
    }

    /// A flag, `default` when absent; anything but true or false is refused (`"yes"` would
    /// be read as the default otherwise).
    fn bool_or(&self, key: &str, default: bool) -> Result<bool, RossImportError> {
        match self.table.get(key) {
            None => Ok(default),
            Some(i) => i.as_bool().ok_or_else(|| {
                err(&self.key, format!("`{key}` = {}: expected true or false", i.to_string().trim()))
            }),
        }
    }

    /// [`f64`](Self::f64), which must be positive (`what`: its quantity and unit, for the
    /// message).
    fn positive(&self, key: &str, what: &str) -> Result<f64, RossImportError> {
        let v = self.f64(key)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(err(&self.key, format!("`{key}` = {v}: expected a positive {what}")))
        }
    }

    /// [`opt_f64`](Self::opt_f64), which must not be negative when given.
    fn opt_non_negative(&self, key: &str, what: &str) -> Result<Option<f64>, RossImportError> {
        match self.opt_f64(key)? {
            Some(v) if v < 0.0 => Err(err(&self.key, format!("`{key}` = {v}: expected a {what} that is not negative"))),
            v => Ok(v),
        }
    }

    /// [`f64`](Self::f64), which must not be negative.
    fn non_negative(&self, key: &str, what: &str) -> Result<f64, RossImportError> {
        let v = self.f64(key)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(err(&self.key, format!("`{key}` = {v}: expected a {what} that is not negative")))
        }
    }

    fn str(&self, key: &str) -> Option<&str> {
        self.table.get(key).and_then(Item::as_str)
    }

    fn tag(&self) -> String {
        self.str("tag")
            .map(str::to_string)
            .unwrap_or_else(|| self.key.split_once('_').map(|x| x.1).unwrap_or("").to_string())
    }

    /// A coefficient as rows: a number (one row of one), a list (one value per row) or a list
    /// of lists (a speed × frequency grid, rows by speed); `None` when absent.
    fn rows(&self, key: &str) -> Result<Option<Vec<Vec<f64>>>, RossImportError> {
        let Some(arr) = self.table.get(key).and_then(Item::as_array) else {
            return self.opt_f64(key).map(|v| v.map(|x| vec![vec![x]]));
        };
        if !arr.iter().any(|v| v.is_array()) {
            return self.list(key).map(|v| v.map(|v| v.into_iter().map(|x| vec![x]).collect()));
        }
        let bad = || err(&self.key, format!("`{key}` must be a list of lists of finite numbers"));
        let mut out = Vec::with_capacity(arr.len());
        for row in arr.iter() {
            let row = row.as_array().ok_or_else(bad)?;
            let mut r = Vec::with_capacity(row.len());
            for v in row.iter() {
                match v {
                    Value::Float(f) if f.value().is_finite() => r.push(*f.value()),
                    Value::Integer(i) => r.push(*i.value() as f64),
                    _ => return Err(bad()),
                }
            }
            out.push(r);
        }
        Ok(Some(out))
    }

    /// A list of numbers (ROSS writes coefficients and axes as lists); `None` when absent.
    fn list(&self, key: &str) -> Result<Option<Vec<f64>>, RossImportError> {
        let Some(item) = self.table.get(key) else { return Ok(None) };
        let arr = match item.as_array() {
            Some(a) => a,
            None => return self.opt_f64(key).map(|v| v.map(|x| vec![x])),
        };
        let mut out = Vec::with_capacity(arr.len());
        for v in arr.iter() {
            match v {
                Value::Float(f) if f.value().is_finite() => out.push(*f.value()),
                Value::Integer(i) => out.push(*i.value() as f64),
                Value::Array(_) => return Err(err(&self.key, format!("`{key}` is a 2-D table (speed × frequency)"))),
                _ => return Err(err(&self.key, format!("`{key}` must be a list of finite numbers"))),
            }
        }
        Ok(Some(out))
    }
}

#[derive(Clone, PartialEq)]
struct Mat {
    name: String,
    /// The ROSS table it was first read from (`<element>.material`), for the messages.
    from: String,
    e: f64,
    g: f64,
    rho: f64,
}

/// Converts the text of a ROSS rotor file.
pub fn import_ross(text: &str, source_name: &str) -> Result<RossImport, RossImportError> {
    let doc = Document::parse(text).map_err(|e| RossImportError::Toml(e.message().to_string()))?;
    let root = doc.as_table();
    let ross_version = root.get("ross_version").and_then(Item::as_str).map(str::to_string);
    let mut not_converted = Vec::new();
    let mut notes = Vec::new();

    let mut elems: Vec<Elem<'_>> = Vec::new();
    for (key, item) in root.iter() {
        if key == "ross_version" || key == "parameters" || key.starts_with('_') {
            continue;
        }
        let Some(table) = item.as_table() else {
            notes.push(format!("top-level key `{key}` is not an element table; ignored"));
            continue;
        };
        let class = key.split('_').next().unwrap_or("").to_string();
        elems.push(Elem { key: key.to_string(), class, table });
    }

    // --- shaft ---
    // couplings are ROSS shaft elements (a subclass placed in the shaft list): in the chain
    let in_line = |e: &&Elem<'_>| e.class == "ShaftElement" || e.class == "CouplingElement";
    let mut shafts: Vec<&Elem<'_>> = elems.iter().filter(in_line).collect();
    if !shafts.iter().any(|e| e.class == "ShaftElement") {
        return Err(RossImportError::NoShaft);
    }
    let mut with_n = Vec::new();
    for s in &shafts {
        with_n.push((s.node("n")?, *s));
    }
    // elements sharing an `n` are layers on the same two nodes (ROSS's compressor_example: a
    // shaft and a sleeve of another material): the first in the file is the chain element
    with_n.sort_by_key(|(n, _)| *n); // stable: file order within an `n`
    let mut layer_of = vec![false; with_n.len()];
    for k in 1..with_n.len() {
        if with_n[k].0 == with_n[k - 1].0 {
            layer_of[k] = true;
            if let Some(c) = [with_n[k - 1].1, with_n[k].1].into_iter().find(|e| e.class == "CouplingElement") {
                return Err(err(&c.key, format!("shares node n = {} with another element of the shaft line; a coupling layered on a shaft element is not supported", with_n[k].0)));
            }
            let (a, b) = (with_n[k - 1].1.f64("L")?, with_n[k].1.f64("L")?);
            if (a - b).abs() > 1e-9 * a {
                return Err(err(
                    &with_n[k].1.key,
                    format!("shares node n = {} with another element of length {a} m but is {b} m long", with_n[k].0),
                ));
            }
        }
    }
    let chain: Vec<(usize, &Elem<'_>)> =
        with_n.iter().zip(&layer_of).filter(|(_, layer)| !**layer).map(|(&(n, s), _)| (n, s)).collect();
    for (i, &(n, s)) in chain.iter().enumerate() {
        if n != i {
            // an element of another class in the shaft line (a coupling) breaks the chain
            if let Some(o) =
                elems.iter().find(|e| !in_line(e) && e.table.contains_key("L") && e.node("n").ok() == Some(i))
            {
                return Err(err(&o.key, format!("element class {} sits in the shaft line at n = {i} and is not supported; the rotor cannot be converted", o.class)));
            }
            return Err(err(&s.key, format!("shaft elements must be numbered 0, 1, 2, … in a chain; found n = {n} where {i} was expected (a missing element)")));
        }
    }
    shafts = with_n.into_iter().map(|(_, s)| s).collect();
    let n_shaft_nodes = chain.len() + 1;

    // ROSS's C0 (rotor_assembly.py `_build_base_matrices`): the rotor alpha/beta if given
    // (everything else ignored); else the element damping (shaft alpha/beta, coupling dampers)
    // or modal_damping_ratio, but neither when both are given
    let params = root.get("parameters").and_then(Item::as_table).map(|p| Elem {
        key: "parameters".into(),
        class: String::new(),
        table: p,
    });
    let (a, b) = match &params {
        Some(p) => (
            p.opt_non_negative("alpha", "mass-proportional damping (1/s)")?.unwrap_or(0.0),
            p.opt_non_negative("beta", "stiffness-proportional damping (s)")?.unwrap_or(0.0),
        ),
        None => (0.0, 0.0),
    };
    let modal = params.as_ref().is_some_and(|p| p.table.contains_key("modal_damping_ratio"));
    let mut elemental = false;
    for s in &shafts {
        let keys: &[&str] = match s.class.as_str() {
            "CouplingElement" => &["ct_x", "ct_y", "ct_z", "cr_x", "cr_y", "cr_z"],
            _ => &["alpha", "beta"],
        };
        for k in keys {
            elemental |= s.opt_f64(k)?.unwrap_or(0.0) != 0.0;
        }
    }
    let ross_damping = match (a != 0.0 || b != 0.0, elemental, modal) {
        (true, _, _) => RossDamping::Global(a, b),
        (false, true, true) => RossDamping::Neither,
        (false, true, false) => RossDamping::Elemental,
        (false, false, true) => RossDamping::Modal,
        (false, false, false) => RossDamping::None,
    };

    let mut materials: Vec<Mat> = Vec::new();
    let mut shaft_text = String::new();
    for (s, &layer) in shafts.iter().zip(&layer_of) {
        if s.class == "CouplingElement" {
            shaft_text.push_str(&coupling(s, ross_damping == RossDamping::Elemental, &mut notes)?);
            continue;
        }
        let me = s.material()?;
        let base = me.str("name").unwrap_or("material").to_string();
        let mat = Mat {
            name: base.clone(),
            from: me.key.clone(),
            e: me.positive("E", "Young's modulus (Pa)")?,
            g: me.positive("G_s", "shear modulus (Pa)")?,
            rho: me.positive("rho", "density (kg/m³)")?,
        };
        let name = match materials
            .iter()
            .find(|m| m.e == mat.e && m.g == mat.g && m.rho == mat.rho && m.name.starts_with(&base))
        {
            Some(m) => m.name.clone(),
            None => {
                let mut name = base.clone();
                let mut k = 2;
                while materials.iter().any(|m| m.name == name) {
                    name = format!("{base}_{k}");
                    k += 1;
                }
                materials.push(Mat { name: name.clone(), ..mat });
                name
            }
        };
        let (l, idl, odl) =
            (s.positive("L", "length (m)")?, s.non_negative("idl", "diameter (m)")?, s.positive("odl", "diameter (m)")?);
        let (idr, odr) = (s.opt_f64("idr")?, s.opt_f64("odr")?);
        let (idr, odr) = (idr.unwrap_or(idl), odr.unwrap_or(odl));
        for (key, v) in [("odr", odr), ("idr", idr + f64::MIN_POSITIVE)] {
            if v <= 0.0 {
                return Err(err(&s.key, format!("`{key}` = {v}: expected a positive diameter (m)")));
            }
        }
        for (side, id, od) in [("l", idl, odl), ("r", idr, odr)] {
            if id >= od {
                return Err(err(&s.key, format!("`id{side}` = {id} is not below `od{side}` = {od}: the bore must be inside the shaft")));
            }
        }
        let _ = writeln!(shaft_text, "\n[[shaft]]  # {}", s.tag());
        if layer {
            let _ = writeln!(shaft_text, "layer = true  # on the element before it (same ROSS n)");
        }
        let _ = writeln!(shaft_text, "length = {}", num(l));
        if idl == idr && odl == odr {
            let _ = writeln!(shaft_text, "outer_diameter = {}", num(odl));
            if idl != 0.0 {
                let _ = writeln!(shaft_text, "inner_diameter = {}", num(idl));
            }
        } else {
            let _ = writeln!(shaft_text, "outer_diameter_left = {}\nouter_diameter_right = {}", num(odl), num(odr));
            let _ = writeln!(shaft_text, "inner_diameter_left = {}\ninner_diameter_right = {}", num(idl), num(idr));
        }
        let _ = writeln!(shaft_text, "material = {}", quote(&name));
        for (ross, ours) in
            [("shear_effects", "shear"), ("rotary_inertia", "rotary_inertia"), ("gyroscopic", "gyroscopic")]
        {
            if !s.bool_or(ross, true)? {
                let _ = writeln!(shaft_text, "{ours} = false");
            }
        }
        match s.str("shear_method_calc").unwrap_or("cowper") {
            "cowper" => {}
            "hutchinson" => {
                let _ =
                    writeln!(shaft_text, "shear_coefficient = \"hutchinson-ross\"  # ROSS 3.1's Hutchinson variant");
            }
            other => {
                not_converted.push(format!("{}: shear_method_calc = \"{other}\" is unknown; Cowper used", s.tag()))
            }
        }
        let (a, b) = (
            s.opt_non_negative("alpha", "mass-proportional damping (1/s)")?.unwrap_or(0.0),
            s.opt_non_negative("beta", "stiffness-proportional damping (s)")?.unwrap_or(0.0),
        );
        if (a != 0.0 || b != 0.0) && ross_damping == RossDamping::Elemental {
            let _ = writeln!(shaft_text, "rayleigh_alpha = {}  # 1/s\nrayleigh_beta = {}  # s", num(a), num(b));
        }
        for (key, unit) in [("axial_force", "N, tension positive"), ("torque", "N*m")] {
            let v = s.opt_f64(key)?.unwrap_or(0.0);
            if v != 0.0 {
                let _ = writeln!(shaft_text, "{key} = {}  # {unit}", num(v));
            }
        }
    }

    // --- off-shaft nodes: ROSS gives them DOF only through point masses; they become pedestals
    let mut pedestals: BTreeMap<usize, (f64, f64, Vec<String>)> = BTreeMap::new();
    for e in elems.iter().filter(|e| e.class == "PointMass") {
        let n = e.node("n")?;
        if n >= n_shaft_nodes {
            let m = e.opt_f64("m")?;
            let entry = pedestals.entry(n).or_insert((0.0, 0.0, Vec::new()));
            entry.0 += e.opt_f64("mx")?.or(m).unwrap_or(0.0);
            entry.1 += e.opt_f64("my")?.or(m).unwrap_or(0.0);
            entry.2.push(e.tag());
        }
    }
    let pedestal_name = |n: usize| format!("node {n}");

    // --- disks, point masses, bearings ---
    let mut disk_text = String::new();
    let mut pm_text = String::new();
    let mut sup_text = String::new();
    for e in &elems {
        match e.class.as_str() {
            "ShaftElement" | "CouplingElement" => {}
            "DiskElement" => {
                let n = e.node("n")?;
                if n >= n_shaft_nodes {
                    not_converted.push(format!("{}: disk on off-shaft node {n}", e.tag()));
                    continue;
                }
                let (m, ip, id) = (
                    e.non_negative("m", "mass (kg)")?,
                    e.non_negative("Ip", "polar inertia (kg·m²)")?,
                    e.non_negative("Id", "diametral inertia (kg·m²)")?,
                );
                // any body symmetric about its axis has Ip ≤ 2·Id (perpendicular axes)
                if ip > 2.0 * id * (1.0 + 1e-9) {
                    return Err(err(
                        &e.key,
                        format!("`Ip` = {ip} is more than twice `Id` = {id}: no body symmetric about its axis has that"),
                    ));
                }
                let _ = writeln!(disk_text, "\n[[disks]]  # {}\nname = {}\nnode = {n}", e.tag(), quote(&e.tag()));
                let _ = writeln!(
                    disk_text,
                    "mass = {}  # kg\npolar_inertia = {}  # kg*m^2\ndiametral_inertia = {}  # kg*m^2",
                    num(m),
                    num(ip),
                    num(id)
                );
            }
            "PointMass" => {
                let n = e.node("n")?;
                let m = e.opt_f64("m")?;
                let mx = e.opt_f64("mx")?.or(m).unwrap_or(0.0);
                let my = e.opt_f64("my")?.or(m).unwrap_or(0.0);
                if n >= n_shaft_nodes {
                    continue; // a pedestal, written below
                }
                let _ = writeln!(
                    pm_text,
                    "\n[[point_masses]]  # {}\nnode = {n}\nmass_x = {}  # kg\nmass_y = {}  # kg",
                    e.tag(),
                    num(mx),
                    num(my)
                );
                if e.opt_f64("mz")?.unwrap_or(0.0) != mx {
                    notes.push(format!("{}: axial mass mz ignored (no axial DOF)", e.tag()));
                }
            }
            "BearingElement" | "SealElement" | "BallBearingElement" | "RollerBearingElement" => {
                match bearing(e, n_shaft_nodes, &pedestals, &mut notes)? {
                    Ok(t) => sup_text.push_str(&t),
                    Err(why) => not_converted.push(why),
                }
            }
            other => not_converted.push(format!("{}: element class {other} is not supported", e.key)),
        }
    }

    // --- rotor-level damping (chosen above, as ROSS chooses) ---
    let mut damping_text = String::new();
    match ross_damping {
        RossDamping::Global(a, b) => {
            let _ = writeln!(damping_text, "\n[shaft_damping]  # ROSS [parameters] `alpha`, `beta`: C = alpha*M + beta*K of shaft, couplings, disks and point masses\ntype = \"rayleigh\"\nalpha = {}  # 1/s\nbeta = {}  # s", num(a), num(b));
            if elemental || modal {
                notes.push("parameters: rotor alpha/beta given with element damping or modal_damping_ratio: ROSS uses alpha/beta alone, and so does the import".into());
            }
        }
        RossDamping::Neither => notes.push(
            "parameters: modal_damping_ratio given with element damping: ROSS then uses neither (C0 = 0), and so does the import".into(),
        ),
        RossDamping::Modal | RossDamping::Elemental | RossDamping::None => {}
    }
    if let (Some(p), false) = (&params, ross_damping == RossDamping::Modal) {
        if p.opt_non_negative("default_damping_ratio", "damping ratio")?.unwrap_or(0.0) != 0.0 {
            notes.push("parameters: default_damping_ratio is not used by bbsim's modal analysis".into());
        }
    }

    let mut out = String::new();
    let _ = writeln!(out, "# bbsim model imported from the ROSS file {source_name}");
    if let Some(v) = &ross_version {
        let _ = writeln!(out, "# written by ROSS {v}");
    }
    let _ = writeln!(out, "# All values in SI units (m, kg, kg*m^2, Pa, kg/m^3, N/m, N*s/m, rad/s).");
    for n in &not_converted {
        let _ = writeln!(out, "# NOT CONVERTED: {n}");
    }
    let _ = writeln!(out, "version = 1\nname = {}", quote(source_name.trim_end_matches(".toml")));
    let _ = writeln!(out, "description = {}", quote(&format!("Imported from ROSS ({source_name})")));
    for m in &materials {
        let _ = writeln!(
            out,
            "\n[[materials]]  # {}\nname = {}\nyoungs_modulus = {}  # Pa\nshear_modulus = {}  # Pa\ndensity = {}  # kg/m^3",
            m.from,
            quote(&m.name),
            num(m.e),
            num(m.g),
            num(m.rho)
        );
    }
    out.push_str(&shaft_text);
    out.push_str(&disk_text);
    out.push_str(&pm_text);
    for (n, (mx, my, tags)) in &pedestals {
        let _ = writeln!(
            out,
            "\n[[pedestals]]  # ROSS off-shaft node {n}: {}\nname = {}\nmass_x = {}  # kg\nmass_y = {}  # kg",
            tags.join(", "),
            quote(&pedestal_name(*n)),
            num(*mx),
            num(*my)
        );
    }
    out.push_str(&sup_text);
    if let (RossDamping::Modal, Some(p)) = (ross_damping, &params) {
        match modal_supported(&out, &elems, &shafts, n_shaft_nodes, &pedestals, p)? {
            Ok(t) => damping_text.push_str(&t),
            Err(why) => {
                let why = format!("parameters: modal_damping_ratio is not converted: {why}");
                let at = out.find("version = 1\n").unwrap_or(0);
                out.insert_str(at, &format!("# NOT CONVERTED: {why}\n"));
                not_converted.push(why);
            }
        }
    }
    out.push_str(&damping_text);
    Ok(RossImport { model_toml: out, not_converted, notes, ross_version })
}

/// A bearing or seal as `[[supports]]` text, or why it cannot be converted.
fn bearing(
    e: &Elem<'_>,
    n_shaft_nodes: usize,
    pedestals: &BTreeMap<usize, (f64, f64, Vec<String>)>,
    notes: &mut Vec<String>,
) -> Result<Result<String, String>, RossImportError> {
    let tag = e.tag();
    let n = e.node("n")?;
    // ROSS's BearingElement requires kxx (kyy and the rest default from it): a file without it
    // is not one ROSS wrote
    if !e.table.contains_key("kxx") {
        return Err(err(&e.key, "missing `kxx` (ROSS's BearingElement requires it; kyy and cyy default from kxx and cxx)"));
    }
    let link = if e.table.contains_key("n_link") { Some(e.node("n_link")?) } else { None };
    // ends: a shaft node or an off-shaft node (pedestal), then a pedestal or ground
    let mut ends = String::new();
    if n < n_shaft_nodes {
        let _ = writeln!(ends, "node = {n}");
    } else if pedestals.contains_key(&n) {
        let _ = writeln!(ends, "pedestal = {}", quote(&format!("node {n}")));
    } else {
        return Ok(Err(format!("{tag}: bearing on off-shaft node {n}, which has no point mass")));
    }
    if let Some(l) = link {
        if l < n_shaft_nodes {
            return Ok(Err(format!(
                "{tag}: bearing linking node {n} to shaft node {l} (a shaft-to-shaft link is not modelled)"
            )));
        }
        if !pedestals.contains_key(&l) {
            return Ok(Err(format!("{tag}: bearing linking node {n} to off-shaft node {l}, which has no point mass")));
        }
        let _ = writeln!(ends, "to = {}", quote(&format!("node {l}")));
    }
    let (speed, freq) = match (e.list("speed"), e.list("frequency")) {
        (Ok(s), Ok(f)) => (s, f),
        (Err(x), _) | (_, Err(x)) => return Ok(Err(x.to_string())),
    };
    // ROSS evaluates a 1-D table against either axis at the rotor speed (synchronous whirl), so
    // a frequency table is a speed table; both axes make a speed × frequency grid
    let (axis, grid_freq) = match (speed, freq) {
        (Some(s), Some(f)) => (Some(s), Some(f)),
        (s, f) => (s.or(f), None),
    };
    let ns = axis.as_ref().map_or(1, |a| a.len());
    let nf = grid_freq.as_ref().map_or(1, |f| f.len());
    // every coefficient as ns rows of nf values
    let mut coef: BTreeMap<&str, Vec<Vec<f64>>> = BTreeMap::new();
    for key in ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy", "kzz", "czz", "mxx", "mxy", "myx", "myy", "mzz"]
    {
        match e.rows(key) {
            Ok(Some(rows)) => {
                let shape = (rows.len(), rows.first().map_or(0, |r| r.len()));
                let rows = match shape {
                    (1, 1) => vec![vec![rows[0][0]; nf]; ns],
                    (n, 1) if grid_freq.is_none() && n == ns => rows,
                    (n, m) if grid_freq.is_some() && (n, m) == (ns, nf) && rows.iter().all(|r| r.len() == nf) => rows,
                    _ => {
                        return Ok(Err(format!(
                            "{tag}: `{key}` has {} values for a table of {ns} × {nf} points",
                            rows.iter().map(|r| r.len()).sum::<usize>()
                        )))
                    }
                };
                coef.insert(key, rows);
            }
            Ok(None) => {}
            Err(x) => return Ok(Err(x.to_string())),
        }
    }
    let nonzero = |k: &str| coef.get(k).is_some_and(|v| v.iter().flatten().any(|x| *x != 0.0));
    if coef.get("mxy") != coef.get("myx") && (nonzero("mxy") || nonzero("myx")) {
        return Ok(Err(format!(
            "{tag}: non-symmetric added mass (mxy ≠ myx; bbsim's time integration needs a symmetric mass matrix)"
        )));
    }
    for k in ["kzz", "czz", "mzz"] {
        if nonzero(k) {
            notes.push(format!("{tag}: axial coefficient {k} ignored (no axial DOF)"));
        }
    }
    let scale = e.opt_f64("scale_factor")?;
    let _ = scale; // ROSS uses scale_factor only to draw the element
    let mut t = String::new();
    let _ = writeln!(t, "\n[[supports]]  # ROSS {} {tag}\nname = {}\n{ends}", e.class, quote(&tag));
    let t_trim = t.trim_end().to_string();
    t = t_trim + "\n";
    let list = |v: &[f64]| format!("[{}]", v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", "));
    let increasing = |a: &[f64]| a.windows(2).all(|w| w[1] > w[0]);
    if ns > 1 || nf > 1 {
        let ax = axis.as_deref().unwrap_or(&[0.0]);
        if !increasing(ax) || !grid_freq.as_deref().is_none_or(increasing) {
            return Ok(Err(format!("{tag}: table speeds or frequencies are not strictly increasing")));
        }
        let longest = ns.max(nf);
        let interp = match e.str("interpolation").unwrap_or("pchip") {
            "linear" => "linear",
            _ if longest == 2 => "linear",
            "pchip" => "pchip",
            other => return Ok(Err(format!("{tag}: interpolation \"{other}\" is not supported"))),
        };
        let _ = writeln!(t, "speeds = {}  # rad/s", list(ax));
        if let Some(f) = &grid_freq {
            let _ = writeln!(t, "frequencies = {}  # rad/s, whirl (evaluated at the speed, as ROSS)", list(f));
        }
        let _ = writeln!(t, "interpolation = \"{interp}\"\nextrapolation = \"linear\"  # as ROSS");
    }
    let zero = vec![vec![0.0; nf]; ns];
    let mut written: BTreeMap<&str, Vec<Vec<f64>>> = BTreeMap::new();
    for key in ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy", "mxx", "mxy", "myx", "myy"] {
        // ROSS's defaults (kyy = kxx, cyy = cxx, the rest 0) for absent keys
        let v = match coef.get(key) {
            Some(v) => v.clone(),
            None => match key {
                "kyy" => coef.get("kxx").cloned().unwrap_or_else(|| zero.clone()),
                "cyy" => coef.get("cxx").cloned().unwrap_or_else(|| zero.clone()),
                _ => zero.clone(),
            },
        };
        // bbsim's defaults: kyy = kxx, cyy = cxx, myy = mxx, myx = mxy, the rest 0: a key whose
        // value is its default is left out
        let default = match key {
            "kyy" => written.get("kxx"),
            "cyy" => written.get("cxx"),
            "myy" => written.get("mxx"),
            "myx" => written.get("mxy"),
            _ => None,
        }
        .cloned()
        .unwrap_or_else(|| zero.clone());
        written.insert(key, v.clone());
        if v == default && !matches!(key, "kxx" | "cxx") {
            continue;
        }
        let unit = match &key[..1] {
            "k" => "N/m",
            "c" => "N*s/m",
            _ => "kg",
        };
        let text = if v.iter().flatten().all(|x| *x == v[0][0]) {
            num(v[0][0])
        } else if grid_freq.is_some() {
            format!("[{}]", v.iter().map(|r| list(r)).collect::<Vec<_>>().join(", "))
        } else {
            list(&v.iter().map(|r| r[0]).collect::<Vec<_>>())
        };
        let _ = writeln!(t, "{key} = {text}  # {unit}");
    }
    let extra: Vec<&str> = e
        .table
        .iter()
        .map(|(k, _)| k)
        .filter(|k| {
            !matches!(
                *k,
                "n" | "n_link"
                    | "tag"
                    | "color"
                    | "scale_factor"
                    | "speed"
                    | "frequency"
                    | "interpolation"
                    | "seal_leakage"
                    | "radial_clearance"
            ) && !coef.contains_key(k)
        })
        .collect();
    if !extra.is_empty() {
        notes.push(format!(
            "{tag}: converted as its coefficient table; model parameters not used: {}",
            extra.join(", ")
        ));
    }
    Ok(Ok(t))
}

/// Which damping ROSS's rotor uses (its C0).
#[derive(Clone, Copy, PartialEq)]
enum RossDamping {
    /// The rotor-level alpha, beta: C0 = alpha M0 + beta K0.
    Global(f64, f64),
    /// The element matrices C: shaft elements' alpha/beta, couplings' dampers.
    Elemental,
    /// modal_damping_ratio.
    Modal,
    /// Element damping and modal_damping_ratio both: ROSS warns and uses neither.
    Neither,
    None,
}

/// A CouplingElement as a `[[shaft]]` entry of `type = "coupling"`: hub masses and inertias,
/// the lateral springs and (if ROSS uses the element damping) dampers; its axial and torsional
/// terms in the notes.
fn coupling(e: &Elem<'_>, damped: bool, notes: &mut Vec<String>) -> Result<String, RossImportError> {
    let tag = e.tag();
    let l = e.opt_f64("L")?.unwrap_or(0.2); // ROSS's default
    if l <= 0.0 {
        return Err(err(&e.key, format!("coupling length L = {l}: bbsim needs its two nodes apart (L > 0)")));
    }
    let inertia = "polar inertia (kg·m²)";
    let (ipl, ipr) = (e.non_negative("Ip_l", inertia)?, e.non_negative("Ip_r", inertia)?);
    // ROSS: Id = Ip/2 when Id is 0 or not given
    let id = |key: &str, ip: f64| -> Result<f64, RossImportError> {
        Ok(e.opt_non_negative(key, "diametral inertia (kg·m²)")?.filter(|v| *v != 0.0).unwrap_or(ip / 2.0))
    };
    let mut t = String::new();
    let _ = writeln!(t, "\n[[shaft]]  # ROSS CouplingElement {tag}\ntype = \"coupling\"\nname = {}", quote(&tag));
    let _ = writeln!(t, "length = {}  # m (places the nodes)", num(l));
    let (ml, mr) = (e.non_negative("m_l", "mass (kg)")?, e.non_negative("m_r", "mass (kg)")?);
    let _ = writeln!(t, "mass_left = {}  # kg\nmass_right = {}  # kg", num(ml), num(mr));
    let _ = writeln!(t, "polar_inertia_left = {}  # kg*m^2\npolar_inertia_right = {}  # kg*m^2", num(ipl), num(ipr));
    let _ = writeln!(
        t,
        "diametral_inertia_left = {}  # kg*m^2\ndiametral_inertia_right = {}  # kg*m^2",
        num(id("Id_l", ipl)?),
        num(id("Id_r", ipr)?)
    );
    let mut keys = vec![
        ("kt_x", "stiffness_x", "N/m"),
        ("kt_y", "stiffness_y", "N/m"),
        ("kr_x", "rotational_stiffness_x", "N*m/rad"),
        ("kr_y", "rotational_stiffness_y", "N*m/rad"),
    ];
    if damped {
        keys.extend([
            ("ct_x", "damping_x", "N*s/m"),
            ("ct_y", "damping_y", "N*s/m"),
            ("cr_x", "rotational_damping_x", "N*m*s/rad"),
            ("cr_y", "rotational_damping_y", "N*m*s/rad"),
        ]);
    }
    for (ross, ours, unit) in keys {
        let v = e.opt_f64(ross)?.unwrap_or(0.0);
        if v != 0.0 {
            let _ = writeln!(t, "{ours} = {}  # {unit}", num(v));
        }
    }
    for key in ["kt_z", "kr_z", "ct_z", "cr_z"] {
        let v = e.opt_f64(key)?.unwrap_or(0.0);
        if v != 0.0 {
            notes.push(format!("{tag}: axial/torsional coefficient {key} = {v} ignored (no axial or torsional DOF)"));
        }
    }
    Ok(t)
}

/// Frequencies (rad/s, ascending) of the undamped problem K φ = ω² M φ, or why not.
fn frequencies(k: &faer::Mat<f64>, m: &faer::Mat<f64>, what: &str) -> Result<Vec<f64>, String> {
    let (w2, _) = crate::linalg::symmetric_generalized_eigen(k.as_ref(), m.as_ref())
        .map_err(|e| format!("the {what} modes at speed 0 cannot be found ({e})"))?;
    Ok(w2.iter().map(|v| v.max(0.0).sqrt()).collect())
}

/// ROSS's `modal_damping_ratio` as `[shaft_damping] type = "modal-supported"`, or why not.
///
/// ROSS (`_compute_modal_damping`) takes the eigenvectors of M(0)⁻¹K(0) of its whole 6-DOF
/// model, bearings at speed 0 included, sorts lateral, axial and torsional modes together by
/// frequency, leaves those below 1 rpm undamped and not counted, gives the j-th counted mode
/// `modal_damping_ratio[j]` and the rest `default_damping_ratio`. At speed 0 the three blocks
/// are decoupled, so on the lateral block C0 is the same construction over the lateral modes
/// alone, each with the ratio of its place in the combined list: this finds the axial and
/// torsional frequencies (ROSS_NOTES.md §2.7, §3.5: bars, disks' m and Ip, point masses' mz,
/// bearings' kzz and mzz, couplings' kt_z and kr_z) and the lateral ones (the model so far,
/// `model_text`, on M(0) with the bearings' added mass), and lists the lateral modes' ratios.
fn modal_supported(
    model_text: &str,
    elems: &[Elem<'_>],
    shafts: &[&Elem<'_>],
    n_shaft_nodes: usize,
    pedestals: &BTreeMap<usize, (f64, f64, Vec<String>)>,
    params: &Elem<'_>,
) -> Result<Result<String, String>, RossImportError> {
    use crate::model::rotor::{Extrapolation, Interpolation, LinearSupport, RotorMatrices};
    let ratios = params.list("modal_damping_ratio")?.unwrap_or_default();
    let default = params.opt_f64("default_damping_ratio")?.unwrap_or(0.0);
    // axial (z) and torsional (θ) DOF: shaft nodes, then off-shaft nodes (axial only)
    let extra: Vec<usize> = pedestals.keys().copied().collect();
    let zdof = |n: usize| {
        if n < n_shaft_nodes {
            Some(n)
        } else {
            extra.iter().position(|&p| p == n).map(|i| n_shaft_nodes + i)
        }
    };
    let (na, nt) = (n_shaft_nodes + extra.len(), n_shaft_nodes);
    let (mut ma, mut ka) = (faer::Mat::<f64>::zeros(na, na), faer::Mat::<f64>::zeros(na, na));
    let (mut mt, mut kt) = (faer::Mat::<f64>::zeros(nt, nt), faer::Mat::<f64>::zeros(nt, nt));
    let bar = |a: &mut faer::Mat<f64>, i: usize, j: usize, v: [[f64; 2]; 2]| {
        for (r, p) in [i, j].into_iter().enumerate() {
            for (c, q) in [i, j].into_iter().enumerate() {
                a[(p, q)] += v[r][c];
            }
        }
    };
    let spring = |k: f64| [[k, -k], [-k, k]];
    let lumped = |m: f64| [[2.0 * m, m], [m, 2.0 * m]];
    let pi = std::f64::consts::PI;
    for s in shafts {
        let n = s.node("n")?;
        if s.class == "CouplingElement" {
            bar(&mut ma, n, n + 1, [[s.f64("m_l")?, 0.0], [0.0, s.f64("m_r")?]]);
            bar(&mut ka, n, n + 1, spring(s.opt_f64("kt_z")?.unwrap_or(0.0)));
            bar(&mut mt, n, n + 1, [[s.f64("Ip_l")?, 0.0], [0.0, s.f64("Ip_r")?]]);
            bar(&mut kt, n, n + 1, spring(s.opt_f64("kr_z")?.unwrap_or(0.0)));
            continue;
        }
        let me = s.material()?;
        let (rho, e, g) = (me.f64("rho")?, me.f64("E")?, me.f64("G_s")?);
        let (l, idl, odl) = (s.f64("L")?, s.f64("idl")?, s.f64("odl")?);
        let (idr, odr) = (s.opt_f64("idr")?.unwrap_or(idl), s.opt_f64("odr")?.unwrap_or(odl));
        let ae = (pi * (odl * odl - idl * idl) / 4.0 + pi * (odr * odr - idr * idr) / 4.0) / 2.0;
        let je = pi * (odl.powi(4) - idl.powi(4)) / 64.0 + pi * (odr.powi(4) - idr.powi(4)) / 64.0;
        bar(&mut ma, n, n + 1, lumped(rho * ae * l / 6.0));
        bar(&mut ka, n, n + 1, spring(e * ae / l));
        bar(&mut mt, n, n + 1, lumped(rho * je * l / 6.0));
        bar(&mut kt, n, n + 1, spring(g * je / l));
    }
    for e in elems {
        let Ok(n) = e.node("n") else { continue };
        match e.class.as_str() {
            "DiskElement" if n < n_shaft_nodes => {
                ma[(n, n)] += e.f64("m")?;
                mt[(n, n)] += e.f64("Ip")?;
            }
            "PointMass" => {
                let Some(i) = zdof(n) else { continue };
                let m = e.opt_f64("m")?;
                let (mx, my) = (e.opt_f64("mx")?, e.opt_f64("my")?);
                // ROSS: mz = m when none of mx, my, mz is given, else mz or 0
                ma[(i, i)] += e.opt_f64("mz")?.or(if mx.is_none() && my.is_none() { m } else { None }).unwrap_or(0.0);
            }
            "BearingElement" | "SealElement" | "BallBearingElement" | "RollerBearingElement" => {
                if e.table.contains_key("speed") && e.table.contains_key("frequency") {
                    return Ok(Err(format!("{}: a speed × frequency coefficient grid", e.tag())));
                }
                let axis = match (e.list("speed"), e.list("frequency")) {
                    (Ok(s), Ok(f)) => s.or(f),
                    _ => return Ok(Err(format!("{}: a 2-D coefficient table", e.tag()))),
                };
                let at0 = |key: &str| -> Result<Result<f64, String>, RossImportError> {
                    let v = e.list(key)?.unwrap_or_else(|| vec![0.0]);
                    Ok(match (&axis, v.len()) {
                        (_, 1) => Ok(v[0]),
                        (Some(ax), len) if len == ax.len() && ax.windows(2).all(|w| w[1] > w[0]) => {
                            let interp = match e.str("interpolation") {
                                Some("linear") => Interpolation::Linear,
                                _ if len == 2 => Interpolation::Linear,
                                _ => Interpolation::Pchip,
                            };
                            let z = vec![0.0; len];
                            let t = LinearSupport::tabulated(
                                "",
                                0,
                                ax.clone(),
                                [v, z.clone(), z.clone(), z.clone()],
                                [z.clone(), z.clone(), z.clone(), z],
                                interp,
                                Extrapolation::Linear,
                            );
                            Ok(t.stiffness(0.0)[0][0])
                        }
                        _ => Err(format!("{}: `{key}` does not match its table", e.tag())),
                    })
                };
                let (kzz, mzz) = match (at0("kzz")?, at0("mzz")?) {
                    (Ok(k), Ok(m)) => (k, m),
                    (Err(w), _) | (_, Err(w)) => return Ok(Err(w)),
                };
                let link = if e.table.contains_key("n_link") { Some(e.node("n_link")?) } else { None };
                let Some(i) = zdof(n) else { continue };
                match link.map(zdof) {
                    None => {
                        ka[(i, i)] += kzz;
                        ma[(i, i)] += mzz;
                    }
                    Some(Some(j)) => {
                        bar(&mut ka, i, j, spring(kzz));
                        bar(&mut ma, i, j, spring(mzz));
                    }
                    Some(None) => continue,
                }
            }
            _ => {}
        }
    }
    let axial = match frequencies(&ka, &ma, "axial") {
        Ok(w) => w,
        Err(w) => return Ok(Err(w)),
    };
    let torsional = match frequencies(&kt, &mt, "torsional") {
        Ok(w) => w,
        Err(w) => return Ok(Err(w)),
    };
    // the lateral modes of the model so far (bearings at speed 0)
    let Ok(model) = crate::io::parse_model(model_text, "ross") else {
        return Ok(Err("the imported model does not load".into()));
    };
    let mats = match RotorMatrices::assemble(&model.rotor) {
        Ok(m) => m,
        Err(e) => return Ok(Err(e.to_string())),
    };
    let k0 = mats.stiffness_at(0.0);
    let n = k0.nrows();
    if (0..n).any(|i| (0..i).any(|j| (k0[(i, j)] - k0[(j, i)]).abs() > 1e-12 * (k0[(i, i)].abs() + k0[(j, j)].abs()))) {
        return Ok(Err("cross-coupled bearing stiffness at speed 0 (kxy ≠ kyx): ROSS's modes are then those of a non-symmetric problem".into()));
    }
    let lateral = match frequencies(&k0, &mats.mass_at(0.0), "lateral") {
        Ok(w) => w,
        Err(w) => return Ok(Err(w)),
    };
    // the combined list of counted modes (≥ 1 rpm), ascending: (ω, lateral)
    let rpm = crate::units::RPM;
    let mut all: Vec<(f64, bool)> = lateral
        .iter()
        .map(|w| (*w, true))
        .chain(axial.iter().chain(&torsional).map(|w| (*w, false)))
        .filter(|(w, _)| *w >= rpm)
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let ratio = |p: usize| ratios.get(p).copied().unwrap_or(default);
    for (p, pair) in all.windows(2).enumerate() {
        if (pair[1].0 - pair[0].0) <= 1e-6 * pair[1].0 && ratio(p) != ratio(p + 1) {
            return Ok(Err(format!(
                "two modes at {:.6} rad/s get different ratios ({} and {}): ROSS's damping then depends on the arbitrary eigenvectors of a repeated frequency",
                pair[0].0,
                ratio(p),
                ratio(p + 1)
            )));
        }
    }
    let zeta: Vec<(f64, usize, f64)> =
        all.iter().enumerate().filter(|(_, (_, lat))| *lat).map(|(p, (w, _))| (ratio(p), p, *w)).collect();
    // the lateral modes up to the last the list reaches (at least one)
    let last = zeta.iter().rposition(|(_, p, _)| *p < ratios.len()).unwrap_or(0);
    let mut t = String::from("\n[shaft_damping]  # ROSS's modal_damping_ratio on the lateral modes (bearings at speed 0)\ntype = \"modal-supported\"\nzeta = [");
    let list: Vec<String> = zeta.iter().take(last + 1).map(|(z, _, _)| num(*z)).collect();
    t.push_str(&list.join(", "));
    let _ = writeln!(t, "]\ndefault_zeta = {}", num(default));
    let _ =
        writeln!(t, "# places of these lateral modes in ROSS's list of lateral, axial and torsional modes (rad/s):");
    for (i, (_, p, w)) in zeta.iter().take(last + 1).enumerate() {
        let _ = writeln!(t, "#   lateral {i}: {w:.6} rad/s, ROSS mode {p}");
    }
    Ok(Ok(t))
}
