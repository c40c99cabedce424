//! clap parsers for bbsim-output's option enums (bbsim-output does not depend on clap, so the
//! Python package builds it as the CLI does): each value is the variant's name in lower case,
//! with its doc line as help.

use bbsim_output::analyze::Spin;
use bbsim_output::identify::Probe;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

/// `--spin cw|ccw`: [`Spin`].
pub fn spin() -> impl TypedValueParser<Value = Spin> {
    PossibleValuesParser::new([
        PossibleValue::new("cw").help("Clockwise (the thesis rig)"),
        PossibleValue::new("ccw").help("Counter-clockwise (positive about +z)"),
    ])
    .map(|s| if s == "cw" { Spin::Cw } else { Spin::Ccw })
}

/// `--probe x|y`: [`Probe`].
pub fn probe() -> impl TypedValueParser<Value = Probe> {
    PossibleValuesParser::new(["x", "y"]).map(|s| if s == "x" { Probe::X } else { Probe::Y })
}
