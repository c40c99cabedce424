//! Whirl of the orbit, window by window: forward or backward relative to the spin, its
//! frequency, and the regime of the rotor motion (Tables 5 and 6 name them: rocking, bouncing,
//! forward whirl, backward whirl).
//!
//! Each window of n samples is classed by what the rotor centre did in it:
//! - **free**: it never reached the clearance (levitated, or in flight after the failure);
//! - **forward / backward whirl**: the rotor went round the clearance in contact: the orbit
//!   angle turned by a full revolution or more, in (or against) the spin direction, and the rotor
//!   was at the clearance for at least `whirl_contact_share` of the window; the whirl frequency
//!   is the net angle over the window's time;
//! - **partial rub**: not a whirl, touching, and the orbit goes round locked to the spin: at
//!   1×, ½× or ⅓× of it, forward or backward (see below);
//! - **bouncing**: not a whirl nor a partial rub, and two or more impacts (arrivals at the
//!   clearance): impacts that lock to nothing;
//! - **rocking**: not a whirl, at most one impact (the rotor swings in the bottom).
//!
//! "At the clearance" is a radius of at least `contact_fraction`·c (default 0.98: measured
//! clearance circles are not exact). The orbit angle is only counted while the rotor is in the
//! outer part of the clearance (radius ≥ `centre_fraction`·c, default 0.5): near the centre the
//! angle is undefined, and a bounce across it adds ±π at random. Two guards keep bounces from
//! reading as whirl. On the thesis rig (measured, issue 11), hops along the clearance at
//! 4 589–5 883 r/min turn the angle by 1–5 revolutions in a 0.1 s window while touching 26–64 %
//! of it with 3–6 impacts per revolution; an established whirl touches 88–100 % with 0–1.
//! So a whirl window must touch for at least 80 % (`whirl_contact_share`); hops stay bouncing,
//! and their lean is kept in [`RegimeSpan::net_revolutions`] ("bouncing that leans towards
//! forward whirl", thesis §6.2).
//!
//! **Whip.** A backward whirl window whose frequency is at least `whip_ratio` (default 0.6) of
//! the contact frequency f_c = √(K/m)/2π (`contact_frequency_hz`, with K the contact stiffness
//! and m the rotor mass the bearing carries) is classed as **whip**. The threshold comes from
//! the closed form of the rolling backward whirl in a bush (Black 1968, Crandall 1990; the
//! derivation is in `tests/whip.rs`): with Λ = R·Ω/(c·ω_c) and ρ = (1 + √(1 + 4Λ²))/2 the whirl
//! runs at |ω| = ω_c·Λ/ρ. Below Λ ≈ 1 it follows Black's ratio R/c (the whirl band); above it the
//! frequency stops following the spin and tends to ω_c (the whip band). Λ = 1, the border, gives
//! |ω| = 0.618·ω_c, hence 0.6. Penetration and frequency go together on such an orbit,
//! ω² = K·δ/(m·(c + δ)): 0.6·ω_c is a penetration of 0.56·c, and bbsim stops a run at δ = c,
//! i.e. at 0.71·ω_c, so a rolling whirl that drives the rotor through the bearing passes this
//! threshold on its way. Without `contact_frequency_hz` (a measured record) no window is whip.
//!
//! **Partial rub and the locking ratio.** The locking ratio of a window is its orbit's net
//! revolutions (the angle counted as for whirl) over the spin's (the integral of the rotor
//! speed), signed positive with the spin. A window that is not a whirl but touches is *locked*
//! to 1/k× (k = 1, 2, 3) when k·|ratio| is within `lock_tolerance` (default 0.1) of 1, and it
//! is a **partial rub** when the window before it was locked to the same k in the same
//! direction too (one window alone can be a drifting ratio passing by; a locked orbit stays).
//! A touch is an arrival at the clearance more than `touch_gap_rev` (default 0.1) spin
//! revolutions after the last contact (closer arrivals are the chatter of one touch); every
//! span reports its touches per spin revolution ([`RegimeSpan::touches_per_revolution`]).
//!
//! Measured (`tests/ross_rubbing.rs`, `tests/thesis_ch6.rs`): ROSS's rubbing case (1 200 r/min
//! held) goes round at 0.94, 1.016, 1.020, 0.999 and 0.935 of the spin in its five windows, touching 2.5 times a
//! revolution (it bounces along the stator while it whirls synchronously), and reads "partial
//! rub, forward, 1×" from 0.1 s on. The rig's bouncing drops at 1 173–5 883 r/min go round at
//! −0.32 to +0.43 of the spin per window (default failure instant), over a bouncing span at
//! most 0.24 (48 drops): their cascade's line near ½× is a forward and a backward component of
//! about one size, a bounce that does not go round, and it drifts over 34–55 Hz; they stay
//! bouncing. 0.1 is above the worst error of a window of two revolutions on ROSS's orbit
//! (6.5 %: its angle is lost while the radius dips below 0.5·c) and keeps ½× (0.45–0.55) and
//! ⅓× (0.30–0.37) apart. Without a rotor speed (a measured record
//! without `--speed`) no window is a partial rub.
//!
//! **Growth of the force.** In whirl windows the peak normal force of each whirl revolution is
//! kept (when forces are pushed, [`Whirl::push_sample`]); the slope of ln(peak force)
//! against time (least squares, 3 revolutions or more) is the window's growth rate,
//! [`RegimeSpan::max_growth_rate_per_s`]. [`Whirl::growing_backward_whirl`] fits the
//! last backward revolutions in a row (up to 64, across windows), for the diagnosis of a run
//! that ends in a bearing.
//!
//! The windows in a row that share a regime are merged into the [`RegimeSpan`]s of
//! [`WhirlSummary::timeline`], so that a drop reads as the thesis describes its drops (§6.2:
//! "a short period of forward whirl, then bouncing, then rocking").

use super::rdq::wrap;

/// Settings of the whirl analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlParams {
    /// Radial clearance c, m.
    pub clearance: f64,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Window, samples. Default 1 000 (0.1 s at 10 kHz, as Vval).
    pub window: usize,
    /// A radius of at least this fraction of c counts as touching. Default 0.98.
    pub contact_fraction: f64,
    /// A whirl window is at the clearance for at least this share of its samples. Default 0.8.
    pub whirl_contact_share: f64,
    /// The orbit angle counts only at radii of at least this fraction of c. Default 0.5.
    pub centre_fraction: f64,
    /// +1 for counter-clockwise spin, −1 for clockwise.
    pub spin_sign: f64,
    /// Contact frequency f_c = √(K/m)/2π of the bearing, Hz; `None`: whip is never named.
    /// Default `None`.
    pub contact_frequency_hz: Option<f64>,
    /// A backward whirl at `whip_ratio`·f_c or more is whip. Default 0.6 (the module notes).
    pub whip_ratio: f64,
    /// Arrivals closer than this many spin revolutions after the last contact are one touch.
    /// Default 0.1.
    pub touch_gap_rev: f64,
    /// A window is locked to 1/k× when k·|locking ratio| is within this of 1. Default 0.1.
    pub lock_tolerance: f64,
}

impl WhirlParams {
    pub fn new(clearance: f64, fs: f64, spin_sign: f64) -> Self {
        WhirlParams {
            clearance,
            fs,
            window: 1000,
            contact_fraction: 0.98,
            whirl_contact_share: 0.8,
            centre_fraction: 0.5,
            spin_sign,
            contact_frequency_hz: None,
            whip_ratio: 0.6,
            touch_gap_rev: 0.1,
            lock_tolerance: 0.1,
        }
    }
}

/// The motion of one window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Regime {
    Free,
    Rocking,
    Bouncing,
    /// An orbit that touches and goes round at 1×, ½× or ⅓× of the spin (the module notes;
    /// [`RegimeSpan::lock`]).
    PartialRub,
    ForwardWhirl,
    BackwardWhirl,
    /// A backward whirl at `whip_ratio`·f_c or more (the module notes).
    Whip,
}

/// The number of regimes.
pub const REGIMES: usize = 7;

impl Regime {
    pub const ALL: [Regime; REGIMES] = [
        Regime::Free,
        Regime::Rocking,
        Regime::Bouncing,
        Regime::PartialRub,
        Regime::ForwardWhirl,
        Regime::BackwardWhirl,
        Regime::Whip,
    ];

    /// A short machine-readable name.
    pub fn key(self) -> &'static str {
        match self {
            Regime::Free => "free",
            Regime::Rocking => "rocking",
            Regime::Bouncing => "bouncing",
            Regime::PartialRub => "partial_rub",
            Regime::ForwardWhirl => "forward_whirl",
            Regime::BackwardWhirl => "backward_whirl",
            Regime::Whip => "whip",
        }
    }

    /// Backward whirl or whip.
    pub fn is_backward(self) -> bool {
        matches!(self, Regime::BackwardWhirl | Regime::Whip)
    }
}

/// What a partial rub locks to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Lock {
    /// The orbit goes round once every `revolutions` spin revolutions (1, 2 or 3): locked to
    /// 1/`revolutions` ×.
    pub revolutions: u8,
    /// It goes round with the spin.
    pub forward: bool,
}

impl Lock {
    /// `1×`, `½×`, `⅓×`.
    pub fn ratio_text(self) -> &'static str {
        match self.revolutions {
            1 => "1×",
            2 => "½×",
            _ => "⅓×",
        }
    }

    /// The nominal locking ratio, orbit revolutions per spin revolution: 1, 0.5, 0.333.
    pub fn ratio(self) -> f64 {
        1.0 / f64::from(self.revolutions)
    }
}

/// Consecutive windows of one regime.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegimeSpan {
    pub regime: Regime,
    /// Time of the first sample of the first window, s.
    pub start_s: f64,
    /// Time of the last sample of the last window plus one sample period, s.
    pub end_s: f64,
    /// Largest whirl frequency of its windows, Hz (0 unless a whirl).
    pub max_whirl_frequency_hz: f64,
    /// Net revolutions of the orbit over the span, positive in the spin direction (the lean of
    /// bouncing or rocking; the whirl itself for a whirl span).
    pub net_revolutions: f64,
    /// Largest growth rate d ln(peak normal force)/dt of its whirl windows, 1/s (`None` without
    /// forces, or with fewer than 3 whirl revolutions in contact in every window).
    pub max_growth_rate_per_s: Option<f64>,
    /// What a partial rub locks to (`None` for every other regime).
    pub lock: Option<Lock>,
    /// Spin revolutions in the span (0 without a rotor speed).
    pub spin_revolutions: f64,
    /// Touches that began in the span.
    pub touches: u64,
}

impl RegimeSpan {
    /// The regime as the trade names it: `bouncing`, `partial rub, forward, 1×`.
    pub fn label(&self) -> String {
        match self.lock {
            Some(l) => format!("partial rub, {}, {}", if l.forward { "forward" } else { "backward" }, l.ratio_text()),
            None => self.regime.key().replace('_', " "),
        }
    }

    /// Touches over spin revolutions in the span (`None` without a rotor speed, or without a
    /// touch).
    pub fn touches_per_revolution(&self) -> Option<f64> {
        (self.touches > 0 && self.spin_revolutions > 0.0).then(|| self.touches as f64 / self.spin_revolutions)
    }
}

/// A backward whirl or whip in contact whose normal force grows, at the end of a record
/// ([`Whirl::growing_backward_whirl`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlDiagnosis {
    /// [`Regime::Whip`] if `frequency_hz` or the class of the last complete window or of the one
    /// in progress says so, else [`Regime::BackwardWhirl`].
    pub regime: Regime,
    /// Whirl frequency over the last two revolutions, Hz.
    pub frequency_hz: f64,
    /// The bearing's contact frequency f_c, Hz, if known.
    pub contact_frequency_hz: Option<f64>,
    /// d ln(peak normal force per revolution)/dt over the last backward revolutions in a row
    /// (at most `RECENT_REVOLUTIONS`), 1/s.
    pub growth_rate_per_s: f64,
    /// Largest normal force of those revolutions, N.
    pub peak_force_n: f64,
    /// Revolutions fitted.
    pub revolutions: usize,
}

impl std::fmt::Display for WhirlDiagnosis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let name = if self.regime == Regime::Whip { "whip" } else { "whirl" };
        write!(f, "dry-friction backward {name} at {:.0} Hz", self.frequency_hz)?;
        if let Some(fc) = self.contact_frequency_hz {
            write!(f, " ({:.2} of the contact frequency √(K/m)/2π = {fc:.0} Hz)", self.frequency_hz / fc)?;
        }
        write!(
            f,
            ", the normal force growing at d ln N/dt = {:.1} /s (peak {:.0} N over the last {} revolutions): \
             the rotor rolls backward round the race and the whirl is pumped until the contact gives way \
             (race drag or a locked race; see rotor.kind in docs/model-file.md)",
            self.growth_rate_per_s, self.peak_force_n, self.revolutions
        )
    }
}

/// The whirl figures of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct WhirlSummary {
    /// Windows classed (complete ones; a record shorter than one window is one window).
    pub windows: u64,
    /// Fraction of the windows in each regime, in the order of [`Regime::ALL`].
    pub fractions: [f64; REGIMES],
    /// The regime of the most windows (the more severe one on a tie); `Free` for no windows.
    pub dominant: Regime,
    /// Largest whirl frequency of a whirl window, Hz (0 without whirl).
    pub max_whirl_frequency_hz: f64,
    /// The regime timeline: complete windows, merged while the regime stays the same (the
    /// window in progress counts only when there is no complete one).
    pub timeline: Vec<RegimeSpan>,
}

impl WhirlSummary {
    pub fn fraction(&self, r: Regime) -> f64 {
        self.fractions[r as usize]
    }
}

/// The whirl accumulator.
#[derive(Debug, Clone)]
pub struct Whirl {
    p: WhirlParams,
    last_raw: Option<f64>,
    was_touching: bool,
    /// Time of the next sample when [`Whirl::push`] is called without one, s.
    clock: f64,
    // window in progress
    n: usize,
    start_s: f64,
    turned: f64,
    touching: usize,
    impacts: usize,
    /// Touches that began in the window.
    touches: u64,
    /// Spin revolutions in the window.
    window_spin: f64,
    /// Spin revolutions since the start (the integral of |Ω|).
    spin: f64,
    /// Spin revolutions at the last touching sample.
    last_contact: Option<f64>,
    /// What the last complete window was locked to.
    prev_lock: Option<Lock>,
    /// Orbit angle turned since the start (all windows), rad.
    orbit: f64,
    /// Orbit angle at the last whirl-revolution boundary, rad.
    rev_mark: f64,
    /// Peak normal force of the revolution in progress, (t, N).
    rev_peak: (f64, f64),
    /// The window's revolutions: (end time, time of the peak force, peak force, backward).
    revs: Vec<Revolution>,
    /// The last [`RECENT_REVOLUTIONS`] revolutions, across windows.
    recent: std::collections::VecDeque<Revolution>,
    /// The regime of the last complete window.
    prev_regime: Option<Regime>,
    // totals
    counts: [u64; REGIMES],
    max_freq: f64,
    timeline: Vec<RegimeSpan>,
}

impl Whirl {
    pub fn new(params: WhirlParams) -> Self {
        Whirl {
            p: WhirlParams { window: params.window.max(1), ..params },
            last_raw: None,
            was_touching: false,
            clock: 0.0,
            n: 0,
            start_s: 0.0,
            turned: 0.0,
            touching: 0,
            impacts: 0,
            touches: 0,
            window_spin: 0.0,
            spin: 0.0,
            last_contact: None,
            prev_lock: None,
            orbit: 0.0,
            rev_mark: 0.0,
            rev_peak: (0.0, 0.0),
            revs: Vec::new(),
            recent: std::collections::VecDeque::new(),
            prev_regime: None,
            counts: [0; REGIMES],
            max_freq: 0.0,
            timeline: Vec::new(),
        }
    }

    /// Adds the rotor centre (x, y), m, relative to the bearing centre; the sample's time is
    /// counted from 0 at the sampling rate.
    pub fn push(&mut self, x: f64, y: f64) {
        self.push_at(self.clock, x, y);
    }

    /// Adds the rotor centre (x, y), m, at time `t`, s (for the timeline).
    pub fn push_at(&mut self, t: f64, x: f64, y: f64) {
        self.push_sample(t, x, y, 0.0, None);
    }

    /// As [`Whirl::push_at`], with the rotor speed Ω (rad/s, either sign; 0 when unknown: no
    /// partial rub is named) and the normal contact force (N) when it is known: the peak force
    /// of each whirl revolution gives the growth rate.
    pub fn push_sample(&mut self, t: f64, x: f64, y: f64, speed: f64, normal_force: Option<f64>) {
        if self.n == 0 {
            self.start_s = t;
        }
        self.clock = t + 1.0 / self.p.fs;
        let turn = if speed.is_finite() { speed.abs() / (std::f64::consts::TAU * self.p.fs) } else { 0.0 };
        self.spin += turn;
        self.window_spin += turn;
        let radius = x.hypot(y);
        if radius >= self.p.centre_fraction * self.p.clearance {
            let raw = y.atan2(x);
            if let Some(last) = self.last_raw {
                self.turned += wrap(raw - last);
                self.orbit += wrap(raw - last);
            }
            self.last_raw = Some(raw);
        } else {
            self.last_raw = None;
        }
        let touching = radius >= self.p.contact_fraction * self.p.clearance;
        if touching {
            self.touching += 1;
            if !self.was_touching {
                self.impacts += 1;
                if self.last_contact.is_none_or(|c| self.spin - c >= self.p.touch_gap_rev) {
                    self.touches += 1;
                }
            }
            self.last_contact = Some(self.spin);
        }
        self.was_touching = touching;
        if let Some(nf) = normal_force {
            if nf > self.rev_peak.1 {
                self.rev_peak = (t, nf);
            }
        }
        let turn = self.orbit - self.rev_mark;
        if turn.abs() >= std::f64::consts::TAU {
            if self.rev_peak.1 > 0.0 {
                let backward = turn * self.p.spin_sign < 0.0;
                let rev = Revolution { end: t, t_peak: self.rev_peak.0, peak: self.rev_peak.1, backward };
                self.revs.push(rev);
                if self.recent.len() == RECENT_REVOLUTIONS {
                    self.recent.pop_front();
                }
                self.recent.push_back(rev);
            }
            self.rev_mark += std::f64::consts::TAU * turn.signum();
            self.rev_peak = (t, 0.0);
        }
        self.n += 1;
        if self.n == self.p.window {
            let (r, f) = self.classify();
            self.counts[r as usize] += 1;
            self.max_freq = self.max_freq.max(f);
            let span = self.span(r, f);
            push_span(&mut self.timeline, span);
            self.prev_lock = self.locked();
            self.n = 0;
            self.turned = 0.0;
            self.touching = 0;
            self.impacts = 0;
            self.touches = 0;
            self.window_spin = 0.0;
            self.revs.clear();
            self.prev_regime = Some(r);
        }
    }

    /// A backward whirl or whip in contact with a growing normal force at the end of the
    /// record so far: the last complete window or the one in progress classed as backward
    /// whirl or whip, 3 or more backward revolutions in contact at the end (the last ones in a
    /// row, at most `RECENT_REVOLUTIONS`), and a positive slope of ln(peak force per
    /// revolution) against time over them. `None` otherwise.
    pub fn growing_backward_whirl(&self) -> Option<WhirlDiagnosis> {
        let current = if self.n > 0 { Some(self.classify()) } else { None };
        let backward_now = current.is_some_and(|(r, _)| r.is_backward());
        let backward_before = self.prev_regime.is_some_and(Regime::is_backward);
        if !backward_now && !backward_before {
            return None;
        }
        let revs: Vec<&Revolution> = self.recent.iter().collect();
        // the backward revolutions at the end
        let start = revs.iter().rposition(|r| !r.backward).map_or(0, |i| i + 1);
        let revs = &revs[start..];
        let growth = growth_rate(revs.iter().copied())?;
        if growth <= 0.0 {
            return None;
        }
        let k = (revs.len() - 1).min(2);
        let frequency_hz = k as f64 / (revs[revs.len() - 1].end - revs[revs.len() - 1 - k].end);
        let whip = self.p.contact_frequency_hz.is_some_and(|fc| frequency_hz >= self.p.whip_ratio * fc)
            || current.is_some_and(|(r, _)| r == Regime::Whip)
            || self.prev_regime == Some(Regime::Whip);
        Some(WhirlDiagnosis {
            regime: if whip { Regime::Whip } else { Regime::BackwardWhirl },
            frequency_hz,
            contact_frequency_hz: self.p.contact_frequency_hz,
            growth_rate_per_s: growth,
            peak_force_n: revs.iter().map(|r| r.peak).fold(0.0, f64::max),
            revolutions: revs.len(),
        })
    }

    /// What the window in progress is locked to (the module notes): it touches, and its orbit
    /// goes round at 1/k of the spin, k = 1, 2, 3.
    fn locked(&self) -> Option<Lock> {
        if self.touching == 0 || self.window_spin <= 0.0 {
            return None;
        }
        let ratio = self.turned * self.p.spin_sign / (std::f64::consts::TAU * self.window_spin);
        (1u8..=3)
            .find(|&k| (f64::from(k) * ratio.abs() - 1.0).abs() <= self.p.lock_tolerance)
            .map(|k| Lock { revolutions: k, forward: ratio > 0.0 })
    }

    /// A partial rub's lock: the window in progress and the one before locked alike.
    fn lock(&self) -> Option<Lock> {
        self.locked().filter(|l| self.prev_lock == Some(*l))
    }

    /// The regime of the window in progress and its whirl frequency (Hz, 0 if not whirl).
    fn classify(&self) -> (Regime, f64) {
        if self.touching == 0 {
            return (Regime::Free, 0.0);
        }
        let revolutions = self.turned.abs() / std::f64::consts::TAU;
        if revolutions >= 1.0 && self.touching as f64 >= self.p.whirl_contact_share * self.n as f64 {
            let duration = self.n as f64 / self.p.fs;
            let f = revolutions / duration;
            let forward = self.turned * self.p.spin_sign > 0.0;
            if forward {
                return (Regime::ForwardWhirl, f);
            }
            let whip = self.p.contact_frequency_hz.is_some_and(|fc| f >= self.p.whip_ratio * fc);
            return (if whip { Regime::Whip } else { Regime::BackwardWhirl }, f);
        }
        if self.lock().is_some() {
            return (Regime::PartialRub, 0.0);
        }
        if self.impacts >= 2 {
            (Regime::Bouncing, 0.0)
        } else {
            (Regime::Rocking, 0.0)
        }
    }

    /// The window in progress as a span.
    fn span(&self, regime: Regime, f: f64) -> RegimeSpan {
        RegimeSpan {
            regime,
            start_s: self.start_s,
            end_s: self.clock,
            max_whirl_frequency_hz: f,
            net_revolutions: self.turned * self.p.spin_sign / std::f64::consts::TAU,
            max_growth_rate_per_s: if f > 0.0 { growth_rate(self.revs.iter()) } else { None },
            lock: if regime == Regime::PartialRub { self.lock() } else { None },
            spin_revolutions: self.window_spin,
            touches: self.touches,
        }
    }

    /// The figures so far.
    pub fn summary(&self) -> WhirlSummary {
        let mut counts = self.counts;
        let mut max_freq = self.max_freq;
        let mut timeline = self.timeline.clone();
        if counts.iter().sum::<u64>() == 0 && self.n > 0 {
            let (r, f) = self.classify();
            counts[r as usize] += 1;
            max_freq = f;
            timeline.push(self.span(r, f));
        }
        let total: u64 = counts.iter().sum();
        let fractions = std::array::from_fn(|i| if total > 0 { counts[i] as f64 / total as f64 } else { 0.0 });
        // most windows; on a tie the later (more severe) regime of Regime::ALL
        let dominant = Regime::ALL.iter().copied().max_by_key(|r| counts[*r as usize]).unwrap_or(Regime::Free);
        let dominant = if total == 0 { Regime::Free } else { dominant };
        WhirlSummary { windows: total, fractions, dominant, max_whirl_frequency_hz: max_freq, timeline }
    }
}

/// Appends a window's span, merging it into the last one when the regime (and a partial rub's
/// lock) is the same.
fn push_span(timeline: &mut Vec<RegimeSpan>, w: RegimeSpan) {
    match timeline.last_mut() {
        Some(last) if last.regime == w.regime && last.lock == w.lock => {
            last.end_s = w.end_s;
            last.touches += w.touches;
            last.spin_revolutions += w.spin_revolutions;
            last.max_whirl_frequency_hz = last.max_whirl_frequency_hz.max(w.max_whirl_frequency_hz);
            last.net_revolutions += w.net_revolutions;
            last.max_growth_rate_per_s = match (last.max_growth_rate_per_s, w.max_growth_rate_per_s) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (a, b) => a.or(b),
            };
        }
        _ => timeline.push(w),
    }
}

/// Revolutions kept for [`Whirl::growing_backward_whirl`].
pub const RECENT_REVOLUTIONS: usize = 64;

/// One whirl revolution in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Revolution {
    /// Time the orbit angle completed the revolution, s.
    end: f64,
    /// Time of the largest normal force in it, s.
    t_peak: f64,
    /// That force, N (> 0).
    peak: f64,
    /// Against the spin.
    backward: bool,
}

/// Least-squares slope of ln(peak force) against the time of the peak, 1/s; `None` for fewer
/// than 3 revolutions.
fn growth_rate<'a>(revs: impl Iterator<Item = &'a Revolution>) -> Option<f64> {
    let pts: Vec<(f64, f64)> = revs.map(|r| (r.t_peak, r.peak.ln())).collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mt, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}
