//! The step-size control both methods share: the trial step (bounded by `h_max`, ending
//! exactly at the limit, `h_min`), the weighted RMS error norm and the accept/reject decision
//! with the next proposal (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4).

use super::{StepEnd, StepError, StepSettings, StepStats};

/// One attempt from t with step h.
#[derive(Debug, Clone, Copy)]
pub(super) struct Trial {
    pub t: f64,
    pub h: f64,
    /// The step ends exactly at `t_limit`.
    pub last: bool,
    t_limit: f64,
}

/// The decision on an attempted step; the next proposal has been set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Verdict {
    Accepted,
    /// Rejected (error too large, or not finite): retry with the new proposal.
    Rejected,
    /// Not finite, and the shrunk step has fallen below `h_min`: diverged.
    Diverged,
}

impl Trial {
    /// The step from t for the proposal `h`: at most `h_max`, shortened (or stretched) to end
    /// exactly at `t_limit` when it would reach it; below `h_min` otherwise, the integration
    /// is stuck.
    pub fn new(s: &StepSettings, h: f64, t: f64, t_limit: f64) -> Result<Trial, StepError> {
        let mut h = h.min(s.h_max);
        let last = t + h >= t_limit;
        if last {
            h = t_limit - t;
        }
        if h < s.h_min && !last {
            return Err(StepError::StepTooSmall { t, h });
        }
        Ok(Trial { t, h, last, t_limit })
    }

    /// The end of the step, once accepted.
    pub fn end(&self) -> StepEnd {
        if self.last {
            StepEnd::ReachedLimit { t: self.t_limit }
        } else {
            StepEnd::Accepted { t: self.t + self.h }
        }
    }

    /// Judges the step by its error norm `err` (the estimate scaling with h^q) and whether
    /// its result is `finite`; sets the next proposal `h_next` and counts the step. A NaN or
    /// infinity shrinks the step by `nonfinite_shrink`; otherwise fac = safety·err^(−1/q)
    /// within [`min_factor`, `max_factor`] and an accepted step (err ≤ 1) moves to h·fac
    /// (a last step only shrinks), a rejected one to h·min(fac, 1).
    pub fn judge(
        &self,
        s: &StepSettings,
        q: f64,
        err: f64,
        finite: bool,
        h_next: &mut f64,
        stats: &mut StepStats,
    ) -> Verdict {
        let h = self.h;
        if !finite || !err.is_finite() {
            // shrink hard; a true divergence ends below h_min
            stats.rejected += 1;
            *h_next = h * s.nonfinite_shrink;
            return if *h_next < s.h_min { Verdict::Diverged } else { Verdict::Rejected };
        }
        let fac = (s.safety * err.powf(-1.0 / q)).clamp(s.min_factor, s.max_factor);
        if err <= 1.0 {
            stats.accepted += 1;
            if !self.last || fac < 1.0 {
                *h_next = h * fac;
            }
            Verdict::Accepted
        } else {
            stats.rejected += 1;
            *h_next = h * fac.min(1.0);
            Verdict::Rejected
        }
    }
}

/// The weighted RMS norm of the error estimate e (e_i = `e(i)`) of a step from y to `y_new`:
/// sqrt(Σ (e_i/sc_i)²/n), sc_i = atol_i + rtol·max(|y_i|, |y_new_i|), over the states whose
/// atol is finite (an infinite atol carries a state without controlling it: it neither limits
/// the steps nor dilutes the others' error).
pub(super) fn error_norm(s: &StepSettings, y: &[f64], y_new: &[f64], e: impl Fn(usize) -> f64) -> f64 {
    let mut err = 0.0;
    let mut n = 0usize;
    for i in 0..y.len() {
        if s.atol[i] == f64::INFINITY {
            continue;
        }
        let sc = s.atol[i] + s.rtol * y[i].abs().max(y_new[i].abs());
        let r = e(i) / sc;
        err += r * r;
        n += 1;
    }
    (err / n.max(1) as f64).sqrt()
}

/// `Err(NotFinite)` at t for the first NaN or infinity of `v` (`index` maps its position to a
/// state).
pub(super) fn check_finite(t: f64, v: &[f64], index: impl Fn(usize) -> usize) -> Result<(), StepError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(p) => Err(StepError::NotFinite { t, index: index(p) }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state with an infinite atol is left out: the norm is that of the others alone.
    #[test]
    fn an_infinite_atol_is_carried_not_controlled() {
        let mut s = settings();
        let (y, e) = ([1.0, 2.0], [3e-9, 7.0]);
        let alone = error_norm(&StepSettings { atol: vec![1e-9], ..s.clone() }, &y[..1], &y[..1], |i| e[i]);
        s.atol[1] = f64::INFINITY;
        assert_eq!(error_norm(&s, &y, &y, |i| e[i]), alone);
    }

    fn settings() -> StepSettings {
        StepSettings { atol: vec![1e-9; 2], ..Default::default() }
    }

    #[test]
    fn trial_is_bounded_and_ends_at_the_limit() {
        let s = settings();
        let tr = Trial::new(&s, 1.0, 0.0, 1.0).unwrap();
        assert_eq!((tr.h, tr.last), (s.h_max, false));
        assert_eq!(tr.end(), StepEnd::Accepted { t: s.h_max });
        let tr = Trial::new(&s, 1e-4, 0.99995, 1.0).unwrap();
        assert!(tr.last);
        assert_eq!(tr.end(), StepEnd::ReachedLimit { t: 1.0 });
        assert_eq!(Trial::new(&s, 1e-15, 0.5, 1.0).unwrap_err(), StepError::StepTooSmall { t: 0.5, h: 1e-15 });
        // a last step below h_min is still taken
        assert!(Trial::new(&s, 1e-4, 1.0 - 1e-15, 1.0).unwrap().last);
    }

    #[test]
    fn judge_grows_shrinks_and_gives_up() {
        let s = settings();
        let mut stats = StepStats::default();
        let tr = Trial::new(&s, 1e-4, 0.0, 1.0).unwrap();
        let mut h = 0.0;
        assert_eq!(tr.judge(&s, 5.0, 0.0, true, &mut h, &mut stats), Verdict::Accepted);
        assert_eq!(h, 1e-4 * s.max_factor);
        assert_eq!(tr.judge(&s, 5.0, 1e9, true, &mut h, &mut stats), Verdict::Rejected);
        assert_eq!(h, 1e-4 * s.min_factor);
        assert_eq!(tr.judge(&s, 5.0, 0.5, false, &mut h, &mut stats), Verdict::Rejected);
        assert_eq!(h, 1e-4 * s.nonfinite_shrink);
        assert_eq!((stats.accepted, stats.rejected), (1, 2));
        // a last step keeps the proposal unless it has to shrink
        let last = Trial::new(&s, 1e-4, 1.0 - 1e-5, 1.0).unwrap();
        h = 1e-4;
        assert_eq!(last.judge(&s, 5.0, 0.0, true, &mut h, &mut stats), Verdict::Accepted);
        assert_eq!(h, 1e-4);
        let tiny = Trial::new(&s, 5e-14, 0.0, 1.0).unwrap();
        assert_eq!(tiny.judge(&s, 5.0, f64::NAN, true, &mut h, &mut stats), Verdict::Diverged);
    }
}
