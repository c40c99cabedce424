//! What a run reports: per backup bearing and for the whole run.

use crate::integrate::StepStats;
use crate::metrics::Severity;
use crate::warning::Warning;

/// Severity-free summary of one backup bearing over the run.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingSummary {
    pub name: String,
    /// Time of the first contact, s (located as an event), if any.
    pub first_contact_s: Option<f64>,
    /// Largest penetration, m (over every integration step, not only the samples).
    pub max_penetration_m: f64,
    /// Largest normal contact force, N (over every integration step).
    pub peak_contact_force_n: f64,
    /// Fraction of the samples of the metrics span ([`RunSummary::metrics_span`]; after the
    /// failure for a drop) with the rotor in contact.
    pub contact_fraction: f64,
    /// Race speed at the end, rpm, in the rotor's spin direction.
    pub final_race_speed_rpm: f64,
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
    pub initial_speed_rpm: f64,
    pub final_speed_rpm: f64,
    pub bearings: Vec<BearingSummary>,
    pub stats: StepStats,
    pub samples: u64,
    /// What is physically doubtful in this run (docs/warnings.md): the rotor deep in a
    /// bearing, contact while levitated, a drag guard that fired, a run cut short.
    pub warnings: Vec<Warning>,
    /// Which part of the record the severity figures and contact fractions cover.
    pub metrics_span: MetricsSpanReport,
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
