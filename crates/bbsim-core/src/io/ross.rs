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
//! DiskElement → `[[disks]]`; PointMass on a shaft node → `[[point_masses]]`,
//! on an off-shaft node → `[[pedestals]]` (named "node N"), bearings with `n_link` → supports
//! between their two ends;
//! BearingElement, SealElement (and the coefficient tables of BallBearingElement,
//! RollerBearingElement, magnetic bearings) → `[[supports]]` with their tables against speed
//! (ROSS evaluates a 1-D `speed` or `frequency` table at the rotor speed in `run_modal`), or
//! on a speed × frequency grid (`speeds` and `frequencies`, both axes given), PCHIP or linear
//! with ROSS's linear extrapolation, with their added mass (mxx … myy, symmetric); rotor
//! `alpha`/`beta` → `[shaft_damping]`.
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

impl Elem<'_> {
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

    fn bool_or(&self, key: &str, default: bool) -> bool {
        self.table.get(key).and_then(Item::as_bool).unwrap_or(default)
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
    let mut shafts: Vec<&Elem<'_>> = elems.iter().filter(|e| e.class == "ShaftElement").collect();
    if shafts.is_empty() {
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
            if let Some(o) = elems
                .iter()
                .find(|e| e.class != "ShaftElement" && e.table.contains_key("L") && e.node("n").ok() == Some(i))
            {
                return Err(err(&o.key, format!("element class {} sits in the shaft line at n = {i} and is not supported; the rotor cannot be converted", o.class)));
            }
            return Err(err(&s.key, format!("shaft elements must be numbered 0, 1, 2, … in a chain; found n = {n} where {i} was expected (a missing element)")));
        }
    }
    shafts = with_n.into_iter().map(|(_, s)| s).collect();
    let n_shaft_nodes = chain.len() + 1;

    let mut materials: Vec<Mat> = Vec::new();
    let mut shaft_text = String::new();
    let mut any_element_damping = false;
    for (s, &layer) in shafts.iter().zip(&layer_of) {
        let mt = s
            .table
            .get("material")
            .and_then(Item::as_table)
            .ok_or_else(|| err(&s.key, "missing the `material` sub-table"))?;
        let me = Elem { key: format!("{}.material", s.key), class: String::new(), table: mt };
        let base = me.str("name").unwrap_or("material").to_string();
        let mat = Mat { name: base.clone(), e: me.f64("E")?, g: me.f64("G_s")?, rho: me.f64("rho")? };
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
        let (l, idl, odl, idr, odr) = (s.f64("L")?, s.f64("idl")?, s.f64("odl")?, s.opt_f64("idr")?, s.opt_f64("odr")?);
        let (idr, odr) = (idr.unwrap_or(idl), odr.unwrap_or(odl));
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
            if !s.bool_or(ross, true) {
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
        let (a, b) = (s.opt_f64("alpha")?.unwrap_or(0.0), s.opt_f64("beta")?.unwrap_or(0.0));
        if a != 0.0 || b != 0.0 {
            any_element_damping = true;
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
            "ShaftElement" => {}
            "DiskElement" => {
                let n = e.node("n")?;
                if n >= n_shaft_nodes {
                    not_converted.push(format!("{}: disk on off-shaft node {n}", e.tag()));
                    continue;
                }
                let _ = writeln!(disk_text, "\n[[disks]]\nname = {}\nnode = {n}", quote(&e.tag()));
                let _ = writeln!(
                    disk_text,
                    "mass = {}  # kg\npolar_inertia = {}  # kg*m^2\ndiametral_inertia = {}  # kg*m^2",
                    num(e.f64("m")?),
                    num(e.f64("Ip")?),
                    num(e.f64("Id")?)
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

    // --- rotor-level damping ---
    let mut damping_text = String::new();
    if let Some(p) = root.get("parameters").and_then(Item::as_table) {
        let pe = Elem { key: "parameters".into(), class: String::new(), table: p };
        let (a, b) = (pe.opt_f64("alpha")?.unwrap_or(0.0), pe.opt_f64("beta")?.unwrap_or(0.0));
        if p.contains_key("modal_damping_ratio") {
            not_converted.push(
                "parameters: modal_damping_ratio (ROSS's modal damping of the assembled rotor) is not converted".into(),
            );
        }
        if a != 0.0 || b != 0.0 {
            if any_element_damping {
                // ROSS uses the element damping and ignores the rotor-level alpha/beta then
                notes.push(
                    "parameters: rotor alpha/beta ignored because shaft elements have their own (as ROSS does)".into(),
                );
            } else {
                let _ = writeln!(damping_text, "\n[shaft_damping]  # C = alpha*M + beta*K of shaft, disks and point masses\ntype = \"rayleigh\"\nalpha = {}  # 1/s\nbeta = {}  # s", num(a), num(b));
            }
        }
        if pe.opt_f64("default_damping_ratio")?.unwrap_or(0.0) != 0.0 {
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
            "\n[[materials]]\nname = {}\nyoungs_modulus = {}  # Pa\nshear_modulus = {}  # Pa\ndensity = {}  # kg/m^3",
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
    let _ = writeln!(t, "\n[[supports]]  # ROSS {}\nname = {}\n{ends}", e.class, quote(&tag));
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
