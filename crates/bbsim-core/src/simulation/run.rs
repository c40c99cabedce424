//! Driving a drop: levitated settle, failure, drop; contact onsets located as events; samples
//! at a fixed rate from the dense output; a summary accumulated on the fly (memory stays flat).

use crate::contact::NormalLaw;
use crate::error::AnalysisError;
use crate::integrate::{
    locate_root, Dopri5, LinearlyImplicit, OdeSystem, RosW, StepError, StepSettings, StepStats, Stepper, Switching,
};
use crate::metrics::{BearingSeverity, RdqParams, Severity, SeverityParams, WhirlDiagnosis};
use crate::model::load::ExternalLoad;
use crate::model::rotor::RotorMatrices;
use crate::model::{Event, Failure, MassShare, Method, Model, Solver, Unbalance};
use crate::units::RPM;

use super::submodel::ToleranceScales;
use super::system::{DropSystem, ProbeRunout};
use super::{ModalRotor, ReductionSettings};

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The model cannot be simulated as given.
    #[error("{0}")]
    Setup(String),
    /// The integration diverged: time and the sub-model whose state failed first.
    #[error("the simulation diverged at t = {t:.6} s in {submodel}")]
    Diverged { t: f64, submodel: String },
    /// The rotor was driven through a backup bearing (penetration beyond the clearance) by a
    /// growing dry-friction backward whirl or whip in contact: the orbit's diagnosis
    /// ([`WhirlDiagnosis`], `metrics::whirl`) instead of "the contact is too soft".
    #[error(
        "the simulation diverged at t = {t:.6} s in backup bearing {bearing} (penetration {penetration_um:.0} µm, \
         more than the clearance) by {diagnosis}"
    )]
    Whirl { t: f64, bearing: String, penetration_um: f64, diagnosis: WhirlDiagnosis },
}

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
    /// Fraction of the samples after the failure with the rotor in contact.
    pub contact_fraction: f64,
    /// Race speed at the end, rpm, in the rotor's spin direction.
    pub final_race_speed_rpm: f64,
    /// Severity figures (thesis chapter 5) of the samples after the failure; `None` when there
    /// were none.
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
}

/// A prepared run.
pub struct Simulation {
    pub system: DropSystem,
    pub event: Event,
    pub solver: Solver,
    /// +1 for counter-clockwise spin, −1 for clockwise.
    pub spin_sign: f64,
    /// Initial state.
    pub y0: Vec<f64>,
    /// Absolute tolerances per state.
    pub atol: Vec<f64>,
    /// Settings of the severity figures of each backup bearing (thesis chapter 5).
    pub severity: Vec<SeverityParams>,
    /// How the rotor mass of each bearing's RDQ was chosen.
    pub mass_share: MassShare,
    /// Rotation of the bearing frame that puts gravity along −y (the frame of the RDQ
    /// sectors), rad; 0 for a horizontal machine with gravity (0, −g, 0).
    pub gravity_frame: f64,
    /// The AMB nearest each backup bearing (for the load sharing).
    pub nearest_amb: Vec<Option<usize>>,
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

impl Simulation {
    /// Prepares the model's event: reduces the rotor, places AMBs and backup bearings, sets
    /// the initial state (centred and levitated, or at `event.initial_position` without AMBs).
    pub fn new(model: &Model) -> Result<Simulation, SimError> {
        let setup = |e: AnalysisError| SimError::Setup(format!("rotor: {e}"));
        let mats = RotorMatrices::assemble(&model.rotor).map_err(setup)?;
        // probes: every node where something acts or is read
        let mut probes: Vec<usize> = Vec::new();
        let mut probe = |node: usize| -> usize {
            match probes.iter().position(|&p| p == node) {
                Some(i) => i,
                None => {
                    probes.push(node);
                    probes.len() - 1
                }
            }
        };
        let bearing_probes: Vec<usize> = model.backup_bearings.iter().map(|(node, _)| probe(*node)).collect();
        let amb_probes: Vec<(usize, usize)> = model.ambs.iter().map(|a| (probe(a.actuator), probe(a.sensor))).collect();
        let unbalance: Vec<(usize, Unbalance)> = model.unbalance.iter().map(|u| (probe(u.node), u.clone())).collect();
        let loads: Vec<(usize, ExternalLoad)> = model.loads.iter().map(|l| (probe(l.node), l.clone())).collect();
        if bearing_probes.is_empty() {
            return Err(SimError::Setup("the model has no [[backup_bearings]]: nothing to drop into".into()));
        }
        let spin_sign = model.spin_direction.sign();
        let spin0 = spin_sign * model.event.drop_speed;
        let reduction =
            ReductionSettings { max_frequency_hz: model.solver.max_mode_frequency, ..ReductionSettings::default() };
        let rotor = ModalRotor::new(&mats, &probes, &reduction, model.gravity, spin0).map_err(setup)?;
        let mut system = DropSystem::new(rotor, model.rotor_drag, model.rotor.polar_inertia(), spin0);
        for ((_, b), &p) in model.backup_bearings.iter().zip(&bearing_probes) {
            system.add_bearing(b.name.clone(), p, b.clone());
        }
        for (a, &(actuator, sensor)) in model.ambs.iter().zip(&amb_probes) {
            system.add_amb(a.name.clone(), actuator, sensor, a.model.clone());
        }
        system.set_forcing(unbalance, loads);
        // Table 8: the failing AMBs take the mode's switches, the others keep working
        let mode = model.event.failure_mode.switches();
        let per_amb = (0..system.ambs.len())
            .map(|a| {
                if model.event.failing_ambs.is_empty() || model.event.failing_ambs.contains(&a) {
                    mode
                } else {
                    crate::model::amb::AmbSwitches::ALL_ON
                }
            })
            .collect();
        system.set_failure_switches(per_amb);
        // run-out: each profile on the sensors and the contacts at its nodes
        let mut amb_runout = vec![[None; 2]; model.ambs.len()];
        let mut bearing_runout = vec![None; model.backup_bearings.len()];
        for (k, r) in model.runout.iter().enumerate() {
            for (a, amb) in model.ambs.iter().enumerate() {
                if r.targets.sensor && r.nodes.contains(&amb.sensor) {
                    match r.probe {
                        None => amb_runout[a] = [Some(ProbeRunout::Surface(k)); 2],
                        Some(j) => amb_runout[a][j] = Some(ProbeRunout::Trace(k)),
                    }
                }
            }
            for (b, (node, _)) in model.backup_bearings.iter().enumerate() {
                if r.targets.contact && r.nodes.contains(node) {
                    bearing_runout[b] = Some(k);
                }
            }
        }
        system.set_runout(model.runout.iter().map(|r| r.profile.clone()).collect(), amb_runout, bearing_runout);
        // load sharing: each backup bearing with its nearest AMB (by axial position)
        let z = model.rotor.node_positions();
        let nearest_amb: Vec<Option<usize>> = model
            .backup_bearings
            .iter()
            .map(|(node, _)| {
                (0..model.ambs.len()).min_by(|&a, &b| {
                    (z[model.ambs[a].actuator] - z[*node])
                        .abs()
                        .total_cmp(&(z[model.ambs[b].actuator] - z[*node]).abs())
                })
            })
            .collect();
        let y0 = system.initial_state(system.ambs.is_empty().then_some(model.event.initial_position));
        // absolute tolerances: rtol times the scale of each state
        let atol = system.atol(&ToleranceScales {
            rtol: model.solver.rtol,
            clearance: system.bearings.iter().map(|b| b.params.clearance).fold(f64::INFINITY, f64::min),
            frequency: 2.0 * std::f64::consts::PI * 1000.0,
            spin: model.event.drop_speed.max(1.0),
        });
        // severity figures: RDQ needs the bearing, the rotor mass it carries and the frame of gravity
        let (masses, mass_share) = model.bearing_mass_shares();
        let [gx, gy, _] = model.gravity;
        let g_radial = gx.hypot(gy);
        let g_total = model.gravity.iter().map(|g| g * g).sum::<f64>().sqrt();
        let vertical = g_radial <= 1e-9 * g_total.max(1e-300);
        let gravity_frame = if vertical { 0.0 } else { -std::f64::consts::FRAC_PI_2 - gy.atan2(gx) };
        let sample_rate = model.solver.sample_rate;
        let severity = system
            .bearings
            .iter()
            .zip(&masses)
            .map(|(b, &m)| {
                let mut p = SeverityParams::new(b.params.clearance, spin_sign);
                p.fs = sample_rate;
                p.whirl.fs = sample_rate;
                // whip is named against the contact frequency √(K/m)/2π of a linear contact
                if b.params.normal_law == NormalLaw::Linear && m > 0.0 && b.params.stiffness > 0.0 {
                    p.whirl.contact_frequency_hz = Some((b.params.stiffness / m).sqrt() / std::f64::consts::TAU);
                }
                p.rdq = Some(RdqParams {
                    clearance: b.params.clearance,
                    stiffness: b.params.stiffness,
                    damping: b.params.damping,
                    rotor_mass: m,
                    rated_speed: b.params.rated_speed,
                    max_force: b.params.max_force,
                    spin_sign,
                    vertical,
                    fs: sample_rate,
                    scale: b.params.rdq_scale,
                    centripetal_in_contact_only: true,
                });
                p
            })
            .collect();
        Ok(Simulation {
            system,
            event: model.event.clone(),
            solver: model.solver.clone(),
            spin_sign,
            y0,
            atol,
            severity,
            mass_share,
            gravity_frame,
            nearest_amb,
        })
    }

    /// Names of the sampled channels, with units.
    pub fn channels(&self) -> Vec<String> {
        self.system.channel_names(&self.y0, self.spin_sign)
    }

    /// Runs the event to its end. `sink` receives every sample (one value per channel),
    /// `progress` (t, rotor speed rpm) now and then. On divergence the samples so far have
    /// been delivered and the error names the time and the sub-model.
    pub fn run(&mut self, sink: impl FnMut(&[f64]), progress: impl FnMut(f64, f64)) -> Result<RunSummary, SimError> {
        let settings = StepSettings {
            rtol: self.solver.rtol,
            atol: self.atol.clone(),
            h_max: self.solver.max_step,
            h_min: 1e-13,
            h_initial: 1e-6,
            ..StepSettings::default()
        };
        match self.solver.method {
            Method::RosW => {
                let mut ig =
                    RosW::new(settings, 0.0, &self.y0, self.system.implicit_states(), self.system.second_order());
                self.drive(&mut ig, sink, progress)
            }
            Method::Dopri5 => {
                let mut ig = Dopri5::new(settings, 0.0, &self.y0);
                self.drive(&mut ig, sink, progress)
            }
            Method::Auto => {
                let implicit = RosW::new(
                    settings.clone(),
                    0.0,
                    &self.y0,
                    self.system.implicit_states(),
                    self.system.second_order(),
                );
                let mut ig = Switching::new(Dopri5::new(settings, 0.0, &self.y0), implicit);
                self.drive(&mut ig, sink, progress)
            }
        }
    }

    /// The run loop, for either integrator.
    fn drive<I: Stepper<DropSystem>>(
        &mut self,
        ig: &mut I,
        mut sink: impl FnMut(&[f64]),
        mut progress: impl FnMut(f64, f64),
    ) -> Result<RunSummary, SimError> {
        let dim = self.system.dim();
        let nb = self.system.bearings.len();
        let end = self.event.end_time;
        let fail_at = match self.event.failure {
            Failure::AtTime(t) => Some(t),
            Failure::Never | Failure::AtAngle { .. } => None,
        };
        // delevitation angle (section 7.2): g = sin(φ − φ_target), crossing zero with cos > 0
        let angle_event = match self.event.failure {
            Failure::AtAngle { bearing, angle, not_before } if bearing < nb => Some((bearing, angle, not_before)),
            _ => None,
        };
        let angle_g = |sys: &DropSystem, y: &[f64], b: usize, target: f64| -> (f64, f64) {
            let (e, _) = sys.bearing_kinematics(b, y);
            let phi = e[1].atan2(e[0]) - target;
            (phi.sin(), phi.cos())
        };
        let mut g_angle_old = angle_event.map(|(b, a, _)| angle_g(&self.system, &self.y0, b, a).0).unwrap_or(0.0);
        if self.system.ambs.is_empty() {
            self.system.set_failed(true); // nothing holds the rotor: the drop starts at once
        }
        let channels = self.channels().len();
        let mut out = vec![0.0; channels];
        let mut ybuf = vec![0.0; dim];
        let dt_sample = 1.0 / self.solver.sample_rate;
        let mut next_sample = 0usize;
        let mut g_old = vec![0.0; nb];
        let mut g_new = vec![0.0; nb];
        self.system.penetrations(ig.y(), &mut g_old);
        // the kinks of the contact force inside the contact (separation and re-contact) are
        // events: steps end there and restart, as at an onset, instead of stepping across them
        // (measured in issue 11: the rejected steps stay as many, BENCHMARKS.md)
        let mut sw_old = vec![(0.0, 0.0); nb];
        let mut sw_new = vec![(0.0, 0.0); nb];
        self.system.contact_switches(ig.y(), &mut sw_old);

        let mut summary = RunSummary {
            simulated_s: 0.0,
            failure_s: None,
            initial_speed_rpm: self.spin_sign * self.y0[self.system.spin_index()] / RPM,
            final_speed_rpm: 0.0,
            bearings: self
                .system
                .bearings
                .iter()
                .map(|b| BearingSummary {
                    name: b.name.clone(),
                    first_contact_s: None,
                    max_penetration_m: 0.0,
                    peak_contact_force_n: 0.0,
                    contact_fraction: 0.0,
                    final_race_speed_rpm: 0.0,
                    severity: None,
                    rdq_mass_kg: 0.0,
                    load_sharing: None,
                })
                .collect(),
            stats: StepStats::default(),
            samples: 0,
        };
        let mut contact_samples = vec![0u64; nb];
        let mut severity: Vec<BearingSeverity> = self.severity.iter().map(BearingSeverity::new).collect();
        // load sharing sums: [amb sum, amb peak, bb sum, bb peak, count]
        let mut sharing = vec![[0.0f64; 5]; nb];
        let never_fails = matches!(self.event.failure, Failure::Never);
        let (rot_s, rot_c) = self.gravity_frame.sin_cos();
        let mut post_failure_samples = 0u64;
        let mut last_progress = -1.0;

        // emit samples with t_k ≤ t_upto from the current dense output (or the state at t = 0)
        let mut emit = |sim: &mut Simulation,
                        ig: &I,
                        upto: f64,
                        next_sample: &mut usize,
                        summary: &mut RunSummary,
                        ybuf: &mut Vec<f64>,
                        severity: &mut Vec<BearingSeverity>| {
            loop {
                let ts = *next_sample as f64 * dt_sample;
                if ts > upto + 1e-12 || ts > end + 1e-12 {
                    break;
                }
                if ts >= ig.t() - 1e-15 {
                    ybuf.copy_from_slice(ig.y());
                } else {
                    ig.dense(ts, ybuf);
                }
                sim.system.outputs(ts, ybuf, sim.spin_sign, &mut out);
                sink(&out);
                summary.samples += 1;
                if sim.system.failed() {
                    post_failure_samples += 1;
                }
                // the drop's record for the severity figures starts at the failure instant
                let in_record = sim.system.failed() || fail_at.is_some_and(|tf| ts >= tf - 1e-12);
                if in_record || never_fails {
                    for (b, acc) in sharing.iter_mut().enumerate() {
                        if let Some(a) = sim.nearest_amb[b] {
                            let fa = sim.system.ambs[a].last_force;
                            let fb = sim.system.bearings[b].last.force_on_rotor;
                            let (ma, mb) = (fa[0].hypot(fa[1]), fb[0].hypot(fb[1]));
                            *acc = [acc[0] + ma, acc[1].max(ma), acc[2] + mb, acc[3].max(mb), acc[4] + 1.0];
                        }
                    }
                }
                if in_record {
                    let spin = ybuf[sim.system.spin_index()];
                    for (b, acc) in severity.iter_mut().enumerate() {
                        let (e, _) = sim.system.bearing_kinematics(b, ybuf);
                        let (x, y) = (rot_c * e[0] - rot_s * e[1], rot_s * e[0] + rot_c * e[1]);
                        acc.push(ts, x, y, spin, Some(sim.system.bearings[b].last.normal_force));
                    }
                }
                for b in 0..nb {
                    let cf = &sim.system.bearings[b].last;
                    let s = &mut summary.bearings[b];
                    s.max_penetration_m = s.max_penetration_m.max(cf.penetration);
                    s.peak_contact_force_n = s.peak_contact_force_n.max(cf.normal_force);
                    if cf.in_contact && sim.system.failed() {
                        contact_samples[b] += 1;
                    }
                }
                *next_sample += 1;
            }
        };
        emit(self, ig, 0.0, &mut next_sample, &mut summary, &mut ybuf, &mut severity);

        let mut events = 0u64;
        while ig.t() < end {
            // steps end exactly at the timed changes: the failure, a sudden unbalance
            let mut limit = match fail_at {
                Some(tf) if !self.system.failed() && tf > ig.t() => tf.min(end),
                _ => end,
            };
            for (_, ts) in self.system.forcing.pending_starts() {
                if ts > ig.t() {
                    limit = limit.min(ts);
                }
            }
            let t0 = ig.t();
            let t1 = match ig.step(&mut self.system, limit).map(|s| s.t()) {
                Ok(t) => t,
                Err(StepError::NotFinite { t, index }) => {
                    return Err(SimError::Diverged { t, submodel: self.system.state_owner(index) })
                }
                Err(StepError::StepTooSmall { t, .. }) => {
                    let worst = ig.y().iter().position(|v| !v.is_finite()).unwrap_or(0);
                    return Err(SimError::Diverged { t, submodel: self.system.state_owner(worst) });
                }
            };
            // peaks between samples: the last stage of an accepted DOPRI5 step evaluates the new
            // state (FSAL), so the system's contact results are those of the step end
            for b in 0..nb {
                let cf = &self.system.bearings[b].last;
                let s = &mut summary.bearings[b];
                s.max_penetration_m = s.max_penetration_m.max(cf.penetration);
                s.peak_contact_force_n = s.peak_contact_force_n.max(cf.normal_force);
            }
            // contact onsets: a penetration crossing zero upwards
            self.system.penetrations(ig.y(), &mut g_new);
            // a rotor driven through its bearing by more than the clearance has left the model's
            // range: a growing dry-friction backward whirl or whip (the orbit says so), or a
            // contact far too soft for the loads, or a numerical blow-up
            for b in 0..nb {
                let c = self.system.bearings[b].params.clearance;
                if g_new[b] > c {
                    if let Some(diagnosis) = severity[b].growing_backward_whirl() {
                        return Err(SimError::Whirl {
                            t: ig.t(),
                            bearing: self.system.bearings[b].name.clone(),
                            penetration_um: g_new[b] * 1e6,
                            diagnosis,
                        });
                    }
                }
                if g_new[b].is_nan() || g_new[b] > c {
                    return Err(SimError::Diverged {
                        t: ig.t(),
                        submodel: format!(
                            "backup bearing {} (penetration {:.0} µm, more than the clearance: the contact is too soft for the loads)",
                            self.system.bearings[b].name,
                            g_new[b] * 1e6
                        ),
                    });
                }
            }
            let mut first: Option<(f64, usize)> = None;
            for b in 0..nb {
                if g_old[b] < 0.0 && g_new[b] >= 0.0 {
                    let sys = &self.system;
                    let mut yb = vec![0.0; dim];
                    let mut g = vec![0.0; nb];
                    let tc = locate_root(
                        |t| {
                            ig.dense(t, &mut yb);
                            sys.penetrations(&yb, &mut g);
                            g[b]
                        },
                        t0,
                        t1,
                        g_old[b],
                        g_new[b],
                        1e-12_f64.max(1e-9 * (t1 - t0)),
                    );
                    if first.is_none_or(|(t, _)| tc < t) {
                        first = Some((tc, b));
                    }
                }
            }
            // a kink inside the contact before any onset: K·δ + C·δ̇ changing sign while δ > 0
            // (the contacts of the step end are those the last right-hand side evaluated)
            self.system.last_contact_switches(&mut sw_new);
            let mut kink: Option<(f64, usize)> = None;
            for b in 0..nb {
                let ((g0, d0), (g1, d1)) = (sw_old[b], sw_new[b]);
                if (g0 > 0.0 && g1 <= 0.0 || g0 < 0.0 && g1 >= 0.0) && (d0 > 0.0 || d1 > 0.0) {
                    let sys = &self.system;
                    let mut yb = vec![0.0; dim];
                    let mut sw = vec![(0.0, 0.0); nb];
                    // the root on the far side of the kink: the sign g takes after it
                    let sign = if g1 > 0.0 { 1.0 } else { -1.0 };
                    let tk = locate_root(
                        |t| {
                            ig.dense(t, &mut yb);
                            sys.contact_switches(&yb, &mut sw);
                            sign * sw[b].0
                        },
                        t0,
                        t1,
                        sign * g0,
                        sign * g1,
                        1e-12_f64.max(1e-9 * (t1 - t0)),
                    );
                    ig.dense(tk, &mut yb);
                    sys.contact_switches(&yb, &mut sw);
                    let inside = sw[b].1 > 0.0;
                    if inside && kink.is_none_or(|(t, _)| tk < t) && first.is_none_or(|(t, _)| tk < t) && tk < t1 {
                        kink = Some((tk, b));
                    }
                }
            }
            if let Some((tk, b)) = kink {
                emit(self, ig, tk, &mut next_sample, &mut summary, &mut ybuf, &mut severity);
                let mut yk = vec![0.0; dim];
                ig.dense(tk, &mut yk);
                ig.reset(&self.system, tk, &yk);
                self.system.penetrations(ig.y(), &mut g_old);
                self.system.contact_switches(ig.y(), &mut sw_old);
                sw_old[b].0 = 0.0;
            } else if let Some((tc, b)) = first {
                emit(self, ig, tc, &mut next_sample, &mut summary, &mut ybuf, &mut severity);
                let mut yc = vec![0.0; dim];
                ig.dense(tc, &mut yc);
                ig.reset(&self.system, tc, &yc);
                events += 1;
                let s = &mut summary.bearings[b];
                if s.first_contact_s.is_none() {
                    s.first_contact_s = Some(tc);
                }
                self.system.penetrations(ig.y(), &mut g_old);
                // the bearing that triggered is at contact now
                g_old[b] = g_old[b].max(0.0);
                self.system.contact_switches(ig.y(), &mut sw_old);
            } else {
                emit(self, ig, t1, &mut next_sample, &mut summary, &mut ybuf, &mut severity);
                g_old.copy_from_slice(&g_new);
                sw_old.copy_from_slice(&sw_new);
            }
            if let (Some((b, target, not_before)), false) = (angle_event, self.system.failed()) {
                let (g_new_a, c_new) = angle_g(&self.system, ig.y(), b, target);
                // the crossing counts only at or after `not_before`: in the step that straddles
                // it, start from the state at not_before
                let mut t_prev = ig.last_step_start();
                let mut g_prev = g_angle_old;
                if t_prev < not_before && not_before <= ig.t() {
                    let mut yb = vec![0.0; dim];
                    ig.dense(not_before, &mut yb);
                    (t_prev, g_prev) = (not_before, angle_g(&self.system, &yb, b, target).0);
                }
                if ig.t() >= not_before && g_prev * g_new_a < 0.0 && c_new > 0.0 {
                    let sys = &self.system;
                    let mut yb = vec![0.0; dim];
                    let tc = locate_root(
                        |t| {
                            ig.dense(t, &mut yb);
                            angle_g(sys, &yb, b, target).0
                        },
                        t_prev,
                        ig.t(),
                        g_prev,
                        g_new_a,
                        1e-12,
                    );
                    let mut yc = vec![0.0; dim];
                    ig.dense(tc, &mut yc);
                    // the equations change first: the integrator re-reads its implicit states
                    self.system.set_failed(true);
                    ig.reset(&self.system, tc, &yc);
                    summary.failure_s = Some(tc);
                }
                g_angle_old = g_new_a;
            }
            // a sudden unbalance (blade loss) appears
            let mut appeared = false;
            let now = ig.t();
            let started: Vec<usize> =
                self.system.forcing.pending_starts().filter(|&(_, ts)| now >= ts).map(|(i, _)| i).collect();
            for i in started {
                self.system.forcing.unbalance_active[i] = true;
                appeared = true;
            }
            if appeared {
                let (t, y) = (ig.t(), ig.y().to_vec());
                ig.reset(&self.system, t, &y);
            }
            if let Some(tf) = fail_at {
                if !self.system.failed() && ig.t() >= tf {
                    self.system.set_failed(true);
                    summary.failure_s = Some(ig.t());
                    let (t, y) = (ig.t(), ig.y().to_vec());
                    ig.reset(&self.system, t, &y);
                }
            }
            if ig.t() - last_progress >= 0.01 {
                last_progress = ig.t();
                progress(ig.t(), self.spin_sign * ig.y()[self.system.spin_index()] / RPM);
            }
        }
        summary.simulated_s = ig.t();
        summary.final_speed_rpm = self.spin_sign * ig.y()[self.system.spin_index()] / RPM;
        // the final contact and AMB forces, for the load sharing
        self.system.observe(ig.y());
        for b in 0..nb {
            let s = &mut summary.bearings[b];
            s.contact_fraction =
                if post_failure_samples > 0 { contact_samples[b] as f64 / post_failure_samples as f64 } else { 0.0 };
            s.final_race_speed_rpm = self.spin_sign * ig.y()[self.system.bearings[b].states.race] / RPM;
            let sv = severity[b].result();
            s.severity = (sv.samples > 0).then_some(sv);
            s.rdq_mass_kg = self.severity[b].rdq.map_or(0.0, |p| p.rotor_mass);
            if let (Some(a), true) = (self.nearest_amb[b], sharing[b][4] > 0.0) {
                let k = &sharing[b];
                s.load_sharing = Some(LoadSharing {
                    amb: self.system.ambs[a].name.clone(),
                    amb_mean_n: k[0] / k[4],
                    amb_peak_n: k[1],
                    bb_mean_n: k[2] / k[4],
                    bb_peak_n: k[3],
                    amb_final_n: self.system.ambs[a].last_force,
                    bb_final_n: self.system.bearings[b].last.force_on_rotor,
                });
            }
        }
        summary.stats = ig.stats();
        summary.stats.events += events;
        Ok(summary)
    }
}
