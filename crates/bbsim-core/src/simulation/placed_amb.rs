//! An AMB placed on the rotor, as a [`SubModel`]: the controller, amplifiers and
//! electromagnets (§3.5, Figure 14, eq. 3.22) or the linear stiffness and damping, reading the
//! rotor at its sensor (with run-out, §3.4.3, 4.7, and the failure mode's faulty signals,
//! Table 8) and pushing it at its actuator.

use std::f64::consts::FRAC_PI_2;
use std::ops::Range;

use crate::figures::{Figure, Figures, Owner};
use crate::model::amb::{AmbModel, AmbState, AmbSwitches, CURRENT_FLOOR};
use crate::model::runout::RunoutProfile;

use super::forward_difference::forward_jacobian;
use super::submodel::{Channels, Jac, Offered, Point, Stage, StateLayout, SubModel, ToleranceScales};

/// A run-out on one probe's reading: the surface profile r(ψ), or a measured trace m(θ) of
/// that probe.
#[derive(Debug, Clone, PartialEq)]
pub enum ReadingRunout {
    Surface(RunoutProfile),
    Trace(RunoutProfile),
}

/// An AMB placed on the rotor.
#[derive(Debug, Clone)]
pub struct PlacedAmb {
    pub name: String,
    /// Probe indices of the actuator and the sensor nodes.
    pub actuator: usize,
    pub sensor: usize,
    pub model: AmbModel,
    /// Its states (`AmbModel::n_states`).
    pub states: Range<usize>,
    /// What it does once failed (its Table 8 mode, or all on for one that keeps working).
    pub failure: AmbSwitches,
    /// The run-out on its (x, y) readings (`DropSystem::set_runout`).
    pub runout: [Option<ReadingRunout>; 2],
    /// Its force of the last right-hand side or `observe`, (x, y) N.
    pub last_force: [f64; 2],
    /// The largest magnitude of its force so far, N ([`SubModel::record`]).
    pub peak_force: f64,
}

/// The largest magnitude of an AMB's force over the run, N (every accepted step's end and
/// every sample): against its force limit, how hard it held before the failure.
pub const PEAK_FORCE: Figure = Figure::number("peak_force_n", "N", "peak AMB force", 0);

impl PlacedAmb {
    /// An AMB, its states taken from `layout`.
    pub fn new(name: String, actuator: usize, sensor: usize, model: AmbModel, layout: &mut StateLayout) -> Self {
        let states = layout.take(model.n_states());
        PlacedAmb {
            name,
            actuator,
            sensor,
            model,
            states,
            failure: AmbSwitches::ALL_OFF,
            runout: [None, None],
            last_force: [0.0; 2],
            peak_force: 0.0,
        }
    }

    /// Its switches: all on before the failure, its failure mode's after.
    #[inline]
    pub fn switches(&self, failed: bool) -> AmbSwitches {
        if failed {
            self.failure
        } else {
            AmbSwitches::ALL_ON
        }
    }

    /// The kinematic inputs: [sensor reading, reading rate, actuator position, actuator
    /// velocity], each (x, y). The reading is the sensor node's position plus the run-out the
    /// probes see, r(−θ) on x and r(π/2 − θ) on y, rate −Ω·r′. The linear model is collocated
    /// (it acts on the actuator displacement): its run-out adds to the actuator.
    #[inline]
    pub fn inputs(&self, at: &Point<'_>) -> [[f64; 2]; 4] {
        let (y, rotor) = (at.y, at.rotor);
        let n = rotor.n;
        let (q, v) = (&y[..n], &y[n..2 * n]);
        let mut k = [
            rotor.probe_position(self.sensor, q),
            rotor.probe_position(self.sensor, v),
            rotor.probe_position(self.actuator, q),
            rotor.probe_position(self.actuator, v),
        ];
        let (spin, angle) = (at.spin(), at.angle());
        let i = if matches!(self.model, AmbModel::Linear { .. }) { 2 } else { 0 };
        for (j, phi) in [0.0, FRAC_PI_2].into_iter().enumerate() {
            match &self.runout[j] {
                None => {}
                // the surface: the probe at φ sees the body angle φ − θ
                Some(ReadingRunout::Surface(p)) => {
                    let (r, dr) = p.eval(phi - angle);
                    k[i][j] += r;
                    k[i + 1][j] -= spin * dr;
                }
                // a measured trace of this probe against the rotor angle
                Some(ReadingRunout::Trace(p)) => {
                    let (m, dm) = p.eval(angle);
                    k[i][j] += m;
                    k[i + 1][j] += spin * dm;
                }
            }
        }
        k
    }

    /// Whether it is dormant: its amplifiers and controller off and every coil empty (below
    /// [`CURRENT_FLOOR`]), so that its state derivatives and its force are exactly zero and the
    /// right-hand side and the Jacobian skip it (mode 13, ~1.4 s after the failure).
    #[inline]
    pub fn dormant(&self, at: &Point<'_>) -> bool {
        let sw = self.switches(at.failed);
        if !sw.all_off() || sw.controller_on {
            return false;
        }
        match &self.model {
            AmbModel::Linear { .. } => true,
            AmbModel::Controller(_) => {
                AmbState::read_from(&at.y[self.states.clone()]).currents().iter().all(|i| i.abs() < CURRENT_FLOOR)
            }
        }
    }

    /// What its controller sees as the rotor position (x, y), m: the reading with run-out and
    /// with the failure mode's faulty signals (Table 8). For the linear model, the actuator
    /// displacement with run-out.
    pub fn sensor_reading(&self, at: &Point<'_>) -> [f64; 2] {
        let k = self.inputs(at);
        match &self.model {
            AmbModel::Linear { .. } => k[2],
            AmbModel::Controller(p) => {
                let sw = self.switches(at.failed);
                std::array::from_fn(|j| crate::model::amb::faulty_reading(p, j, sw.sensors[j], k[0][j], k[1][j]).0)
            }
        }
    }
}

impl SubModel for PlacedAmb {
    fn label(&self) -> String {
        format!("AMB {}", self.name)
    }

    fn states(&self) -> Range<usize> {
        self.states.clone()
    }

    fn initial_state(&self, y0: &mut [f64]) {
        self.model.write_levitated_state(&mut y0[self.states.clone()]);
    }

    fn atol(&self, s: &ToleranceScales, atol: &mut [f64]) {
        for a in &mut atol[self.states.clone()] {
            *a = s.rtol * 1e-3;
        }
    }

    /// A switched-off AMB's states (decaying coil currents, a controller acting on nothing)
    /// are not stiff enough to matter: explicit.
    fn implicit_states(&self, failed: bool, out: &mut Vec<usize>) {
        if !(failed && self.failure.all_off()) {
            out.extend(self.states.clone());
        }
    }

    fn observe(&mut self, at: &Point<'_>, _offered: &mut Offered) {
        let [_, _, act, act_v] = self.inputs(at);
        self.last_force = self.model.force(&at.y[self.states.clone()], self.switches(at.failed), act, act_v);
    }

    fn rhs(&mut self, x: &mut Stage<'_>) {
        let at = x.at;
        if self.dormant(&at) {
            x.dy[self.states.clone()].fill(0.0);
            self.last_force = [0.0; 2];
            return;
        }
        let [sensor, sensor_v, act, act_v] = self.inputs(&at);
        let f = self.model.derivatives(
            &at.y[self.states.clone()],
            self.switches(at.failed),
            sensor,
            sensor_v,
            act,
            act_v,
            &mut x.dy[self.states.clone()],
        );
        x.add_force(self.actuator, f);
        self.last_force = f;
    }

    /// Axis by axis (the axes do not interact): forward differences of the outputs (4 state
    /// derivatives, force) with respect to the inputs (4 states, sensor position and velocity,
    /// actuator position and velocity). Run-out shifts the readings; its slopes in θ and Ω
    /// are left out.
    fn jacobian(&self, at: &Point<'_>, jm: &mut Jac<'_>) {
        if self.dormant(at) {
            return; // no force, no state derivatives: no terms
        }
        let (y, r, n) = (at.y, at.rotor, at.rotor.n);
        let vi = n;
        let switches = self.switches(at.failed);
        let model = &self.model;
        let ns = model.axis_states();
        let kin = self.inputs(at);
        let probes = [self.sensor, self.sensor, self.actuator, self.actuator];
        let [fx, fy] = &r.probe_forces[self.actuator];
        let mut p = std::mem::take(jm.p);
        for ax in 0..2 {
            let o = self.states.start + ax * ns;
            let mut x0 = [0.0; 8];
            x0[..ns].copy_from_slice(&y[o..o + ns]);
            for c in 0..4 {
                x0[4 + c] = kin[c][ax];
            }
            let g = |x: &[f64; 8]| {
                let mut out = [0.0; 5];
                let (ds, f) = out.split_at_mut(4);
                f[0] = model.axis_derivatives(ax, &x[..ns], switches, x[4], x[5], x[6], x[7], &mut ds[..ns]);
                out
            };
            let mut dx = [0.0; 8];
            for j in 0..ns {
                dx[j] = 1e-7 * x0[j].abs().max(1e-3);
            }
            dx[4..].copy_from_slice(&[1e-9, 1e-6, 1e-9, 1e-6]);
            // explicit states: only the force's dependence on the rotor at the actuator
            let states_implicit = ns > 0 && jm.implicit(o);
            if !states_implicit {
                dx[..6].fill(0.0);
            }
            if !model.force_depends_on_velocity() {
                dx[7] = 0.0;
            }
            let d = forward_jacobian(x0, dx, g(&x0), g);
            let fa = if ax == 0 { fx } else { fy };
            for c in 0..4 {
                let pr = &r.probe_rows[probes[c]][ax];
                let velocity = c % 2 == 1;
                // state rows (outputs 0..ns)
                if states_implicit {
                    for out in 0..ns {
                        jm.add_row(o + out, velocity, d[out][4 + c], pr);
                    }
                }
                // rotor rows (force, output 4)
                let w = d[4][4 + c];
                if w != 0.0 {
                    for (pj, x) in p.iter_mut().zip(pr) {
                        *pj = w * x;
                    }
                    jm.add_rotor_outer(fa, velocity, &p);
                }
            }
            if states_implicit {
                for out in 0..ns {
                    for j in 0..ns {
                        jm.add(o + out, o + j, d[out][j]);
                    }
                }
                for j in 0..ns {
                    let w = d[4][j];
                    if w != 0.0 {
                        for i in 0..n {
                            jm.add(vi + i, o + j, fa[i] * w);
                        }
                    }
                }
            }
        }
        *jm.p = p;
    }

    fn record(&mut self, _t: f64) {
        self.peak_force = self.peak_force.max(self.last_force[0].hypot(self.last_force[1]));
    }

    fn figures(&self, _at: &Point<'_>, _spin_sign: f64, out: &mut Figures) {
        out.owner(Owner::amb(&self.name));
        out.number(&PEAK_FORCE, Some(self.peak_force));
    }

    fn channels(&self, at: &Point<'_>, _spin_sign: f64, out: &mut Channels<'_>) {
        let cur = match &self.model {
            AmbModel::Controller(_) => AmbState::read_from(&at.y[self.states.clone()]).currents(),
            _ => [0.0; 4],
        };
        out.prefix(&self.name);
        for (s, i) in ["i_x_upper_a", "i_x_lower_a", "i_y_upper_a", "i_y_lower_a"].into_iter().zip(cur) {
            out.put(s, i);
        }
        out.put("force_x_n", self.last_force[0]);
        out.put("force_y_n", self.last_force[1]);
        let reading = self.sensor_reading(at);
        out.put("sensor_x_m", reading[0]);
        out.put("sensor_y_m", reading[1]);
    }
}
