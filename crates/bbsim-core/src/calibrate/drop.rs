//! A drop's summary figures by name, as a sweep's results columns name them (`bb1_vval`,
//! `final_speed_rpm`); numbers only.

use crate::metrics::Regime;
use crate::simulation::RunSummary;

/// The per-bearing figures (each `NAME_figure`).
pub const BEARING_FIGURES: [&str; 14] = [
    "first_contact_s",
    "max_penetration_m",
    "peak_contact_force_n",
    "contact_fraction",
    "final_race_speed_rpm",
    "impulse_n_s",
    "impulse_per_second_n",
    "rdq",
    "vval",
    "vvala",
    "forward_whirl_fraction",
    "backward_whirl_fraction",
    "whip_fraction",
    "max_whirl_frequency_hz",
];

/// The run's figures.
pub const RUN_FIGURES: [&str; 3] = ["simulated_s", "final_speed_rpm", "failure_s"];

/// Whether `name` is a figure of a model with these bearing names.
pub fn is_figure(name: &str, bearings: &[String]) -> bool {
    RUN_FIGURES.contains(&name)
        || bearings.iter().any(|b| {
            name.strip_prefix(b.as_str())
                .and_then(|r| r.strip_prefix('_'))
                .is_some_and(|f| BEARING_FIGURES.contains(&f))
        })
}

/// The figure `name` of a run (`None`: not a figure, or none in this run, e.g. no contact).
pub fn figure(s: &RunSummary, name: &str) -> Option<f64> {
    let v = match name {
        "simulated_s" => Some(s.simulated_s),
        "final_speed_rpm" => Some(s.final_speed_rpm),
        "failure_s" => s.failure_s,
        _ => s.bearings.iter().find_map(|b| {
            let f = name.strip_prefix(b.name.as_str())?.strip_prefix('_')?;
            let sv = b.severity.as_ref();
            match f {
                "first_contact_s" => b.first_contact_s,
                "max_penetration_m" => Some(b.max_penetration_m),
                "peak_contact_force_n" => Some(b.peak_contact_force_n),
                "contact_fraction" => Some(b.contact_fraction),
                "final_race_speed_rpm" => Some(b.final_race_speed_rpm),
                "impulse_n_s" => sv?.impulse_n_s,
                "impulse_per_second_n" => sv?.impulse_per_second_n,
                "rdq" => sv?.rdq.map(|r| r.rdq),
                "vval" => sv.map(|s| s.vval.vval),
                "vvala" => sv.map(|s| s.vvala.vval),
                "forward_whirl_fraction" => sv.map(|s| s.whirl.fraction(Regime::ForwardWhirl)),
                "backward_whirl_fraction" => sv.map(|s| s.whirl.fraction(Regime::BackwardWhirl)),
                "whip_fraction" => sv.map(|s| s.whirl.fraction(Regime::Whip)),
                "max_whirl_frequency_hz" => sv.map(|s| s.whirl.max_whirl_frequency_hz),
                _ => None,
            }
        }),
    };
    v.filter(|v| v.is_finite())
}
