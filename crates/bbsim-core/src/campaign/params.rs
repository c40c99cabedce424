//! The `[campaign]` table of a model file (docs/model-file.md#campaign):
//!
//! ```toml
//! [campaign]
//! drops = 10                    # 1 … 10 000
//! interval = "10 min"           # from the end of one drop's record to the start of the next
//! ambient = "25 °C"             # optional: every network's ambient (and start), for the whole campaign
//! temperature_limit = "150 °C"  # the first drop whose journal or race passes it is reported
//! spin_up = { time = "2 min", rotor_loss = "150 W" }  # optional: the levitated rotor's losses between drops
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
    /// How the rotor runs between drops; `None`: its losses are not modelled (no heat comes in
    /// during the interval). Default none.
    pub spin_up: Option<SpinUp>,
}

impl Default for CampaignParams {
    fn default() -> Self {
        CampaignParams {
            drops: 10,
            interval: 600.0,
            ambient: None,
            temperature_limit: 150.0 + ZERO_CELSIUS,
            spin_up: None,
        }
    }
}

/// The rotor between two drops: re-levitated at once at the end of a drop's record, spun up
/// on its AMBs linearly from the speed it ended at to the drop speed Ω over `time`, then held
/// at Ω until the next drop. Its own losses (the AMBs' eddy currents and hysteresis in its
/// laminations, windage, the motor's rotor) heat each backup bearing's rotor section by
/// P(ω) = `rotor_loss`·(ω/Ω)² (the eddy-current law of a laminated rotor, ∝ f²); no heat
/// comes into the races, which stand clear of the levitated rotor.
#[derive(Debug, Clone, PartialEq)]
pub struct SpinUp {
    /// Time of the spin-up to the drop speed, s, at most the interval. Default 60 s.
    pub time: f64,
    /// The rotor's losses at the drop speed that reach each backup bearing's rotor section
    /// (its network's `Rotor` node), W. Default 0 W \[assumed]: nothing pins it; for scale, a
    /// large AMB machine loses of the order of 1 kW in its rotor at rated speed, shared over
    /// its bearing journals, laminations and motor.
    pub rotor_loss: f64,
}

impl Default for SpinUp {
    fn default() -> Self {
        SpinUp { time: 60.0, rotor_loss: 0.0 }
    }
}

impl SpinUp {
    /// Rotor loss: 0 … 1 MW; typically up to 5 kW per bearing.
    pub const ROTOR_LOSS: Plausible =
        Plausible { what: "a rotor loss", unit: ("W", 1.0), min: 0.0, max: 1e6, typical: (0.0, 5e3) };

    /// The heat into each rotor section at time `s` (s) after a drop that ended at speed
    /// `from` (rad/s), the drop speed being `to` (rad/s), W.
    pub fn rotor_heat(&self, s: f64, from: f64, to: f64) -> f64 {
        if to == 0.0 {
            return 0.0;
        }
        let w = if s < self.time { from + (to - from) * (s / self.time) } else { to };
        self.rotor_loss * (w / to).powi(2)
    }

    /// ∫ P dt over the interval `interval` (s, at least `time`) after a drop that ended at
    /// `from` (rad/s), drop speed `to`, J: L·[t_s·(ω₀² + ω₀Ω + Ω²)/(3Ω²) + (interval − t_s)],
    /// the closed form the tests check the networks against.
    pub fn heat(&self, interval: f64, from: f64, to: f64) -> f64 {
        if to == 0.0 {
            return 0.0;
        }
        let ramp = self.time * (from * from + from * to + to * to) / (3.0 * to * to);
        self.rotor_loss * (ramp + (interval - self.time))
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
        if let Some(s) = &self.spin_up {
            out.extend(Self::INTERVAL.check("spin_up.time", s.time));
            if s.time > self.interval {
                out.push(Issue::error("spin_up.time", format!(
                    "expected at most the interval ({} s): the spin-up is part of the time between drops",
                    crate::units::short(self.interval)
                )));
            }
            out.extend(SpinUp::ROTOR_LOSS.check("spin_up.rotor_loss", s.rotor_loss));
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
    if let Some(f) = t.get("spin_up") {
        match f.table() {
            Some(s) => {
                let mut spin = SpinUp::default();
                for (key, dim, field) in
                    [("time", Dim::TIME, &mut spin.time), ("rotor_loss", Dim::POWER, &mut spin.rotor_loss)]
                {
                    if let Some(f) = s.get(key) {
                        match f.quantity(dim) {
                            Some(v) => *field = v,
                            None => ok = false,
                        }
                    }
                }
                s.finish();
                c.spin_up = Some(spin);
            }
            None => ok = false,
        }
    }
    // a value that failed to read keeps its default, so the checks report only the others
    let invalid = t.report(c.validate());
    (ok && !invalid).then_some(c)
}
