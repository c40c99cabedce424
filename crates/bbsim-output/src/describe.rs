//! One-line descriptions of model parts, shared by `bbsim check` and report.html.

use bbsim_core::model::drag::{RaceDrag, THESIS_RACE_DRAG_P};
use bbsim_core::model::load::ExternalLoad;
use bbsim_core::model::runout::Runout;
use bbsim_core::model::Model;

/// `bb1 (node 1)`, or `node 4` where no station names the node.
pub fn place(model: &Model, node: usize) -> String {
    match model.stations.iter().find(|s| s.node == node) {
        Some(s) => format!("{} (node {node})", s.name),
        None => format!("node {node}"),
    }
}

/// `(0, -800) N static` or `(0, 100) N harmonic 20.000 Hz, phase x 0.0°, y 0.0°`.
pub fn load(l: &ExternalLoad) -> String {
    let kind = match l.frequency {
        None => "static".to_string(),
        Some(w) => format!(
            "harmonic {:.3} Hz, phase x {:.1}°, y {:.1}°",
            w / std::f64::consts::TAU,
            l.phase[0].to_degrees(),
            l.phase[1].to_degrees()
        ),
    };
    format!("({}, {}) N  {kind}", l.force[0], l.force[1])
}

/// `sensor1 (node 3), bb1 (node 1) on the sensors and contacts: harmonics 1× 10.0 µm at 0°`.
pub fn runout(model: &Model, r: &Runout) -> String {
    let on = match (r.probe, r.targets.sensor, r.targets.contact) {
        (Some(0), ..) => "x probes (a measured trace against the rotor angle)",
        (Some(_), ..) => "y probes (a measured trace against the rotor angle)",
        (None, true, true) => "sensors and contacts",
        (None, true, false) => "sensors",
        _ => "contacts",
    };
    let places: Vec<String> = r.nodes.iter().map(|n| place(model, *n)).collect();
    format!("{} on the {on}: {}", places.join(", "), r.profile.describe())
}

/// `Palmgren (3.18): Z 0.001, preload 100 N, C0 10.2 kN, Dm 38.5 mm`.
pub fn race_drag(d: &RaceDrag) -> String {
    match *d {
        RaceDrag::None => "none (free race)".into(),
        RaceDrag::Locked => "locked (plain bush bearing: the race does not turn)".into(),
        RaceDrag::Palmgren { z, preload, static_load_rating, mean_diameter } => format!(
            "Palmgren (3.18): Z {z}, preload {preload} N, C0 {:.4} kN, Dm {:.2} mm",
            static_load_rating / 1e3,
            mean_diameter * 1e3
        ),
        RaceDrag::Polynomial { p, share } => {
            let what = if p == THESIS_RACE_DRAG_P {
                "the thesis rig polynomial (4.8)".to_string()
            } else {
                let deg = p.iter().position(|c| *c != 0.0).map_or(0, |i| 9 - i);
                format!("a polynomial of degree {deg}")
            };
            if share == 1.0 {
                format!("{what}, in full")
            } else {
                format!("{what}, share {share}")
            }
        }
        RaceDrag::Linear { a, b } => format!("a + b·|ω|: a {a:.3e} N·m, b {b:.3e} N·m·s/rad"),
    }
}
