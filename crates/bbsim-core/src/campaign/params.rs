//! The `[campaign]` table of a model file (docs/model-file.md#campaign):
//!
//! ```toml
//! [campaign]
//! drops = 10                    # 1 … 10 000
//! interval = "10 min"           # from the end of one drop's record to the start of the next
//! ambient = "25 °C"             # optional: every network's ambient (and start), for the whole campaign
//! temperature_limit = "150 °C"  # the first drop whose journal or race passes it is reported
//! ```

use crate::io::toml_reader::Table;
use crate::plausible::{Issue, Plausible};
use crate::thermal::ThermalParams;
use crate::units::{Dim, ZERO_CELSIUS};

/// A campaign of repeated drops ([`crate::campaign`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignParams {
    /// Number of drops, 1 … [`CampaignParams::MAX_DROPS`]. Default 10.
    pub drops: usize,
    /// Time from the end of one drop's record to the start of the next, s: the rotor is
    /// re-levitated and spun up on its AMBs, and the bearings cool. Default 600 s (10 min).
    pub interval: f64,
    /// The ambient of every bearing's network for the whole campaign, K (and every node's
    /// temperature at the first drop); `None`: each network's own. Default none.
    pub ambient: Option<f64>,
    /// The temperature whose passing the campaign reports: the first drop at which a journal
    /// layer or an inner race is hotter, K. Default 423.15 K (150 °C) \[assumed]: the tempering
    /// of 100Cr6 bearing steel (150–180 °C after hardening; standard rings are stabilised for
    /// 120–150 °C), above which the hardness and the dimensions of the surfaces start to go.
    pub temperature_limit: f64,
}

impl Default for CampaignParams {
    fn default() -> Self {
        CampaignParams { drops: 10, interval: 600.0, ambient: None, temperature_limit: 150.0 + ZERO_CELSIUS }
    }
}

impl CampaignParams {
    /// The most drops a campaign takes: each drop is a whole run (0.1–1 s of wall time on the
    /// rig), and the journal keeps a line per drop.
    pub const MAX_DROPS: usize = 10_000;
    /// Interval: 0 … 1e7 s (116 days); typically 1 s … 1 day.
    pub const INTERVAL: Plausible =
        Plausible { what: "an interval between drops", unit: ("s", 1.0), min: 0.0, max: 1e7, typical: (1.0, 86_400.0) };

    /// The problems of the settings, by key.
    pub fn validate(&self) -> Vec<Issue> {
        let mut out = Vec::new();
        if self.drops == 0 || self.drops > Self::MAX_DROPS {
            out.push(Issue::error("drops", format!("expected 1 to {} drops", Self::MAX_DROPS)));
        }
        out.extend(Self::INTERVAL.check("interval", self.interval));
        out.extend(ThermalParams::TEMPERATURE.check("temperature_limit", self.temperature_limit));
        if let Some(a) = self.ambient {
            out.extend(ThermalParams::TEMPERATURE.check("ambient", a));
        }
        out
    }
}

/// Reads the `[campaign]` table `t`; `None` after recording its problems at their keys.
pub fn read_campaign(t: &Table<'_>) -> Option<CampaignParams> {
    let mut c = CampaignParams::default();
    let mut ok = true;
    if let Some(f) = t.get("drops") {
        match f.index() {
            Some(n) => c.drops = n,
            None => ok = false,
        }
    }
    for (key, dim, field) in [
        ("interval", Dim::TIME, &mut c.interval),
        ("temperature_limit", Dim::TEMPERATURE, &mut c.temperature_limit),
    ] {
        if let Some(f) = t.get(key) {
            match f.quantity(dim) {
                Some(v) => *field = v,
                None => ok = false,
            }
        }
    }
    if let Some(f) = t.get("ambient") {
        match f.quantity(Dim::TEMPERATURE) {
            Some(v) => c.ambient = Some(v),
            None => ok = false,
        }
    }
    // a value that failed to read keeps its default, so the checks report only the others
    let invalid = t.report(c.validate());
    (ok && !invalid).then_some(c)
}
