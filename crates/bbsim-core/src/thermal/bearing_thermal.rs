//! A backup bearing's thermal network as a [`SubModel`], advanced one way after each accepted
//! step of the drop from the heat its bearing offers ([`Offered::bearings`], written by the
//! bearing's stage); its channels and figures are named here.
//!
//! **A one-way pass beside the drop.** The network's time constants are seconds (the rig's
//! fastest, C_j/G_jr, 0.32 s), the contact's microseconds, and nothing in the drop reads a
//! temperature back. As 16 states of the drop (measured on the default drop) the network
//! diluted the RMS error of the others and changed the drop (109 462 → 99 680 steps). So the
//! drop carries only the heat, two integrals per bearing (the contact's, friction and damping,
//! and the race drag's) outside its error norm (an infinite atol: they neither limit nor
//! change its steps), integrated by the drop's own stages; and after each accepted step the
//! network takes the step's heat by Heun's method (h ≤ `max_step`, 0.1 ms by default, so
//! h/τ ≤ 3e-4). The trapezoidal rule on the steps' end points instead missed the closed form
//! of a race's spin-up by 2e-3 at the default tolerance. A step the run takes again after a
//! restart at an event (its part after the root) is not counted twice: the pass only moves
//! forward in time.
//!
//! ```
//! use bbsim_core::io::{overrides::apply_overrides, parse_model};
//! let sets = ["backup_bearings[0].thermal=\"thesis\"".to_string()];
//! let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets).unwrap();
//! let sim = bbsim_core::simulation::Simulation::new(&parse_model(&text, "rig").unwrap()).unwrap();
//! assert!(sim.channels().iter().any(|c| c == "bb1_journal_temp_c"));
//! assert!(sim.figures().names().iter().any(|f| f == "bb1_max_race_temp_c"));
//! //! ```

use std::ops::Range;

use crate::contact::BearingHeat;
use crate::figures::{Figure, Figures, Owner};
use crate::model::backup_bearing::BackupBearing;
use crate::model::drag::RaceDrag;
use crate::units::ZERO_CELSIUS;
use crate::simulation::submodel::{
    BearingAdjustment, Channels, Offered, Point, Stage, StateLayout, SubModel, ToleranceScales,
};

use super::network::temperature_rates;
use super::params::{Node, ThermalParams, NODES};

/// The heat the bearing's contact and race produced over the run, J.
pub const HEAT: Figure = Figure::number("heat_j", "J", "heat", 2);
/// The journal layer's highest temperature, °C.
pub const MAX_JOURNAL_TEMP: Figure = Figure::number("max_journal_temp_c", "°C", "max journal temperature", 2);
/// The inner races' highest temperature, °C.
pub const MAX_RACE_TEMP: Figure = Figure::number("max_race_temp_c", "°C", "max race temperature", 2);
/// The heat the network lost to the ambient over the run, J (the rest is stored in it).
pub const HEAT_LOST: Figure = Figure::number("heat_lost_j", "J", "heat lost to ambient", 2);
/// The smallest clearance the thermal growth left, m.
pub const MIN_CLEARANCE: Figure =
    Figure::number("min_clearance_m", "m", "min clearance (thermal growth)", 8).shown(1e6, "µm", 2);
/// The largest preload of the angular-contact pair with its thermal growth, N (Palmgren drag only).
pub const MAX_PRELOAD: Figure = Figure::number("max_preload_n", "N", "max preload (thermal growth)", 1);

/// The channel of each node's temperature, °C (after the bearing's name: `bb1_journal_temp_c`).
pub const TEMPERATURE_CHANNELS: [(&str, Node); NODES] = [
    ("journal_temp_c", Node::Journal),
    ("rotor_temp_c", Node::Rotor),
    ("race_temp_c", Node::InnerRace),
    ("balls_temp_c", Node::Balls),
    ("outer_race_temp_c", Node::OuterRace),
    ("housing_temp_c", Node::Housing),
];

/// The thermal network of backup bearing `bearing`.
#[derive(Debug, Clone)]
pub struct BearingThermal {
    /// Index of its bearing among the backup bearings (its entry of [`Offered::bearings`]).
    pub bearing: usize,
    /// Its bearing's name (the prefix of its channels, the owner of its figures).
    pub name: String,
    pub params: ThermalParams,
    /// Its bearing's geometry, as placed: the journal radius R_j and the clearance c (m), and,
    /// for a Palmgren drag, the preload (N), at the ambient.
    bearing_geometry: BearingGeometry,
    /// Its states: the heat of the contact (friction and damping) and of the race drag so far,
    /// J.
    pub states: Range<usize>,
    /// Where the pass has come to.
    done: Pass,
    /// The pass one step before, for the temperatures between the two at a sample.
    before: Pass,
    /// The heat sources (W) and the heats (J) of the last evaluation (`rhs` or `observe`).
    last: (BearingHeat, [f64; 2]),
    /// Highest temperature of each node so far, K.
    peaks: [f64; NODES],
    /// The smallest clearance (m) and the largest preload (N) so far.
    extremes: (f64, f64),
    /// The growth at the pass ([`BearingThermal::growth`]), computed once per pass for
    /// `record`, `adjust`, `stop` and the channels.
    grown: BearingAdjustment,
}

#[derive(Debug, Clone, Copy)]
struct BearingGeometry {
    journal_radius: f64,
    clearance: f64,
    preload: Option<f64>,
}

/// The network at a time: t (s), node temperatures (K), the contact's and the drag's heat (J).
#[derive(Debug, Clone, Copy)]
struct Pass {
    t: f64,
    temperatures: [f64; NODES],
    heat: [f64; 2],
}

impl BearingThermal {
    /// The network `params` of backup bearing number `bearing`, `bb`, at its initial
    /// temperatures at t = 0, its two heat states taken from `layout`.
    pub fn new(bearing: usize, bb: &BackupBearing, params: ThermalParams, layout: &mut StateLayout) -> Self {
        let start = Pass { t: 0.0, temperatures: params.initial, heat: [0.0; 2] };
        let peaks = params.initial;
        let states = layout.take(2);
        let preload = match bb.race_drag {
            RaceDrag::Palmgren { preload, .. } => Some(preload),
            _ => None,
        };
        let bearing_geometry =
            BearingGeometry { journal_radius: bb.contact.journal_radius, clearance: bb.contact.clearance, preload };
        let mut th = BearingThermal {
            bearing,
            name: bb.name.clone(),
            params,
            bearing_geometry,
            states,
            done: start,
            before: start,
            last: (BearingHeat::default(), [0.0; 2]),
            peaks,
            extremes: (f64::INFINITY, f64::NEG_INFINITY),
            grown: BearingAdjustment::default(),
        };
        th.grown = th.growth_now();
        th.extremes = th.clearance_and_preload();
        th
    }

    /// What the growth at the pass changes in the bearing ([`Growth`](super::params::Growth)):
    /// the clearance (m) and the preload (N); zero when the growth is off.
    pub fn growth(&self) -> BearingAdjustment {
        self.grown
    }

    /// [`BearingThermal::growth`] from the pass's temperatures.
    fn growth_now(&self) -> BearingAdjustment {
        let g = &self.params.growth;
        if !g.enabled {
            return BearingAdjustment::default();
        }
        let dt = |n: Node| self.done.temperatures[n as usize] - self.params.ambient;
        let journal = g.layer_share * dt(Node::Journal) + (1.0 - g.layer_share) * dt(Node::Rotor);
        let b = &self.bearing_geometry;
        // the inner race's bore is R_j + c (the contact's race_radius sets only its surface speed)
        let bore = b.journal_radius + b.clearance;
        let clearance = g.expansion * (bore * dt(Node::InnerRace) - b.journal_radius * journal);
        let interference = g.expansion
            * (g.inner_raceway_radius * dt(Node::InnerRace) + g.ball_diameter * dt(Node::Balls)
                - g.outer_raceway_radius * dt(Node::OuterRace));
        let preload = g.axial_stiffness * interference / g.contact_angle.tan();
        BearingAdjustment { clearance, preload }
    }

    /// The clearance (m) and the preload (N; NaN without a Palmgren drag) with the growth at
    /// the pass.
    pub fn clearance_and_preload(&self) -> (f64, f64) {
        let a = self.growth();
        let b = &self.bearing_geometry;
        (b.clearance + a.clearance, b.preload.map_or(f64::NAN, |p| (p + a.preload).max(0.0)))
    }

    /// The node temperatures at `t`, K: linear between the last two passes (a sample lies
    /// inside the last accepted step), the last one's after it.
    pub fn temperatures_at(&self, t: f64) -> [f64; NODES] {
        let (a, b) = (&self.before, &self.done);
        if t >= b.t || b.t <= a.t {
            return b.temperatures;
        }
        let w = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
        std::array::from_fn(|i| a.temperatures[i] + w * (b.temperatures[i] - a.temperatures[i]))
    }

    /// The heat produced up to the pass, J.
    pub fn heat(&self) -> f64 {
        self.done.heat[0] + self.done.heat[1]
    }

    /// The heat lost to the ambient up to the pass, J: the heat produced less what the network
    /// stores, Σ C·(T − T₀).
    pub fn heat_lost(&self) -> f64 {
        let p = &self.params;
        let stored: f64 = (0..NODES).map(|i| p.capacity[i] * (self.done.temperatures[i] - p.initial[i])).sum();
        self.heat() - stored
    }

    fn read(&mut self, y: &[f64], offered: &Offered) {
        let s = self.states.start;
        self.last = (offered.bearings[self.bearing], [y[s], y[s + 1]]);
    }

    /// Advances the pass to `t`, where the heats are `heat` (J): the network by Heun's method
    /// with the step's mean powers.
    fn advance(&mut self, t: f64, heat: [f64; 2]) {
        let h = t - self.done.t;
        let p = &self.params;
        let mean = BearingHeat {
            friction: (heat[0] - self.done.heat[0]) / h,
            race_drag: (heat[1] - self.done.heat[1]) / h,
            damping: 0.0,
        };
        let t0 = self.done.temperatures;
        let (mut k1, mut k2) = ([0.0; NODES], [0.0; NODES]);
        temperature_rates(p, &t0, &mean, &mut k1);
        let t1: [f64; NODES] = std::array::from_fn(|i| t0[i] + h * k1[i]);
        temperature_rates(p, &t1, &mean, &mut k2);
        let next = Pass { t, temperatures: std::array::from_fn(|i| t0[i] + 0.5 * h * (k1[i] + k2[i])), heat };
        self.before = std::mem::replace(&mut self.done, next);
        for (peak, t) in self.peaks.iter_mut().zip(next.temperatures) {
            *peak = peak.max(t);
        }
    }
}

impl SubModel for BearingThermal {
    fn label(&self) -> String {
        format!("the thermal network of backup bearing {}", self.name)
    }

    fn states(&self) -> Range<usize> {
        self.states.clone()
    }

    fn state_name(&self, i: usize) -> &'static str {
        ["contact heat", "drag heat"][i.min(1)]
    }

    /// Carried, not controlled (infinite): see the module's doc.
    fn atol(&self, _s: &ToleranceScales, atol: &mut [f64]) {
        atol[self.states.clone()].fill(f64::INFINITY);
    }

    fn observe(&mut self, at: &Point<'_>, offered: &mut Offered) {
        self.read(at.y, offered);
    }

    /// The heats' rates, the powers its bearing offers; the network is [`record`](SubModel::record)'s.
    fn rhs(&mut self, x: &mut Stage<'_>) {
        self.read(x.at.y, x.offered);
        let q = &self.last.0;
        let s = self.states.start;
        x.dy[s] = q.friction + q.damping;
        x.dy[s + 1] = q.race_drag;
    }

    fn channels(&self, at: &Point<'_>, _spin_sign: f64, out: &mut Channels<'_>) {
        let q = &self.last.0;
        let t = self.temperatures_at(at.t);
        out.prefix(&self.name);
        out.put("heat_w", q.total());
        out.put("friction_heat_w", q.friction);
        out.put("drag_heat_w", q.race_drag);
        out.put("damping_heat_w", q.damping);
        for (name, node) in TEMPERATURE_CHANNELS {
            out.put(name, t[node as usize] - ZERO_CELSIUS);
        }
        let (clearance, preload) = self.clearance_and_preload();
        out.put("clearance_m", clearance);
        if self.bearing_geometry.preload.is_some() {
            out.put("preload_n", preload);
        }
    }

    /// The pass: after an accepted step (the last evaluation is at its end) it moves to `t`; a
    /// sample (inside the step done) or a step taken again after a restart leaves it.
    fn record(&mut self, t: f64) {
        if t > self.done.t {
            self.advance(t, self.last.1);
            self.grown = self.growth_now();
            let (c, p) = self.clearance_and_preload();
            self.extremes = (self.extremes.0.min(c), self.extremes.1.max(p));
        }
    }

    fn adjust(&self, out: &mut [BearingAdjustment]) {
        let a = self.growth();
        let o = &mut out[self.bearing];
        o.clearance += a.clearance;
        o.preload += a.preload;
    }

    /// A seizure: the growth has closed the clearance.
    fn stop(&self, _t: f64) -> Option<String> {
        let (c, _) = self.clearance_and_preload();
        (c <= 0.0).then(|| {
            let a = self.growth();
            format!(
                "backup bearing {} seized: the thermal growth closed its clearance of {:.1} µm by {:.1} µm (the journal \
                 at {:.1} °C, the inner race at {:.1} °C)",
                self.name,
                self.bearing_geometry.clearance * 1e6,
                -a.clearance * 1e6,
                self.done.temperatures[Node::Journal as usize] - ZERO_CELSIUS,
                self.done.temperatures[Node::InnerRace as usize] - ZERO_CELSIUS
            )
        })
    }

    fn figures(&self, _at: &Point<'_>, _spin_sign: f64, out: &mut Figures) {
        out.owner(Owner::bearing(&self.name));
        out.number(&HEAT, Some(self.heat()));
        out.number(&HEAT_LOST, Some(self.heat_lost()));
        out.number(&MAX_JOURNAL_TEMP, Some(self.peaks[Node::Journal as usize] - ZERO_CELSIUS));
        out.number(&MAX_RACE_TEMP, Some(self.peaks[Node::InnerRace as usize] - ZERO_CELSIUS));
        out.number(&MIN_CLEARANCE, Some(self.extremes.0));
        out.number(&MAX_PRELOAD, self.bearing_geometry.preload.map(|_| self.extremes.1));
    }
}
