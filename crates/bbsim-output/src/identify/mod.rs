//! The machine's own parameters from its own measurements (thesis chapter 4; `bbsim identify`).
//! Each identification reads its records (CSV or Parquet, units in the column names,
//! [`crate::record`]), calls its fit in `bbsim_core::identify` and gives an [`Identified`]:
//! the rows of its table, its JSON fields, the model-file keys it sets and its fit plots.
//! [`write_identified`] writes the fit plots, `identified.toml` (the keys, each with a comment on
//! where it came from) and, with `apply`, a copy of a model with those keys set.
//!
//! | module | what it is |
//! | --- | --- |
//! | [`identified`] | `Identified` (with `Row`, `ModelKey`): its `--json` document and identified.toml |
//! | [`outputs`] | `IdentifyOutputs` and `write_identified`: the files of an identification |
//! | [`fit_plots`] | the fit and residual plots of y(x) |
//! | [`clearance`] | clearance and centre offset: a circle fit (§4.2) |
//! | [`speed_record`] | the speed readings of a spin-down record and its window (§4.3, §4.5, §4.6) |
//! | [`windage_source`] | the windage a `--windage` value names |
//! | [`friction`] | μ from a slow drop into locked races (§4.3) |
//! | [`windage`] | windage from a levitated coast-down (§4.5) |
//! | [`bearing_friction`] | the bearings' drag torque from a sleeved coast-down (§4.6) |
//! | [`unbalance`] | unbalance per plane from levitated runs (§4.4) |
//! | [`runout`] | a probe's run-out trace from a slow roll and a keyphasor (§4.7) |

use std::path::Path;

use anyhow::{bail, Context, Result};
use bbsim_core::units::{parse_quantity, Dim};

use crate::record::Record;

pub mod bearing_friction;
pub mod clearance;
pub mod fit_plots;
pub mod friction;
pub mod identified;
pub mod outputs;
pub mod runout;
pub mod speed_record;
pub mod unbalance;
pub mod windage;
pub mod windage_source;

pub use bearing_friction::{identify_bearing_friction, BearingFrictionInput};
pub use clearance::{identify_clearance, ClearanceInput};
pub use friction::{identify_friction, FrictionInput};
pub use identified::{Identified, ModelKey, Row};
pub use outputs::{write_identified, IdentifyOutputs};
pub use runout::{identify_runout, Probe, RunoutInput};
pub use speed_record::SpeedInput;
pub use unbalance::{identify_unbalance, UnbalanceInput};
pub use windage::{identify_windage, WindageInput};

/// What a fit's residuals say (bbsim_core::identify::ResidualCheck), unit-free, for the JSON
/// document: `null` when there were too few residuals to judge.
pub fn residual_check_json(c: &bbsim_core::identify::ResidualCheck) -> serde_json::Value {
    if c.points == 0 {
        return serde_json::Value::Null;
    }
    serde_json::json!({
        "points": c.points,
        "rms_over_robust_scale": c.rms / c.robust_scale.max(f64::MIN_POSITIVE),
        "outliers": c.outliers(),
        "lag1_correlation": c.lag1,
        "durbin_watson": c.durbin_watson,
        "runs_test_z": c.runs_z,
        "correlated": c.correlated(),
        "ar1_rho": c.rho,
        "sigma_widening": c.widening,
    })
}

/// The column `name` of `rec` in SI units of `dim`: the unit its name states (`x_um`,
/// `t [ms]`), or SI when it states none.
pub fn column_si(rec: &Record, name: &str, dim: Dim) -> Result<Vec<f64>> {
    rec.finite_column(name, crate::record::column_factor(name, dim, None)?)
}

/// A quantity argument (`"290 um"`, `"0.0225 kg*m^2"`) in SI units of `dim`; `what` names
/// the option in errors.
pub fn quantity_arg(what: &str, s: &str, dim: Dim) -> Result<f64> {
    let v = parse_quantity(s, dim).map_err(|e| anyhow::anyhow!("{what} = {s:?}: {e}"))?;
    if !v.is_finite() {
        bail!("{what} = {s:?}: expected a finite value");
    }
    Ok(v)
}

/// [`quantity_arg`], positive.
pub fn positive(what: &str, s: &str, dim: Dim) -> Result<f64> {
    let v = quantity_arg(what, s, dim)?;
    if v <= 0.0 {
        bail!("{what} = {s:?}: expected a positive value");
    }
    Ok(v)
}

/// The text of a model file named by an option (`--apply`, `--model`).
fn model_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))
}
