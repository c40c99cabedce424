//! Whirl of the orbit, window by window: forward or backward relative to the spin, its
//! frequency, and the regime of the rotor motion (Tables 5 and 6 name them: rocking, bouncing,
//! forward whirl, backward whirl).
//!
//! Each window of n samples is classed by what the rotor centre did in it:
//! - **free**: it never reached the clearance (levitated, or in flight after the failure);
//! - **forward / backward whirl**: the orbit angle turned by a full revolution or more, in (or
//!   against) the spin direction; the whirl frequency is the net angle over the window's time;
//! - **bouncing**: less than a revolution, and two or more impacts (arrivals at the clearance);
//! - **rocking**: less than a revolution, at most one impact (the rotor swings in the bottom).
//!
//! "At the clearance" is a radius of at least `contact_fraction`·c (default 0.98: measured
//! clearance circles are not exact).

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
    /// +1 for counter-clockwise spin, −1 for clockwise.
    pub spin_sign: f64,
}

impl WhirlParams {
    pub fn new(clearance: f64, fs: f64, spin_sign: f64) -> Self {
        WhirlParams { clearance, fs, window: 1000, contact_fraction: 0.98, spin_sign }
    }
}

/// The motion of one window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Regime {
    Free,
    Rocking,
    Bouncing,
    ForwardWhirl,
    BackwardWhirl,
}

impl Regime {
    pub const ALL: [Regime; 5] =
        [Regime::Free, Regime::Rocking, Regime::Bouncing, Regime::ForwardWhirl, Regime::BackwardWhirl];

    /// A short machine-readable name.
    pub fn key(self) -> &'static str {
        match self {
            Regime::Free => "free",
            Regime::Rocking => "rocking",
            Regime::Bouncing => "bouncing",
            Regime::ForwardWhirl => "forward_whirl",
            Regime::BackwardWhirl => "backward_whirl",
        }
    }
}

/// The whirl figures of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct WhirlSummary {
    /// Windows classed (complete ones; a record shorter than one window is one window).
    pub windows: u64,
    /// Fraction of the windows in each regime, in the order of [`Regime::ALL`].
    pub fractions: [f64; 5],
    /// The regime of the most windows (the more severe one on a tie); `Free` for no windows.
    pub dominant: Regime,
    /// Largest whirl frequency of a whirl window, Hz (0 without whirl).
    pub max_whirl_frequency_hz: f64,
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
    // window in progress
    n: usize,
    turned: f64,
    touching: usize,
    impacts: usize,
    // totals
    counts: [u64; 5],
    max_freq: f64,
}

impl Whirl {
    pub fn new(params: WhirlParams) -> Self {
        Whirl {
            p: WhirlParams { window: params.window.max(1), ..params },
            last_raw: None,
            was_touching: false,
            n: 0,
            turned: 0.0,
            touching: 0,
            impacts: 0,
            counts: [0; 5],
            max_freq: 0.0,
        }
    }

    /// Adds the rotor centre (x, y), m, relative to the bearing centre.
    pub fn push(&mut self, x: f64, y: f64) {
        let raw = y.atan2(x);
        if let Some(last) = self.last_raw {
            self.turned += wrap(raw - last);
        }
        self.last_raw = Some(raw);
        let touching = x.hypot(y) >= self.p.contact_fraction * self.p.clearance;
        if touching {
            self.touching += 1;
            if !self.was_touching {
                self.impacts += 1;
            }
        }
        self.was_touching = touching;
        self.n += 1;
        if self.n == self.p.window {
            let (r, f) = self.classify();
            self.counts[r as usize] += 1;
            self.max_freq = self.max_freq.max(f);
            self.n = 0;
            self.turned = 0.0;
            self.touching = 0;
            self.impacts = 0;
        }
    }

    /// The regime of the window in progress and its whirl frequency (Hz, 0 if not whirl).
    fn classify(&self) -> (Regime, f64) {
        if self.touching == 0 {
            return (Regime::Free, 0.0);
        }
        let revolutions = self.turned.abs() / std::f64::consts::TAU;
        if revolutions >= 1.0 {
            let duration = self.n as f64 / self.p.fs;
            let f = revolutions / duration;
            let forward = self.turned * self.p.spin_sign > 0.0;
            return (if forward { Regime::ForwardWhirl } else { Regime::BackwardWhirl }, f);
        }
        if self.impacts >= 2 {
            (Regime::Bouncing, 0.0)
        } else {
            (Regime::Rocking, 0.0)
        }
    }

    /// The figures so far.
    pub fn summary(&self) -> WhirlSummary {
        let mut counts = self.counts;
        let mut max_freq = self.max_freq;
        if counts.iter().sum::<u64>() == 0 && self.n > 0 {
            let (r, f) = self.classify();
            counts[r as usize] += 1;
            max_freq = f;
        }
        let total: u64 = counts.iter().sum();
        let fractions = std::array::from_fn(|i| if total > 0 { counts[i] as f64 / total as f64 } else { 0.0 });
        // most windows; on a tie the later (more severe) regime of Regime::ALL
        let dominant = Regime::ALL.iter().copied().max_by_key(|r| counts[*r as usize]).unwrap_or(Regime::Free);
        let dominant = if total == 0 { Regime::Free } else { dominant };
        WhirlSummary { windows: total, fractions, dominant, max_whirl_frequency_hz: max_freq }
    }
}
