//! What a validation study expects of the drops at one speed, and the verdict on a set of
//! drops (the thesis' words of §6.2 made numbers; docs/validation.md#thesis-chapter-6).
//!
//! One run is one outcome, so every criterion counts over the drops of a speed (failure
//! instants spread over a revolution):
//! - **ends rocking**: the last span of the chosen bearing's regime timeline is rocking, in at
//!   least `ends_rocking` drops ("then settles to rocking");
//! - **forward whirl first**: the chosen bearing's timeline has a forward-whirl span followed
//!   later by a bouncing or rocking span, in at least `forward_whirl_first` drops ("a period of
//!   forward whirl, then bouncing, then rocking");
//! - **Vval median**: the median Vval of each bearing over the drops lies in `[lo, hi]` (the
//!   Table 6 class the thesis' words name);
//! - **no backward whirl**: no window of backward whirl or whip at any bearing of any drop.

use super::{Regime, WhirlSummary};

/// The expectations at one speed. `None` (or `false`) leaves a criterion out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Expectation {
    /// The bearing (by name) whose timeline the two regime criteria read. Default: the first.
    pub bearing: Option<String>,
    /// At least this many drops end rocking at `bearing`.
    pub ends_rocking: Option<usize>,
    /// At least this many drops have, at `bearing`, a forward-whirl span before a bouncing or
    /// rocking span.
    pub forward_whirl_first: Option<usize>,
    /// The median Vval of every bearing lies in this range (inclusive).
    pub vval_median: Option<[f64; 2]>,
    /// No backward-whirl or whip window anywhere.
    pub no_backward_whirl: bool,
}

/// One bearing of one drop, as the criteria read it.
#[derive(Debug, Clone, Copy)]
pub struct BearingOutcome<'a> {
    pub name: &'a str,
    pub whirl: &'a WhirlSummary,
    pub vval: f64,
}

/// The verdict on one criterion.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// `ends_rocking`, `forward_whirl_first`, `vval_median` or `no_backward_whirl`.
    pub criterion: &'static str,
    /// The bearing it was read at (`all` for no_backward_whirl).
    pub bearing: String,
    /// What was expected, as text: `≥ 6 of 8`, `0–170`, `none`.
    pub expected: String,
    /// What the drops gave: `2 of 8`, `312`, `3 windows in 2 drops`.
    pub measured: String,
    pub pass: bool,
}

/// Whether a timeline ends rocking.
pub fn ends_rocking(w: &WhirlSummary) -> bool {
    w.timeline.last().is_some_and(|s| s.regime == Regime::Rocking)
}

/// Whether a timeline has a forward-whirl span followed later by bouncing or rocking.
pub fn forward_whirl_then_settles(w: &WhirlSummary) -> bool {
    w.timeline
        .iter()
        .position(|s| s.regime == Regime::ForwardWhirl)
        .is_some_and(|i| w.timeline[i + 1..].iter().any(|s| matches!(s.regime, Regime::Bouncing | Regime::Rocking)))
}

/// The median of `v` (the mean of the middle two for an even count); NaN for none.
pub fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

impl Expectation {
    /// The expectations of a study file's `expect = { … }` table (docs/validation.md); an
    /// unknown key or a wrong value is an error naming the key, the value and what was expected.
    pub fn from_table(t: &toml::Table) -> Result<Self, String> {
        let mut e = Expectation::default();
        for (k, v) in t {
            let count = || {
                v.as_integer()
                    .filter(|n| *n >= 0)
                    .map(|n| n as usize)
                    .ok_or_else(|| format!("expect.{k} = {v}: expected a count of drops (0 or more)"))
            };
            match k.as_str() {
                "bearing" => {
                    e.bearing = Some(v.as_str().ok_or_else(|| format!("expect.bearing = {v}: expected a bearing name"))?.into())
                }
                "ends_rocking" => e.ends_rocking = Some(count()?),
                "forward_whirl_first" => e.forward_whirl_first = Some(count()?),
                "vval_median" => {
                    let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
                    let r: Option<Vec<f64>> = v.as_array().map(|a| a.iter().filter_map(num).collect());
                    match r.as_deref() {
                        Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() && lo <= hi => e.vval_median = Some([lo, hi]),
                        _ => return Err(format!("expect.vval_median = {v}: expected [low, high] with low ≤ high")),
                    }
                }
                "no_backward_whirl" => {
                    e.no_backward_whirl =
                        v.as_bool().ok_or_else(|| format!("expect.no_backward_whirl = {v}: expected true or false"))?
                }
                _ => {
                    return Err(format!(
                        "expect.{k}: unknown key (expected bearing, ends_rocking, forward_whirl_first, vval_median, no_backward_whirl)"
                    ))
                }
            }
        }
        Ok(e)
    }

    /// Whether it asks anything.
    pub fn is_empty(&self) -> bool {
        self.ends_rocking.is_none()
            && self.forward_whirl_first.is_none()
            && self.vval_median.is_none()
            && !self.no_backward_whirl
    }

    /// The verdicts on `drops` (each drop: its bearings in model order; a failed drop is an
    /// empty list and counts against the regime criteria).
    pub fn judge(&self, drops: &[Vec<BearingOutcome<'_>>]) -> Vec<Verdict> {
        let n = drops.len();
        let names: Vec<&str> =
            drops.iter().find(|d| !d.is_empty()).map_or(vec![], |d| d.iter().map(|b| b.name).collect());
        let chosen = self.bearing.clone().or_else(|| names.first().map(|s| s.to_string())).unwrap_or_default();
        fn at<'a>(d: &[BearingOutcome<'a>], name: &str) -> Option<BearingOutcome<'a>> {
            d.iter().find(|b| b.name == name).copied()
        }
        let mut out = Vec::new();
        let mut count = |criterion: &'static str, need: usize, f: &dyn Fn(&WhirlSummary) -> bool| {
            let got = drops.iter().filter(|d| at(d, &chosen).is_some_and(|b| f(b.whirl))).count();
            out.push(Verdict {
                criterion,
                bearing: chosen.clone(),
                expected: format!("≥ {need} of {n}"),
                measured: format!("{got} of {n}"),
                pass: got >= need,
            });
        };
        if let Some(need) = self.ends_rocking {
            count("ends_rocking", need, &ends_rocking);
        }
        if let Some(need) = self.forward_whirl_first {
            count("forward_whirl_first", need, &forward_whirl_then_settles);
        }
        if let Some([lo, hi]) = self.vval_median {
            for name in &names {
                let v: Vec<f64> =
                    drops.iter().filter_map(|d| d.iter().find(|b| b.name == *name).map(|b| b.vval)).collect();
                let m = median(&v);
                out.push(Verdict {
                    criterion: "vval_median",
                    bearing: name.to_string(),
                    expected: format!("{lo}–{hi}"),
                    measured: format!("{m:.0}"),
                    pass: m >= lo && m <= hi,
                });
            }
        }
        if self.no_backward_whirl {
            let backward = |w: &WhirlSummary| w.fraction(Regime::BackwardWhirl) + w.fraction(Regime::Whip);
            let windows: u64 =
                drops.iter().flatten().map(|b| (backward(b.whirl) * b.whirl.windows as f64).round() as u64).sum();
            let in_drops = drops.iter().filter(|d| d.iter().any(|b| backward(b.whirl) > 0.0)).count();
            out.push(Verdict {
                criterion: "no_backward_whirl",
                bearing: "all".into(),
                expected: "none".into(),
                measured: if windows == 0 {
                    "none".into()
                } else {
                    format!("{windows} window(s) in {in_drops} of {n} drops")
                },
                pass: windows == 0 && drops.iter().all(|d| !d.is_empty()),
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::RegimeSpan;

    fn summary(regimes: &[Regime]) -> WhirlSummary {
        let mut fractions = [0.0; crate::metrics::REGIMES];
        for r in regimes {
            fractions[*r as usize] += 1.0 / regimes.len() as f64;
        }
        WhirlSummary {
            windows: regimes.len() as u64,
            fractions,
            dominant: regimes[0],
            max_whirl_frequency_hz: 0.0,
            timeline: regimes
                .iter()
                .enumerate()
                .map(|(i, &regime)| RegimeSpan {
                    regime,
                    start_s: i as f64 * 0.1,
                    end_s: (i + 1) as f64 * 0.1,
                    max_whirl_frequency_hz: 0.0,
                    net_revolutions: 0.0,
                    max_growth_rate_per_s: None,
                    lock: None,
                    spin_revolutions: 0.0,
                    touches: 0,
                })
                .collect(),
        }
    }

    /// Each criterion counts what it says, and fails one short of its threshold.
    #[test]
    fn criteria_count_the_drops() {
        use Regime::*;
        let a = summary(&[ForwardWhirl, Bouncing, Rocking]);
        let b = summary(&[Bouncing, Rocking]);
        let c = summary(&[Bouncing, BackwardWhirl, Bouncing]);
        assert!(ends_rocking(&a) && ends_rocking(&b) && !ends_rocking(&c));
        assert!(forward_whirl_then_settles(&a) && !forward_whirl_then_settles(&b));
        assert!(!forward_whirl_then_settles(&summary(&[Bouncing, ForwardWhirl])));
        let d = |w, vval| vec![BearingOutcome { name: "bb1", whirl: w, vval }];
        let drops = vec![d(&a, 100.0), d(&b, 200.0), d(&c, 400.0)];
        let e = Expectation {
            bearing: None,
            ends_rocking: Some(2),
            forward_whirl_first: Some(2),
            vval_median: Some([0.0, 200.0]),
            no_backward_whirl: true,
        };
        let v = e.judge(&drops);
        let pass: Vec<(&str, bool, &str)> = v.iter().map(|v| (v.criterion, v.pass, v.measured.as_str())).collect();
        assert_eq!(
            pass,
            vec![
                ("ends_rocking", true, "2 of 3"),
                ("forward_whirl_first", false, "1 of 3"),
                ("vval_median", true, "200"),
                ("no_backward_whirl", false, "1 window(s) in 1 of 3 drops"),
            ]
        );
        assert!(Expectation::default().is_empty() && Expectation::default().judge(&drops).is_empty());
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
        assert!(median(&[]).is_nan());
        let t: toml::Table =
            toml::from_str("ends_rocking = 6\nvval_median = [0, 170.5]\nno_backward_whirl = true").unwrap();
        let e = Expectation::from_table(&t).unwrap();
        assert_eq!((e.ends_rocking, e.vval_median, e.no_backward_whirl), (Some(6), Some([0.0, 170.5]), true));
        for bad in ["ends_rocking = -1", "vval_median = [200, 100]", "vval_median = 3", "rocking = 6", "bearing = 1"] {
            let t: toml::Table = toml::from_str(bad).unwrap();
            assert!(Expectation::from_table(&t).is_err(), "{bad}");
        }
    }
}
