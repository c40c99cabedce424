//! Automatic choice between the explicit [`Dopri5`] and the linearly implicit [`RosW`], by the
//! work each takes to advance the same system.
//!
//! A drop changes character while it runs: a bouncing rotor's steps are set by the accuracy of
//! the bending modes ringing after each impact, where the explicit order-5 method takes fewer
//! and cheaper steps; a rotor rolling in contact (rocking, forward or backward whirl) makes the
//! regularised friction stiff, where only the implicit method keeps large steps. On the thesis
//! rig (issue 11, BENCHMARKS.md) DOPRI5 ran the bouncing 4 119 r/min drop in 0.61 s against
//! RosW's 1.40 s, RosW the rolling 5 547 r/min forward whirl in 1.00 s against 1.31 s, and
//! RosW with the rotor-level race drag's backward whirl ~30× faster.
//!
//! The policy, deterministic (it counts steps, never reads a clock). DOPRI5 hands over to RosW
//! when its own stiffness detection (Hairer's test: 15 accepted steps in a row limited by
//! stability, [`Dopri5::stiff`]) has held for a whole [`WINDOW`]: a rotor rolling in contact.
//! The contacts of a bouncing rotor are stiff too, but each lasts well under a millisecond, and
//! DOPRI5 crosses them in small steps for less work than a hand-over. A trial of DOPRI5 after
//! RosW ends at its first stiffness detection, and each failed trial doubles the wait before
//! the next (up to [`MAX_BACKOFF`]×), so a drop that stays stiff (a rolling whirl) pays little
//! for the trials. RosW hands back to DOPRI5 for a trial every [`PROBE_EVERY`]
//! windows of [`WINDOW`] s of simulated time; the trial ends when DOPRI5 finds the problem
//! stiff again, or when its work per simulated second over a window (attempted steps, a RosW
//! step counted as [`ROSW_STEP_COST`] DOPRI5 steps) exceeds RosW's last by more than
//! 1/[`HYSTERESIS`]. A switch restarts the other integrator at the current point with the step
//! size of the one it replaces, as an event does; dense output and the last step are always
//! the active integrator's.

use super::{Dopri5, LinearlyImplicit, RosW, StepEnd, StepError, StepStats, Stepper};

/// Length of a work window, s of simulated time.
pub const WINDOW: f64 = 0.02;
/// RosW's windows before it lets DOPRI5 try again.
pub const PROBE_EVERY: u32 = 10;
/// Largest factor by which failed trials stretch the wait.
pub const MAX_BACKOFF: u32 = 16;
/// Cost of one attempted RosW step in DOPRI5 steps (measured on the thesis rig: 5.7 µs against
/// 4.2 µs per attempted step, issue 11).
pub const ROSW_STEP_COST: f64 = 1.35;
/// The probed method takes over when its work per second is below this fraction of the
/// incumbent's.
pub const HYSTERESIS: f64 = 0.9;

/// Which integrator is stepping.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Active {
    Explicit,
    Implicit,
}

/// The two integrators and the policy's state.
pub struct Switching {
    pub explicit: Dopri5,
    pub implicit: RosW,
    active: Active,
    /// Switch before the next step.
    pending: bool,
    /// Start of the current window and the active integrator's attempted steps then.
    window_start: f64,
    attempts_start: u64,
    /// RosW's work per simulated second over its last full window.
    incumbent_rate: f64,
    /// RosW's windows since it took over.
    windows: u32,
    /// DOPRI5 has found the problem stiff since this time.
    stiff_since: Option<f64>,
    /// DOPRI5 is on trial (since a hand-over from RosW, for one window).
    trial: bool,
    /// The wait between trials, in windows.
    wait: u32,
    /// Switches made (for the statistics).
    pub switches: u64,
}

impl Switching {
    /// Both integrators at the same point; RosW steps first.
    pub fn new(explicit: Dopri5, implicit: RosW) -> Self {
        let t = implicit.t;
        Switching {
            explicit,
            implicit,
            active: Active::Implicit,
            pending: false,
            window_start: t,
            attempts_start: 0,
            incumbent_rate: f64::INFINITY,
            windows: 0,
            stiff_since: None,
            trial: false,
            wait: PROBE_EVERY,
            switches: 0,
        }
    }

    /// The integrator stepping now.
    pub fn active(&self) -> Active {
        self.active
    }

    fn attempts(&self) -> u64 {
        let s = match self.active {
            Active::Explicit => self.explicit.stats,
            Active::Implicit => self.implicit.stats,
        };
        s.accepted + s.rejected
    }

    fn cost(&self) -> f64 {
        match self.active {
            Active::Explicit => 1.0,
            Active::Implicit => ROSW_STEP_COST,
        }
    }

    /// Closes a window at time `t` and decides whether to switch.
    fn close_window(&mut self, t: f64) {
        let span = t - self.window_start;
        if span < WINDOW {
            return;
        }
        let rate = (self.attempts() - self.attempts_start) as f64 * self.cost() / span;
        self.attempts_start = self.attempts();
        self.window_start = t;
        match self.active {
            Active::Implicit => {
                self.incumbent_rate = rate;
                self.windows += 1;
                if self.windows >= self.wait {
                    self.pending = true;
                }
            }
            Active::Explicit => {
                if rate * HYSTERESIS > self.incumbent_rate {
                    self.fail_trial();
                } else if self.trial {
                    // a whole window without lasting stiffness and for less work: DOPRI5 stays
                    self.trial = false;
                    self.wait = PROBE_EVERY;
                }
            }
        }
    }

    /// DOPRI5's trial failed: back to RosW, and wait twice as long before the next one.
    fn fail_trial(&mut self) {
        self.pending = true;
        if self.trial {
            self.wait = (self.wait * 2).min(PROBE_EVERY * MAX_BACKOFF);
        }
        self.trial = false;
    }

    /// Hands over to the other integrator at the current point.
    fn switch<S: LinearlyImplicit>(&mut self, sys: &S) {
        match self.active {
            Active::Explicit => {
                let (t, h) = (self.explicit.t, self.explicit.step_size());
                Stepper::reset(&mut self.implicit, sys, t, &self.explicit.y);
                self.implicit.set_step_size(h);
                self.active = Active::Implicit;
            }
            Active::Implicit => {
                let (t, h) = (self.implicit.t, self.implicit.step_size());
                self.explicit.reset(t, &self.implicit.y);
                self.explicit.set_step_size(h);
                self.active = Active::Explicit;
                self.trial = true;
            }
        }
        self.pending = false;
        self.switches += 1;
        self.windows = 0;
        self.stiff_since = None;
        self.attempts_start = self.attempts();
        self.window_start = self.implicit.t.max(self.explicit.t);
    }
}

impl<S: LinearlyImplicit> Stepper<S> for Switching {
    fn t(&self) -> f64 {
        match self.active {
            Active::Explicit => self.explicit.t,
            Active::Implicit => self.implicit.t,
        }
    }
    fn y(&self) -> &[f64] {
        match self.active {
            Active::Explicit => &self.explicit.y,
            Active::Implicit => &self.implicit.y,
        }
    }
    fn stats(&self) -> StepStats {
        let (a, b) = (self.explicit.stats, self.implicit.stats);
        StepStats {
            accepted: a.accepted + b.accepted,
            rejected: a.rejected + b.rejected,
            rhs_evaluations: a.rhs_evaluations + b.rhs_evaluations,
            events: a.events + b.events,
            jacobians: a.jacobians + b.jacobians,
            factorisations: a.factorisations + b.factorisations,
        }
    }
    fn step(&mut self, sys: &mut S, t_limit: f64) -> Result<StepEnd, StepError> {
        if self.pending {
            self.switch(sys);
        }
        let end = match self.active {
            Active::Explicit => {
                let end = self.explicit.step(sys, t_limit)?;
                let t = end.t();
                if self.explicit.stiff() {
                    let since = *self.stiff_since.get_or_insert(self.explicit.last_step_start());
                    if self.trial {
                        self.fail_trial();
                    } else if t - since >= WINDOW {
                        self.pending = true;
                    }
                } else {
                    self.stiff_since = None;
                }
                end
            }
            Active::Implicit => self.implicit.step(sys, t_limit)?,
        };
        self.close_window(end.t());
        Ok(end)
    }
    fn dense(&self, t: f64, out: &mut [f64]) {
        match self.active {
            Active::Explicit => self.explicit.dense(t, out),
            Active::Implicit => self.implicit.dense(t, out),
        }
    }
    fn reset(&mut self, sys: &S, t: f64, y: &[f64]) {
        match self.active {
            Active::Explicit => self.explicit.reset(t, y),
            Active::Implicit => Stepper::reset(&mut self.implicit, sys, t, y),
        }
    }
    fn last_step_start(&self) -> f64 {
        match self.active {
            Active::Explicit => self.explicit.last_step_start(),
            Active::Implicit => self.implicit.last_step_start(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{OdeSystem, StepSettings};

    /// y₀' = −λ(t)·(y₀ − cos t), y₁' = y₂, y₂' = −ω²·y₁: a slow forced state whose relaxation
    /// rate λ is 1e6 1/s (stiff) for t in [0.3, 0.6) and 1 1/s otherwise, beside a smooth
    /// oscillator that sets the accuracy steps.
    struct Phased;
    const OMEGA: f64 = 20.0;
    fn lambda(t: f64) -> f64 {
        if (0.3..0.6).contains(&t) {
            1e6
        } else {
            1.0
        }
    }
    impl OdeSystem for Phased {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -lambda(t) * (y[0] - t.cos());
            dy[1] = y[2];
            dy[2] = -OMEGA * OMEGA * y[1];
        }
    }
    impl LinearlyImplicit for Phased {
        fn implicit_states(&self) -> Vec<usize> {
            vec![0]
        }
        fn jacobian(&mut self, t: f64, _y: &[f64], _f: &[f64], jac: &mut [f64]) {
            jac[0] = -lambda(t);
        }
    }

    fn run(until: f64) -> (Switching, Vec<(f64, Active)>) {
        let settings = StepSettings { atol: vec![1e-9; 3], h_max: 1e-2, ..Default::default() };
        let y0 = [1.0, 1.0, 0.0];
        let mut s = Switching::new(Dopri5::new(settings.clone(), 0.0, &y0), RosW::new(settings, 0.0, &y0, vec![0], 0));
        let mut log = Vec::new();
        let mut sys = Phased;
        while Stepper::<Phased>::t(&s) < until {
            let t = s.step(&mut sys, until).unwrap().t();
            log.push((t, s.active()));
        }
        (s, log)
    }

    /// RosW starts; DOPRI5 takes over at its first trial (after 10 windows, 0.2 s) while the
    /// system is smooth, hands back within a window of the stiff phase, fails its trial inside
    /// it (the wait doubles to 0.4 s), and takes over again after it; the solution stays
    /// accurate through the hand-overs (the oscillator to 1e-5 of its amplitude).
    #[test]
    fn explicit_while_smooth_implicit_while_stiff() {
        let (s, log) = run(1.3);
        let share = |a: f64, b: f64, m: Active| {
            let sel: Vec<_> = log.iter().filter(|(t, _)| *t > a && *t < b).collect();
            sel.iter().filter(|(_, x)| *x == m).count() as f64 / sel.len().max(1) as f64
        };
        assert!(share(0.0, 0.2, Active::Implicit) == 1.0, "RosW first");
        assert!(share(0.21, 0.3, Active::Explicit) > 0.9, "smooth phase");
        assert!(share(0.33, 0.6, Active::Implicit) > 0.9, "stiff phase");
        assert!(share(1.0, 1.3, Active::Explicit) > 0.9, "smooth again");
        assert!(s.switches >= 4, "{}", s.switches);
        let y = Stepper::<Phased>::y(&s);
        let t: f64 = 1.3;
        assert!((y[1] - (OMEGA * t).cos()).abs() < 1e-5, "{}", y[1]);
        // the same run twice is the same run, bit for bit
        let (s2, log2) = run(1.3);
        assert_eq!(log, log2);
        assert_eq!(Stepper::<Phased>::y(&s2), y);
    }

    /// In the stiff phase the forced state follows cos t (up to sin t/λ) with RosW's steps.
    #[test]
    fn stiff_phase_is_followed() {
        let (s, _) = run(0.55);
        let y = Stepper::<Phased>::y(&s);
        let t: f64 = 0.55;
        assert!((y[0] - (t.cos() + t.sin() / 1e6)).abs() < 1e-6, "{} vs {}", y[0], t.cos());
    }
}
