//! What a run keeps of its trajectory: the fixed-rate samples (to a sink) and the summary
//! figures accumulated on the fly (memory stays flat), behind the [`Recorder`] contract.

use crate::metrics::{BearingSeverity, WhirlDiagnosis};
use crate::model::Failure;
use crate::warning::{codes, Warning};

use super::summary::{BearingSummary, LoadSharing, MetricsBasis, MetricsSpanReport, RunSummary};
use super::system::DropSystem;
use super::{Simulation, Stop};

/// What the run loop tells whoever keeps the record.
pub trait Recorder {
    /// One sample at `t` of state `y`; the system has observed `y` and `outputs` holds the
    /// channels ([`Simulation::channels`]).
    fn on_sample(&mut self, sys: &DropSystem, t: f64, y: &[f64], outputs: &[f64]);
    /// After each accepted step; the system holds the contacts of the step's end.
    fn on_step(&mut self, _sys: &DropSystem) {}
    /// The run stopped for a reason other than a plain step (a root, a timed change), after
    /// the samples up to it.
    fn on_stop(&mut self, _stop: &Stop) {}
}

/// The record of [`Simulation::run`]: each sample to a sink, and the [`RunSummary`].
pub struct SummaryRecorder<F: FnMut(&[f64])> {
    sink: F,
    summary: RunSummary,
    /// Samples of the metrics span in contact, per bearing, and of the span in all.
    contact_samples: Vec<u64>,
    post_failure_samples: u64,
    /// Where the severity figures start: a fixed time, or the failure.
    span_start: SpanStart,
    severity: Vec<BearingSeverity>,
    /// Load sharing sums per bearing: [AMB sum, AMB peak, bearing sum, bearing peak, count].
    sharing: Vec<[f64; 5]>,
    nearest_amb: Vec<Option<usize>>,
    fail_at: Option<f64>,
    /// sin and cos of the rotation into the frame of gravity.
    frame: (f64, f64),
    /// Whether the windage guard, and each race's drag guard, fired at a sample.
    windage_guard: bool,
    race_guard: Vec<bool>,
    /// Whether AMBs levitate the rotor before a failure (contact before it is a warning).
    levitated: bool,
}

/// The penetration, as a fraction of the clearance, beyond which a run warns
/// ([`codes::DEEP_PENETRATION`]): the linear contact law (3.1) is a small-overlap law, and
/// the thesis rig's own drops stay below it (docs/warnings.md gives the measured depths).
pub const DEEP_PENETRATION_FRACTION: f64 = 0.25;

impl<F: FnMut(&[f64])> SummaryRecorder<F> {
    /// A record of `sim`'s run, sending each sample to `sink`.
    pub fn new(sim: &Simulation, sink: F) -> Self {
        let nb = sim.system.bearings.len();
        SummaryRecorder {
            sink,
            summary: RunSummary {
                simulated_s: 0.0,
                failure_s: None,
                bearings: sim
                    .system
                    .bearings
                    .iter()
                    .map(|b| BearingSummary {
                        name: b.name.clone(),
                        first_contact_s: None,
                        contact_fraction: 0.0,
                        severity: None,
                        rdq_mass_kg: 0.0,
                        load_sharing: None,
                    })
                    .collect(),
                stats: Default::default(),
                samples: 0,
                warnings: Vec::new(),
                metrics_span: MetricsSpanReport { basis: MetricsBasis::Failure, from_s: None, to_s: None },
                parts: Default::default(),
            },
            contact_samples: vec![0; nb],
            post_failure_samples: 0,
            span_start: SpanStart::of(sim),
            severity: sim.severity.iter().map(BearingSeverity::new).collect(),
            sharing: vec![[0.0; 5]; nb],
            nearest_amb: sim.nearest_amb.clone(),
            fail_at: match sim.event.failure {
                Failure::AtTime(t) => Some(t),
                Failure::Never | Failure::AtAngle { .. } => None,
            },
            frame: sim.gravity_frame.sin_cos(),
            windage_guard: false,
            race_guard: vec![false; nb],
            levitated: !sim.system.ambs.is_empty() && !matches!(sim.event.failure, Failure::Never),
        }
    }

    /// The warnings of the run's figures (docs/warnings.md).
    fn warnings(&self, sim: &Simulation) -> Vec<Warning> {
        let mut w = Vec::new();
        let us = |m: f64| crate::units::short(m * 1e6);
        for (b, (s, bb)) in self.summary.bearings.iter().zip(&sim.system.bearings).enumerate() {
            let c = bb.params.contact.clearance;
            let depth = bb.peaks.penetration;
            if depth > DEEP_PENETRATION_FRACTION * c {
                w.push(Warning::at(
                    codes::DEEP_PENETRATION,
                    format!("backup_bearings[{b}].stiffness"),
                    format!(
                        "the rotor went {} µm into backup bearing {}, {:.0} % of its {} µm clearance (more than {:.0} %): \
                         the contact stiffness {} N/m is soft for these loads and the linear contact law is stretched",
                        us(depth),
                        s.name,
                        100.0 * depth / c,
                        us(c),
                        100.0 * DEEP_PENETRATION_FRACTION,
                        crate::units::short(bb.params.contact.stiffness)
                    ),
                ));
            }
            let failed_at = self.summary.failure_s.unwrap_or(f64::INFINITY);
            if let Some(tc) = s.first_contact_s.filter(|tc| self.levitated && *tc < failed_at) {
                w.push(Warning::at(
                    codes::CONTACT_WHILE_LEVITATED,
                    format!("backup_bearings[{b}]"),
                    format!(
                        "backup bearing {} was touched at t = {} ms, while the AMBs still levitated the rotor{}: \
                         the unbalance or the loads exceed what the AMBs hold",
                        s.name,
                        crate::units::short(tc * 1e3),
                        match self.summary.failure_s {
                            Some(tf) => format!(" (they failed at {} ms)", crate::units::short(tf * 1e3)),
                            None => String::new(),
                        }
                    ),
                ));
            }
            if self.race_guard[b] {
                w.push(Warning::at(
                    codes::DRAG_GUARD,
                    format!("backup_bearings[{b}].race_drag"),
                    format!(
                        "the race drag polynomial of {} would have driven the race at some speeds of this run; \
                         it was held at zero there (outside the range it was fitted on)",
                        s.name
                    ),
                ));
            }
        }
        if self.windage_guard {
            w.push(Warning::at(
                codes::DRAG_GUARD,
                "drag.windage",
                "the windage polynomial would have accelerated the rotor at some speeds of this run; it was held at \
                 zero there (outside the range it was fitted on)",
            ));
        }
        w
    }

    /// The diagnosis of a growing backward whirl or whip at bearing `b`, if its orbit shows one.
    pub fn growing_backward_whirl(&self, b: usize) -> Option<WhirlDiagnosis> {
        self.severity[b].growing_backward_whirl()
    }

    /// The summary at the end of the run, with the system observed at the final state `y`.
    pub fn finish(mut self, sim: &Simulation, t: f64, y: &[f64], stats: crate::integrate::StepStats) -> RunSummary {
        let sys = &sim.system;
        let s = &mut self.summary;
        s.simulated_s = t;
        s.metrics_span.basis = self.span_start.basis(sim);
        s.parts = sys.figures(t, y, sim.spin_sign);
        for (b, bs) in s.bearings.iter_mut().enumerate() {
            bs.contact_fraction = if self.post_failure_samples > 0 {
                self.contact_samples[b] as f64 / self.post_failure_samples as f64
            } else {
                0.0
            };
            let sv = self.severity[b].result();
            bs.severity = (sv.samples > 0).then_some(sv);
            bs.rdq_mass_kg = sim.severity[b].rdq.map_or(0.0, |p| p.rotor_mass);
            if let (Some(a), true) = (self.nearest_amb[b], self.sharing[b][4] > 0.0) {
                let k = &self.sharing[b];
                bs.load_sharing = Some(LoadSharing {
                    amb: sys.ambs[a].name.clone(),
                    amb_mean_n: k[0] / k[4],
                    amb_peak_n: k[1],
                    bb_mean_n: k[2] / k[4],
                    bb_peak_n: k[3],
                    amb_final_n: sys.ambs[a].last_force,
                    bb_final_n: sys.bearings[b].last.force_on_rotor,
                });
            }
        }
        s.stats = stats;
        self.summary.warnings = self.warnings(sim);
        self.summary
    }
}

/// Where a run's severity figures start.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SpanStart {
    /// At the failure instant (thesis chapter 5: the drop's record).
    Failure,
    /// At a time, s: `[metrics] from`, or 0 when the AMBs do not fail during the run.
    At(f64),
}

impl SpanStart {
    fn of(sim: &Simulation) -> Self {
        // without AMBs nothing fails: the whole record (as the failure at t = 0 it counts as)
        let fails = !sim.system.ambs.is_empty()
            && match sim.event.failure {
                Failure::AtTime(tf) => tf <= sim.event.end_time,
                Failure::AtAngle { .. } => true,
                Failure::Never => false,
            };
        match sim.metrics.from {
            Some(t0) => SpanStart::At(t0),
            None if fails => SpanStart::Failure,
            None => SpanStart::At(0.0),
        }
    }

    fn basis(self, sim: &Simulation) -> MetricsBasis {
        match (self, sim.metrics.from) {
            (SpanStart::Failure, _) => MetricsBasis::Failure,
            (SpanStart::At(_), Some(_)) => MetricsBasis::From,
            (SpanStart::At(_), None) => MetricsBasis::WholeRecord,
        }
    }
}

impl<F: FnMut(&[f64])> Recorder for SummaryRecorder<F> {
    fn on_sample(&mut self, sys: &DropSystem, t: f64, y: &[f64], outputs: &[f64]) {
        (self.sink)(outputs);
        self.summary.samples += 1;
        // the drop's record for the severity figures starts at the failure instant (the
        // contact fraction counts from the first sample after it), or at a fixed time
        let (in_record, in_fraction) = match self.span_start {
            SpanStart::Failure => (sys.failed() || self.fail_at.is_some_and(|tf| t >= tf - 1e-12), sys.failed()),
            SpanStart::At(t0) => (t >= t0 - 1e-12, t >= t0 - 1e-12),
        };
        if in_fraction {
            self.post_failure_samples += 1;
        }
        if in_record {
            let span = &mut self.summary.metrics_span;
            span.from_s.get_or_insert(t);
            span.to_s = Some(t);
            for (b, acc) in self.sharing.iter_mut().enumerate() {
                if let Some(a) = self.nearest_amb[b] {
                    let fa = sys.ambs[a].last_force;
                    let fb = sys.bearings[b].last.force_on_rotor;
                    let (ma, mb) = (fa[0].hypot(fa[1]), fb[0].hypot(fb[1]));
                    *acc = [acc[0] + ma, acc[1].max(ma), acc[2] + mb, acc[3].max(mb), acc[4] + 1.0];
                }
            }
        }
        if in_record {
            let spin = y[sys.spin_index()];
            let (rot_s, rot_c) = self.frame;
            for (b, acc) in self.severity.iter_mut().enumerate() {
                let (e, _) = sys.bearing_kinematics(b, y);
                let (x, y) = (rot_c * e[0] - rot_s * e[1], rot_s * e[0] + rot_c * e[1]);
                acc.push(t, x, y, spin, Some(sys.bearings[b].last.normal_force));
            }
        }
        for (b, bb) in sys.bearings.iter().enumerate() {
            if bb.last.in_contact && in_fraction {
                self.contact_samples[b] += 1;
            }
            let race = y[bb.states.race];
            self.race_guard[b] |= !bb.params.race_locked() && bb.race_drag_torque(race, bb.last.normal_force).clamped;
        }
        if sys.failed() {
            let speed = &sys.speed;
            self.windage_guard |= speed.drag.torque(speed.polar_inertia, y[sys.spin_index()]).clamped;
        }
    }

    fn on_stop(&mut self, stop: &Stop) {
        match *stop {
            Stop::ContactStarted { bearing, t } => {
                let s = &mut self.summary.bearings[bearing];
                if s.first_contact_s.is_none() {
                    s.first_contact_s = Some(t);
                }
            }
            Stop::Failed { t } => self.summary.failure_s = Some(t),
            _ => {}
        }
    }
}
