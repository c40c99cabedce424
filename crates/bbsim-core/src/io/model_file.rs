//! The model file: versioned TOML (`version = 1`), quantities as SI numbers or strings with
//! units. See `docs/model-file.md` for the format.

use std::path::Path;

use toml_edit::Document;

use super::toml_reader::{Ctx, Field, Table};
use crate::contact::NormalLaw;
use crate::error::{ModelError, ModelErrors};
use crate::model::amb::{AmbModel, AmbParams, FailureMode};
use crate::model::backup_bearing::BackupBearing;
use crate::model::drag::{RaceDrag, RotorDrag, Windage};
use crate::model::load::ExternalLoad;
use crate::model::rotor::{
    Attachment, Coupling, Disk, Extrapolation, Interpolation, LinearSupport, Material, Pedestal, PointMass, Rotor,
    RotorKind, ShaftDamping, ShaftElement, ShaftLayer, ShearCoefficient, SupportTables,
};
use crate::model::runout::{Harmonic, Runout, RunoutProfile, RunoutTargets};
use crate::model::{
    Drive, Event, Failure, Method, MetricsSpan, Model, PlacedAmbModel, Solver, SpeedProfile, SpinDirection, Station,
    Unbalance,
};
use crate::units::Dim;

/// The model-file versions this build reads.
pub const SUPPORTED_VERSIONS: &[i64] = &[1];

/// Reads and validates a model file.
pub fn load_model(path: &Path) -> Result<Model, ModelErrors> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ModelErrors {
        file: Some(file.clone()),
        errors: vec![ModelError {
            path: String::new(),
            value: None,
            expected: format!("cannot read the file: {e}"),
            line: None,
        }],
    })?;
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    parse_model_in(&text, &stem, path.parent()).map_err(|mut e| {
        e.file = Some(file);
        e
    })
}

/// Parses and validates model-file text. `default_name` names the model if the file does not.
/// File names in it (run-out tables) are relative to the working directory.
pub fn parse_model(text: &str, default_name: &str) -> Result<Model, ModelErrors> {
    parse_model_in(text, default_name, None)
}

/// [`parse_model`] with the file names in the text relative to `dir` (the directory of the
/// model file the text came from).
pub fn parse_model_in(text: &str, default_name: &str, dir: Option<&Path>) -> Result<Model, ModelErrors> {
    let doc = Document::parse(text).map_err(|e| {
        let ctx = Ctx::new(text);
        let line = e.span().map(|s| ctx.line_col(s.start));
        ModelErrors {
            file: None,
            errors: vec![ModelError {
                path: String::new(),
                value: None,
                expected: format!("not valid TOML: {}", e.message()),
                line,
            }],
        }
    })?;
    let ctx = Ctx::new(text).with_base_dir(dir);
    let model = read_model(&ctx, Table::root(&ctx, doc.as_table()), default_name);
    match model {
        Some(mut m) if !ctx.has_errors() => {
            m.warnings = ctx.take_warnings();
            m.warnings.extend(m.physics_warnings());
            Ok(m)
        }
        _ => Err(ModelErrors { file: None, errors: ctx.into_errors() }),
    }
}

fn read_model(ctx: &Ctx<'_>, root: Table<'_>, default_name: &str) -> Option<Model> {
    // version first: a file of an unknown version is not read further
    match root.get("version") {
        None => {
            if !root.misspelled("version", "expected `version = 1` as the first line") {
                root.missing("version", "`version = 1` as the first line");
            }
            return None;
        }
        Some(f) => match f.index() {
            Some(v) if SUPPORTED_VERSIONS.contains(&(v as i64)) => {}
            Some(_) => {
                f.error(format!("unsupported model-file version; this bbsim reads version {:?}", SUPPORTED_VERSIONS));
                return None;
            }
            None => return None,
        },
    }
    let name = root.get("name").and_then(|f| f.string()).unwrap_or(default_name).to_string();
    let description = root.get("description").and_then(|f| f.string()).unwrap_or("").to_string();

    // [rotor]
    let mut kind = RotorKind::Flexible;
    let mut spin = SpinDirection::Ccw;
    let mut z0 = 0.0;
    let mut shear_coefficient = ShearCoefficient::Cowper;
    if let Some(t) = root.get("rotor").and_then(|f| f.table()) {
        kind = t
            .get("kind")
            .and_then(|f| f.choice(&[("flexible", RotorKind::Flexible), ("rigid", RotorKind::Rigid)]))
            .unwrap_or(kind);
        spin = t
            .get("spin_direction")
            .and_then(|f| f.choice(&[("ccw", SpinDirection::Ccw), ("cw", SpinDirection::Cw)]))
            .unwrap_or(spin);
        z0 = t.quantity_or("z0", Dim::LENGTH, 0.0).unwrap_or(0.0);
        if let Some(f) = t.get("shear_coefficient") {
            shear_coefficient = read_shear_coefficient(&f).unwrap_or(shear_coefficient);
        }
        t.finish();
    }

    // [environment]
    let mut gravity = [0.0, -9.81, 0.0];
    if let Some(t) = root.get("environment").and_then(|f| f.table()) {
        if let Some(f) = t.get("gravity") {
            match f.quantities(Dim::ACCELERATION) {
                Some(g) if g.len() == 3 => {
                    gravity = [g[0], g[1], g[2]];
                    // the largest component, at the key
                    let worst = g.iter().copied().max_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0);
                    t.report(Model::GRAVITY.check("gravity", worst).into_iter().collect());
                }
                Some(_) => f.error("expected three components [gx, gy, gz], e.g. [0, \"-9.81 m/s^2\", 0]"),
                None => {}
            }
        }
        t.finish();
    }

    let materials = read_materials(&root);
    let errors_before_shaft = ctx.error_count();
    let (elements, layers, couplings) = read_shaft(&root, &materials, shear_coefficient).unwrap_or_default();
    if kind == RotorKind::Flexible && !root.has("shaft") {
        root.missing(
            "shaft",
            "[[shaft]] elements: a flexible rotor needs them (or use `kind = \"rigid\"` in [rotor], with disks)",
        );
    }
    let mut rotor = Rotor { kind, z0, elements, layers, couplings, ..Rotor::default() };
    let node_z = rotor.node_positions();
    // if [[shaft]] had errors (or is missing), elements are missing and node numbers shifted:
    // node and station references are not checked (that would only give misleading errors)
    let nodes = NodeLocator { z: &node_z, checked: ctx.error_count() == errors_before_shaft };

    rotor.disks = read_list(&root, "disks", |t| read_disk(t, &materials, &nodes));
    rotor.point_masses = read_list(&root, "point_masses", |t| read_point_mass(t, &nodes));
    rotor.pedestals = read_list(&root, "pedestals", unique_names(|p: &Pedestal| p.name.clone(), read_pedestal));
    let pedestal_names: Vec<String> = rotor.pedestals.iter().map(|p| p.name.clone()).collect();
    rotor.supports = read_list(
        &root,
        "supports",
        unique_names(|s: &LinearSupport| s.name.clone(), |t| read_support(t, &nodes, &pedestal_names)),
    );
    if let Some(t) = root.get("shaft_damping").and_then(|f| f.table()) {
        rotor.damping = read_damping(&t).unwrap_or_default();
        t.finish();
    }
    let stations =
        read_list(&root, "stations", unique_names(|s: &Station| s.name.clone(), |t| read_station(t, &nodes)));
    let station_names = root.entry_names("stations");
    let locate = StationLocator { nodes: &nodes, stations: &stations, written: &station_names };
    let unbalance = read_list(&root, "unbalance", |t| read_unbalance(t, &locate));
    let loads = read_list(&root, "loads", |t| read_load(t, &locate));
    let ambs = read_list(
        &root,
        "ambs",
        unique_names(
            |a: &PlacedAmbModel| a.name.clone(),
            one_per_node("magnetic bearing", |a: &PlacedAmbModel| a.actuator, |t| read_amb(t, &locate)),
        ),
    );
    let backup_bearings = read_list(
        &root,
        "backup_bearings",
        unique_names(
            |b: &(usize, BackupBearing)| b.1.name.clone(),
            one_per_node("backup bearing", |b: &(usize, BackupBearing)| b.0, |t| read_backup_bearing(t, &locate)),
        ),
    );
    let placed = Placed {
        stations: &stations,
        sensors: ambs.iter().map(|a| a.sensor).collect(),
        bearings: backup_bearings.iter().map(|(n, _)| *n).collect(),
        clearances: backup_bearings.iter().map(|(_, b)| (b.name.clone(), b.contact.clearance)).collect(),
    };
    let runout = read_list(&root, "runout", |t| read_runout(t, &locate, &placed));
    check_runout_overlap(&root, &runout, &placed);
    let rotor_drag = read_table(&root, "drag", read_drag);
    // the names as written, also of entries that failed to read (no false "unknown" errors)
    let bearing_names = root.entry_names("backup_bearings");
    let amb_names = root.entry_names("ambs");
    let event = read_table(&root, "event", |t| read_event(t, &bearing_names, &amb_names));
    let solver = read_table(&root, "solver", read_solver);
    let drive = read_table(&root, "drive", read_drive);
    let metrics = read_table(&root, "metrics", read_metrics);
    if let (Some(from), Some(t)) = (metrics.from, root.get("metrics").and_then(|f| f.table())) {
        if from >= event.end_time {
            t.key_error(
                "from",
                format!(
                    "expected a time before event.end_time ({} s): the figures would cover no sample",
                    crate::units::short(event.end_time)
                ),
            );
        }
    }
    let campaign = root.get("campaign").and_then(|f| f.table()).and_then(|t| {
        let c = crate::campaign::read_campaign(&t);
        if c.is_some() && backup_bearings.iter().all(|(_, b)| b.thermal.is_none()) {
            t.error("a campaign carries the backup bearings' heat from drop to drop: give at least one a `thermal` network");
        }
        t.finish();
        c
    });
    if drive.profile().is_some() {
        if let Some(t) = root.get("event").and_then(|f| f.table()).filter(|t| t.has("drop_speed")) {
            t.key_error(
                "drop_speed",
                "no `event.drop_speed` with a [drive] speed: the drive sets the speed (remove one)",
            );
        }
    }

    if rotor.n_nodes() == 1 && rotor.disks.is_empty() && !ctx.has_errors() {
        root.missing("shaft", "at least one [[shaft]] element (or a disk, for a rigid rotor)");
    }
    root.finish();
    Some(Model {
        name,
        description,
        rotor,
        spin_direction: spin,
        gravity,
        stations,
        unbalance,
        loads,
        ambs,
        backup_bearings,
        runout,
        rotor_drag,
        event,
        solver,
        warnings: Vec::new(),
        drive,
        metrics,
        campaign,
    })
}

fn read_shear_coefficient(f: &Field<'_>) -> Option<ShearCoefficient> {
    if f.is_str() {
        f.choice(&[
            ("cowper", ShearCoefficient::Cowper),
            ("hutchinson", ShearCoefficient::Hutchinson),
            ("hutchinson-ross", ShearCoefficient::HutchinsonRoss),
        ])
    } else {
        let k = f.positive(Dim::NONE)?;
        Some(ShearCoefficient::Fixed(k))
    }
}

/// Reads the optional table `key` with `read` (defaults when absent or wrong; errors recorded).
fn read_table<'a, T: Default>(root: &Table<'a>, key: &'static str, read: impl FnOnce(&Table<'a>) -> Option<T>) -> T {
    match root.get(key).and_then(|f| f.table()) {
        Some(t) => {
            let v = read(&t);
            t.finish();
            v.unwrap_or_default()
        }
        None => T::default(),
    }
}

/// Reads each table of the array `key` with `read`, keeping those that read without error.
fn read_list<'a, T>(root: &Table<'a>, key: &'static str, mut read: impl FnMut(&Table<'a>) -> Option<T>) -> Vec<T> {
    let Some(f) = root.get(key) else { return Vec::new() };
    let Some(tables) = f.tables() else { return Vec::new() };
    let mut out = Vec::new();
    for t in tables {
        if let Some(v) = read(&t) {
            out.push(v);
        }
        t.finish();
    }
    out
}

/// Wraps an entry reader so that a name used twice is reported at the entry that repeats it
/// (`stations[3].name`, with its line and value).
fn unique_names<'a, T>(
    name: impl Fn(&T) -> String,
    mut read: impl FnMut(&Table<'a>) -> Option<T>,
) -> impl FnMut(&Table<'a>) -> Option<T> {
    let mut seen: Vec<String> = Vec::new();
    move |t| {
        let v = read(t);
        // the name as written (so that entries with other errors count too), else the default
        let n = match t.get("name") {
            Some(f) if f.is_str() => f.string().map(str::to_string),
            _ => v.as_ref().map(&name),
        };
        if let Some(n) = n {
            if seen.contains(&n) {
                t.key_error("name", format!("the name \"{n}\" is used twice; names must be unique"));
                return None;
            }
            seen.push(n);
        }
        v
    }
}

/// Refuses a second component of a kind at a node one already holds (two AMBs or two backup
/// bearings at one station), at the key that placed it.
fn one_per_node<'a, T>(
    what: &'static str,
    node_of: impl Fn(&T) -> usize,
    mut read: impl FnMut(&Table<'a>) -> Option<T>,
) -> impl FnMut(&Table<'a>) -> Option<T> {
    let mut seen: Vec<usize> = Vec::new();
    move |t| {
        let v = read(t)?;
        let node = node_of(&v);
        if seen.contains(&node) {
            let key = ["station", "actuator", "node", "z"].into_iter().find(|k| t.has(k)).unwrap_or("name");
            t.key_error(key, format!("node {node} already has a {what}: one {what} per station"));
            return None;
        }
        seen.push(node);
        Some(v)
    }
}

/// Resolves `node = N` or `z = "…"` against the shaft's nodes.
struct NodeLocator<'z> {
    z: &'z [f64],
    /// False when the shaft had errors: references are then dropped without a message.
    checked: bool,
}

impl NodeLocator<'_> {
    fn read(&self, t: &Table<'_>) -> Option<usize> {
        if !self.checked {
            let _ = (t.get("node"), t.get("z"));
            return None;
        }
        match (t.get("node"), t.get("z")) {
            (Some(_), Some(_)) => {
                t.key_error("z", "give either `node` or `z`, not both");
                None
            }
            (Some(f), None) => {
                let n = f.index()?;
                if n < self.z.len() {
                    Some(n)
                } else {
                    f.error(format!(
                        "expected a node index from 0 to {} (the shaft has {} nodes)",
                        self.z.len() - 1,
                        self.z.len()
                    ));
                    None
                }
            }
            (None, Some(f)) => {
                let z = f.quantity(Dim::LENGTH)?;
                let (i, zi) = self
                    .z
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - z).abs().total_cmp(&(b.1 - z).abs()))
                    .map(|(i, v)| (i, *v))?;
                if (zi - z).abs() <= 1e-6 {
                    Some(i)
                } else {
                    f.error(format!("no shaft node at this position; the nearest is node {i} at z = {:.6} m", zi));
                    None
                }
            }
            (None, None) => {
                t.missing("node", "the node index (`node = 3`) or its axial position (`z = \"120 mm\"`)");
                None
            }
        }
    }
}

fn read_materials(root: &Table<'_>) -> Vec<Material> {
    read_list(
        root,
        "materials",
        unique_names(
            |m: &Material| m.name.clone(),
            |t| {
                // an invalid material stays in the list (NaN properties) so that the elements and disks
                // that use it give no misleading "unknown material" errors; no model is built from it
                let name = t.get("name").filter(|f| f.is_str()).and_then(|f| f.string()).map(str::to_string);
                let nan =
                    |name| Material { name, youngs_modulus: f64::NAN, shear_modulus: f64::NAN, density: f64::NAN };
                read_material(t).or_else(|| name.map(nan))
            },
        ),
    )
}

fn read_material(t: &Table<'_>) -> Option<Material> {
    let name = t.require("name", "a name that shaft elements refer to").and_then(|f| f.string());
    let e = t.require("youngs_modulus", "Young's modulus, e.g. \"211 GPa\"").and_then(|f| f.positive(Dim::PRESSURE));
    let rho = t.require("density", "the density, e.g. \"7810 kg/m^3\"").and_then(|f| f.positive(Dim::DENSITY));
    let g = match (t.get("shear_modulus"), t.get("poisson_ratio")) {
        (Some(_), Some(_)) => {
            t.key_error("poisson_ratio", "give either `shear_modulus` or `poisson_ratio`, not both");
            None
        }
        (Some(f), None) => f.positive(Dim::PRESSURE),
        (None, Some(f)) => {
            let nu = f.quantity(Dim::NONE)?;
            if nu > -1.0 && nu < 0.5 {
                e.map(|e| e / (2.0 * (1.0 + nu)))
            } else {
                f.error("expected a Poisson ratio between -1 and 0.5");
                None
            }
        }
        (None, None) => {
            t.missing("shear_modulus", "`shear_modulus` (e.g. \"81.2 GPa\") or `poisson_ratio` (e.g. 0.3)");
            None
        }
    };
    if let (Some(e), Some(g)) = (e, g) {
        let nu = e / (2.0 * g) - 1.0;
        if !(nu > -1.0 && nu < 0.5) {
            t.key_error("shear_modulus", format!("gives a Poisson ratio E/(2G) - 1 = {nu:.3}, outside (-1, 0.5)"));
            return None;
        }
    }
    let m = Material { name: name?.to_string(), youngs_modulus: e?, shear_modulus: g?, density: rho? };
    let mut issues = m.validate();
    if t.has("shear_modulus") {
        issues.iter_mut().filter(|i| i.key == "poisson_ratio").for_each(|i| i.key = "shear_modulus");
    }
    if t.report(issues) {
        return None;
    }
    Some(m)
}

/// A material reference `material = "steel"` (may be omitted when there is exactly one).
fn material_ref(t: &Table<'_>, materials: &[Material]) -> Option<Material> {
    match t.get("material") {
        Some(f) => {
            let name = f.string()?;
            match materials.iter().find(|m| m.name == name) {
                Some(m) => Some(m.clone()),
                None => {
                    let names: Vec<String> = materials.iter().map(|m| format!("\"{}\"", m.name)).collect();
                    f.error(if names.is_empty() {
                        "no [[materials]] are defined".to_string()
                    } else {
                        format!("unknown material; defined: {}", names.join(", "))
                    });
                    None
                }
            }
        }
        None if materials.len() == 1 => Some(materials[0].clone()),
        None if materials.is_empty() => {
            t.missing("material", "a material: define one in [[materials]]");
            None
        }
        None => {
            t.missing("material", "the material name (several [[materials]] are defined)");
            None
        }
    }
}

/// The keys a [`diameter_pair`] was read from: `(key, key)` or `(left, right)`.
fn pair_keys(
    t: &Table<'_>,
    key: &'static str,
    left: &'static str,
    right: &'static str,
) -> (&'static str, &'static str) {
    if t.has(key) {
        (key, key)
    } else {
        (left, right)
    }
}

/// A diameter given once (`key`) or at both ends (`key_left`, `key_right`).
fn diameter_pair(
    t: &Table<'_>,
    key: &'static str,
    left: &'static str,
    right: &'static str,
    required: bool,
) -> Option<(f64, f64)> {
    let read = |f: Field<'_>| if required { f.positive(Dim::LENGTH) } else { f.non_negative(Dim::LENGTH) };
    let absent = if required {
        Err(format!("`{key}` for a cylinder, or `{left}` and `{right}` for a cone"))
    } else {
        Ok((0.0, 0.0))
    };
    pair(t, key, left, right, read, absent)
}

/// A pair of values given once for both (`key`) or as its two parts (`a` and `b`), each read
/// by `read`; `absent` when none of the three is given (an error: what is missing).
fn pair(
    t: &Table<'_>,
    key: &'static str,
    a: &'static str,
    b: &'static str,
    read: impl Fn(Field<'_>) -> Option<f64>,
    absent: Result<(f64, f64), String>,
) -> Option<(f64, f64)> {
    match (t.get(key), t.get(a), t.get(b)) {
        (Some(f), None, None) => read(f).map(|d| (d, d)),
        (None, Some(l), Some(r)) => Some((read(l)?, read(r)?)),
        (None, None, None) => match absent {
            Ok(v) => Some(v),
            Err(what) => {
                t.missing(key, &what);
                None
            }
        },
        (Some(_), _, _) => {
            t.key_error(key, format!("give either `{key}` or both `{a}` and `{b}`, not both forms"));
            None
        }
        (None, Some(_), None) => {
            t.missing(b, &format!("`{b}` together with `{a}`"));
            None
        }
        (None, None, Some(_)) => {
            t.missing(a, &format!("`{a}` together with `{b}`"));
            None
        }
    }
}

/// A `[[shaft]]` entry with `type = "coupling"` (its node is set by the caller).
fn read_coupling(t: &Table<'_>) -> Option<Coupling> {
    let name = t.get("name").and_then(|f| f.string()).map(str::to_string);
    let length = t
        .require("length", "the coupling length (it places the nodes), e.g. \"100 mm\"")
        .and_then(|f| f.positive(Dim::LENGTH));
    let mass =
        |key: &'static str| t.require(key, "the hub mass, e.g. \"2 kg\"").and_then(|f| f.non_negative(Dim::MASS));
    let (ml, mr) = (mass("mass_left"), mass("mass_right"));
    let inertia = |key: &'static str| {
        t.require(key, "the hub's polar inertia, e.g. \"0.004 kg*m^2\"").and_then(|f| f.non_negative(Dim::INERTIA))
    };
    let (ipl, ipr) = (inertia("polar_inertia_left"), inertia("polar_inertia_right"));
    // the diametral inertia of a hub defaults to Ip/2 (a thin disk; ROSS's default)
    let idl = t.get("diametral_inertia_left").map(|f| f.non_negative(Dim::INERTIA));
    let idr = t.get("diametral_inertia_right").map(|f| f.non_negative(Dim::INERTIA));
    let xy = |key: &'static str, x: &'static str, y: &'static str, dim: Dim| {
        pair(t, key, x, y, |f| f.non_negative(dim), Ok((0.0, 0.0))).map(|(a, b)| [a, b])
    };
    let k = xy("stiffness", "stiffness_x", "stiffness_y", Dim::STIFFNESS);
    let kr = xy("rotational_stiffness", "rotational_stiffness_x", "rotational_stiffness_y", Dim::ROTARY_STIFFNESS);
    let c = xy("damping", "damping_x", "damping_y", Dim::DAMPING);
    let cr = xy("rotational_damping", "rotational_damping_x", "rotational_damping_y", Dim::ROTARY_DAMPING);
    let (ipl, ipr) = (ipl?, ipr?);
    let coupling = Coupling {
        name,
        node: 0,
        length: length?,
        mass_left: ml?,
        mass_right: mr?,
        polar_inertia_left: ipl,
        polar_inertia_right: ipr,
        diametral_inertia_left: idl.unwrap_or(Some(ipl / 2.0))?,
        diametral_inertia_right: idr.unwrap_or(Some(ipr / 2.0))?,
        stiffness: k?,
        rotational_stiffness: kr?,
        damping: c?,
        rotational_damping: cr?,
    };
    let mut issues: Vec<_> = ShaftElement::LENGTH.check("length", coupling.length).into_iter().collect();
    issues.extend(coupling.validate());
    // an issue of `stiffness_x` is at `stiffness` when that gives both (once)
    for issue in &mut issues {
        for both in ["stiffness", "rotational_stiffness", "damping", "rotational_damping"] {
            if t.has(both) && issue.key.strip_prefix(both).is_some_and(|r| r == "_x" || r == "_y") {
                issue.key = both;
            }
        }
    }
    issues.dedup();
    if t.report(issues) {
        return None;
    }
    Some(coupling)
}

/// `[[shaft]]`: the chain of elements and couplings, and the layers (`layer = true`: on the same
/// two nodes as the chain element before it, same length, matrices added).
fn read_shaft(
    root: &Table<'_>,
    materials: &[Material],
    shear_coefficient: ShearCoefficient,
) -> Option<(Vec<ShaftElement>, Vec<ShaftLayer>, Vec<Coupling>)> {
    enum Entry {
        Chain(Vec<ShaftElement>),
        Layer(ShaftElement, usize),
        Coupling(Coupling),
    }
    // the chain element a layer lies on: its index and length (None before the first, or
    // after an entry with errors); whether the entry before is a coupling
    let mut chain_end: Option<(usize, f64)> = None;
    let mut after_coupling = false;
    let (mut n_elements, mut n_chain) = (0usize, 0usize);
    let entries = read_list(root, "shaft", |t| {
        // an unknown `type` is an error; the entry is then read as an element (no false
        // "unknown key" errors) and dropped
        let kind = t.get("type").map(|f| f.choice(&[("element", false), ("coupling", true)]));
        if kind == Some(Some(true)) {
            if t.has("layer") {
                t.key_error("layer", "a coupling is not a layer: it joins two nodes of its own");
                return None;
            }
            let mut c = read_coupling(t)?;
            c.node = n_chain;
            n_chain += 1;
            (chain_end, after_coupling) = (None, true);
            return Some(Entry::Coupling(c));
        }
        let layer = t.bool_or("layer", false).unwrap_or(false);
        let length = t.require("length", "the element length, e.g. \"50 mm\"").and_then(|f| f.positive(Dim::LENGTH));
        let od = diameter_pair(t, "outer_diameter", "outer_diameter_left", "outer_diameter_right", true);
        let id = diameter_pair(t, "inner_diameter", "inner_diameter_left", "inner_diameter_right", false);
        let material = material_ref(t, materials);
        let n = match t.get("elements") {
            Some(f) => match f.index() {
                Some(n) if (1..=1000).contains(&n) => Some(n),
                Some(_) => {
                    f.error("expected a number of elements from 1 to 1000");
                    None
                }
                None => None,
            },
            None => Some(1),
        };
        let shear = t.bool_or("shear", true);
        let rotary = t.bool_or("rotary_inertia", true);
        let gyro = t.bool_or("gyroscopic", true);
        let shear_coefficient = match t.get("shear_coefficient") {
            Some(f) => read_shear_coefficient(&f),
            None => Some(shear_coefficient),
        };
        let alpha = t.get("rayleigh_alpha").map_or(Some(0.0), |f| f.non_negative(Dim::FREQUENCY));
        let beta = t.get("rayleigh_beta").map_or(Some(0.0), |f| f.non_negative(Dim::TIME));
        let axial_force = t.quantity_or("axial_force", Dim::FORCE, 0.0);
        let torque = t.quantity_or("torque", Dim::TORQUE, 0.0);
        let (length, od, id, material, n) = (length?, od?, id?, material?, n?);
        let (axial_force, torque) = (axial_force?, torque?);
        let (shear, rotary, gyro, damping_alpha, damping_beta) = (shear?, rotary?, gyro?, alpha?, beta?);
        let shear_coefficient = shear_coefficient?;
        if kind == Some(None) {
            return None;
        }
        if id.0 >= od.0 || id.1 >= od.1 {
            let key = if t.has("inner_diameter") {
                "inner_diameter"
            } else if id.0 >= od.0 {
                "inner_diameter_left"
            } else {
                "inner_diameter_right"
            };
            t.key_error(key, "the inner diameter must be smaller than the outer diameter");
            return None;
        }
        let mut issues: Vec<_> = ShaftElement::LENGTH.check("length", length).into_iter().collect();
        let (l, r) = pair_keys(t, "outer_diameter", "outer_diameter_left", "outer_diameter_right");
        issues.extend(ShaftElement::DIAMETER.check(l, od.0));
        issues.extend(ShaftElement::DIAMETER.check(r, od.1).filter(|_| r != l));
        issues.extend(ShaftElement::AXIAL_FORCE.check("axial_force", axial_force.abs()));
        issues.extend(ShaftElement::TORQUE.check("torque", torque.abs()));
        issues.extend(alpha.and_then(|a| ShaftElement::RAYLEIGH_ALPHA.check("rayleigh_alpha", a)));
        issues.extend(beta.and_then(|b| ShaftElement::RAYLEIGH_BETA.check("rayleigh_beta", b)));
        if t.report(issues) {
            return None;
        }
        // subdivide into n equal elements, tapering linearly
        let els: Vec<ShaftElement> = (0..n)
            .map(|j| {
                let (a, b) = (j as f64 / n as f64, (j + 1) as f64 / n as f64);
                let lerp = |p: (f64, f64), s: f64| p.0 + (p.1 - p.0) * s;
                ShaftElement {
                    length: length / n as f64,
                    outer_diameter_left: lerp(od, a),
                    outer_diameter_right: lerp(od, b),
                    inner_diameter_left: lerp(id, a),
                    inner_diameter_right: lerp(id, b),
                    material: material.clone(),
                    shear,
                    rotary_inertia: rotary,
                    gyroscopic: gyro,
                    shear_coefficient,
                    damping_alpha,
                    damping_beta,
                    axial_force,
                    torque,
                }
            })
            .collect::<Vec<_>>();
        if layer {
            if n != 1 {
                t.key_error("elements", "a layer (`layer = true`) is one element, on the chain element before it");
                return None;
            }
            match chain_end {
                None if after_coupling => {
                    t.key_error("layer", "a layer lies on a shaft element, and the entry before it is a coupling");
                    return None;
                }
                None => {
                    t.key_error(
                        "layer",
                        "a layer lies on the chain element before it: put a `[[shaft]]` without `layer` first",
                    );
                    return None;
                }
                Some((_, l)) if (l - length).abs() > 1e-9 * l => {
                    t.key_error("length", format!("a layer has the length of the element it lies on ({l} m)"));
                    return None;
                }
                Some((element, _)) => return els.into_iter().next().map(|e| Entry::Layer(e, element)),
            }
        }
        n_elements += n;
        n_chain += n;
        (chain_end, after_coupling) = (Some((n_elements - 1, length / n as f64)), false);
        Some(Entry::Chain(els))
    });
    let (mut chain, mut layers, mut couplings) = (Vec::new(), Vec::new(), Vec::new());
    for entry in entries {
        match entry {
            Entry::Chain(els) => chain.extend(els),
            Entry::Layer(shaft, element) => layers.push(ShaftLayer { element, shaft }),
            Entry::Coupling(c) => couplings.push(c),
        }
    }
    Some((chain, layers, couplings))
}

fn read_disk(t: &Table<'_>, materials: &[Material], nodes: &NodeLocator<'_>) -> Option<Disk> {
    let name = t.get("name").and_then(|f| f.string()).map(str::to_string);
    let node = nodes.read(t);
    let by_inertia = t.has("mass") || t.has("polar_inertia") || t.has("diametral_inertia");
    let by_geometry = t.has("outer_diameter") || t.has("width");
    let mut disk = if by_inertia && by_geometry {
        for key in
            ["mass", "polar_inertia", "diametral_inertia", "outer_diameter", "inner_diameter", "width", "material"]
        {
            let _ = t.get(key);
        }
        t.error("give a disk either by `mass`, `polar_inertia`, `diametral_inertia` or by `outer_diameter`, `inner_diameter`, `width`, `material`, not both");
        None
    } else if by_geometry {
        let od = t.require("outer_diameter", "the disk's outer diameter").and_then(|f| f.positive(Dim::LENGTH));
        let id = t.quantity_or("inner_diameter", Dim::LENGTH, 0.0);
        let w = t.require("width", "the disk's axial width").and_then(|f| f.positive(Dim::LENGTH));
        let mat = material_ref(t, materials);
        let (od, id, w, mat) = (od?, id?, w?, mat?);
        let issues = [ShaftElement::DIAMETER.check("outer_diameter", od), ShaftElement::LENGTH.check("width", w)];
        if t.report(issues.into_iter().flatten().collect()) {
            return None;
        }
        if id < 0.0 || id >= od {
            t.key_error("inner_diameter", "expected a bore diameter from 0 up to the outer diameter");
            return None;
        }
        Some(Disk::from_geometry(0, mat.density, od, id, w))
    } else {
        let m = t.require("mass", "the disk mass, e.g. \"1.2 kg\"").and_then(|f| f.positive(Dim::MASS));
        let ip = t.require("polar_inertia", "Ip, e.g. \"0.004 kg*m^2\"").and_then(|f| f.non_negative(Dim::INERTIA));
        let id = t.require("diametral_inertia", "Id, e.g. \"0.002 kg*m^2\"").and_then(|f| f.non_negative(Dim::INERTIA));
        let d = Disk { name: None, node: 0, mass: m?, polar_inertia: ip?, diametral_inertia: id? };
        if t.report(d.validate()) {
            return None;
        }
        Some(d)
    };
    if let Some(d) = disk.as_mut() {
        d.node = node?;
        d.name = name;
    }
    disk
}

fn read_point_mass(t: &Table<'_>, nodes: &NodeLocator<'_>) -> Option<PointMass> {
    let node = nodes.read(t);
    let (mx, my) = read_masses(t)?;
    Some(PointMass { node: node?, mass_x: mx, mass_y: my })
}

/// `mass`, or `mass_x` and `mass_y` (kg, not negative).
fn read_masses(t: &Table<'_>) -> Option<(f64, f64)> {
    Some(match (t.get("mass"), t.get("mass_x"), t.get("mass_y")) {
        (Some(f), None, None) => {
            let m = f.non_negative(Dim::MASS)?;
            (m, m)
        }
        (None, Some(x), Some(y)) => (x.non_negative(Dim::MASS)?, y.non_negative(Dim::MASS)?),
        (None, None, None) => {
            t.missing("mass", "`mass`, or `mass_x` and `mass_y`");
            return None;
        }
        _ => {
            t.key_error("mass", "give either `mass` or both `mass_x` and `mass_y`");
            return None;
        }
    })
    .filter(|&(mx, my)| {
        let key = if t.get("mass").is_some() { "mass" } else { "mass_x" };
        let issues = [PointMass::MASS.check(key, mx), PointMass::MASS.check("mass_y", my).filter(|_| key != "mass")];
        !t.report(issues.into_iter().flatten().collect())
    })
}

/// A pedestal: `name`, `mass` or `mass_x` and `mass_y`.
fn read_pedestal(t: &Table<'_>) -> Option<Pedestal> {
    let name = t.require("name", "a pedestal name that supports refer to").and_then(|f| f.string());
    let masses = read_masses(t);
    let (mass_x, mass_y) = masses?;
    if mass_x <= 0.0 || mass_y <= 0.0 {
        t.key_error("mass", "a pedestal needs a positive mass in x and in y");
        return None;
    }
    Some(Pedestal { name: name?.to_string(), mass_x, mass_y })
}

/// A pedestal reference by name.
fn pedestal_ref(f: &Field<'_>, pedestals: &[String]) -> Option<usize> {
    let name = f.string()?;
    let found = pedestals.iter().position(|p| p == name);
    if found.is_none() {
        let names: Vec<String> = pedestals.iter().map(|p| format!("\"{p}\"")).collect();
        f.error(if names.is_empty() {
            "no [[pedestals]] are defined".to_string()
        } else {
            format!("unknown pedestal; defined: {}", names.join(", "))
        });
    }
    found
}

fn read_support(t: &Table<'_>, nodes: &NodeLocator<'_>, pedestals: &[String]) -> Option<LinearSupport> {
    // first end: a shaft node (`node` or `z`) or a pedestal; second end: `to` a pedestal, or ground
    let at = match t.get("pedestal") {
        Some(f) => {
            if t.has("node") || t.has("z") {
                t.key_error(
                    "pedestal",
                    "give the first end either as `node`/`z` or as `pedestal`, not both (use `to` for the second end)",
                );
                None
            } else {
                pedestal_ref(&f, pedestals).map(Attachment::Pedestal)
            }
        }
        None => nodes.read(t).map(Attachment::Node),
    };
    let to = match t.get("to") {
        Some(f) => pedestal_ref(&f, pedestals).map(Some),
        None => Some(None),
    };
    if let (Some(Attachment::Pedestal(a)), Some(Some(b))) = (at, to) {
        if a == b {
            t.key_error("to", "a support cannot connect a pedestal to itself");
            return None;
        }
    }
    let name = t.get("name").and_then(|f| f.string()).map(str::to_string);
    let axis = |key: &'static str, absent: Vec<f64>| match t.get(key) {
        Some(f) => {
            let s = f.quantities(Dim::ANGULAR_SPEED);
            if let Some(s) = &s {
                if s.is_empty() || s.windows(2).any(|w| w[1] <= w[0]) {
                    f.error(format!("expected a non-empty list of strictly increasing {key}"));
                }
            }
            s.filter(|s| !s.is_empty() && s.windows(2).all(|w| w[1] > w[0]))
        }
        None => Some(absent),
    };
    let speeds = axis("speeds", vec![0.0]);
    // a speed × whirl-frequency grid (ROSS's 2-D tables), evaluated at frequency = speed
    let frequencies = axis("frequencies", Vec::new());
    let interp = match t.get("interpolation") {
        Some(f) => f.choice(&[("linear", Interpolation::Linear), ("pchip", Interpolation::Pchip)]),
        None => Some(Interpolation::Linear),
    };
    let extrap = match t.get("extrapolation") {
        Some(f) => f.choice(&[("hold", Extrapolation::Hold), ("linear", Extrapolation::Linear)]),
        None => Some(Extrapolation::Hold),
    };
    // without valid axes the coefficients are only marked as known
    let ns = speeds.as_ref().map_or(0, |s| s.len());
    let nf = frequencies.as_ref().map(|f| f.len());
    let coef = |key: &'static str, dim: Dim, default: Option<&Vec<Vec<f64>>>| -> Option<Vec<Vec<f64>>> {
        let Some(nf) = nf.filter(|_| ns > 0) else {
            let _ = t.get(key);
            return None;
        };
        let f = match t.get(key) {
            Some(f) => f,
            None => return Some(default.cloned().unwrap_or_else(|| vec![vec![0.0; nf.max(1)]; ns])),
        };
        if nf == 0 {
            let v = f.quantity_or_list(dim)?;
            return match v.len() {
                1 => Some(vec![vec![v[0]]; ns]),
                n if n == ns => Some(v.into_iter().map(|x| vec![x]).collect()),
                _ => {
                    f.error(format!("expected one value or {ns} values (one per entry of `speeds`)"));
                    None
                }
            };
        }
        let grid = format!(
            "one value, or {ns} rows (one per entry of `speeds`) of {nf} values (one per entry of `frequencies`)"
        );
        if !f.is_array() {
            return f.quantity(dim).map(|v| vec![vec![v; nf]; ns]);
        }
        let rows = f.array()?;
        if rows.len() != ns || !rows.iter().all(Field::is_array) {
            f.error(format!("expected {grid}"));
            return None;
        }
        let rows: Vec<Option<Vec<f64>>> = rows
            .iter()
            .map(|r| {
                let v = r.quantities(dim)?;
                if v.len() == nf {
                    Some(v)
                } else {
                    r.error(format!("expected {nf} values (one per entry of `frequencies`)"));
                    None
                }
            })
            .collect();
        rows.into_iter().collect()
    };
    let kxx = coef("kxx", Dim::STIFFNESS, None);
    let kxy = coef("kxy", Dim::STIFFNESS, None);
    let kyx = coef("kyx", Dim::STIFFNESS, None);
    let kyy = coef("kyy", Dim::STIFFNESS, kxx.as_ref());
    let cxx = coef("cxx", Dim::DAMPING, None);
    let cxy = coef("cxy", Dim::DAMPING, None);
    let cyx = coef("cyx", Dim::DAMPING, None);
    let cyy = coef("cyy", Dim::DAMPING, cxx.as_ref());
    let mxx = coef("mxx", Dim::MASS, None);
    let mxy = coef("mxy", Dim::MASS, None);
    let myx = coef("myx", Dim::MASS, mxy.as_ref());
    let myy = coef("myy", Dim::MASS, mxx.as_ref());
    let (at, to, speeds, frequencies) = (at?, to?, speeds?, frequencies?);
    let (mxx, mxy, myx, myy) = (mxx?, mxy?, myx?, myy?);
    if mxy != myx {
        t.key_error(
            "myx",
            "the added mass must be symmetric (myx = mxy): bbsim integrates with a symmetric positive mass matrix",
        );
        return None;
    }
    let default_name = match at {
        Attachment::Node(n) => format!("support@{n}"),
        Attachment::Pedestal(p) => format!("support@{}", pedestals[p]),
    };
    let tables = SupportTables { k: [kxx?, kxy?, kyx?, kyy?], c: [cxx?, cxy?, cyx?, cyy?], m: [mxx, mxy, myx, myy] };
    let support = LinearSupport::grid(name.unwrap_or(default_name), 0, speeds, frequencies, tables, interp?, extrap?);
    Some(support.between(at, to))
}

fn read_damping(t: &Table<'_>) -> Option<ShaftDamping> {
    #[derive(Clone, Copy)]
    enum K {
        None,
        Rayleigh,
        Modal,
        Supported,
    }
    let kind = t.require("type", "\"rayleigh\", \"modal\", \"modal-supported\" or \"none\"").and_then(|f| {
        f.choice(&[
            ("none", K::None),
            ("rayleigh", K::Rayleigh),
            ("modal", K::Modal),
            ("modal-supported", K::Supported),
        ])
    });
    let Some(kind) = kind else {
        let _ = (t.get("alpha"), t.get("beta"), t.get("zeta"), t.get("default_zeta"));
        return None;
    };
    let not_here = |key: &'static str, what: &str| {
        if t.has(key) {
            t.key_error(key, format!("`{key}` is not used with type = \"{what}\""));
        }
    };
    let ratios = |f: Field<'_>| -> Option<Vec<f64>> {
        let z = f.quantity_or_list(Dim::NONE)?;
        if z.is_empty() || z.iter().any(|v| !(0.0..1.0).contains(v)) {
            f.error("expected damping ratios from 0 to below 1");
            return None;
        }
        Some(z)
    };
    match kind {
        K::None => {
            for key in ["alpha", "beta", "zeta", "default_zeta"] {
                not_here(key, "none");
            }
            Some(ShaftDamping::None)
        }
        K::Rayleigh => {
            not_here("zeta", "rayleigh");
            not_here("default_zeta", "rayleigh");
            let (alpha, beta) = (t.non_negative_or("alpha", Dim::FREQUENCY, 0.0)?, t.non_negative_or("beta", Dim::TIME, 0.0)?);
            let issues = [ShaftElement::RAYLEIGH_ALPHA.check("alpha", alpha), ShaftElement::RAYLEIGH_BETA.check("beta", beta)];
            if t.report(issues.into_iter().flatten().collect()) {
                return None;
            }
            Some(ShaftDamping::Rayleigh { alpha, beta })
        }
        K::Modal => {
            not_here("alpha", "modal");
            not_here("beta", "modal");
            not_here("default_zeta", "modal");
            let f = t.require("zeta", "a damping ratio, or a list of them per mode pair, e.g. 0.01")?;
            Some(ShaftDamping::Modal { zeta: ratios(f)? })
        }
        K::Supported => {
            not_here("alpha", "modal-supported");
            not_here("beta", "modal-supported");
            let f = t.require("zeta", "a list of damping ratios, one per mode, e.g. [0.01, 0.02]");
            let default = t.get("default_zeta").map_or(Some(vec![0.0]), ratios);
            let (zeta, default) = (ratios(f?)?, default?);
            if default.len() != 1 {
                t.key_error("default_zeta", "expected one damping ratio");
                return None;
            }
            Some(ShaftDamping::Supported { zeta, default: default[0] })
        }
    }
}

fn read_station(t: &Table<'_>, nodes: &NodeLocator<'_>) -> Option<Station> {
    let name = t.require("name", "a station name such as \"amb1\" or \"bb1\"").and_then(|f| f.string());
    let node = nodes.read(t);
    let kind = t.get("kind").and_then(|f| f.string()).unwrap_or("").to_string();
    let node = node?;
    Some(Station { name: name?.to_string(), node, z: nodes.z[node], kind })
}

/// Resolves a component's position: `station = "name"`, or `node`/`z` like other entries.
struct StationLocator<'a> {
    nodes: &'a NodeLocator<'a>,
    stations: &'a [Station],
    /// The station names as written, also of stations that failed to read (their error is
    /// reported once, at the station, not again at every reference).
    written: &'a [String],
}

impl StationLocator<'_> {
    fn read(&self, t: &Table<'_>, key: &'static str) -> Option<usize> {
        match t.get(key) {
            Some(f) => {
                if t.has("node") || t.has("z") {
                    t.key_error(key, format!("give either `{key}` or `node`/`z`, not both"));
                    return None;
                }
                self.find(&f)
            }
            None if !t.has("node") && !t.has("z") && self.nodes.checked => {
                t.missing(key, &format!("the station it sits at (`{key} = \"bb1\"`), or `node`/`z`"));
                None
            }
            None => self.nodes.read(t),
        }
    }

    /// The station named `name`; `Err(true)` when it is unknown and should be reported,
    /// `Err(false)` when the shaft had errors (stations were not placed: say nothing).
    fn station(&self, name: &str) -> Result<&Station, bool> {
        let report = self.nodes.checked && !self.written.iter().any(|w| w == name);
        self.stations.iter().find(|s| s.name == name).ok_or(report)
    }

    /// The node of the station named by `f`.
    fn find(&self, f: &Field<'_>) -> Option<usize> {
        let name = f.string()?;
        match self.station(name) {
            Ok(s) => Some(s.node),
            Err(false) => None,
            Err(true) => {
                let names: Vec<String> = self.stations.iter().map(|s| format!("\"{}\"", s.name)).collect();
                f.error(if names.is_empty() {
                    "no [[stations]] are defined".to_string()
                } else {
                    format!("unknown station; defined: {}", names.join(", "))
                });
                None
            }
        }
    }
}

fn read_unbalance(t: &Table<'_>, locate: &StationLocator<'_>) -> Option<Unbalance> {
    let node = locate.read(t, "station");
    let magnitude = t
        .require("magnitude", "the unbalance m·e, e.g. \"163 g*mm\"")
        .and_then(|f| f.non_negative(Dim::MASS_LENGTH))
        .filter(|m| !t.report(Unbalance::MAGNITUDE.check("magnitude", *m).into_iter().collect()));
    let phase = t.quantity_or("phase", Dim::ANGLE, 0.0);
    let start_time = match t.get("start_time") {
        Some(f) => Some(Some(f.non_negative(Dim::TIME)?)),
        None => Some(None),
    };
    Some(Unbalance { node: node?, magnitude: magnitude?, phase: phase?, start_time: start_time? })
}

fn read_load(t: &Table<'_>, locate: &StationLocator<'_>) -> Option<ExternalLoad> {
    let node = locate.read(t, "station");
    let force = match t.require("force", "the force [x, y], e.g. [0, \"-800 N\"]") {
        Some(f) => match f.quantities(Dim::FORCE) {
            Some(v) if v.len() == 2 => Some([v[0], v[1]]),
            Some(_) => {
                f.error("expected two components [x, y]");
                None
            }
            None => None,
        },
        None => None,
    };
    // harmonic: F·cos(ωt + φ), with `phase` (both components) or `phase_x`/`phase_y`
    let frequency = match t.get("frequency") {
        Some(f) => Some(Some(f.positive(Dim::ANGULAR_SPEED)?)),
        None => Some(None),
    };
    let harmonic_only = ["phase", "phase_x", "phase_y"];
    if frequency == Some(None) {
        if let Some(k) = harmonic_only.iter().find(|k| t.has(k)) {
            t.key_error(k, "a phase needs `frequency` (a harmonic load F·cos(ωt + φ)); a static load has none");
            return None;
        }
    }
    if t.has("phase") && (t.has("phase_x") || t.has("phase_y")) {
        t.key_error("phase", "give either `phase` (both components) or `phase_x`/`phase_y`, not both");
        return None;
    }
    let common = t.quantity_or("phase", Dim::ANGLE, 0.0)?;
    let phase = [t.quantity_or("phase_x", Dim::ANGLE, common)?, t.quantity_or("phase_y", Dim::ANGLE, common)?];
    Some(ExternalLoad { node: node?, force: force?, frequency: frequency?, phase })
}

/// What the run-out profiles may attach to: the stations, and the nodes of the AMB sensors and
/// of the backup bearings.
struct Placed<'a> {
    stations: &'a [Station],
    sensors: Vec<usize>,
    bearings: Vec<usize>,
    /// (name, clearance) of each backup bearing, in the order of `bearings`.
    clearances: Vec<(String, f64)>,
}

impl Placed<'_> {
    fn node_name(&self, node: usize) -> String {
        match self.stations.iter().find(|s| s.node == node) {
            Some(s) => format!("station \"{}\"", s.name),
            None => format!("node {node}"),
        }
    }
}

/// `[[runout]]`: a surface profile (inline `angle`/`offset` or a CSV `file`) at `station` or
/// `stations`, acting on the sensors and/or contacts there (`acts_on`).
fn read_runout(t: &Table<'_>, locate: &StationLocator<'_>, placed: &Placed<'_>) -> Option<Runout> {
    let nodes: Option<Vec<usize>> = match (t.has("station"), t.get("stations")) {
        (true, Some(_)) => {
            t.key_error("stations", "give either `station` or `stations`, not both");
            None
        }
        (_, Some(f)) => match f.array() {
            Some(items) if items.is_empty() => {
                f.error("expected at least one station name");
                None
            }
            Some(items) => items.iter().map(|i| locate.find(i)).collect(),
            None => None,
        },
        (_, None) if !t.has("station") && !t.has("node") && !t.has("z") => {
            t.missing(
                "station",
                "where the profile is: station = \"bb1\", or stations = [\"sensor1\", \"bb1\"] (surfaces alike)",
            );
            None
        }
        _ => locate.read(t, "station").map(|n| vec![n]),
    };
    // `None`: a mistake, recorded
    let targets = match t.get("acts_on") {
        None => Some(RunoutTargets::default()),
        Some(f) => read_runout_targets(&f),
    };
    let targets_ok = targets.is_some();
    let mut targets = targets.unwrap_or_default();
    // a measured probe trace: that probe's reading against the rotor angle, on that probe only
    let probe = match t.get("probe") {
        None => Some(None),
        Some(f) => match f.choice(&[("x", 0usize), ("y", 1)]) {
            Some(_) if t.has("acts_on") && targets.contact => {
                t.key_error(
                    "acts_on",
                    "a probe trace acts on its probe's reading only: leave out `acts_on` or give \"sensor\"",
                );
                None
            }
            Some(j) => {
                targets = RunoutTargets { sensor: true, contact: false };
                Some(Some(j))
            }
            None => None,
        },
    };
    let table = read_runout_profile(t);
    let nodes = nodes?;
    if !targets_ok {
        return None;
    }
    // every station holds a sensor or a bearing, and the profile acts on at least one
    let key = if t.has("stations") { "stations" } else { "station" };
    for &n in &nodes {
        if !placed.sensors.contains(&n) && !placed.bearings.contains(&n) {
            t.key_error(key, format!("{} holds neither an AMB sensor nor a backup bearing", placed.node_name(n)));
            return None;
        }
    }
    let acts = nodes
        .iter()
        .any(|n| (targets.sensor && placed.sensors.contains(n)) || (targets.contact && placed.bearings.contains(n)));
    if !acts {
        let what = if targets.sensor { "no AMB sensor" } else { "no backup bearing" };
        t.key_error(key, format!("there is {what} at these stations: the profile would act on nothing"));
        return None;
    }
    let profile = table?;
    let probe = probe?;
    // on a contact surface the profile must stay inside the clearance
    if targets.contact {
        let r = profile.max_abs();
        for (b, node) in placed.bearings.iter().enumerate() {
            let (name, c) = &placed.clearances[b];
            if nodes.contains(node) && r >= *c {
                t.error(format!(
                    "the profile reaches {:.1} µm, not less than the clearance of backup bearing {name} ({:.1} µm): the surface would cross the bearing; use acts_on = \"sensor\" for a run-out the probes see only",
                    r * 1e6,
                    c * 1e6
                ));
                return None;
            }
        }
    }
    Some(Runout { nodes, targets, probe, profile })
}

/// `acts_on`: one word ("sensor", "contact", "both") or a list of "sensor" and "contact".
fn read_runout_targets(f: &Field<'_>) -> Option<RunoutTargets> {
    let both = RunoutTargets { sensor: true, contact: true };
    let sensor = RunoutTargets { sensor: true, contact: false };
    let contact = RunoutTargets { sensor: false, contact: true };
    if f.is_str() {
        return f.choice(&[("sensor", sensor), ("contact", contact), ("both", both)]);
    }
    match f.array() {
        Some(items) if !items.is_empty() => {
            let words: Vec<Option<RunoutTargets>> =
                items.iter().map(|i| i.choice(&[("sensor", sensor), ("contact", contact)])).collect();
            words
                .into_iter()
                .collect::<Option<Vec<_>>>()
                .map(|w| RunoutTargets { sensor: w.iter().any(|x| x.sensor), contact: w.iter().any(|x| x.contact) })
        }
        Some(_) => {
            f.error("expected one or both of \"sensor\", \"contact\"");
            None
        }
        None => None,
    }
}

/// The profile of a `[[runout]]` entry, in one of its three forms: `file`, `angle` and
/// `offset`, or `harmonics`.
fn read_runout_profile(t: &Table<'_>) -> Option<RunoutProfile> {
    let forms = [t.has("file"), t.has("angle") || t.has("offset"), t.has("harmonics")];
    if forms.iter().filter(|f| **f).count() > 1 {
        let key = if forms[0] { "file" } else { "harmonics" };
        t.key_error(key, "give one of `file`, `angle` and `offset`, or `harmonics`, not several");
        None
    } else if let Some(f) = t.get("file") {
        let path = f.path_value()?;
        match super::runout_csv::read_runout_csv(&path) {
            Ok((a, r)) => RunoutProfile::new(&a, &r).map_err(|e| f.error(format!("{}: {e}", path.display()))).ok(),
            Err(e) => {
                f.error(e);
                None
            }
        }
    } else if let Some(f) = t.get("harmonics") {
        f.tables().and_then(|items| {
            let terms: Vec<Option<Harmonic>> = items.into_iter().map(read_harmonic).collect();
            terms.into_iter().collect::<Option<Vec<_>>>().map(|h| RunoutProfile::harmonics(&h))
        })
    } else {
        let a = t
            .require(
                "angle",
                "the body angles of the table, e.g. [\"0 deg\", \"90 deg\", \"180 deg\", \"270 deg\"] (or `file`, or `harmonics`)",
            )
            .and_then(|f| f.quantities(Dim::ANGLE));
        let r = t
            .require("offset", "the radius offset at each angle, e.g. [\"10 um\", \"0 um\", \"-10 um\", \"0 um\"]")
            .and_then(|f| f.quantities(Dim::LENGTH));
        match (a, r) {
            (Some(a), Some(r)) => RunoutProfile::new(&a, &r).map_err(|e| t.key_error("angle", e.to_string())).ok(),
            _ => None,
        }
    }
}

/// One `harmonics` entry `{ order, amplitude, phase }`.
fn read_harmonic(t: Table<'_>) -> Option<Harmonic> {
    let order = t.require("order", "the harmonic order, 1 for once per revolution").and_then(|f| match f.index() {
        Some(k) if (1..=1000).contains(&k) => Some(k as u32),
        Some(_) => {
            f.error("expected an order from 1 to 1000");
            None
        }
        None => None,
    });
    let amplitude = t.require("amplitude", "the amplitude, e.g. \"10 um\"").and_then(|f| f.non_negative(Dim::LENGTH));
    let phase = t.quantity_or("phase", Dim::ANGLE, 0.0);
    t.finish();
    Some(Harmonic { order: order?, amplitude: amplitude?, phase: phase? })
}

/// At most one profile per sensor and per contact.
fn check_runout_overlap(root: &Table<'_>, runout: &[Runout], placed: &Placed<'_>) {
    for (i, a) in runout.iter().enumerate() {
        for b in &runout[..i] {
            for n in a.nodes.iter().filter(|n| b.nodes.contains(n)) {
                // two traces of different probes share a sensor; anything else on one probe clashes
                let probes_clash = match (a.probe, b.probe) {
                    (Some(i), Some(j)) => i == j,
                    _ => true,
                };
                let sensor = a.targets.sensor && b.targets.sensor && probes_clash && placed.sensors.contains(n);
                let contact = a.targets.contact && b.targets.contact && placed.bearings.contains(n);
                if sensor || contact {
                    root.key_error(
                        "runout",
                        format!(
                            "entry {i} gives {} a second run-out profile for its {}",
                            placed.node_name(*n),
                            if sensor { "sensor" } else { "backup bearing" }
                        ),
                    );
                    return;
                }
            }
        }
    }
}

fn read_event(t: &Table<'_>, bearings: &[String], ambs: &[String]) -> Option<Event> {
    let d = Event::default();
    let drop_speed = t
        .non_negative_or("drop_speed", Dim::ANGULAR_SPEED, d.drop_speed)
        .filter(|w| !t.report(Event::SPEED.check("drop_speed", *w).into_iter().collect()));
    let end_time = t.positive_or("end_time", Dim::TIME, d.end_time);
    let failure = match (t.get("failure_time"), t.get("never_fail"), t.get("failure_angle")) {
        (None, None, Some(f)) => {
            // section 7.2: fail when the rotor centre at a bearing reaches this angle
            let angle = f.quantity(Dim::ANGLE);
            let bearing = match t.get("failure_bearing") {
                Some(bf) => bf.string().and_then(|n| {
                    let i = bearings.iter().position(|b| b == n);
                    if i.is_none() {
                        bf.error(format!("unknown backup bearing; defined: {}", bearings.join(", ")));
                    }
                    i
                }),
                None if bearings.is_empty() => {
                    f.error("a failure angle needs a [[backup_bearings]] entry to measure it at");
                    None
                }
                None => Some(0),
            };
            let not_before = t.quantity_or("failure_not_before", Dim::TIME, 0.5);
            Some(Failure::AtAngle { bearing: bearing?, angle: angle?, not_before: not_before? })
        }
        (_, _, Some(_)) => {
            t.key_error("failure_angle", "give one of `failure_time`, `failure_angle` or `never_fail = true`");
            None
        }
        (Some(_), Some(_), None) => {
            t.key_error("never_fail", "give either `failure_time` or `never_fail = true`");
            None
        }
        (Some(f), None, None) => f.non_negative(Dim::TIME).map(Failure::AtTime),
        (None, Some(f), None) => f.bool().map(|never| if never { Failure::Never } else { d.failure.clone() }),
        (None, None, None) => Some(d.failure.clone()),
    };
    let initial = match t.get("initial_position") {
        Some(f) if !ambs.is_empty() => {
            f.error("no initial position with [[ambs]]: the AMBs hold the rotor levitated and centred at the start (initial_position places a rotor that nothing holds)");
            None
        }
        Some(f) => match f.quantities(Dim::LENGTH) {
            Some(v) if v.len() == 2 => Some([v[0], v[1]]),
            Some(_) => {
                f.error("expected two components [x, y], e.g. [0, \"-100 um\"]");
                None
            }
            None => None,
        },
        None => Some(d.initial_position),
    };
    let (drop_speed, end_time, failure, initial_position) = (drop_speed?, end_time?, failure?, initial?);
    if let (Failure::AtTime(tf), true) = (&failure, t.has("failure_time")) {
        if *tf >= end_time {
            t.key_error("failure_time", format!("must be before end_time ({} s)", crate::units::short(end_time)));
            return None;
        }
    }
    // Table 8: the failure mode, and which AMBs fail (default all)
    let failure_mode = match t.get("failure_mode") {
        Some(f) => match f.index() {
            Some(n) => match FailureMode::new(n.min(255) as u8) {
                Some(m) => Some(m),
                None => {
                    f.error("expected a failure mode of Table 8, 1 to 13 (13: everything off), or 0 (only the motor is released)");
                    None
                }
            },
            None => None,
        },
        None => Some(FailureMode::ALL_OFF),
    };
    let failing_ambs = match t.get("failure_ambs") {
        Some(f) => f.array().map(|items| {
            items
                .iter()
                .filter_map(|it| {
                    let name = it.string()?;
                    let i = ambs.iter().position(|a| a == name);
                    if i.is_none() {
                        it.error(format!("unknown AMB; defined: {}", ambs.join(", ")));
                    }
                    i
                })
                .collect::<Vec<usize>>()
        }),
        None => Some(Vec::new()),
    };
    Some(Event {
        drop_speed,
        failure,
        failure_mode: failure_mode?,
        failing_ambs: failing_ambs?,
        end_time,
        initial_position,
    })
}

/// `[drive]`: one of `speed = "1200 rpm"` (held for all time), `ramp = { from, to, start, end }`,
/// `table = { time = [..], speed = [..] }` (piecewise linear, held beyond its ends),
/// `free = true`, or `until_failure = true` (the default: held until the AMBs fail).
fn read_drive(t: &Table<'_>) -> Option<Drive> {
    const KEYS: [&str; 5] = ["speed", "ramp", "table", "free", "until_failure"];
    let given: Vec<&'static str> = KEYS.into_iter().filter(|k| t.has(k)).collect();
    if given.len() > 1 {
        t.key_error(given[1], format!("give one of `{}` (`{}` is given too)", KEYS.join("`, `"), given[0]));
        return None;
    }
    let only_true = |key: &'static str, drive: Drive| {
        let f = t.get(key)?;
        match f.bool()? {
            true => Some(drive),
            false => {
                f.error("expected `true` (or leave the key out; a drive is one of `speed`, `ramp`, `table`, `free = true`, `until_failure = true`)");
                None
            }
        }
    };
    let profile = match given.first().copied() {
        None => return Some(Drive::UntilFailure),
        Some("free") => return only_true("free", Drive::Free),
        Some("until_failure") => return only_true("until_failure", Drive::UntilFailure),
        Some("speed") => SpeedProfile::constant(t.get("speed")?.non_negative(Dim::ANGULAR_SPEED)?),
        Some("ramp") => {
            let f = t.get("ramp")?;
            let r = f.table()?;
            let from = r
                .require("from", "the speed before and at `start`, e.g. \"0 rpm\"")
                .and_then(|f| f.non_negative(Dim::ANGULAR_SPEED));
            let to = r
                .require("to", "the speed at and after `end`, e.g. \"3000 rpm\"")
                .and_then(|f| f.non_negative(Dim::ANGULAR_SPEED));
            let start = r.non_negative_or("start", Dim::TIME, 0.0);
            let end =
                r.require("end", "the time the ramp reaches `to`, e.g. \"2 s\"").and_then(|f| f.positive(Dim::TIME));
            let (from, to, start, end) = (from, to, start, end);
            let ok = match (start, end) {
                (Some(s0), Some(s1)) if s1 <= s0 => {
                    r.key_error("end", format!("must be after `start` ({s0} s)"));
                    false
                }
                _ => true,
            };
            r.finish();
            if !ok {
                return None;
            }
            SpeedProfile { times: vec![start?, end?], speeds: vec![from?, to?] }
        }
        Some(_) => {
            let f = t.get("table")?;
            let r = f.table()?;
            let times = r.require("time", "the times, e.g. [\"0 s\", \"1 s\"]").and_then(|f| f.quantities(Dim::TIME));
            let speeds = r
                .require("speed", "the speeds at those times, e.g. [\"0 rpm\", \"3000 rpm\"]")
                .and_then(|f| f.quantities(Dim::ANGULAR_SPEED));
            let (Some(times), Some(speeds)) = (times, speeds) else {
                r.finish();
                return None;
            };
            let problem = if times.is_empty() || times.len() != speeds.len() {
                Some((
                    "speed",
                    format!("one speed per time ({} times, {} speeds, at least one)", times.len(), speeds.len()),
                ))
            } else if times.windows(2).any(|w| w[1] <= w[0]) || times[0] < 0.0 {
                Some(("time", "times from 0 s up, strictly increasing".to_string()))
            } else if speeds.iter().any(|w| *w < 0.0) {
                Some(("speed", "speeds ≥ 0 (in the model's spin direction)".to_string()))
            } else {
                None
            };
            if let Some((key, why)) = problem {
                r.key_error(key, why);
                r.finish();
                return None;
            }
            r.finish();
            SpeedProfile { times, speeds }
        }
    };
    // the fastest speed of the profile, at the profile's key
    let fastest = profile.speeds.iter().copied().fold(0.0, f64::max);
    if t.report(Event::SPEED.check(given[0], fastest).into_iter().collect()) {
        return None;
    }
    Some(Drive::Profile(profile))
}

/// `[metrics] from = "0.2 s"`: the severity figures start there.
fn read_metrics(t: &Table<'_>) -> Option<MetricsSpan> {
    let from = match t.get("from") {
        Some(f) => Some(f.non_negative(Dim::TIME)?),
        None => None,
    };
    Some(MetricsSpan { from })
}

fn read_solver(t: &Table<'_>) -> Option<Solver> {
    let d = Solver::default();
    let rtol = match t.get("rtol") {
        Some(f) => f.quantity(Dim::NONE).filter(|v| {
            let ok = *v > 0.0 && *v <= 1e-2;
            if !ok {
                f.error("expected a relative tolerance between 0 (exclusive) and 1e-2");
            }
            ok
        }),
        None => Some(d.rtol),
    };
    let fs = t.positive_or("sample_rate", Dim::FREQUENCY, d.sample_rate);
    let fmax = t.positive_or("max_mode_frequency", Dim::FREQUENCY, d.max_mode_frequency);
    let hmax = t.positive_or("max_step", Dim::TIME, d.max_step);
    let method = match t.get("method") {
        Some(f) => f.choice(&[("rosw", Method::RosW), ("dopri5", Method::Dopri5), ("auto", Method::Auto)]),
        None => Some(d.method),
    };
    let hmin = t.positive_or("min_step", Dim::TIME, d.min_step);
    let h0 = t.positive_or("initial_step", Dim::TIME, d.initial_step);
    let (hmax, hmin, h0) = (hmax?, hmin?, h0?);
    // a default first step longer than a given largest one is that one
    let h0 = if t.has("initial_step") { h0 } else { h0.min(hmax) };
    let mut ok = true;
    let checks = [
        ("min_step", hmin >= hmax, format!("expected a step smaller than solver.max_step ({hmax:e} s)")),
        (
            "initial_step",
            h0 > hmax || h0 < hmin,
            format!("expected a step between solver.min_step ({hmin:e} s) and solver.max_step ({hmax:e} s)"),
        ),
    ];
    for (key, bad, expected) in checks {
        // a default first step follows max_step: only a given one can be out of the bounds
        if !bad || (key == "initial_step" && !t.has(key)) {
            continue;
        }
        // the key given is to blame; a default one (not written) blames max_step, which is
        match (t.get(key), t.get("max_step")) {
            (Some(f), _) => f.error(expected),
            (None, Some(f)) => f.error(format!("expected a step larger than solver.{key} ({hmin:e} s, its default)")),
            (None, None) => t.error(expected),
        }
        ok = false;
    }
    ok.then_some(Solver {
        method: method?,
        rtol: rtol?,
        sample_rate: fs?,
        max_mode_frequency: fmax?,
        max_step: hmax,
        min_step: hmin,
        initial_step: h0,
    })
}

/// Overrides `field` with the quantity at `key` when present (errors recorded).
fn set(t: &Table<'_>, key: &'static str, dim: Dim, positive: bool, field: &mut f64) -> bool {
    match t.get(key) {
        Some(f) => match if positive { f.positive(dim) } else { f.quantity(dim) } {
            Some(v) => {
                *field = v;
                true
            }
            None => false,
        },
        None => true,
    }
}

/// Reads `key`, a Hertzian law's constant, into `field` if given: `unit`/m^`power` (a string,
/// [`parse_power_law`](crate::units::parse_power_law)) or a bare number in SI; false after
/// recording a problem.
fn power_law(t: &Table<'_>, key: &'static str, numerator: Dim, unit: &str, power: f64, field: &mut f64) -> bool {
    let Some(f) = t.get(key) else { return true };
    let what = if key == "stiffness" { "the Hertzian stiffness K" } else { "the Hunt–Crossley damping λ" };
    let expected = format!("expected {what} in {unit}/m^{power}, e.g. \"1e10 {unit}/m^{power}\", or a number in SI units");
    let v = if f.is_str() {
        let s = f.string().unwrap_or_default();
        crate::units::parse_power_law(s, numerator, power).map_err(|e| format!("{expected}; {e}"))
    } else {
        // a bare number, in SI (its own message if it is not a number)
        f.quantity(Dim::NONE).ok_or_else(String::new)
    };
    match v {
        Ok(v) if v.is_finite() && v >= 0.0 => {
            *field = v;
            true
        }
        Ok(_) => {
            f.error(format!("{expected} that is not negative"));
            false
        }
        Err(e) => {
            if !e.is_empty() {
                f.error(e);
            }
            false
        }
    }
}

/// A station reference: `station = "name"`, or `node`/`z`; by default the station named like
/// the component.
fn component_node(t: &Table<'_>, locate: &StationLocator<'_>, key: &'static str, name: Option<&str>) -> Option<usize> {
    if t.has(key) || t.has("node") || t.has("z") {
        return locate.read(t, key);
    }
    match name.map(|n| locate.station(n)) {
        Some(Ok(s)) => Some(s.node),
        Some(Err(false)) => None,
        _ => {
            t.missing(key, "the station it sits at (`station = \"bb1\"`), or `node`/`z` (by default the station with the same name)");
            None
        }
    }
}

fn read_amb(t: &Table<'_>, locate: &StationLocator<'_>) -> Option<PlacedAmbModel> {
    let name = t.require("name", "a name such as \"amb1\"").and_then(|f| f.string());
    let actuator = component_node(t, locate, "station", name);
    let sensor = match t.get("sensor") {
        Some(f) => {
            let sname = f.string();
            sname.and_then(|n| match locate.station(n) {
                Ok(s) => Some(s.node),
                Err(false) => None,
                Err(true) => {
                    f.error("unknown station for the sensor");
                    None
                }
            })
        }
        None => actuator, // collocated when not given
    };
    #[derive(Clone, Copy)]
    enum K {
        Linear,
        Controller,
    }
    let kind = match t.get("model") {
        Some(f) => f.choice(&[("linear", K::Linear), ("controller", K::Controller)]),
        None => Some(K::Controller),
    };
    let model = match kind? {
        K::Linear => {
            let k =
                t.require("stiffness", "the AMB stiffness, e.g. \"4e5 N/m\"").and_then(|f| f.quantity(Dim::STIFFNESS));
            let c = t.quantity_or("damping", Dim::DAMPING, 0.0);
            AmbModel::Linear { stiffness: k?, damping: c? }
        }
        K::Controller => {
            let mut p = AmbParams::thesis_rig();
            let mut ok = true;
            ok &= set(t, "gap", Dim::LENGTH, true, &mut p.gap);
            ok &= set(t, "turns", Dim::NONE, true, &mut p.turns);
            ok &= set(t, "pole_area", Dim::AREA, true, &mut p.pole_area);
            ok &= set(t, "pole_half_angle", Dim::ANGLE, false, &mut p.pole_half_angle);
            ok &= set(t, "bias_current", Dim::CURRENT, false, &mut p.bias_current);
            ok &= set(t, "kp", Dim { length: -1, ..Dim::CURRENT }, false, &mut p.kp);
            ok &= set(t, "ki", Dim { length: -1, time: -1, ..Dim::CURRENT }, false, &mut p.ki);
            ok &= set(t, "kd", Dim { length: -1, time: 1, ..Dim::CURRENT }, false, &mut p.kd);
            ok &= set(t, "derivative_time_constant", Dim::TIME, true, &mut p.derivative_time_constant);
            ok &= set(t, "amplifier_bandwidth", Dim::FREQUENCY, true, &mut p.amplifier_bandwidth);
            ok &= set(t, "current_limit", Dim::CURRENT, true, &mut p.current_limit);
            ok &= set(
                t,
                "coil_inductance",
                Dim { length: 2, mass: 1, time: -2, current: -2, ..Dim::NONE },
                true,
                &mut p.coil_inductance,
            );
            ok &= set(
                t,
                "coil_resistance",
                Dim { length: 2, mass: 1, time: -3, current: -2, ..Dim::NONE },
                true,
                &mut p.coil_resistance,
            );
            ok &= set(t, "sensor_range", Dim::LENGTH, true, &mut p.sensor_range);
            ok &= set(
                t,
                "saturation_flux_density",
                Dim { length: 0, mass: 1, time: -2, current: -1, ..Dim::NONE },
                true,
                &mut p.saturation_flux_density,
            );
            if !ok {
                return None;
            }
            // each problem at its key when the file gives it (a gain written in the file is
            // wrong there), at the table when it is the preset's
            const KEYS: [&str; 15] = [
                "gap",
                "turns",
                "pole_area",
                "pole_half_angle",
                "bias_current",
                "kp",
                "ki",
                "kd",
                "derivative_time_constant",
                "amplifier_bandwidth",
                "current_limit",
                "coil_inductance",
                "coil_resistance",
                "sensor_range",
                "saturation_flux_density",
            ];
            for e in p.validate() {
                match KEYS.iter().find(|k| **k == e.path && t.has(k)) {
                    Some(k) => t.key_error(k, e.expected),
                    None => t.error(e.expected),
                }
            }
            AmbModel::Controller(p)
        }
    };
    Some(PlacedAmbModel { name: name?.to_string(), actuator: actuator?, sensor: sensor?, model })
}

fn read_backup_bearing(t: &Table<'_>, locate: &StationLocator<'_>) -> Option<(usize, BackupBearing)> {
    let name = t.require("name", "a name such as \"bb1\"").and_then(|f| f.string());
    let node = component_node(t, locate, "station", name);
    let mut b = BackupBearing::thesis_rig_bb1();
    let c = &mut b.contact;
    let mut ok = true;
    ok &= t.require("clearance", "the radial clearance, e.g. \"290 um\"").is_some();
    ok &= set(t, "clearance", Dim::LENGTH, true, &mut c.clearance);
    // the Hertzian law's exponent first: it sets the stiffness's unit, N/mⁿ
    let exponent = match t.get("exponent") {
        Some(f) => match f.positive(Dim::NONE) {
            Some(n) => Some(n),
            None => {
                ok = false;
                None
            }
        },
        None => None,
    };
    match exponent {
        None => {
            ok &= set(t, "stiffness", Dim::STIFFNESS, true, &mut c.stiffness);
            ok &= set(t, "damping", Dim::DAMPING, false, &mut c.damping);
        }
        Some(n) => {
            ok &= power_law(t, "stiffness", Dim::FORCE, "N", n, &mut c.stiffness);
            if t.has("damping") {
                t.key_error("damping", "not used by the Hertzian law (`exponent`): its damping is `hunt_crossley`");
                ok = false;
            }
        }
    }
    ok &= set(t, "friction", Dim::NONE, false, &mut c.friction);
    ok &= set(t, "slip_regularisation", Dim { length: 1, time: -1, ..Dim::NONE }, true, &mut c.slip_regularisation);
    ok &= set(t, "journal_radius", Dim::LENGTH, true, &mut c.journal_radius);
    ok &= set(t, "race_radius", Dim::LENGTH, true, &mut c.race_radius);
    ok &= set(t, "race_inertia", Dim::INERTIA, true, &mut b.race_inertia);
    c.whirl_slip = t.bool_or("whirl_slip", true).unwrap_or(true);
    if let Some(n) = exponent {
        let mut lambda = 0.0;
        let read = power_law(t, "hunt_crossley", Dim { time: -1, ..Dim::FORCE }, "N*s", n + 1.0, &mut lambda);
        match (Some(n), read.then_some(lambda)) {
            (Some(exponent), Some(lambda)) if lambda >= 0.0 => {
                c.normal_law = NormalLaw::HuntCrossley { exponent, lambda }
            }
            (Some(_), Some(_)) => {
                t.key_error("hunt_crossley", "expected a damping factor that is not negative");
                ok = false;
            }
            _ => ok = false,
        }
    } else if t.has("hunt_crossley") && !t.has("exponent") {
        t.key_error("hunt_crossley", "`hunt_crossley` needs the Hertzian `exponent`");
        ok = false;
    }
    if let Some(f) = t.get("offset") {
        match f.quantities(Dim::LENGTH) {
            Some(v) if v.len() == 2 => {
                b.offset = [v[0], v[1]];
                // an offset of the clearance or more starts the rotor inside the race
                let (r, c) = (v[0].hypot(v[1]), b.contact.clearance);
                if r >= c && c > 0.0 {
                    f.error(format!(
                        "expected an offset smaller than the clearance ({} µm; this one is {} µm off the rotor's \
                         centre): the rotor would start inside the race",
                        crate::units::short(c * 1e6),
                        crate::units::short(r * 1e6)
                    ));
                    ok = false;
                }
            }
            Some(_) => {
                f.error("expected two components [x, y]");
                ok = false;
            }
            None => ok = false,
        }
    }
    if let Some(f) = t.get("race_drag") {
        match read_race_drag(&f) {
            Some(d) => b.race_drag = d,
            None => ok = false,
        }
    }
    ok &= set(t, "rated_speed", Dim::ANGULAR_SPEED, true, &mut b.rated_speed);
    ok &= set(t, "max_force", Dim::FORCE, true, &mut b.max_force);
    ok &= set(t, "rdq_scale", Dim::NONE, true, &mut b.rdq_scale);
    ok &= t.get("thermal").is_none_or(|f| crate::thermal::read_thermal(&f, b.contact.journal_radius, &mut b.thermal));
    if let Some(h) = t.get("housing").and_then(|f| f.table()) {
        b.housing.rigid = false;
        ok &= set(&h, "mass", Dim::MASS, true, &mut b.housing.mass);
        let mut k = b.housing.stiffness[0];
        let mut c = b.housing.damping[0];
        ok &= set(&h, "stiffness", Dim::STIFFNESS, true, &mut k);
        ok &= set(&h, "damping", Dim::DAMPING, false, &mut c);
        b.housing.stiffness = [k, k];
        b.housing.damping = [c, c];
        h.finish();
    }
    if !ok {
        return None;
    }
    if t.report(b.validate()) {
        return None;
    }
    b.name = name?.to_string();
    Some((node?, b))
}

const RACE_DRAG_FORMS: &str = "\"thesis\" (Palmgren 3.18 with the rig data), \"thesis-4.8\" (the rig polynomial in full), \"none\", \"locked\", or a table: { palmgren = { z, preload, static_load_rating, mean_diameter } }, { polynomial = { coefficients, speed_unit, share } } or { linear = { a, b } }";

/// `race_drag`: a word, or a one-key table naming the law (docs/model-file.md).
fn read_race_drag(f: &Field<'_>) -> Option<RaceDrag> {
    if f.is_str() {
        let words = [("thesis", 0), ("thesis-4.8", 1), ("none", 2), ("locked", 3)];
        return match f.choice(&words)? {
            0 => Some(RaceDrag::thesis_rig()),
            1 => Some(RaceDrag::thesis_polynomial()),
            2 => Some(RaceDrag::None),
            _ => Some(RaceDrag::Locked),
        };
    }
    if !f.is_table() {
        f.error(format!("expected one of {RACE_DRAG_FORMS}"));
        return None;
    }
    let t = f.table()?;
    let forms = [t.get("palmgren"), t.get("polynomial"), t.get("linear")];
    let given = forms.iter().filter(|g| g.is_some()).count();
    if given != 1 {
        t.error(format!("expected exactly one law; one of {RACE_DRAG_FORMS}"));
        t.finish();
        return None;
    }
    let d = match forms {
        [Some(p), _, _] => read_palmgren(p.table()?),
        [_, Some(p), _] => read_drag_polynomial(p.table()?),
        [_, _, Some(l)] => {
            let l = l.table()?;
            let a =
                l.require("a", "the breakaway torque a, e.g. \"1e-3 N*m\"").and_then(|f| f.non_negative(Dim::TORQUE));
            let b = l.non_negative_or("b", Dim::ROTARY_DAMPING, 0.0);
            l.finish();
            Some(RaceDrag::Linear { a: a?, b: b? })
        }
        _ => None,
    };
    t.finish();
    d
}

/// `palmgren = { z, preload, static_load_rating, mean_diameter }` (3.18); z defaults to the
/// thesis' 0.001.
fn read_palmgren(t: Table<'_>) -> Option<RaceDrag> {
    let z = t.positive_or("z", Dim::NONE, 0.001);
    let preload = t.require("preload", "the axial preload, e.g. \"100 N\"").and_then(|f| f.non_negative(Dim::FORCE));
    let c0 = t
        .require("static_load_rating", "the static load rating C0, e.g. \"10.2 kN\"")
        .and_then(|f| f.positive(Dim::FORCE));
    let dm = t
        .require("mean_diameter", "the mean bearing diameter (bore + outer)/2, e.g. \"38.5 mm\"")
        .and_then(|f| f.positive(Dim::LENGTH));
    t.finish();
    Some(RaceDrag::Palmgren { z: z?, preload: preload?, static_load_rating: c0?, mean_diameter: dm? })
}

/// `polynomial = { coefficients = [p1, …], speed_unit = "rad/s" | "rpm", share = 1 }`: torque in
/// N·m, highest power first (as printed in the thesis, and as numpy.polyfit and MATLAB polyfit
/// write them), at most 10 coefficients; braking torques are negative.
fn read_drag_polynomial(t: Table<'_>) -> Option<RaceDrag> {
    let c = t
        .require("coefficients", "the coefficients in N·m, highest power first, e.g. [1.3e-4, -6.62e-3]")
        .and_then(|f| {
            let c = f.quantities(Dim::NONE)?;
            if c.is_empty() || c.len() > 10 {
                f.error(format!("expected 1 to 10 coefficients (degree at most 9), found {}", c.len()));
                return None;
            }
            Some(c)
        });
    let per_rpm = match t.get("speed_unit") {
        Some(f) => f.choice(&[("rad/s", false), ("rpm", true)]),
        None => Some(false),
    };
    let share = t.get("share").map_or(Some(1.0), |f| {
        let v = f.quantity(Dim::NONE)?;
        if v > 0.0 && v <= 1.0 {
            Some(v)
        } else {
            f.error("expected the fraction of the torque this race carries, more than 0 and at most 1");
            None
        }
    });
    t.finish();
    let (c, per_rpm, share) = (c?, per_rpm?, share?);
    // p[10 − n …] = c; a curve in rpm: p_k·n^k = p_k·(30/π)^k·ω^k
    let mut p = [0.0; 10];
    let n = c.len();
    for (i, &ci) in c.iter().enumerate() {
        let power = (n - 1 - i) as i32;
        let scale = if per_rpm { (1.0 / crate::units::RPM).powi(power) } else { 1.0 };
        p[10 - n + i] = ci * scale;
    }
    Some(RaceDrag::Polynomial { p, share })
}

fn read_drag(t: &Table<'_>) -> Option<RotorDrag> {
    let mut d = RotorDrag::default();
    let mut ok = set(t, "braking_torque", Dim::TORQUE, false, &mut d.braking_torque);
    if let Some(f) = t.get("windage") {
        if f.is_table() {
            match read_windage_quadratic(&f) {
                Some(w) => d.windage = w,
                None => ok = false,
            }
        } else {
            match f.choice(&[("thesis", 0), ("thesis-printed", 1), ("none", 2)]) {
                Some(0) => d.windage = Windage::thesis_fit(),
                Some(1) => d.windage = Windage::thesis_printed(),
                Some(_) => d.windage = Windage::None,
                None => ok = false,
            }
        }
    }
    ok.then_some(d)
}

/// `windage = { quadratic = { a, b, c, transition_speed } }`: the deceleration
/// (a + b·|ω| + c·ω²)·S(ω/ω_t), a in rad/s², b in 1/s, c in 1/rad (numbers in SI units, each
/// ≥ 0 and default 0), ω_t a speed (default 0.1 rad/s), as `bbsim identify windage` writes it.
fn read_windage_quadratic(f: &Field<'_>) -> Option<Windage> {
    let t = f.table()?;
    let Some(q) = t.require("quadratic", "the law `quadratic = { a, b, c, transition_speed }`") else {
        t.finish();
        return None;
    };
    t.finish();
    let q = q.table()?;
    let a = q.non_negative_or("a", Dim::NONE, 0.0);
    let b = q.non_negative_or("b", Dim::NONE, 0.0);
    let c = q.non_negative_or("c", Dim::NONE, 0.0);
    let ts = q.positive_or("transition_speed", Dim::ANGULAR_SPEED, 0.1);
    q.finish();
    Some(Windage::Quadratic { a: a?, b: b?, c: c?, transition_speed: ts? })
}
