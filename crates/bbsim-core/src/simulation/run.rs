//! Driving a drop: levitated settle, failure, drop; contact onsets located as events; samples
//! at a fixed rate from the dense output; a summary accumulated on the fly (memory stays flat).

use crate::contact::NormalLaw;
use crate::figures::Figures;
use crate::integrate::{Dopri5, LinearlyImplicit, OdeSystem, RosW, StepError, StepSettings, Stepper, Switching};
use crate::metrics::{RdqParams, SeverityParams};
use crate::model::load::ExternalLoad;
use crate::model::rotor::RotorMatrices;
use crate::model::{Event, Failure, MassShare, Method, Model, Solver, Unbalance};
use crate::progress::Progress;
use crate::units::RPM;
use crate::warning::{codes, Warning};

use super::events::{EventKind, Roots};
use super::recorder::{Recorder, SummaryRecorder};
use super::sim_error::SimError;
use super::submodel::{SubModel, ToleranceScales};
use super::summary::RunSummary;
use super::system::{DropSystem, ProbeRunout};
use super::{ModalRotor, ReductionSettings};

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
    /// Where the severity figures start (`[metrics]`).
    pub metrics: crate::model::MetricsSpan,
}

impl Simulation {
    /// Prepares the model's event: reduces the rotor, places AMBs and backup bearings, sets
    /// the initial state (centred and levitated, or at `event.initial_position` without AMBs).
    pub fn new(model: &Model) -> Result<Simulation, SimError> {
        crate::progress::unreported(|p| Self::new_with_progress(model, p))
    }

    /// [`Simulation::new`], reporting the fraction of the setup done to `progress`: the shares
    /// of the rotor's assembly (its modal damping) and modal reduction are those
    /// [`SetupCost`](crate::model::rotor::SetupCost) estimates, from measured times.
    pub fn new_with_progress(model: &Model, progress: &mut Progress<'_>) -> Result<Simulation, SimError> {
        progress.set(0.0);
        let assembled = crate::model::rotor::SetupCost::of(&model.rotor).shares()[1];
        let mats = RotorMatrices::assemble_with(&model.rotor, &mut progress.part(0.0, assembled))?;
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
            return Err(SimError::NoBackupBearings);
        }
        let spin_sign = model.spin_direction.sign();
        let spin0 = spin_sign * model.initial_speed();
        let reduction =
            ReductionSettings { max_frequency_hz: model.solver.max_mode_frequency, ..ReductionSettings::default() };
        let rotor = ModalRotor::new_with(
            &mats,
            &probes,
            &reduction,
            (model.gravity, spin0),
            &mut progress.part(assembled, 1.0),
        )?;
        let mut system = DropSystem::new(rotor, model.rotor_drag, model.rotor.polar_inertia(), spin0);
        system.speed.drive = model.drive.signed(spin_sign);
        for ((_, b), &p) in model.backup_bearings.iter().zip(&bearing_probes) {
            system.add_bearing(b.name.clone(), p, b.clone());
        }
        for (a, &(actuator, sensor)) in model.ambs.iter().zip(&amb_probes) {
            system.add_amb(a.name.clone(), actuator, sensor, a.model.clone());
        }
        system.set_forcing(unbalance, loads);
        crate::thermal::place(model, &mut system);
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
            clearance: system.bearings.iter().map(|b| b.params.contact.clearance).fold(f64::INFINITY, f64::min),
            frequency: 2.0 * std::f64::consts::PI * 1000.0,
            spin: model.speed_scale().max(1.0),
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
                // the clearance the contact sees at the start, with a thermal growth already
                // applied (a campaign's warm rotor): RDQ's force (5.5) and the whirl's contact
                // test read the rotor's position against it (its change during one drop, below
                // 1 µm on the compressor's, is left)
                let clearance = b.contact.clearance;
                let mut p = SeverityParams::new(clearance, spin_sign);
                p.fs = sample_rate;
                p.whirl.fs = sample_rate;
                // whip is named against the contact frequency √(K/m)/2π of a linear contact
                if b.params.contact.normal_law == NormalLaw::Linear && m > 0.0 && b.params.contact.stiffness > 0.0 {
                    p.whirl.contact_frequency_hz =
                        Some((b.params.contact.stiffness / m).sqrt() / std::f64::consts::TAU);
                }
                p.rdq = Some(RdqParams {
                    clearance,
                    stiffness: b.params.contact.stiffness,
                    damping: b.params.contact.damping,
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
            metrics: model.metrics,
        })
    }

    /// The figures a run of this simulation reports, without values: their names, units and
    /// meanings ([`RunSummary::figures`] of a run that has not started; the same functions
    /// write a run's).
    pub fn figures(&self) -> Figures {
        let rec = SummaryRecorder::new(self, |_: &[f64]| {});
        rec.finish(self, 0.0, &self.y0, Default::default()).figures()
    }

    /// Names of the sampled channels, with units.
    pub fn channels(&self) -> Vec<String> {
        self.system.channel_names(&self.y0, self.spin_sign)
    }

    /// Runs the event to its end. `sink` receives every sample (one value per channel),
    /// `progress` (t, rotor speed rpm) now and then. On an error the samples so far have
    /// been delivered and the error says what happened, when and where.
    ///
    /// ```
    /// use bbsim_core::simulation::Simulation;
    /// let mut model = bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "rig").unwrap();
    /// model.event.end_time = 0.05; // 50 ms levitated: the AMBs hold the rotor
    /// let mut sim = Simulation::new(&model).unwrap();
    /// let channels = sim.channels();
    /// let mut rows = Vec::new();
    /// let summary = sim.run(|row| rows.push(row.to_vec()), |_t, _rpm| {}).unwrap();
    /// assert_eq!(summary.samples as usize, rows.len()); // 10 kHz: 501 samples
    /// assert_eq!(rows.len(), 501);
    /// let x = channels.iter().position(|c| c == "bb1_x_m").unwrap();
    /// assert!(rows.iter().all(|r| r[x].abs() < 1e-4)); // levitated, well inside the clearance
    /// ```
    pub fn run(&mut self, sink: impl FnMut(&[f64]), progress: impl FnMut(f64, f64)) -> Result<RunSummary, SimError> {
        match self.run_partial(sink, progress) {
            (summary, None) => Ok(summary),
            (_, Some(e)) => Err(e),
        }
    }

    /// [`Simulation::run`] that keeps the summary of a run cut short: the figures up to
    /// the error, with a [`codes::CUT_SHORT`] warning that says why, beside the error.
    pub fn run_partial(
        &mut self,
        sink: impl FnMut(&[f64]),
        progress: impl FnMut(f64, f64),
    ) -> (RunSummary, Option<SimError>) {
        self.run_interruptible(sink, progress, || false)
    }

    /// [`Simulation::run_partial`] that can be told to stop: `interrupt()` is asked after every
    /// accepted step, and when it says `true` the run ends there like a run cut short, with
    /// [`SimError::Interrupted`] (a Ctrl-C in Python, a sweep being stopped). The samples up to
    /// that step have been delivered; nothing else changes: a run never interrupted is the same
    /// run, bit for bit.
    ///
    /// ```
    /// use bbsim_core::simulation::{SimError, Simulation};
    /// let mut model = bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "rig").unwrap();
    /// model.event.end_time = 0.05;
    /// let mut sim = Simulation::new(&model).unwrap();
    /// let mut steps = 0;
    /// let (summary, error) = sim.run_interruptible(|_| {}, |_, _| {}, || { steps += 1; steps == 10 });
    /// assert!(matches!(error, Some(SimError::Interrupted { t }) if t > 0.0 && t < 0.05));
    /// assert!(summary.simulated_s < 0.05);
    /// ```
    pub fn run_interruptible(
        &mut self,
        sink: impl FnMut(&[f64]),
        progress: impl FnMut(f64, f64),
        interrupt: impl FnMut() -> bool,
    ) -> (RunSummary, Option<SimError>) {
        let s = &self.solver;
        let settings = StepSettings {
            rtol: s.rtol,
            atol: self.atol.clone(),
            h_max: s.max_step,
            h_min: s.min_step,
            h_initial: s.initial_step,
            ..StepSettings::default()
        };
        let (implicit, m) = (self.system.implicit_states(), self.system.second_order());
        match self.solver.method {
            Method::RosW => self.drive(RosW::new(settings, 0.0, &self.y0, implicit, m), sink, progress, interrupt),
            Method::Dopri5 => self.drive(Dopri5::new(settings, 0.0, &self.y0), sink, progress, interrupt),
            Method::Auto => {
                let rosw = RosW::new(settings.clone(), 0.0, &self.y0, implicit, m);
                self.drive(Switching::new(Dopri5::new(settings, 0.0, &self.y0), rosw), sink, progress, interrupt)
            }
        }
    }

    /// The run loop, for any integrator: steps until the end (or until `interrupt()`),
    /// reporting progress.
    fn drive<I: Stepper<DropSystem>>(
        &mut self,
        ig: I,
        sink: impl FnMut(&[f64]),
        mut progress: impl FnMut(f64, f64),
        mut interrupt: impl FnMut() -> bool,
    ) -> (RunSummary, Option<SimError>) {
        if self.system.ambs.is_empty() {
            self.system.set_failed(true); // nothing holds the rotor: the drop starts at once
        }
        let mut run = Run::new(self, ig, sink);
        run.start();
        let mut last_progress = -1.0;
        while run.ig.t() < run.sim.event.end_time {
            let mut stepped = run.step().map(|_| ());
            let now = run.ig.t();
            // a run that has reached its end is complete, whatever `interrupt` would say
            if stepped.is_ok() && now < run.sim.event.end_time && interrupt() {
                stepped = Err(SimError::Interrupted { t: now });
            }
            if let Err(e) = stepped {
                let mut summary = run.finish();
                summary.warnings.push(Warning::general(
                    codes::CUT_SHORT,
                    format!(
                        "the run stopped at t = {} s of {} s: {e}; the figures cover that span only",
                        crate::units::short(summary.simulated_s),
                        crate::units::short(self.event.end_time)
                    ),
                ));
                return (summary, Some(e));
            }
            let t = run.ig.t();
            if t - last_progress >= 0.01 {
                last_progress = t;
                progress(t, run.speed_rpm());
            }
        }
        (run.finish(), None)
    }
}

/// Why a step of the run loop stopped: an accepted step, or a root or a timed change at
/// which the integrator restarts ([`Recorder::on_stop`] receives all but the plain steps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// An accepted step ended at `t`.
    Stepped { t: f64 },
    /// A contact started at `bearing` at `t` (a root).
    ContactStarted { bearing: usize, t: f64 },
    /// The contact force of `bearing` has a kink at `t` (a root: separation inside).
    ContactKink { bearing: usize, t: f64 },
    /// The AMBs failed at `t` (a root of the delevitation angle, or the failure time).
    Failed { t: f64 },
    /// Sudden unbalance appeared at `t` (a timed change).
    UnbalanceStarted { t: f64 },
}

/// A run in progress: the simulation, its integrator, the roots and the record.
struct Run<'s, I, F: FnMut(&[f64])> {
    sim: &'s mut Simulation,
    ig: I,
    roots: Roots,
    rec: SummaryRecorder<F>,
    events: u64,
    /// Samples: the next one's index, the interval, the end, a state and an output buffer.
    next_sample: usize,
    dt_sample: f64,
    y: Vec<f64>,
    out: Vec<f64>,
}

impl<'s, I: Stepper<DropSystem>, F: FnMut(&[f64])> Run<'s, I, F> {
    fn new(sim: &'s mut Simulation, ig: I, sink: F) -> Self {
        let roots = Roots::new(&sim.system, &sim.event.failure, ig.y());
        let rec = SummaryRecorder::new(sim, sink);
        let (dim, channels) = (sim.system.dim(), sim.channels().len());
        let dt_sample = 1.0 / sim.solver.sample_rate;
        Run { sim, ig, roots, rec, events: 0, next_sample: 0, dt_sample, y: vec![0.0; dim], out: vec![0.0; channels] }
    }

    /// What holds at t = 0 before any step: a failure at or before 0 fails now (not after
    /// the first step), a bearing already in contact starts its contact now (no onset root
    /// will find it); then the first sample.
    fn start(&mut self) {
        let t = self.ig.t();
        self.sim.system.speed.enter(t);
        if let Failure::AtTime(tf) = self.sim.event.failure {
            if tf <= t && !self.sim.system.failed() {
                self.sim.system.set_failed(true);
                self.restart_here();
                self.rec.on_stop(&Stop::Failed { t });
            }
        }
        let mut g = vec![0.0; self.sim.system.bearings.len()];
        self.sim.system.penetrations(self.ig.y(), &mut g);
        for (bearing, _) in g.iter().enumerate().filter(|(_, d)| **d >= 0.0) {
            self.events += 1;
            self.rec.on_stop(&Stop::ContactStarted { bearing, t });
        }
        self.emit_until(t);
    }

    fn speed_rpm(&self) -> f64 {
        self.sim.spin_sign * self.ig.y()[self.sim.system.spin_index()] / RPM
    }

    /// The next time a step must end at: the failure time, a sudden unbalance's start, the end.
    fn next_stop(&self) -> f64 {
        let (t, sys) = (self.ig.t(), &self.sim.system);
        let mut limit = match self.sim.event.failure {
            Failure::AtTime(tf) if !sys.failed() && tf > t => tf.min(self.sim.event.end_time),
            _ => self.sim.event.end_time,
        };
        for (_, ts) in sys.forcing.pending_starts() {
            if ts > t {
                limit = limit.min(ts);
            }
        }
        // a prescribed speed's kinks: its acceleration jumps there
        if let Some(&tk) = sys.speed.drive.profile().and_then(|p| p.kinks().iter().find(|&&tk| tk > t)) {
            limit = limit.min(tk);
        }
        limit
    }

    /// One accepted step, then the earliest root in it (the run restarts there) and the timed
    /// changes at its end.
    fn step(&mut self) -> Result<Stop, SimError> {
        let t0 = self.ig.t();
        let limit = self.next_stop();
        let t1 = self.ig.step(&mut self.sim.system, limit).map_err(|e| self.step_error(e))?.t();
        // peaks between samples: the contacts of the last right-hand side are the step end's
        self.sim.system.record(t1);
        if let Some((owner, reason)) = self.sim.system.stop(t1) {
            return Err(SimError::Stopped { t: t1, owner, reason });
        }
        self.rec.on_step(&self.sim.system);
        self.check_penetrations()?;
        let mut stop = Stop::Stepped { t: t1 };
        match self.roots.earliest(&self.sim.system, &self.ig, t0, t1) {
            Some((t, kind)) => {
                self.emit_until(t);
                let mut y = std::mem::take(&mut self.y);
                self.ig.dense(t, &mut y);
                stop = match kind {
                    EventKind::ContactOnset(bearing) => {
                        self.events += 1;
                        Stop::ContactStarted { bearing, t }
                    }
                    EventKind::ContactKink(bearing) => Stop::ContactKink { bearing, t },
                    EventKind::FailureAngle => {
                        // the equations change first: the integrator re-reads its implicit states
                        self.sim.system.set_failed(true);
                        Stop::Failed { t }
                    }
                };
                self.ig.reset(&self.sim.system, t, &y);
                self.roots.restart(&self.sim.system, &y, kind);
                self.y = y;
                self.rec.on_stop(&stop);
            }
            None => {
                self.emit_until(t1);
                self.roots.accept(&self.sim.system, self.ig.y());
            }
        }
        // timed changes: a sudden unbalance (blade loss) appears; the AMBs fail at their time
        let sys = &mut self.sim.system;
        let now = self.ig.t();
        let started: Vec<usize> = sys.forcing.pending_starts().filter(|&(_, ts)| now >= ts).map(|(i, _)| i).collect();
        if !started.is_empty() {
            for i in started {
                sys.forcing.unbalance_active[i] = true;
            }
            self.restart_here();
            stop = Stop::UnbalanceStarted { t: now };
            self.rec.on_stop(&stop);
        }
        // a kink of the prescribed speed: the next segment's Ω̇ from here
        let speed = &self.sim.system.speed;
        if speed.drive.profile().is_some_and(|p| p.acceleration(now) != speed.drive_acceleration) {
            self.sim.system.speed.enter(now);
            self.restart_here();
        }
        if let Failure::AtTime(tf) = self.sim.event.failure {
            if !self.sim.system.failed() && now >= tf {
                self.sim.system.set_failed(true);
                self.restart_here();
                stop = Stop::Failed { t: now };
                self.rec.on_stop(&stop);
            }
        }
        Ok(stop)
    }

    /// Restarts the integrator at its current point (the equations changed).
    fn restart_here(&mut self) {
        self.y.copy_from_slice(self.ig.y());
        self.ig.reset(&self.sim.system, self.ig.t(), &self.y);
    }

    /// A rotor driven into its bearing by more than its journal radius has passed through it:
    /// the state grows without bound (a growing dry-friction backward whirl or whip, which
    /// the orbit shows, a contact far too soft for the loads, or a numerical blow-up). A deep
    /// but bounded penetration, such as a soft contact's steady rolling whirl or a 5 µm
    /// clearance under a normal drop's force, is not stopped: it is a warning
    /// ([`codes::DEEP_PENETRATION`]).
    fn check_penetrations(&mut self) -> Result<(), SimError> {
        let t = self.ig.t();
        let sys = &self.sim.system;
        let g = self.roots.step_ended(sys, self.ig.y());
        for (b, (&depth, bb)) in g.iter().zip(&sys.bearings).enumerate() {
            if depth.is_nan() {
                return Err(SimError::NotFinite { t, state: bb.states.race, owner: bb.label() });
            }
            let journal = bb.params.contact.journal_radius;
            if depth > journal {
                let bearing = bb.name.clone();
                return Err(match self.rec.growing_backward_whirl(b) {
                    Some(diagnosis) => SimError::Whirl { t, bearing, penetration_um: depth * 1e6, diagnosis },
                    None => SimError::Penetration { t, bearing, depth_m: depth, journal_radius_m: journal },
                });
            }
        }
        Ok(())
    }

    /// The run error of an integrator's.
    fn step_error(&self, e: StepError) -> SimError {
        match e {
            StepError::NotFinite { t, index } => {
                SimError::NotFinite { t, state: index, owner: self.sim.system.state_owner(index) }
            }
            StepError::StepTooSmall { t, h } => match self.ig.y().iter().position(|v| !v.is_finite()) {
                Some(index) => SimError::NotFinite { t, state: index, owner: self.sim.system.state_owner(index) },
                None => SimError::StepTooSmall { t, h },
            },
        }
    }

    /// Emits the samples with t_k ≤ `upto` from the last step's dense output (or the state at
    /// t = 0).
    fn emit_until(&mut self, upto: f64) {
        let end = self.sim.event.end_time;
        loop {
            let ts = self.next_sample as f64 * self.dt_sample;
            if ts > upto + 1e-12 || ts > end + 1e-12 {
                break;
            }
            if ts >= self.ig.t() - 1e-15 {
                self.y.copy_from_slice(self.ig.y());
            } else {
                self.ig.dense(ts, &mut self.y);
            }
            let sys = &mut self.sim.system;
            sys.outputs(ts, &self.y, self.sim.spin_sign, &mut self.out);
            sys.record(ts);
            self.rec.on_sample(sys, ts, &self.y, &self.out);
            self.next_sample += 1;
        }
    }

    /// The summary, with the system observed at the final state (the final forces).
    fn finish(self) -> RunSummary {
        self.sim.system.observe(self.ig.y());
        let mut stats = self.ig.stats();
        stats.events += self.events;
        self.rec.finish(self.sim, self.ig.t(), self.ig.y(), stats)
    }
}
