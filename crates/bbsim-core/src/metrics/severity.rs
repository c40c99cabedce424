//! All the severity figures of one backup bearing, from one pass over its record.

use crate::figures::{Figure, Figures};

use super::{
    Impulse, Regime, REGIMES, Rdq, RdqParams, RdqResult, Vval, VvalClass, VvalResult, Whirl, WhirlDiagnosis, WhirlParams, WhirlSummary,
};

/// Settings of the severity figures of one bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeverityParams {
    /// Radial clearance c, m.
    pub clearance: f64,
    /// Sampling rate fs, Hz. Default 10 kHz.
    pub fs: f64,
    /// Window of Vval, samples. Default 1 000.
    pub vval_window: usize,
    /// Window of Vvala, samples. Default 60 000.
    pub vvala_window: usize,
    /// Whirl analysis (its window defaults to 1 000 samples).
    pub whirl: WhirlParams,
    /// RDQ needs the bearing's stiffness, damping, rated speed and F_max and the rotor mass;
    /// `None` leaves it out.
    pub rdq: Option<RdqParams>,
}

impl SeverityParams {
    /// Defaults of the thesis (fs 10 kHz, n = 1 000 and 60 000) for clearance `c` and a rotor
    /// spinning with sign `spin_sign`; no RDQ.
    pub fn new(clearance: f64, spin_sign: f64) -> Self {
        let fs = 10_000.0;
        SeverityParams {
            clearance,
            fs,
            vval_window: 1000,
            vvala_window: 60_000,
            whirl: WhirlParams::new(clearance, fs, spin_sign),
            rdq: None,
        }
    }
}

/// The figures (thesis chapter 5) of one bearing's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Severity {
    /// Impulse (5.1), N·s, when the contact force was given.
    pub impulse_n_s: Option<f64>,
    /// Impulse per second (5.2), N.
    pub impulse_per_second_n: Option<f64>,
    /// RDQ (5.9) and its parts, when its parameters were given.
    pub rdq: Option<RdqResult>,
    /// Vval (n = `vval_window`).
    pub vval: VvalResult,
    /// Vvala (n = `vvala_window`).
    pub vvala: VvalResult,
    /// Class of Vval (Table 6; meant for n = 1 000 at 10 kHz).
    pub vval_class: VvalClass,
    pub whirl: WhirlSummary,
    /// Samples in the record.
    pub samples: u64,
}

/// The accumulator of all figures of one bearing.
#[derive(Debug, Clone)]
pub struct BearingSeverity {
    impulse: Option<Impulse>,
    rdq: Option<Rdq>,
    vval: Vval,
    vvala: Vval,
    whirl: Whirl,
    samples: u64,
}

impl BearingSeverity {
    pub fn new(p: &SeverityParams) -> Self {
        BearingSeverity {
            impulse: None,
            rdq: p.rdq.map(Rdq::new),
            vval: Vval::new(p.clearance, p.fs, p.vval_window),
            vvala: Vval::new(p.clearance, p.fs, p.vvala_window),
            whirl: Whirl::new(WhirlParams { clearance: p.clearance, fs: p.fs, ..p.whirl }),
            samples: 0,
        }
    }

    /// Adds one sample: time t (s), rotor centre (x, y) relative to the bearing centre (m),
    /// rotor speed (rad/s), and the contact force (N) when it is known (simulations).
    pub fn push(&mut self, t: f64, x: f64, y: f64, speed: f64, normal_force: Option<f64>) {
        if let Some(f) = normal_force {
            self.impulse.get_or_insert_with(Impulse::new).push(t, f);
        }
        if let Some(r) = &mut self.rdq {
            r.push(x, y, speed);
        }
        self.vval.push(x, y);
        self.vvala.push(x, y);
        self.whirl.push_sample(t, x, y, speed, normal_force);
        self.samples += 1;
    }

    /// A growing backward whirl or whip at the end of the record so far
    /// ([`Whirl::growing_backward_whirl`]).
    pub fn growing_backward_whirl(&self) -> Option<WhirlDiagnosis> {
        self.whirl.growing_backward_whirl()
    }

    /// The figures so far.
    pub fn result(&self) -> Severity {
        let vval = self.vval.result();
        Severity {
            impulse_n_s: self.impulse.as_ref().map(Impulse::impulse),
            impulse_per_second_n: self.impulse.as_ref().map(Impulse::per_second),
            rdq: self.rdq.as_ref().map(Rdq::result),
            vval,
            vvala: self.vvala.result(),
            vval_class: VvalClass::of(vval.vval),
            whirl: self.whirl.summary(),
            samples: self.samples,
        }
    }
}

/// Impulse (5.1), N·s.
pub const IMPULSE: Figure = Figure::number("impulse_n_s", "N·s", "impulse (5.1)", 2);
/// Impulse per second (5.2), N.
pub const IMPULSE_PER_SECOND: Figure = Figure::number("impulse_per_second_n", "N", "impulse per second (5.2)", 0);
/// RDQ (5.9) on its Table 5 scale.
pub const RDQ: Figure = Figure::number("rdq", "", "RDQ (5.9)", 1);
/// The RDQ's class (Table 5).
pub const RDQ_CLASS: Figure = Figure::class("rdq_class", "RDQ class (Table 5)");
/// Vval (5.15), n = `vval_window` (1 000).
pub const VVAL: Figure = Figure::number("vval", "1/s", "Vval (5.15), n = 1 000", 1);
/// Vval's class (Table 6).
pub const VVAL_CLASS: Figure = Figure::class("vval_class", "Vval class (Table 6)");
/// Vvala, n = `vvala_window` (60 000).
pub const VVALA: Figure = Figure::number("vvala", "1/s", "Vvala, n = 60 000", 1);
/// The regime of the most whirl windows.
pub const DOMINANT_REGIME: Figure = Figure::class("dominant_regime", "whirl (dominant regime)");
/// The fraction of the whirl windows in each regime, in the order of [`Regime::ALL`].
pub const REGIME_FRACTIONS: [Figure; REGIMES] = [
    Figure::number("free_fraction", "", "free (share of the windows)", 3).shown(100.0, "%", 0),
    Figure::number("rocking_fraction", "", "rocking (share of the windows)", 3).shown(100.0, "%", 0),
    Figure::number("bouncing_fraction", "", "bouncing (share of the windows)", 3).shown(100.0, "%", 0),
    Figure::number("partial_rub_fraction", "", "partial rub (share of the windows)", 3).shown(100.0, "%", 0),
    Figure::number("forward_whirl_fraction", "", "forward whirl (share of the windows)", 3).shown(100.0, "%", 0),
    Figure::number("backward_whirl_fraction", "", "backward whirl (share of the windows)", 3).shown(100.0, "%", 0),
    Figure::number("whip_fraction", "", "whip (share of the windows)", 3).shown(100.0, "%", 0),
];
/// The largest whirl frequency of a whirl window, Hz.
pub const MAX_WHIRL_FREQUENCY: Figure = Figure::number("max_whirl_frequency_hz", "Hz", "max whirl frequency", 1);

/// Writes the severity figures of a record (`None`: no samples in its span, every figure
/// without a value), under the owner `out` has: the same names for a drop's bearing and for
/// a measured record.
pub fn severity_figures(sv: Option<&Severity>, out: &mut Figures) {
    let rdq = sv.and_then(|s| s.rdq);
    out.number(&IMPULSE, sv.and_then(|s| s.impulse_n_s));
    out.number(&IMPULSE_PER_SECOND, sv.and_then(|s| s.impulse_per_second_n));
    out.number(&RDQ, rdq.map(|r| r.rdq));
    out.class(&RDQ_CLASS, rdq.map(|r| r.class().key()));
    out.number(&VVAL, sv.map(|s| s.vval.vval));
    out.class(&VVAL_CLASS, sv.map(|s| s.vval_class.key()));
    out.number(&VVALA, sv.map(|s| s.vvala.vval));
    out.class(&DOMINANT_REGIME, sv.map(|s| s.whirl.dominant.key()));
    for (f, r) in REGIME_FRACTIONS.iter().zip(Regime::ALL) {
        out.number(f, sv.map(|s| s.whirl.fraction(r)));
    }
    out.number(&MAX_WHIRL_FREQUENCY, sv.map(|s| s.whirl.max_whirl_frequency_hz));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fractions' keys follow the regimes' own.
    #[test]
    fn regime_fraction_keys() {
        for (f, r) in REGIME_FRACTIONS.iter().zip(Regime::ALL) {
            assert_eq!(f.key, format!("{}_fraction", r.key()));
        }
    }

    /// Without samples every figure is written, none with a value.
    #[test]
    fn names_without_a_record() {
        let mut f = Figures::new();
        severity_figures(None, &mut f);
        assert_eq!(f.len(), 16);
        assert!(f.iter().all(|e| e.value == crate::figures::Value::None));
    }
}
