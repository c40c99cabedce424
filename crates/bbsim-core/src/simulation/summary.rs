//! What a run reports: per backup bearing and for the whole run.

use crate::figures::{Figure, Figures, Owner};
use crate::integrate::StepStats;
use crate::metrics::{severity_figures, Severity};

use super::rotor_speed::{FINAL_SPEED, INITIAL_SPEED};
use crate::warning::Warning;

/// Severity-free summary of one backup bearing over the run.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingSummary {
    pub name: String,
    /// Time of the first contact, s (located as an event), if any.
    pub first_contact_s: Option<f64>,
    /// Fraction of the samples of the metrics span ([`RunSummary::metrics_span`]; after the
    /// failure for a drop) with the rotor in contact.
    pub contact_fraction: f64,
    /// Severity figures (thesis chapter 5) of the samples of the metrics span (after the failure
    /// for a drop); `None` when there were none.
    pub severity: Option<Severity>,
    /// Rotor mass used for this bearing's RDQ (5.4), kg.
    pub rdq_mass_kg: f64,
    /// The split of the load with the station's AMB, if the model has AMBs.
    pub load_sharing: Option<LoadSharing>,
}

/// Summary of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub simulated_s: f64,
    /// Time of the AMB failure, s.
    pub failure_s: Option<f64>,
    pub bearings: Vec<BearingSummary>,
    pub stats: StepStats,
    pub samples: u64,
    /// What is physically doubtful in this run (docs/warnings.md): the rotor deep in a
    /// bearing, contact while levitated, a drag guard that fired, a run cut short.
    pub warnings: Vec<Warning>,
    /// Which part of the record the severity figures and contact fractions cover.
    pub metrics_span: MetricsSpanReport,
    /// The sub-models' own figures ([`SubModel::figures`](super::SubModel::figures)): the
    /// rotor speed's, each bearing's, each AMB's.
    pub parts: Figures,
}

/// Simulated time, s.
pub const SIMULATED: Figure = Figure::number("simulated_s", "s", "simulated time", 3);
/// Time of the AMB failure, s.
pub const FAILURE: Figure = Figure::number("failure_s", "s", "AMB failure", 4);
/// Accepted integration steps.
pub const STEPS: Figure = Figure::number("steps", "", "integration steps", 0);
/// Time of a bearing's first contact, s.
pub const FIRST_CONTACT: Figure = Figure::number("first_contact_s", "s", "first contact", 4);
/// Share of the metrics span a bearing is in contact.
pub const CONTACT_FRACTION: Figure =
    Figure::number("contact_fraction", "", "in contact (share of the drop)", 3).shown(100.0, "%", 1);

impl RunSummary {
    /// Every figure of the run, each under its one name: the run's (simulated time, failure,
    /// steps, the rotor speed's), then per bearing its contact's, its sub-model's and its
    /// severity figures, then the other parts' (the AMBs').
    pub fn figures(&self) -> Figures {
        let mut f = Figures::new();
        f.owner(Owner::Run);
        f.number(&SIMULATED, Some(self.simulated_s));
        f.number(&FAILURE, self.failure_s);
        f.number(&STEPS, Some(self.stats.accepted as f64));
        f.extend_owned(&self.parts, &Owner::Run);
        for b in &self.bearings {
            let owner = Owner::bearing(&b.name);
            f.owner(owner.clone());
            f.number(&FIRST_CONTACT, b.first_contact_s);
            f.number(&CONTACT_FRACTION, Some(b.contact_fraction));
            f.extend_owned(&self.parts, &owner);
            f.owner(owner);
            severity_figures(b.severity.as_ref(), &mut f);
        }
        for owner in self.parts.owners() {
            let bearing = owner.name().is_some_and(|n| self.bearings.iter().any(|b| b.name == n));
            if *owner != Owner::Run && !bearing {
                f.extend_owned(&self.parts, owner);
            }
        }
        f
    }

    /// The figure `name`'s number (`final_speed_rpm`, `bb1_vval`), if the run has one.
    pub fn figure(&self, name: &str) -> Option<f64> {
        self.figures().value(name)
    }

    /// The rotor speed at the start, rpm, in its spin direction.
    pub fn initial_speed_rpm(&self) -> f64 {
        self.parts.value(INITIAL_SPEED.key).unwrap_or(0.0)
    }

    /// The rotor speed at the end, rpm, in its spin direction.
    pub fn final_speed_rpm(&self) -> f64 {
        self.parts.value(FINAL_SPEED.key).unwrap_or(0.0)
    }

    /// A part's own figure (`("bb1", &MAX_PENETRATION)`), if the run has one.
    pub fn part_value(&self, part: &str, f: &Figure) -> Option<f64> {
        self.parts.part_value(part, f.key)
    }
}

/// Why the severity figures start where they do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MetricsBasis {
    /// At the AMB failure (a drop; thesis chapter 5).
    Failure,
    /// The whole record: the AMBs do not fail during the run.
    WholeRecord,
    /// At `[metrics] from`.
    From,
}

impl MetricsBasis {
    /// The name in summary.json.
    pub fn name(self) -> &'static str {
        match self {
            MetricsBasis::Failure => "failure",
            MetricsBasis::WholeRecord => "whole record",
            MetricsBasis::From => "metrics.from",
        }
    }
}

/// The span of the record the severity figures cover.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsSpanReport {
    pub basis: MetricsBasis,
    /// Time of the first and of the last sample in the span, s (`None`: no sample in it).
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
}

/// How the load at a bearing station is split between its AMB and its backup bearing
/// (section 8.2.1), over the drop's record (the whole run when the AMBs never fail).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSharing {
    /// The AMB of the station.
    pub amb: String,
    /// Mean and peak magnitude of the AMB force, N.
    pub amb_mean_n: f64,
    pub amb_peak_n: f64,
    /// Mean and peak magnitude of the backup-bearing force (normal and friction), N.
    pub bb_mean_n: f64,
    pub bb_peak_n: f64,
    /// Force of the AMB and of the bearing at the end of the run, (x, y) N (a steady state's
    /// split).
    pub amb_final_n: [f64; 2],
    pub bb_final_n: [f64; 2],
}
