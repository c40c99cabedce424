//! Dormand–Prince 5(4) explicit Runge–Kutta with adaptive steps, dense output and event
//! location (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4–II.6; the DOPRI5 code).
//!
//! Works in place on buffers it owns; the system writes its derivative into a slice.

use super::step_control::{check_finite, error_norm, Trial, Verdict};
use super::{OdeSystem, StepEnd, StepError, StepSettings, StepStats, Stepper};

/// The integrator state: the current point, the last step for dense output, the stage buffers.
///
/// The harmonic oscillator y₁' = y₂, y₂' = −y₁ from (1, 0) to t = 2, against cos t, with the
/// dense output inside the last step:
///
/// ```
/// use bbsim_core::integrate::{Dopri5, OdeSystem, StepEnd, StepSettings};
///
/// struct Oscillator;
/// impl OdeSystem for Oscillator {
///     fn dim(&self) -> usize {
///         2
///     }
///     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
///         dy[0] = y[1];
///         dy[1] = -y[0];
///     }
/// }
///
/// let settings = StepSettings { rtol: 1e-9, atol: vec![1e-12; 2], h_max: 1.0, ..StepSettings::default() };
/// let mut ig = Dopri5::new(settings, 0.0, &[1.0, 0.0]);
/// while let StepEnd::Accepted { .. } = ig.step(&mut Oscillator, 2.0).unwrap() {}
/// assert_eq!(ig.t, 2.0);
/// assert!((ig.y[0] - 2f64.cos()).abs() < 1e-8);
/// let (t0, mut y) = (ig.last_step_start(), [0.0; 2]);
/// let tm = 0.5 * (t0 + 2.0);
/// ig.dense(tm, &mut y);
/// assert!((y[0] - tm.cos()).abs() < 1e-8);
/// ```
pub struct Dopri5 {
    pub settings: StepSettings,
    pub stats: StepStats,
    /// Current time and state.
    pub t: f64,
    pub y: Vec<f64>,
    h: f64,
    k: [Vec<f64>; 7],
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    // dense output of the last accepted step [t_old, t_old + h_old]
    t_old: f64,
    h_old: f64,
    rcont: [Vec<f64>; 5],
    fsal_valid: bool,
    /// Hairer's stiffness detection (DOPRI5 code, *Solving ODEs II*, IV.2): accepted steps in a
    /// row with h·ρ > 3.25 (ρ the local Lipschitz estimate ‖k7 − k6‖/‖y7 − y6‖), and without.
    stiff_steps: u32,
    nonstiff_steps: u32,
}

/// h·ρ above which a step counts as limited by stability (the edge of DOPRI5's stability region
/// on the negative real axis is 3.3).
const STIFF_H_RHO: f64 = 3.25;
/// Stability-limited steps in a row that declare the problem stiff (15 in Hairer's code).
const STIFF_STEPS: u32 = 15;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

impl Dopri5 {
    /// An integrator at (t0, y0).
    pub fn new(settings: StepSettings, t0: f64, y0: &[f64]) -> Self {
        let n = y0.len();
        assert_eq!(settings.atol.len(), n, "one absolute tolerance per state");
        let z = || vec![0.0; n];
        Dopri5 {
            h: settings.h_initial,
            settings,
            stats: StepStats::default(),
            t: t0,
            y: y0.to_vec(),
            k: [z(), z(), z(), z(), z(), z(), z()],
            y_stage: z(),
            y_new: z(),
            t_old: t0,
            h_old: 0.0,
            rcont: [z(), z(), z(), z(), z()],
            fsal_valid: false,
            stiff_steps: 0,
            nonstiff_steps: 0,
        }
    }

    /// The last accepted steps were limited by stability, not accuracy (`STIFF_STEPS` (15) in a
    /// row with h·ρ > `STIFF_H_RHO` (3.25)): an implicit method would take larger steps.
    pub fn stiff(&self) -> bool {
        self.stiff_steps >= STIFF_STEPS
    }

    /// The current step-size proposal, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Sets the next step's trial size, s (a hand-over from another integrator).
    pub fn set_step_size(&mut self, h: f64) {
        if h.is_finite() && h > 0.0 {
            self.h = h;
        }
    }

    /// Restarts from a new point (after an event or a change of the equations).
    pub fn reset(&mut self, t: f64, y: &[f64]) {
        self.t = t;
        self.y.copy_from_slice(y);
        self.fsal_valid = false;
        self.stiff_steps = 0;
        self.nonstiff_steps = 0;
    }

    /// Takes one accepted step of at most `t_limit − t`; says where it ended.
    pub fn step<S: OdeSystem>(&mut self, sys: &mut S, t_limit: f64) -> Result<StepEnd, StepError> {
        let n = self.y.len();
        if !self.fsal_valid {
            sys.rhs(self.t, &self.y, &mut self.k[0]);
            self.stats.rhs_evaluations += 1;
            check_finite(self.t, &self.k[0], |i| i)?;
            self.fsal_valid = true;
        }
        loop {
            let trial = Trial::new(&self.settings, self.h, self.t, t_limit)?;
            let (t, h) = (trial.t, trial.h);
            let y = &self.y[..n];
            let [k1, k2, k3, k4, k5, k6, k7] = self.k.each_mut().map(|k| &mut k[..n]);
            let ys = &mut self.y_stage[..n];
            // the stages: ys = y + h·Σ a_ij·k_j (zipped slices of one length: no bounds checks)
            for (ys, (y, k1)) in ys.iter_mut().zip(y.iter().zip(k1.iter())) {
                *ys = y + h * A21 * k1;
            }
            sys.rhs(t + C2 * h, ys, k2);
            for (i, ys) in ys.iter_mut().enumerate() {
                *ys = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
            }
            sys.rhs(t + C3 * h, ys, k3);
            for (i, ys) in ys.iter_mut().enumerate() {
                *ys = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
            }
            sys.rhs(t + C4 * h, ys, k4);
            for (i, ys) in ys.iter_mut().enumerate() {
                *ys = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
            }
            sys.rhs(t + C5 * h, ys, k5);
            for (i, ys) in ys.iter_mut().enumerate() {
                *ys = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
            }
            sys.rhs(t + h, ys, k6);
            let yn = &mut self.y_new[..n];
            for (i, yn) in yn.iter_mut().enumerate() {
                *yn = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
            }
            sys.rhs(t + h, yn, k7);
            self.stats.rhs_evaluations += 6;
            // error estimate of the embedded order 4: it scales with h⁵
            let err = error_norm(&self.settings, y, yn, |i| {
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
            });
            let finite = yn.iter().chain(k7.iter()).all(|v| v.is_finite());
            match trial.judge(&self.settings, 5.0, err, finite, &mut self.h, &mut self.stats) {
                Verdict::Rejected => continue,
                Verdict::Diverged => {
                    let i = yn.iter().position(|v| !v.is_finite()).unwrap_or(0);
                    return Err(StepError::NotFinite { t, index: i });
                }
                Verdict::Accepted => {}
            }
            // stiffness: h·ρ with ρ ≈ ‖f(y7) − f(y6)‖/‖y7 − y6‖ (stages 6 and 7 are both at t + h)
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..n {
                num += (k7[i] - k6[i]) * (k7[i] - k6[i]);
                den += (yn[i] - ys[i]) * (yn[i] - ys[i]);
            }
            if den > 0.0 && h * (num / den).sqrt() > STIFF_H_RHO {
                self.nonstiff_steps = 0;
                self.stiff_steps += 1;
            } else {
                self.nonstiff_steps += 1;
                if self.nonstiff_steps >= 6 {
                    self.stiff_steps = 0;
                }
            }
            // dense output coefficients of this step
            let [r0, r1, r2, r3, r4] = self.rcont.each_mut().map(|r| &mut r[..n]);
            for i in 0..n {
                let ydiff = yn[i] - y[i];
                let bspl = h * k1[i] - ydiff;
                r0[i] = y[i];
                r1[i] = ydiff;
                r2[i] = bspl;
                r3[i] = ydiff - h * k7[i] - bspl;
                r4[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            }
            self.t_old = t;
            self.h_old = h;
            let end = trial.end();
            self.t = end.t();
            std::mem::swap(&mut self.y, &mut self.y_new);
            self.k.swap(0, 6); // FSAL
            return Ok(end);
        }
    }

    /// The state at time `t` inside the last accepted step (5th-order-accurate dense output).
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        let th = if self.h_old > 0.0 { ((t - self.t_old) / self.h_old).clamp(0.0, 1.0) } else { 1.0 };
        let th1 = 1.0 - th;
        let n = out.len();
        let [r0, r1, r2, r3, r4] = self.rcont.each_ref().map(|r| &r[..n]);
        for (i, o) in out.iter_mut().enumerate() {
            *o = r0[i] + th * (r1[i] + th1 * (r2[i] + th * (r3[i] + th1 * r4[i])));
        }
    }

    /// Start of the last accepted step.
    pub fn last_step_start(&self) -> f64 {
        self.t_old
    }
}

impl<S: OdeSystem> Stepper<S> for Dopri5 {
    fn t(&self) -> f64 {
        self.t
    }
    fn y(&self) -> &[f64] {
        &self.y
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
    fn step(&mut self, sys: &mut S, t_limit: f64) -> Result<StepEnd, StepError> {
        Dopri5::step(self, sys, t_limit)
    }
    fn dense(&self, t: f64, out: &mut [f64]) {
        Dopri5::dense(self, t, out)
    }
    fn reset(&mut self, _sys: &S, t: f64, y: &[f64]) {
        Dopri5::reset(self, t, y)
    }
    fn last_step_start(&self) -> f64 {
        Dopri5::last_step_start(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::locate_root;

    struct Oscillator {
        w: f64,
    }
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -self.w * self.w * y[0];
        }
    }

    fn run(rtol: f64) -> (f64, StepStats) {
        let settings =
            StepSettings { rtol, atol: vec![rtol * 1e-3; 2], h_max: 1.0, h_initial: 1e-4, ..Default::default() };
        let mut sys = Oscillator { w: 10.0 };
        let mut ig = Dopri5::new(settings, 0.0, &[1.0, 0.0]);
        while ig.t < 3.0 {
            ig.step(&mut sys, 3.0).unwrap();
        }
        ((ig.y[0] - (30.0f64).cos()).abs(), ig.stats)
    }

    #[test]
    fn oscillator_error_scales_with_tolerance() {
        let (e1, s1) = run(1e-6);
        let (e2, s2) = run(1e-9);
        assert!(e1 < 1e-4 && e2 < 1e-7, "errors {e1}, {e2}");
        assert!(e2 < e1 / 100.0);
        // 5th order: steps grow by about 1000^(1/5) ≈ 4 for 1000× tighter tolerance
        assert!(s2.accepted > 2 * s1.accepted);
    }

    #[test]
    fn dense_output_is_accurate_inside_steps() {
        let settings =
            StepSettings { rtol: 1e-8, atol: vec![1e-11; 2], h_max: 1.0, h_initial: 1e-3, ..Default::default() };
        let mut sys = Oscillator { w: 3.0 };
        let mut ig = Dopri5::new(settings, 0.0, &[1.0, 0.0]);
        let mut out = [0.0; 2];
        let mut worst: f64 = 0.0;
        while ig.t < 2.0 {
            let t0 = ig.t;
            let t1 = ig.step(&mut sys, 2.0).unwrap().t();
            for j in 1..10 {
                let t = t0 + (t1 - t0) * j as f64 / 10.0;
                ig.dense(t, &mut out);
                worst = worst.max((out[0] - (3.0 * t).cos()).abs());
            }
        }
        assert!(worst < 1e-7, "dense output error {worst}");
    }

    #[test]
    fn root_location() {
        let r = locate_root(|t| t * t - 2.0, 1.0, 2.0, -1.0, 2.0, 1e-12);
        assert!((r - 2f64.sqrt()).abs() < 1e-11);
    }
}
