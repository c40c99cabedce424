//! A speed as the command line writes it: a quantity with units, or a bare number in rpm.

use anyhow::{bail, Result};
use bbsim_core::units::{parse_quantity, Dim, RPM};

/// A speed argument: a quantity with units, or a bare number in rpm. Returns rad/s (≥ 0).
pub fn parse_speed_arg(text: &str) -> Result<f64> {
    let t = text.trim();
    let v = match t.parse::<f64>() {
        Ok(rpm) => rpm * RPM,
        Err(_) => parse_quantity(t, Dim::ANGULAR_SPEED).map_err(|e| {
            anyhow::anyhow!("speed \"{text}\": {e}; write e.g. \"4775 rpm\", \"500 rad/s\" or a bare number in rpm")
        })?,
    };
    if !v.is_finite() || v < 0.0 {
        bail!("speed \"{text}\": expected a speed that is not negative");
    }
    Ok(v)
}
