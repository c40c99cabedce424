//! The equations of a drop: one flat state vector and its right-hand side, assembled from the
//! sub-models ([`SubModel`]) in fixed stages: the backup bearings (contacts, races, housings),
//! the AMBs, the rotor speed, the forcing (loads, unbalance), the rotor's accelerations.
//!
//! State layout ([`StateLayout`]): q (n), q̇ (n), Ω, θ, then per backup bearing its
//! [`BearingStates`], then per AMB its `AmbModel::n_states` states, then the states of the later
//! sub-models ([`DropSystem::add_submodel`]) in the order they were added.
//!
//! [`BearingStates`]: super::placed_bearing::BearingStates

use crate::contact::ContactForces;
use crate::figures::Figures;
use crate::integrate::{OdeSystem, SecondOrderBlock};
use crate::model::amb::AmbSwitches;
use crate::model::backup_bearing::BackupBearing;
use crate::model::drag::RotorDrag;
use crate::model::load::ExternalLoad;
use crate::model::runout::RunoutProfile;
use crate::model::Unbalance;

use super::forcing::Forcing;
use super::placed_amb::{PlacedAmb, ReadingRunout};
use super::placed_bearing::PlacedBearing;
use super::rotor_speed::RotorSpeed;
use super::submodel::{BearingAdjustment, Channels, Offered, Point, Stage, StateLayout, SubModel, ToleranceScales};
use super::ModalRotor;

/// A run-out on one probe's reading: the surface profile r(ψ) (index into
/// [`DropSystem::runout`]), or a measured trace m(θ) of that probe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbeRunout {
    Surface(usize),
    Trace(usize),
}

/// The fewest modes at which the Jacobian offers the implicit integrator its structured
/// velocity rows (`jacobian.rs`). Below it the dense LU of the iteration matrix (order n + 3
/// after the failure) is a small part of a step.
pub const STRUCTURED_MIN_MODES: usize = 24;

/// The drop equations.
pub struct DropSystem {
    pub rotor: ModalRotor,
    /// The states handed out so far.
    pub layout: StateLayout,
    pub speed: RotorSpeed,
    pub bearings: Vec<PlacedBearing>,
    pub ambs: Vec<PlacedAmb>,
    pub forcing: Forcing,
    /// The sub-models a feature adds after the built-in ones ([`add_submodel`](Self::add_submodel)):
    /// their stage comes last, and reads what the others offer.
    pub later: Vec<Box<dyn SubModel + Send>>,
    /// What the stages offer the later ones ([`Offered`]), refilled by every right-hand side.
    pub offered: Offered,
    /// Before the failure the AMBs work ([`set_failed`](Self::set_failed)); whether the speed
    /// is then free is the drive's ([`RotorSpeed::drive`]).
    pub(super) failed: bool,
    /// Run-out profiles (sections 3.4.3, 4.7), referred to by index below
    /// ([`set_runout`](Self::set_runout)).
    pub runout: Vec<RunoutProfile>,
    /// Per AMB and probe (x, y), the run-out on that probe's reading.
    pub amb_runout: Vec<[Option<ProbeRunout>; 2]>,
    /// Per backup bearing, the profile on its contact gap.
    pub bearing_runout: Vec<Option<usize>>,
    /// The states the implicit integrator treats implicitly, and each state's position among
    /// them (see `jacobian.rs`).
    pub(super) implicit: Vec<usize>,
    pub(super) pos: Vec<usize>,
    pub(super) jac_scratch: Vec<f64>,
    /// The structured velocity rows the Jacobian offers the implicit integrator (see
    /// `jacobian.rs`), `None` when it offers none.
    pub(super) block: Option<SecondOrderBlock>,
    adjust_scratch: Vec<BearingAdjustment>,
}

impl DropSystem {
    /// A rotor spinning at `initial_speed` (rad/s), nothing placed on it yet: add the backup
    /// bearings, then the AMBs (their states follow in that order).
    pub fn new(rotor: ModalRotor, drag: RotorDrag, polar_inertia: f64, initial_speed: f64) -> Self {
        let layout = StateLayout::new(rotor.n);
        let speed = RotorSpeed::new(&layout, drag, polar_inertia, initial_speed);
        let mut sys = DropSystem {
            rotor,
            layout,
            speed,
            bearings: Vec::new(),
            ambs: Vec::new(),
            forcing: Forcing::default(),
            later: Vec::new(),
            offered: Offered::default(),
            failed: false,
            runout: Vec::new(),
            amb_runout: Vec::new(),
            bearing_runout: Vec::new(),
            implicit: Vec::new(),
            pos: Vec::new(),
            jac_scratch: Vec::new(),
            block: None,
            adjust_scratch: Vec::new(),
        };
        sys.set_structured_jacobian(sys.rotor.n >= STRUCTURED_MIN_MODES);
        sys.relayout();
        sys
    }

    /// Places a backup bearing at probe `probe`.
    pub fn add_bearing(&mut self, name: String, probe: usize, params: BackupBearing) {
        assert!(self.ambs.is_empty(), "the backup bearings' states come before the AMBs'");
        let index = self.bearings.len();
        self.bearings.push(PlacedBearing::new(name, index, probe, params, &mut self.layout));
        self.offered.bearings.push(Default::default());
        self.bearing_runout.push(None);
        self.relayout();
    }

    /// Places an AMB acting at probe `actuator`, read at probe `sensor`.
    pub fn add_amb(&mut self, name: String, actuator: usize, sensor: usize, model: crate::model::amb::AmbModel) {
        self.ambs.push(PlacedAmb::new(name, actuator, sensor, model, &mut self.layout));
        self.amb_runout.push([None; 2]);
        self.relayout();
    }

    /// Adds a sub-model after the built-in ones, its states taken from [`Self::layout`] (after
    /// the AMBs'): its stage runs last in the right-hand side and in `observe`, reading
    /// [`Self::offered`]; its Jacobian block, channels and figures follow the others'.
    pub fn add_submodel(&mut self, m: Box<dyn SubModel + Send>) {
        self.later.push(m);
        self.relayout();
        // what it changes holds from the start (a campaign's warm network at t = 0)
        self.apply_adjustments();
    }

    /// Sets the loads and the unbalance planes, each with its probe index.
    pub fn set_forcing(&mut self, unbalance: Vec<(usize, Unbalance)>, loads: Vec<(usize, ExternalLoad)>) {
        self.forcing = Forcing::new(unbalance, loads);
    }

    /// Sets the run-out profiles and, per AMB probe and per bearing, which one it sees.
    pub fn set_runout(
        &mut self,
        profiles: Vec<RunoutProfile>,
        amb_runout: Vec<[Option<ProbeRunout>; 2]>,
        bearing_runout: Vec<Option<usize>>,
    ) {
        for (amb, map) in self.ambs.iter_mut().zip(&amb_runout) {
            amb.runout = map.map(|r| {
                r.map(|r| match r {
                    ProbeRunout::Surface(k) => ReadingRunout::Surface(profiles[k].clone()),
                    ProbeRunout::Trace(k) => ReadingRunout::Trace(profiles[k].clone()),
                })
            });
        }
        for (bb, k) in self.bearings.iter_mut().zip(&bearing_runout) {
            bb.runout = k.map(|k| profiles[k].clone());
        }
        (self.runout, self.amb_runout, self.bearing_runout) = (profiles, amb_runout, bearing_runout);
    }

    /// Every sub-model, in the order of their states and channels.
    pub fn submodels(&self) -> impl Iterator<Item = &dyn SubModel> {
        std::iter::once(&self.speed as &dyn SubModel)
            .chain(self.bearings.iter().map(|b| b as &dyn SubModel))
            .chain(self.ambs.iter().map(|a| a as &dyn SubModel))
            .chain(std::iter::once(&self.forcing as &dyn SubModel))
            .chain(self.later.iter().map(|m| &**m as &dyn SubModel))
    }

    /// The sub-models, to change: in the same order.
    fn submodels_mut(&mut self) -> impl Iterator<Item = &mut dyn SubModel> {
        std::iter::once(&mut self.speed as &mut dyn SubModel)
            .chain(self.bearings.iter_mut().map(|b| b as &mut dyn SubModel))
            .chain(self.ambs.iter_mut().map(|a| a as &mut dyn SubModel))
            .chain(std::iter::once(&mut self.forcing as &mut dyn SubModel))
            .chain(self.later.iter_mut().map(|m| &mut **m as &mut dyn SubModel))
    }

    /// Each sub-model keeps what its figures need, after an accepted step or a sample at `t`
    /// ([`SubModel::record`]).
    pub fn record(&mut self, t: f64) {
        for m in self.submodels_mut() {
            m.record(t);
        }
        self.apply_adjustments();
    }

    /// Applies the later sub-models' slow couplings to the bearings for the coming steps
    /// ([`SubModel::adjust`]).
    fn apply_adjustments(&mut self) {
        if self.later.is_empty() {
            return;
        }
        let mut adjust = std::mem::take(&mut self.adjust_scratch);
        adjust.clear();
        adjust.resize(self.bearings.len(), BearingAdjustment::default());
        for m in &self.later {
            m.adjust(&mut adjust);
        }
        for (b, a) in self.bearings.iter_mut().zip(&adjust) {
            b.adjust(*a);
        }
        self.adjust_scratch = adjust;
    }

    /// The first sub-model that stops the run after the step that ended at `t`
    /// ([`SubModel::stop`]): its label and its reason.
    pub fn stop(&self, t: f64) -> Option<(String, String)> {
        self.later.iter().find_map(|m| m.stop(t).map(|reason| (m.label(), reason)))
    }

    /// The sub-models' figures at the final state `y` ([`SubModel::figures`]).
    pub fn figures(&self, t: f64, y: &[f64], spin_sign: f64) -> Figures {
        let mut out = Figures::new();
        let at = self.point(t, y);
        for m in self.submodels() {
            m.figures(&at, spin_sign, &mut out);
        }
        out
    }

    /// The point `(t, y)` as the sub-models read it.
    #[inline]
    pub fn point<'a>(&'a self, t: f64, y: &'a [f64]) -> Point<'a> {
        Point { t, y, rotor: &self.rotor, failed: self.failed, spin_free: self.speed.drive.spin_free(self.failed) }
    }

    /// Sets what each AMB does after the failure (the implicit states follow).
    pub fn set_failure_switches(&mut self, switches: Vec<AmbSwitches>) {
        for (amb, s) in self.ambs.iter_mut().zip(switches) {
            amb.failure = s;
        }
        self.relayout();
    }

    /// Whether the AMBs have failed.
    pub fn failed(&self) -> bool {
        self.failed
    }

    /// Switches the AMBs off (or on again); the implicit states change with it (the states of a
    /// switched-off AMB are advanced explicitly).
    pub fn set_failed(&mut self, failed: bool) {
        self.failed = failed;
        self.relayout();
    }

    fn relayout(&mut self) {
        (self.implicit, self.pos) = self.implicit_layout();
    }

    /// Number of states.
    pub fn dim_states(&self) -> usize {
        self.layout.dim()
    }

    /// Index of Ω in the state.
    pub fn spin_index(&self) -> usize {
        self.speed.spin
    }

    /// The initial state: the rotor centred (or at `position`, (x, y) m, when nothing holds
    /// it), each sub-model's own (levitated) states.
    pub fn initial_state(&self, position: Option<[f64; 2]>) -> Vec<f64> {
        let mut y0 = vec![0.0; self.dim_states()];
        if let Some([x, y]) = position {
            let [tx, ty] = &self.rotor.translation;
            for i in 0..self.rotor.n {
                y0[i] = x * tx[i] + y * ty[i];
            }
        }
        for m in self.submodels() {
            m.initial_state(&mut y0);
        }
        y0
    }

    /// The absolute tolerances: rtol times each state's scale (the rotor's modal coordinates
    /// scaled by their largest probe row, so that a probe moving by the clearance is resolved
    /// to rtol).
    pub fn atol(&self, scales: &ToleranceScales) -> Vec<f64> {
        let n = self.rotor.n;
        let mut atol = vec![0.0; self.dim_states()];
        for i in 0..n {
            let s = self.rotor.probe_rows.iter().flat_map(|r| [r[0][i].abs(), r[1][i].abs()]).fold(1e-12, f64::max);
            atol[i] = scales.rtol * scales.clearance / s;
            atol[n + i] = scales.rtol * scales.clearance * scales.frequency / s;
        }
        for m in self.submodels() {
            m.atol(scales, &mut atol);
        }
        atol
    }

    /// What state `index` belongs to, for messages: "backup bearing bb1 (race)".
    pub fn state_owner(&self, index: usize) -> String {
        if index < 2 * self.rotor.n {
            return "the rotor".into();
        }
        for m in self.submodels() {
            let r = m.states();
            if r.contains(&index) {
                return match m.state_name(index - r.start) {
                    "" => m.label(),
                    what => format!("{} ({what})", m.label()),
                };
            }
        }
        "the model".into()
    }

    /// The sampled channels' names, with units: t_s, then each sub-model's.
    pub fn channel_names(&self, y: &[f64], spin_sign: f64) -> Vec<String> {
        let mut names = Vec::new();
        let mut out = Channels::names(&mut names);
        out.put("t_s", 0.0);
        let at = self.point(0.0, y);
        for m in self.submodels() {
            m.channels(&at, spin_sign, &mut out);
        }
        names
    }

    /// Writes the sampled outputs at `(t, y)` into `out` (one per channel).
    pub fn outputs(&mut self, t: f64, y: &[f64], spin_sign: f64, out: &mut [f64]) {
        self.observe(y);
        let mut ch = Channels::values(out);
        ch.put("t_s", t);
        let at = self.point(t, y);
        for m in self.submodels() {
            m.channels(&at, spin_sign, &mut ch);
        }
    }

    /// Rotor centre at bearing `b` relative to the bearing (housing) centre and offset, and its
    /// velocity.
    #[inline]
    pub fn bearing_kinematics(&self, b: usize, y: &[f64]) -> ([f64; 2], [f64; 2]) {
        self.bearings[b].kinematics(&self.point(0.0, y))
    }

    /// Run-out r (m) and its rate ṙ (m/s) on bearing `b`'s gap ([`PlacedBearing::contact_runout`]).
    #[inline]
    pub fn contact_runout(&self, b: usize, e: [f64; 2], e_dot: [f64; 2], y: &[f64]) -> (f64, f64) {
        self.bearings[b].contact_runout(e, e_dot, &self.point(0.0, y))
    }

    /// The kinematic inputs of AMB `a` ([`PlacedAmb::inputs`]).
    #[inline]
    pub fn amb_inputs(&self, a: usize, y: &[f64]) -> [[f64; 2]; 4] {
        self.ambs[a].inputs(&self.point(0.0, y))
    }

    /// The contact of each bearing at the last right-hand side or [`observe`](Self::observe).
    pub fn last_contacts(&self) -> Vec<ContactForces> {
        self.bearings.iter().map(|b| b.last).collect()
    }

    /// The force of each AMB at the last right-hand side or [`observe`](Self::observe).
    pub fn last_amb_forces(&self) -> Vec<[f64; 2]> {
        self.ambs.iter().map(|a| a.last_force).collect()
    }

    /// Evaluates only what the outputs show (the contacts, the AMB forces) at state `y`, as
    /// the right-hand side would.
    pub fn observe(&mut self, y: &[f64]) {
        let spin_free = self.speed.drive.spin_free(self.failed);
        let at = Point { t: 0.0, y, rotor: &self.rotor, failed: self.failed, spin_free };
        for b in &mut self.bearings {
            b.observe(&at, &mut self.offered);
        }
        for a in &mut self.ambs {
            a.observe(&at, &mut self.offered);
        }
        for m in &mut self.later {
            m.observe(&at, &mut self.offered);
        }
    }

    /// Per bearing, the switch function of its contact force's kink inside the contact and
    /// its penetration ([`PlacedBearing::switch_value`]).
    pub fn contact_switches(&self, y: &[f64], out: &mut [(f64, f64)]) {
        let at = self.point(0.0, y);
        for (b, o) in self.bearings.iter().zip(out.iter_mut()) {
            *o = b.switch_value(&b.contact_at(&at));
        }
    }

    /// [`Self::contact_switches`] from the contacts of the last right-hand side, without
    /// evaluating them again.
    pub fn last_contact_switches(&self, out: &mut [(f64, f64)]) {
        for (b, o) in self.bearings.iter().zip(out.iter_mut()) {
            *o = b.switch_value(&b.last);
        }
    }

    /// Penetration of each bearing, run-out included (event functions: contact starts when
    /// one crosses 0).
    pub fn penetrations(&self, y: &[f64], out: &mut [f64]) {
        let at = self.point(0.0, y);
        for (b, o) in self.bearings.iter().zip(out.iter_mut()) {
            *o = b.penetration(&at);
        }
    }
}

impl OdeSystem for DropSystem {
    fn dim(&self) -> usize {
        self.layout.dim()
    }

    /// The stages, in this order: the rotor's kinematics (q̇ = v); the backup bearings; the
    /// AMBs; the rotor speed (it needs the contacts' torques); the loads and unbalance (it
    /// needs Ω̇); the later sub-models (they read what the others offer); the rotor's
    /// accelerations (3.1).
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.rotor.n;
        dy[..n].copy_from_slice(&y[n..2 * n]);
        dy[n..2 * n].fill(0.0);
        let spin_free = self.speed.drive.spin_free(self.failed);
        let at = Point { t, y, rotor: &self.rotor, failed: self.failed, spin_free };
        let mut x = Stage { at, dy, spin_torque: 0.0, spin_acceleration: 0.0, offered: &mut self.offered };
        for b in &mut self.bearings {
            b.rhs(&mut x);
        }
        for a in &mut self.ambs {
            a.rhs(&mut x);
        }
        self.speed.rhs(&mut x);
        self.forcing.rhs(&mut x);
        for m in &mut self.later {
            m.rhs(&mut x);
        }
        let (q, v) = (&y[..n], &y[n..2 * n]);
        self.rotor.accelerations(q, v, y[2 * n], &mut x.dy[n..2 * n]);
    }
}
