//! Export of a bbsim rotor to ROSS (`Rotor.load("rotor.toml")` of ross-rotordynamics 3.1): the
//! way back of [`super::ross::import_ross`], for the parts both codes model the same way — the
//! shaft (its layers as elements sharing an `n`, its couplings as `CouplingElement`s with no
//! axial or torsional terms), disks, point masses on shaft nodes, linear
//! bearings to ground (constant, or tabulated against speed with ROSS's linear extrapolation)
//! and Rayleigh damping. What has no faithful ROSS counterpart is refused by name, never
//! dropped. Format: `tools/ross/ROSS_NOTES.md` §1.

use std::fmt::Write;

use super::ross::{num, quote};
use crate::model::rotor::{
    Attachment, Extrapolation, Interpolation, Rotor, RotorKind, ShaftDamping, ShaftElement, ShearCoefficient,
};

/// What cannot be exported, with the part it concerns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{part}: {message}")]
pub struct RossExportError {
    /// The model part, e.g. `supports[1] (mount)`.
    pub part: String,
    pub message: String,
}

fn refuse(part: impl Into<String>, message: impl Into<String>) -> RossExportError {
    RossExportError { part: part.into(), message: message.into() }
}

fn list(v: &[f64]) -> String {
    format!("[{}]", v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", "))
}

/// The ROSS file (TOML text) of `rotor`, named `name` in its comment.
pub fn export_ross(rotor: &Rotor, name: &str) -> Result<String, RossExportError> {
    if rotor.kind == RotorKind::Rigid {
        return Err(refuse(
            "rotor.kind",
            "a rigid rotor has no ROSS counterpart (ROSS's shaft is flexible); export it with kind = \"flexible\"",
        ));
    }
    if let Some(p) = rotor.pedestals.first() {
        return Err(refuse(
            format!("pedestals[0] ({})", p.name),
            "off-shaft masses are not exported (ROSS places them on extra nodes of its own numbering)",
        ));
    }
    let any_element_damping = rotor.elements.iter().any(|e| e.damping_alpha != 0.0 || e.damping_beta != 0.0)
        || rotor.couplings.iter().any(|c| c.damping.iter().chain(&c.rotational_damping).any(|v| *v != 0.0));
    let (alpha, beta) = match &rotor.damping {
        ShaftDamping::None => (0.0, 0.0),
        ShaftDamping::Rayleigh { .. } if any_element_damping => {
            return Err(refuse(
                "shaft_damping",
                "ROSS uses the rotor-level alpha/beta alone when elements (or couplings) have damping of their own; give one of the two",
            ));
        }
        ShaftDamping::Rayleigh { alpha, beta } => (*alpha, *beta),
        ShaftDamping::Supported { .. } => {
            return Err(refuse(
                "shaft_damping",
                "modal-supported damping is not exported (ROSS counts its axial and torsional modes in the same list)",
            ))
        }
        ShaftDamping::Modal { .. } => {
            return Err(refuse(
                "shaft_damping",
                "modal damping ratios are not exported (ROSS's modal_damping_ratio is another model)",
            ))
        }
    };
    let mut out = String::new();
    let _ = writeln!(out, "# ROSS rotor exported by bbsim {} from {name}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(out, "# Load with ross.Rotor.load(\"<this file>\"). SI units.\n");
    let _ = writeln!(
        out,
        "ross_version = \"3.1.0\"\n\n[parameters]\ndefault_damping_ratio = 0.0\nalpha = {}\nbeta = {}",
        num(alpha),
        num(beta)
    );
    rotor.check_chain().map_err(|e| refuse("shaft", e))?;
    let nodes = rotor.element_nodes();
    let layers = rotor.layers.iter().filter_map(|l| Some((*nodes.get(l.element)?, &l.shaft)));
    let mut shafts: Vec<(usize, &ShaftElement)> = nodes.iter().copied().zip(&rotor.elements).chain(layers).collect();
    shafts.sort_by_key(|(n, _)| *n); // stable: each chain element before its layers
    for (k, (n, e)) in shafts.iter().enumerate() {
        let method = match e.shear_coefficient {
            ShearCoefficient::Cowper => "cowper",
            ShearCoefficient::HutchinsonRoss => "hutchinson",
            _ => return Err(refuse(
                format!("shaft element {k}"),
                "shear coefficient: ROSS knows \"cowper\" and its own Hutchinson variant (\"hutchinson-ross\") only",
            )),
        };
        let tag = format!("ShaftElement {k}");
        let _ = writeln!(out, "\n[{}]", quote(&format!("ShaftElement_{tag}")));
        let _ = writeln!(
            out,
            "L = {}\nidl = {}\nodl = {}\nidr = {}\nodr = {}\nn = {n}\naxial_force = {}\ntorque = {}",
            num(e.length),
            num(e.inner_diameter_left),
            num(e.outer_diameter_left),
            num(e.inner_diameter_right),
            num(e.outer_diameter_right),
            num(e.axial_force),
            num(e.torque)
        );
        let _ = writeln!(
            out,
            "shear_effects = {}\nrotary_inertia = {}\ngyroscopic = {}\nshear_method_calc = \"{method}\"\ntag = {}\nalpha = {}\nbeta = {}",
            e.shear,
            e.rotary_inertia,
            e.gyroscopic,
            quote(&tag),
            num(e.damping_alpha),
            num(e.damping_beta)
        );
        let m = &e.material;
        let _ = writeln!(
            out,
            "\n[{}.material]\nname = {}\nrho = {}\nE = {}\nG_s = {}\ncolor = \"#525252\"",
            quote(&format!("ShaftElement_{tag}")),
            quote(&m.name),
            num(m.density),
            num(m.youngs_modulus),
            num(m.shear_modulus)
        );
    }
    for (k, c) in rotor.couplings.iter().enumerate() {
        let tag = c.name.clone().unwrap_or_else(|| format!("Coupling {k}"));
        for (id, ip) in
            [(c.diametral_inertia_left, c.polar_inertia_left), (c.diametral_inertia_right, c.polar_inertia_right)]
        {
            if id == 0.0 && ip != 0.0 {
                return Err(refuse(
                    format!("couplings[{k}] ({tag})"),
                    "a hub with no diametral inertia but a polar one: ROSS reads Id = 0 as Id = Ip/2",
                ));
            }
        }
        let _ = writeln!(out, "\n[{}]", quote(&format!("CouplingElement_{tag}")));
        let _ = writeln!(
            out,
            "m_l = {}\nm_r = {}\nIp_l = {}\nIp_r = {}\nId_l = {}\nId_r = {}",
            num(c.mass_left),
            num(c.mass_right),
            num(c.polar_inertia_left),
            num(c.polar_inertia_right),
            num(c.diametral_inertia_left),
            num(c.diametral_inertia_right)
        );
        let (k, kr, ct, cr) = (c.stiffness, c.rotational_stiffness, c.damping, c.rotational_damping);
        let springs = [("kt", k), ("kr", kr), ("ct", ct), ("cr", cr)];
        for (key, v) in springs
            .iter()
            .flat_map(|(p, v)| [(format!("{p}_x"), v[0]), (format!("{p}_y"), v[1]), (format!("{p}_z"), 0.0)])
        {
            let _ = writeln!(out, "{key} = {}", num(v));
        }
        let _ = writeln!(
            out,
            "o_d = 0.2\nL = {}\nn = {}\ntag = {}\nscale_factor = 1\ncolor = \"#647e91\"",
            num(c.length),
            c.node,
            quote(&tag)
        );
    }
    for (k, d) in rotor.disks.iter().enumerate() {
        let tag = d.name.clone().unwrap_or_else(|| format!("Disk {k}"));
        let _ = writeln!(
            out,
            "\n[{}]\nn = {}\nm = {}\nId = {}\nIp = {}\ntag = {}\nscale_factor = 1.0\ncolor = \"Firebrick\"",
            quote(&format!("DiskElement_{tag}")),
            d.node,
            num(d.mass),
            num(d.diametral_inertia),
            num(d.polar_inertia),
            quote(&tag)
        );
    }
    for (k, p) in rotor.point_masses.iter().enumerate() {
        let tag = format!("Point Mass {k}");
        let _ = writeln!(
            out,
            "\n[{}]\nn = {}\nmx = {}\nmy = {}\nmz = 0.0\ntag = {}\nscale_factor = 1.0\ncolor = \"DarkSalmon\"",
            quote(&format!("PointMass_{tag}")),
            p.node,
            num(p.mass_x),
            num(p.mass_y),
            quote(&tag)
        );
    }
    for (k, s) in rotor.supports.iter().enumerate() {
        let part = format!("supports[{k}] ({})", s.name);
        let (Attachment::Node(n), None) = (s.at, s.to) else {
            return Err(refuse(part, "only supports from a shaft node to ground are exported"));
        };
        let _ = writeln!(
            out,
            "\n[{}]\nn = {n}\ntag = {}\nscale_factor = 1\ncolor = \"#355d7a\"",
            quote(&format!("BearingElement_{}", s.name)),
            quote(&s.name)
        );
        let grid = !s.frequencies.is_empty();
        if s.is_speed_dependent() {
            if s.extrapolation == Extrapolation::Hold {
                return Err(refuse(part, "extrapolation = \"hold\" has no ROSS counterpart (ROSS continues the end slopes): set extrapolation = \"linear\" to export"));
            }
            let interp = match s.interpolation {
                Interpolation::Linear => "linear",
                Interpolation::Pchip => "pchip",
            };
            let _ = writeln!(out, "speed = {}\ninterpolation = \"{interp}\"", list(&s.speeds));
            if grid {
                let _ = writeln!(out, "frequency = {}", list(&s.frequencies));
            }
        }
        // a table against speed is a list; a speed × frequency grid a list of rows
        let table = |rows: &[Vec<f64>]| {
            if grid {
                format!("[{}]", rows.iter().map(|r| list(r)).collect::<Vec<_>>().join(", "))
            } else {
                list(&rows.iter().map(|r| r[0]).collect::<Vec<_>>())
            }
        };
        let t = s.tables();
        let keys = [["kxx", "kxy", "kyx", "kyy"], ["cxx", "cxy", "cyx", "cyy"], ["mxx", "mxy", "myx", "myy"]];
        for (names, tab) in keys.iter().zip([&t.k, &t.c, &t.m]) {
            for (key, rows) in names.iter().zip(tab) {
                let _ = writeln!(out, "{key} = {}", table(rows));
            }
        }
        let zeros = table(&t.k[0].iter().map(|r| vec![0.0; r.len()]).collect::<Vec<_>>());
        for key in ["kzz", "czz", "mzz"] {
            let _ = writeln!(out, "{key} = {zeros}");
        }
    }
    Ok(out)
}
