//! The severity classes of Tables 5 (RDQ) and 6 (Vval) against the motion the whirl classifier
//! saw. Both tables name a motion beside each class ("rocking with minor bouncing", "high speed
//! backward whirl"…); where the class of a figure names a motion the orbit did not show, the run
//! says so and why, instead of printing two contradicting words.

use super::{RdqClass, Regime, Severity, VvalClass, WhirlSummary};

/// The motions a class level of Tables 5 and 6 names (levels 0–4, same words in both tables).
/// A partial rub is a bounce that goes round locked to the spin: level 1's "minor bouncing" and
/// level 2's "low speed forward whirl" both name it.
fn named(level: usize) -> &'static [Regime] {
    match level {
        0 => &[Regime::Free, Regime::Rocking],
        1 => &[Regime::Rocking, Regime::Bouncing, Regime::PartialRub],
        2 => &[Regime::PartialRub, Regime::ForwardWhirl],
        3 => &[Regime::ForwardWhirl, Regime::BackwardWhirl],
        _ => &[Regime::BackwardWhirl, Regime::Whip],
    }
}

/// Level 0–4 of a Table 5 class.
pub fn rdq_level(c: RdqClass) -> usize {
    match c {
        RdqClass::IdealRocking => 0,
        RdqClass::RockingMinorBouncing => 1,
        RdqClass::LowSpeedForwardWhirl => 2,
        RdqClass::HighSpeedForwardOrLowSpeedBackwardWhirl => 3,
        RdqClass::HighSpeedBackwardWhirl => 4,
    }
}

/// Level 0–4 of a Table 6 class.
pub fn vval_level(c: VvalClass) -> usize {
    match c {
        VvalClass::IdealRocking => 0,
        VvalClass::RockingMinorBouncing => 1,
        VvalClass::LowSpeedForwardWhirl => 2,
        VvalClass::HighSpeedForwardOrLowSpeedBackwardWhirl => 3,
        VvalClass::HighSpeedBackwardWhirl => 4,
    }
}

/// The motion of a record for the class check: the most severe regime of at least 10 % of the
/// windows (whip, backward whirl, forward whirl, partial rub, bouncing, rocking), else the
/// dominant one.
pub fn observed_regime(w: &WhirlSummary) -> Regime {
    [Regime::Whip, Regime::BackwardWhirl, Regime::ForwardWhirl, Regime::PartialRub, Regime::Bouncing, Regime::Rocking]
        .into_iter()
        .find(|r| w.fraction(*r) >= 0.1)
        .unwrap_or(w.dominant)
}

/// The check of one record.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassCheck {
    /// The motion the classes are held against ([`observed_regime`]).
    pub regime: Regime,
    /// The RDQ class names that motion (`None` without RDQ).
    pub rdq_agrees: Option<bool>,
    /// The Vval class names that motion.
    pub vval_agrees: bool,
    /// Why they disagree, in words (empty when they agree).
    pub notes: Vec<String>,
}

impl ClassCheck {
    pub fn of(s: &Severity) -> ClassCheck {
        let regime = observed_regime(&s.whirl);
        let pct = |r: Regime| 100.0 * s.whirl.fraction(r);
        let seen = match regime {
            Regime::ForwardWhirl | Regime::BackwardWhirl | Regime::Whip => {
                format!("{} in {:.0} % of the windows", regime.key().replace('_', " "), pct(regime))
            }
            r => format!("{} (no whirl window of 10 % or more)", r.key().replace('_', " ")),
        };
        let mut notes = Vec::new();
        let vval_level = vval_level(s.vval_class);
        let vval_agrees = named(vval_level).contains(&regime);
        if !vval_agrees {
            notes.push(format!(
                "Vval {:.0} is in Table 6's class \"{}\", but the orbit shows {seen}. Vval measures the \
                 path speed of the rotor centre only, not the direction of the orbit nor the force, \
                 and the thesis calls Table 6 \"only a guide\" (§5.4).",
                s.vval.vval,
                s.vval_class.describe().0
            ));
        }
        let rdq_agrees = s.rdq.map(|r| {
            let agrees = named(rdq_level(r.class())).contains(&regime);
            if !agrees {
                notes.push(format!(
                    "RDQ {:.0} is in Table 5's class \"{}\", but the orbit shows {seen}. RDQ weighs the \
                     contact and centripetal forces by the position in the clearance (5.5) and the speed, \
                     not the direction of the orbit; its scale onto Table 5 is [assumed] (k = {}).",
                    r.rdq,
                    r.class().describe().0,
                    r.scale
                ));
            }
            agrees
        });
        ClassCheck { regime, rdq_agrees, vval_agrees, notes }
    }
}
