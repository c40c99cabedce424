//! Dval, Vval and Vvala (5.13–5.15): the path length of the rotor centre per window of n
//! samples, over the clearance radius, times fs/n; Vval is the largest window value. The
//! thesis uses n = 1 000 (Vval) and n = 60 000 (Vvala) at fs = 10 kHz. A circular orbit of
//! radius r at f Hz gives Vval = 2π·f·r/c.

/// Classes of Table 6 (valid for n = 1 000 at fs = 10 kHz).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VvalClass {
    /// 0–90: ideal rocking motion; degradation minimal.
    IdealRocking,
    /// 90–170: rocking motion with minor bouncing; very low.
    RockingMinorBouncing,
    /// 170–250: low-speed forward whirl; low.
    LowSpeedForwardWhirl,
    /// 250–500: high-speed forward whirl or low-speed backward whirl; high.
    HighSpeedForwardOrLowSpeedBackwardWhirl,
    /// Above 500: high-speed backward whirl; destructive.
    HighSpeedBackwardWhirl,
}

impl VvalClass {
    /// The class of a Vval value (Table 6).
    pub fn of(vval: f64) -> VvalClass {
        match vval {
            v if v < 90.0 => VvalClass::IdealRocking,
            v if v < 170.0 => VvalClass::RockingMinorBouncing,
            v if v < 250.0 => VvalClass::LowSpeedForwardWhirl,
            v if v < 500.0 => VvalClass::HighSpeedForwardOrLowSpeedBackwardWhirl,
            _ => VvalClass::HighSpeedBackwardWhirl,
        }
    }

    /// Rotor motion and bearing degradation as Table 6 words them.
    pub fn describe(self) -> (&'static str, &'static str) {
        match self {
            VvalClass::IdealRocking => ("ideal rocking motion", "minimal"),
            VvalClass::RockingMinorBouncing => ("rocking motion with minor bouncing", "very low"),
            VvalClass::LowSpeedForwardWhirl => ("low speed forward whirl", "low"),
            VvalClass::HighSpeedForwardOrLowSpeedBackwardWhirl => {
                ("high speed forward whirl or low speed backward whirl", "high")
            }
            VvalClass::HighSpeedBackwardWhirl => ("high speed backward whirl", "destructive"),
        }
    }

    /// A short machine-readable name.
    pub fn key(self) -> &'static str {
        match self {
            VvalClass::IdealRocking => "ideal_rocking",
            VvalClass::RockingMinorBouncing => "rocking_minor_bouncing",
            VvalClass::LowSpeedForwardWhirl => "low_speed_forward_whirl",
            VvalClass::HighSpeedForwardOrLowSpeedBackwardWhirl => "high_speed_forward_or_low_speed_backward_whirl",
            VvalClass::HighSpeedBackwardWhirl => "high_speed_backward_whirl",
        }
    }
}

/// The result of a Vval calculation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VvalResult {
    /// Vval (5.15), 1/s: the largest window value; for a record shorter than one window, the
    /// value of the whole record (its own length as the window).
    pub vval: f64,
    /// The largest Dval (5.13), dimensionless.
    pub dval: f64,
    /// Complete windows seen.
    pub windows: u64,
    /// The record was shorter than one window (`vval` is then over the whole record).
    pub short_record: bool,
}

/// Incremental Vval (section 5.3.1): push one sample at a time, read the value so far; the
/// work per sample is constant. Windows are consecutive and do not overlap: window k holds the
/// n path increments from sample (k−1)·n to k·n.
#[derive(Debug, Clone)]
pub struct Vval {
    clearance: f64,
    fs: f64,
    n: usize,
    last: Option<[f64; 2]>,
    in_window: usize,
    window_path: f64,
    best_dval: f64,
    windows: u64,
}

impl Vval {
    /// Window of `n` samples (n ≥ 1) at `fs` Hz, clearance radius `clearance` m.
    pub fn new(clearance: f64, fs: f64, n: usize) -> Self {
        Vval { clearance, fs, n: n.max(1), last: None, in_window: 0, window_path: 0.0, best_dval: 0.0, windows: 0 }
    }

    /// Adds the rotor centre (x, y), m.
    #[inline]
    pub fn push(&mut self, x: f64, y: f64) {
        if let Some([x0, y0]) = self.last {
            self.window_path += (x - x0).hypot(y - y0);
            self.in_window += 1;
            if self.in_window == self.n {
                let dval = self.window_path / self.clearance;
                self.best_dval = self.best_dval.max(dval);
                self.windows += 1;
                self.window_path = 0.0;
                self.in_window = 0;
            }
        }
        self.last = Some([x, y]);
    }

    /// Vval so far (5.15). Before the first complete window: the record so far as one window.
    pub fn result(&self) -> VvalResult {
        if self.windows > 0 {
            VvalResult {
                vval: self.best_dval * self.fs / self.n as f64,
                dval: self.best_dval,
                windows: self.windows,
                short_record: false,
            }
        } else {
            let dval = self.window_path / self.clearance;
            let vval = if self.in_window > 0 { dval * self.fs / self.in_window as f64 } else { 0.0 };
            VvalResult { vval, dval, windows: 0, short_record: true }
        }
    }

    /// The path of the window in progress over the clearance: the live Dval.
    pub fn current_dval(&self) -> f64 {
        self.window_path / self.clearance
    }
}

/// Vval of a whole record (x, y in m, sampled at `fs` Hz) with windows of `n` samples.
pub fn vval(x: &[f64], y: &[f64], clearance: f64, fs: f64, n: usize) -> VvalResult {
    let mut v = Vval::new(clearance, fs, n);
    for (a, b) in x.iter().zip(y) {
        v.push(*a, *b);
    }
    v.result()
}
