//! Impulse of the contact force (5.1) and impulse per second (5.2).

/// Accumulates I = ∫F dt (5.1) by the trapezoidal rule over the samples pushed, and
/// I/t_total (5.2) with t_total the time the record covers.
#[derive(Debug, Clone, Default)]
pub struct Impulse {
    last: Option<(f64, f64)>,
    first_t: Option<f64>,
    integral: f64,
}

impl Impulse {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the sample (t s, F N).
    pub fn push(&mut self, t: f64, force: f64) {
        if let Some((t0, f0)) = self.last {
            self.integral += 0.5 * (force + f0) * (t - t0);
        } else {
            self.first_t = Some(t);
        }
        self.last = Some((t, force));
    }

    /// I, N·s (5.1).
    pub fn impulse(&self) -> f64 {
        self.integral
    }

    /// Duration covered, s.
    pub fn duration(&self) -> f64 {
        match (self.first_t, self.last) {
            (Some(a), Some((b, _))) => b - a,
            _ => 0.0,
        }
    }

    /// I/t_total, N (5.2); 0 for a record of one sample.
    pub fn per_second(&self) -> f64 {
        let d = self.duration();
        if d > 0.0 {
            self.integral / d
        } else {
            0.0
        }
    }
}
