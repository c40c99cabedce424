//! The runner of a campaign ([`crate::campaign`]): one drop from a thermal state, the cooling
//! between drops, the temperature limit.

use crate::figures::{Figure, Figures, Owner};
use crate::metrics::trend;
use crate::model::Model;
use crate::simulation::{RunSummary, SimError, Simulation, FINAL_SPEED, INITIAL_SPEED};
use crate::thermal::bearing_thermal::{MAX_JOURNAL_TEMP, MAX_RACE_TEMP, TEMPERATURE_CHANNELS};
use crate::thermal::network::{advance, cool};
use crate::thermal::{ThermalParams, NODES};
use crate::units::ZERO_CELSIUS;

use super::params::CampaignParams;

/// The drops a campaign ran (fewer than asked when one was cut short).
pub const DROPS_RUN: Figure = Figure::number("campaign_drops_run", "", "drops run (campaign)", 0);
/// The first drop, numbered from 1, whose journal layer or inner race passed the limit; none if
/// none did.
pub const FIRST_OVER_LIMIT: Figure =
    Figure::number("campaign_first_over_limit", "", "first drop over the temperature limit", 0);
/// Per bearing: the campaign's peak journal-layer temperature, °C.
pub const PEAK_JOURNAL_TEMP: Figure =
    Figure::number("campaign_max_journal_temp_c", "°C", "campaign's max journal temperature", 2);
/// Per bearing: the campaign's peak inner-race temperature, °C.
pub const PEAK_RACE_TEMP: Figure =
    Figure::number("campaign_max_race_temp_c", "°C", "campaign's max race temperature", 2);
/// Per bearing: RDQ's rise over the drops, a fraction of its mean (the least-squares slope
/// times the drops less one, [`trend`]); ≥ 0.10 over three drops or more flags bearings that
/// degrade (§5.2.3.1).
pub const RDQ_RISE: Figure = Figure::number("campaign_rdq_rise", "", "RDQ's rise over the campaign", 3);

/// What a campaign carries from drop to drop: per backup bearing (in the model's order) the
/// temperatures of its network's nodes (in [`Node`](crate::thermal::Node) order), K; `None`
/// for a bearing without a network.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalState {
    pub bearings: Vec<Option<[f64; NODES]>>,
}

/// One drop of a campaign, as run.
#[derive(Debug)]
pub struct CampaignDrop {
    /// Its number, from 0.
    pub index: usize,
    /// The campaign's clock at its start, s: index × (the drop's end time + the interval).
    pub start_s: f64,
    /// The temperatures it started from and those at the end of its record (before the
    /// interval's cooling).
    pub start: ThermalState,
    pub end: ThermalState,
    /// Its summary (of the part before the error, for a drop cut short).
    pub summary: RunSummary,
    /// Why it was cut short, if it was (a seizure: [`SimError::Stopped`]); the campaign ends
    /// with it.
    pub error: Option<SimError>,
}

/// A journal layer's or an inner race's peak over the campaign's temperature limit.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitPassed {
    /// The drop's number, from 0.
    pub drop: usize,
    /// The bearing's name, the part ("journal" or "race") and its peak, K.
    pub bearing: String,
    pub part: &'static str,
    pub temperature: f64,
}

/// A campaign on a model: its settings and, per backup bearing with a network, where its node
/// temperatures are in a drop's channels.
#[derive(Debug, Clone)]
pub struct Campaign {
    model: Model,
    pub params: CampaignParams,
}

impl Campaign {
    /// The campaign of `model` with `params` (the model's `[campaign]`, or the caller's); an
    /// error if no backup bearing has a thermal network (nothing to carry).
    pub fn new(model: &Model, params: CampaignParams) -> Result<Campaign, String> {
        if model.backup_bearings.iter().all(|(_, b)| b.thermal.is_none()) {
            return Err("a campaign carries the backup bearings' heat from drop to drop: give at least one a \
                        `thermal` network (thermal = \"thesis\", docs/model-file.md#thermal)"
                .into());
        }
        let issues: Vec<String> =
            params.validate().into_iter().filter(|i| !i.warning).map(|i| format!("{}: {}", i.key, i.message)).collect();
        if !issues.is_empty() {
            return Err(format!("campaign: {}", issues.join("; ")));
        }
        Ok(Campaign { model: model.clone(), params })
    }

    /// The drops' model, as written (each drop's networks start from the state it is given).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The state of the first drop: every node at the campaign's ambient, or at its network's
    /// `initial`.
    pub fn initial_state(&self) -> ThermalState {
        let bearings = self
            .model
            .backup_bearings
            .iter()
            .map(|(_, b)| b.thermal.as_ref().map(|p| self.params.ambient.map_or(p.initial, |a| [a; NODES])))
            .collect();
        ThermalState { bearings }
    }

    /// The campaign's clock at the start of drop `index`, s.
    pub fn start_of(&self, index: usize) -> f64 {
        index as f64 * (self.model.event.end_time + self.params.interval)
    }

    /// The model of a drop from `state`: each network's start (and the campaign's ambient).
    pub fn model_from(&self, state: &ThermalState) -> Model {
        let mut m = self.model.clone();
        for ((_, b), s) in m.backup_bearings.iter_mut().zip(&state.bearings) {
            if let (Some(p), Some(t)) = (b.thermal.as_mut(), s) {
                if let Some(a) = self.params.ambient {
                    p.ambient = a;
                }
                p.initial = *t;
            }
        }
        m
    }

    /// Runs drop `index` from `state`, calling `progress(t, rpm)` as a run does; an error only
    /// if the drop cannot be set up (a model that sets up for one drop sets up for all: only
    /// the temperatures differ).
    pub fn run_drop(
        &self,
        index: usize,
        state: &ThermalState,
        progress: impl FnMut(f64, f64),
    ) -> Result<CampaignDrop, SimError> {
        self.run_drop_until(index, state, progress, || false)
    }

    /// [`Campaign::run_drop`] that stops when `interrupt()` says so (asked after every step):
    /// the drop then ends with [`SimError::Interrupted`].
    pub fn run_drop_until(
        &self,
        index: usize,
        state: &ThermalState,
        progress: impl FnMut(f64, f64),
        interrupt: impl FnMut() -> bool,
    ) -> Result<CampaignDrop, SimError> {
        let model = self.model_from(state);
        let mut sim = Simulation::new(&model)?;
        let channels = sim.channels();
        let columns: Vec<Option<[usize; NODES]>> = model
            .backup_bearings
            .iter()
            .map(|(_, b)| {
                b.thermal.as_ref()?;
                let at = |c: &str| channels.iter().position(|n| *n == format!("{}_{c}", b.name));
                let mut out = [0; NODES];
                for (name, node) in TEMPERATURE_CHANNELS {
                    out[node as usize] = at(name)?;
                }
                Some(out)
            })
            .collect();
        let mut last: Vec<f64> = Vec::new();
        let (summary, error) = sim.run_interruptible(|row| last = row.to_vec(), progress, interrupt);
        // the node temperatures of the last sample, K (the channels' °C back: exact to 1e-13 K)
        let end = ThermalState {
            bearings: columns
                .iter()
                .zip(&state.bearings)
                .map(|(c, s)| match (c, last.is_empty()) {
                    (Some(c), false) => Some(std::array::from_fn(|i| last[c[i]] + ZERO_CELSIUS)),
                    _ => *s,
                })
                .collect(),
        };
        Ok(CampaignDrop { index, start_s: self.start_of(index), start: state.clone(), end, summary, error })
    }

    /// The state after the interval that follows a drop ending at `state`: each network cooled
    /// for `interval`, with the rotor's losses into its rotor section where the campaign has a
    /// [`SpinUp`](super::SpinUp) (the ramp from the drop's end speed to its start speed, `speeds` = (end,
    /// start) in rpm, [`Campaign::speeds`]; nothing comes in without one).
    pub fn cool(&self, state: &ThermalState, speeds: (f64, f64)) -> ThermalState {
        let interval = self.params.interval;
        let bearings = self
            .model
            .backup_bearings
            .iter()
            .zip(&state.bearings)
            .map(|((_, b), s)| {
                let (p, mut t) = (b.thermal.as_ref()?, (*s)?);
                let owned;
                let p = match self.params.ambient {
                    Some(ambient) => {
                        owned = ThermalParams { ambient, ..p.clone() };
                        &owned
                    }
                    None => p,
                };
                match &self.params.spin_up {
                    // the ramp and the hold apart: P(t) has a kink at the end of the ramp
                    Some(spin) => {
                        let (from, to) = speeds;
                        advance(p, &mut t, spin.time, |s| spin.rotor_heat(s, from, to));
                        advance(p, &mut t, interval - spin.time, |s| spin.rotor_heat(spin.time + s, from, to));
                    }
                    None => cool(p, &mut t, interval),
                }
                Some(t)
            })
            .collect();
        ThermalState { bearings }
    }

    /// The speeds of a drop's end and start (rpm), from its figures, for [`Campaign::cool`].
    pub fn speeds(figures: &Figures) -> (f64, f64) {
        let rpm = |f: &Figure| figures.value(f.key).unwrap_or(0.0);
        (rpm(&FINAL_SPEED), rpm(&INITIAL_SPEED))
    }

    /// Where drop `d`'s peaks pass the limit: the hottest journal layer or inner race above it.
    pub fn limit_passed(&self, d: &CampaignDrop) -> Option<LimitPassed> {
        let f = d.summary.figures();
        let mut worst: Option<LimitPassed> = None;
        for (_, b) in self.model.backup_bearings.iter().filter(|(_, b)| b.thermal.is_some()) {
            for (part, figure) in [("journal", &MAX_JOURNAL_TEMP), ("race", &MAX_RACE_TEMP)] {
                let Some(c) = f.value(&format!("{}_{}", b.name, figure.key)) else { continue };
                let t = c + ZERO_CELSIUS;
                if t > self.params.temperature_limit && worst.as_ref().is_none_or(|w| t > w.temperature) {
                    worst = Some(LimitPassed { drop: d.index, bearing: b.name.clone(), part, temperature: t });
                }
            }
        }
        worst
    }

    /// A campaign's figures: the last drop's, then the campaign's own ([`DROPS_RUN`],
    /// [`FIRST_OVER_LIMIT`], and per bearing with a network its peaks and [`RDQ_RISE`]).
    pub fn figures(&self, drops: &[CampaignDrop]) -> Figures {
        let mut f = drops.last().map(|d| d.summary.figures()).unwrap_or_default();
        let all: Vec<Figures> = drops.iter().map(|d| d.summary.figures()).collect();
        f.owner(Owner::Run);
        f.number(&DROPS_RUN, Some(drops.len() as f64));
        let first = drops.iter().find_map(|d| self.limit_passed(d)).map(|l| (l.drop + 1) as f64);
        f.number(&FIRST_OVER_LIMIT, first);
        for (_, b) in self.model.backup_bearings.iter().filter(|(_, b)| b.thermal.is_some()) {
            let series = |figure: &Figure| -> Vec<f64> {
                all.iter().filter_map(|x| x.value(&format!("{}_{}", b.name, figure.key))).collect()
            };
            let peak = |figure: &Figure| series(figure).into_iter().reduce(f64::max);
            f.owner(Owner::bearing(&b.name));
            f.number(&PEAK_JOURNAL_TEMP, peak(&MAX_JOURNAL_TEMP));
            f.number(&PEAK_RACE_TEMP, peak(&MAX_RACE_TEMP));
            let rdq = series(&crate::metrics::RDQ);
            f.number(&RDQ_RISE, (rdq.len() == drops.len()).then(|| trend(&rdq)).flatten().map(|t| t.1));
        }
        f
    }

    /// Runs drops `from.0 ..` from the state `from.1` (the first drop's, or the cooled state
    /// after the last one journalled), handing each to `on_drop`, which says whether to go on;
    /// `interrupt()` is asked after every step of a drop (a stopped sweep). The campaign ends
    /// after its last drop or a drop cut short (interrupted too).
    pub fn run(
        &self,
        from: (usize, ThermalState),
        mut progress: impl FnMut(usize, f64, f64),
        mut interrupt: impl FnMut() -> bool,
        mut on_drop: impl FnMut(CampaignDrop) -> bool,
    ) -> Result<(), SimError> {
        let (mut index, mut state) = from;
        while index < self.params.drops {
            let d = self.run_drop_until(index, &state, |t, rpm| progress(index, t, rpm), &mut interrupt)?;
            let stop = d.error.is_some();
            let next = self.cool(&d.end, Self::speeds(&d.summary.figures()));
            if !on_drop(d) || stop {
                return Ok(());
            }
            state = next;
            index += 1;
        }
        Ok(())
    }
}
