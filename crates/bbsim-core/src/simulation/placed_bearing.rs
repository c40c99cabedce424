//! A backup bearing placed on the rotor, as a [`SubModel`]: the contact law at its probe
//! (normal force (3.10)–(3.14), friction (3.15)–(3.17), run-out on the gap, §3.4.3, 4.7), the
//! inner race's spin-up against its drag (3.18) and the housing on its mount (3.8), (3.9).
//!
//! States [`BearingStates`]: ω_race, then the housing's displacement (x, y) and velocity (x, y)
//! (zero and constant for a rigid housing; always taken, so the layout does not depend on it).
//!
//! ```
//! use bbsim_core::simulation::{Simulation, SubModel};
//! let model = bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "rig").unwrap();
//! let sim = Simulation::new(&model).unwrap();
//! let bb = &sim.system.bearings[0];
//! assert_eq!(bb.label(), "backup bearing bb1");
//! assert_eq!(bb.state_name(bb.states.race - bb.states().start), "race");
//! // its channels are named by the same function that fills them
//! assert!(sim.channels().iter().any(|c| c == "bb1_normal_force_n"));
//! ```

use std::ops::Range;

use crate::contact::{
    contact_forces_with_runout, contact_jacobian_with_runout, BearingHeat, ContactForces, ContactParams,
};
use crate::figures::{Figure, Figures, Owner};
use crate::model::backup_bearing::BackupBearing;
use crate::model::drag::{DragTorque, RaceDrag};
use crate::model::runout::RunoutProfile;
use crate::units::RPM;

use super::submodel::{
    combine, BearingAdjustment, Channels, Jac, Offered, Point, Stage, StateLayout, SubModel, ToleranceScales,
};

/// Number of states of a backup bearing.
pub const BB_STATES: usize = 5;

/// Where a backup bearing's states sit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BearingStates {
    /// Inner-race speed ω, rad/s.
    pub race: usize,
    /// Housing displacement (x, y), m.
    pub housing_position: [usize; 2],
    /// Housing velocity (x, y), m/s.
    pub housing_velocity: [usize; 2],
}

impl BearingStates {
    /// Takes the bearing's states from the layout.
    pub fn take(layout: &mut StateLayout) -> Self {
        let r = layout.take(BB_STATES);
        let o = r.start;
        BearingStates { race: o, housing_position: [o + 1, o + 2], housing_velocity: [o + 3, o + 4] }
    }

    /// All of them.
    pub fn range(&self) -> Range<usize> {
        self.race..self.race + BB_STATES
    }
}

/// A backup bearing placed on the rotor.
#[derive(Debug, Clone)]
pub struct PlacedBearing {
    pub name: String,
    /// Its index among the backup bearings (its entry of [`Offered::bearings`]).
    pub index: usize,
    /// Probe index of its node.
    pub probe: usize,
    pub params: BackupBearing,
    /// The contact law's parameters (from `params`, prepared once; the clearance as adjusted,
    /// [`adjust`](Self::adjust)).
    pub contact: ContactParams,
    /// The race drag (`params.race_drag`, its preload as adjusted).
    pub race_drag: RaceDrag,
    /// What the later sub-models change in it for the coming steps ([`BearingAdjustment`]).
    pub adjustment: BearingAdjustment,
    /// Its states.
    pub states: BearingStates,
    /// The run-out profile on its contact gap, if any (`DropSystem::set_runout`).
    pub runout: Option<RunoutProfile>,
    /// The contact of the last right-hand side or `observe` (for the outputs and the peaks).
    pub last: ContactForces,
    /// The peaks of the contact so far ([`SubModel::record`]).
    pub peaks: ContactPeaks,
}

/// The peaks of a bearing's contact over the run: every accepted step's end and every sample,
/// not only the samples.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactPeaks {
    /// Largest penetration, m.
    pub penetration: f64,
    /// Largest normal contact force, N.
    pub normal_force: f64,
}

/// The largest penetration of the run, m.
pub const MAX_PENETRATION: Figure = Figure::number("max_penetration_m", "m", "max penetration", 2).shown(1e6, "µm", 1);
/// The largest normal contact force of the run, N.
pub const PEAK_CONTACT_FORCE: Figure = Figure::number("peak_contact_force_n", "N", "peak contact force", 0);
/// The inner race's speed at the end of the run, rpm, in the rotor's spin direction.
pub const FINAL_RACE_SPEED: Figure = Figure::number("final_race_speed_rpm", "rpm", "final race speed", 0);

impl PlacedBearing {
    /// Bearing number `index`, at `probe`, its states taken from `layout`.
    pub fn new(name: String, index: usize, probe: usize, params: BackupBearing, layout: &mut StateLayout) -> Self {
        let contact = params.contact_params();
        let states = BearingStates::take(layout);
        PlacedBearing {
            name,
            index,
            probe,
            race_drag: params.race_drag,
            adjustment: BearingAdjustment::default(),
            params,
            contact,
            states,
            runout: None,
            last: ContactForces::default(),
            peaks: ContactPeaks::default(),
        }
    }

    /// Applies what the later sub-models change for the coming steps: the clearance the contact
    /// law sees, c + Δc, and the Palmgren drag's preload, F_pre + ΔF (at least 0).
    pub fn adjust(&mut self, a: BearingAdjustment) {
        if a == self.adjustment {
            return;
        }
        self.adjustment = a;
        self.contact.clearance = self.params.contact.clearance + a.clearance;
        self.race_drag = match self.params.race_drag {
            RaceDrag::Palmgren { z, preload, static_load_rating, mean_diameter } => {
                RaceDrag::Palmgren { z, preload: (preload + a.preload).max(0.0), static_load_rating, mean_diameter }
            }
            other => other,
        };
    }

    /// The race drag torque at race speed `race_speed` (rad/s) and normal force `normal_force`
    /// (N), with the preload as adjusted.
    #[inline]
    pub fn race_drag_torque(&self, race_speed: f64, normal_force: f64) -> DragTorque {
        self.race_drag.torque(race_speed, normal_force, self.params.race_speed_regularisation)
    }

    /// Rotor centre relative to the bearing (housing) centre and offset, and its velocity.
    #[inline]
    pub fn kinematics(&self, at: &Point<'_>) -> ([f64; 2], [f64; 2]) {
        let (y, n) = (at.y, at.rotor.n);
        let p = at.rotor.probe_position(self.probe, &y[..n]);
        let v = at.rotor.probe_position(self.probe, &y[n..2 * n]);
        let [hx, hy] = self.states.housing_position;
        let [vx, vy] = self.states.housing_velocity;
        (self.params.relative_position(p, [y[hx], y[hy]]), [v[0] - y[vx], v[1] - y[vy]])
    }

    /// Run-out r (m) and its rate ṙ (m/s) on the gap, for the rotor centre `e` and velocity
    /// `e_dot` relative to the bearing: r(φ_n − θ), ṙ = r′·(φ̇_n − Ω) (§3.4.3, 4.7).
    #[inline]
    pub fn contact_runout(&self, e: [f64; 2], e_dot: [f64; 2], at: &Point<'_>) -> (f64, f64) {
        let Some(profile) = &self.runout else {
            return (0.0, 0.0);
        };
        let (spin, angle) = (at.spin(), at.angle());
        let s2 = e[0] * e[0] + e[1] * e[1];
        if s2 == 0.0 {
            // centred: no contact direction; the rate is that of the point facing +x
            let (r, dr) = profile.eval(-angle);
            return (r, -dr * spin);
        }
        let phi = e[1].atan2(e[0]);
        let phi_dot = (e[0] * e_dot[1] - e[1] * e_dot[0]) / s2;
        let (r, dr) = profile.eval(phi - angle);
        (r, dr * (phi_dot - spin))
    }

    /// The contact law at `at` (run-out included).
    #[inline]
    pub fn contact_at(&self, at: &Point<'_>) -> ContactForces {
        let (e, ev) = self.kinematics(at);
        let (r, dr) = self.contact_runout(e, ev, at);
        contact_forces_with_runout(&self.contact, e, ev, at.spin(), at.y[self.states.race], r, dr)
    }

    /// Penetration, run-out included, m (the onset event: contact starts when it crosses 0).
    #[inline]
    pub fn penetration(&self, at: &Point<'_>) -> f64 {
        let (e, ev) = self.kinematics(at);
        let (r, _) = self.contact_runout(e, ev, at);
        (e[0] * e[0] + e[1] * e[1]).sqrt() - self.contact.clearance + r
    }

    /// The switch function of the contact force's kink inside the contact, and δ: a linear
    /// law that never pulls (`Separation::ForceZero`) has Fn = max(0, K·δ + C·δ̇) while δ > 0,
    /// with a kink where K·δ + C·δ̇ crosses zero; 0 for the other laws (their kink is at δ = 0,
    /// the onset event, or they are smooth).
    pub fn switch_value(&self, c: &ContactForces) -> (f64, f64) {
        use crate::contact::{NormalLaw, Separation};
        let p = &self.contact;
        match (p.normal_law, p.separation) {
            (NormalLaw::Linear, Separation::ForceZero) => {
                (p.stiffness * c.penetration + p.damping * c.penetration_rate, c.penetration)
            }
            _ => (0.0, c.penetration),
        }
    }
}

impl SubModel for PlacedBearing {
    fn label(&self) -> String {
        format!("backup bearing {}", self.name)
    }

    fn states(&self) -> Range<usize> {
        self.states.range()
    }

    fn state_name(&self, i: usize) -> &'static str {
        if i == 0 {
            "race"
        } else {
            "housing"
        }
    }

    fn atol(&self, s: &ToleranceScales, atol: &mut [f64]) {
        let s_ = &self.states;
        atol[s_.race] = s.rtol * s.spin;
        for i in s_.housing_position {
            atol[i] = s.rtol * s.clearance;
        }
        for i in s_.housing_velocity {
            atol[i] = s.rtol * s.clearance * s.frequency;
        }
    }

    fn implicit_states(&self, _failed: bool, out: &mut Vec<usize>) {
        if !self.params.race_locked() {
            out.push(self.states.race);
        }
        if !self.params.housing.rigid {
            out.extend(self.states.race + 1..self.states.race + BB_STATES);
        }
    }

    fn observe(&mut self, at: &Point<'_>, offered: &mut Offered) {
        self.last = self.contact_at(at);
        let race = at.y[self.states.race];
        let drag =
            if self.params.race_locked() { 0.0 } else { self.race_drag_torque(race, self.last.normal_force).torque };
        offered.bearings[self.index] = BearingHeat::of(&self.contact, &self.last, drag, race);
    }

    /// The contact forces on the rotor and their torque on its spin; the race, ω̇ = (τ_race +
    /// τ_drag)/J (3.18); the housing, m·ḧ = mount force − (force on the rotor) (3.8), (3.9).
    /// Offers its heat ([`BearingHeat::of`]).
    fn rhs(&mut self, x: &mut Stage<'_>) {
        let cf = self.contact_at(&x.at);
        let y = x.at.y;
        let race = y[self.states.race];
        x.add_force(self.probe, cf.force_on_rotor);
        x.spin_torque += cf.torque_on_rotor;
        let p = &self.params;
        let drag = if p.race_locked() { 0.0 } else { self.race_drag_torque(race, cf.normal_force).torque };
        x.dy[self.states.race] = if p.race_locked() { 0.0 } else { (cf.torque_on_race + drag) / p.race_inertia };
        x.offered.bearings[self.index] = BearingHeat::of(&self.contact, &cf, drag, race);
        let h = &p.housing;
        let [px, py] = self.states.housing_position;
        let [vx, vy] = self.states.housing_velocity;
        if h.rigid {
            for i in [px, py, vx, vy] {
                x.dy[i] = 0.0;
            }
        } else {
            let fm = h.mount_force([y[px], y[py]], [y[vx], y[vy]]);
            x.dy[px] = y[vx];
            x.dy[py] = y[vy];
            x.dy[vx] = (fm[0] - cf.force_on_rotor[0]) / h.mass;
            x.dy[vy] = (fm[1] - cf.force_on_rotor[1]) / h.mass;
        }
        self.last = cf;
    }

    /// The exact derivatives of the contact law ([`contact_jacobian_with_runout`]) and
    /// central differences of the race drag with respect to the six inputs (e, ė, Ω, ω_race),
    /// mapped to the states through the probe rows (e = Φ_b·q − h, ė = Φ_b·q̇ − ḣ) and forces
    /// (M⁻¹Φ_bᵀ). The stiffness of the contact and of the regularised friction (slope
    /// 15·μ·Fn/(8·v_reg)) lives here.
    fn jacobian(&self, at: &Point<'_>, jm: &mut Jac<'_>) {
        let (y, r, n) = (at.y, at.rotor, at.rotor.n);
        let (vi, si) = (n, 2 * n); // first velocity index, spin index
        let spin = at.spin();
        let o = self.states.race;
        let (e, ev) = self.kinematics(at);
        let par = &self.params;
        let (ro, ro_rate) = self.contact_runout(e, ev, at);
        let (cf, cj) = contact_jacobian_with_runout(&self.contact, e, ev, spin, y[o], ro, ro_rate);
        // race drag τ_d(ω, Fn): its slopes by central differences
        let (w0, dw) = (y[o], 1e-6 * y[o].abs().max(1.0));
        let dfn = 1e-6 * cf.normal_force.abs().max(1.0);
        let drag = |w: f64, f: f64| self.race_drag_torque(w, f).torque;
        let drag_w = (drag(w0 + dw, cf.normal_force) - drag(w0 - dw, cf.normal_force)) / (2.0 * dw);
        let drag_fn = if cf.in_contact {
            (drag(w0, cf.normal_force + dfn) - drag(w0, (cf.normal_force - dfn).max(0.0)))
                / (cf.normal_force + dfn - (cf.normal_force - dfn).max(0.0))
        } else {
            0.0
        };
        let mut race_row = cj.torque_on_race;
        for c in 0..6 {
            race_row[c] += drag_fn * cj.normal_force[c];
        }
        race_row[5] += drag_w;
        // outputs (fx, fy, τ_rotor, τ_race incl. drag) of inputs (e, ė, Ω, ω)
        let d = [cj.force[0], cj.force[1], cj.torque_on_rotor, race_row];
        if d.iter().all(|row| row.iter().all(|v| *v == 0.0)) {
            return; // out of contact, no drag slope
        }
        let mut p = std::mem::take(jm.p);
        let [rx, ry] = &r.probe_rows[self.probe];
        let [fx, fy] = &r.probe_forces[self.probe];
        let rigid = par.housing.rigid;
        // rotor rows: M⁻¹Φᵀ·(∂f/∂e·Φ_b, ∂f/∂ė·Φ_b), and the Ω, race and housing columns
        for (u, dr) in [(fx, &d[0]), (fy, &d[1])] {
            combine(&mut p, dr[0], rx, dr[1], ry);
            jm.add_rotor_outer(u, false, &p);
            combine(&mut p, dr[2], rx, dr[3], ry);
            jm.add_rotor_outer(u, true, &p);
        }
        for i in 0..n {
            let w: [f64; 6] = std::array::from_fn(|c| fx[i] * d[0][c] + fy[i] * d[1][c]);
            jm.add(vi + i, si, w[4]);
            jm.add(vi + i, o, w[5]);
            if !rigid {
                for c in 0..4 {
                    jm.add(vi + i, o + 1 + c, -w[c]);
                }
            }
        }
        // spin row (after the failure), race row and housing acceleration rows: outputs
        // 2 (τ_rotor / Ip), 3 (τ_race / J) and 0, 1 (−f / m_h)
        let mut rows = [(0usize, 0usize, 0.0f64); 4];
        let mut nrows = 0;
        let mut push = |row: (usize, usize, f64)| {
            rows[nrows] = row;
            nrows += 1;
        };
        push((o, 3, if par.race_locked() { 0.0 } else { 1.0 / par.race_inertia }));
        if at.spin_free {
            push((si, 2, jm.inverse_polar_inertia));
        }
        if !rigid {
            let h = &par.housing;
            for c in 0..2 {
                let acc_row = self.states.housing_velocity[c];
                jm.add(self.states.housing_position[c], acc_row, 1.0);
                jm.add(acc_row, self.states.housing_position[c], -h.stiffness[c] / h.mass);
                jm.add(acc_row, acc_row, -h.damping[c] / h.mass);
                push((acc_row, c, -1.0 / h.mass));
            }
        }
        for &(row, out, scale) in &rows[..nrows] {
            if scale == 0.0 {
                continue;
            }
            let dd: [f64; 6] = std::array::from_fn(|c| d[out][c] * scale);
            combine(&mut p, dd[0], rx, dd[1], ry);
            jm.add_row(row, false, 1.0, &p);
            combine(&mut p, dd[2], rx, dd[3], ry);
            jm.add_row(row, true, 1.0, &p);
            jm.add(row, si, dd[4]);
            jm.add(row, o, dd[5]);
            if !rigid {
                for c in 0..4 {
                    jm.add(row, o + 1 + c, -dd[c]);
                }
            }
        }
        *jm.p = p;
    }

    fn channels(&self, at: &Point<'_>, spin_sign: f64, out: &mut Channels<'_>) {
        let (e, _) = self.kinematics(at);
        let cf = &self.last;
        out.prefix(&self.name);
        out.put("x_m", e[0]);
        out.put("y_m", e[1]);
        out.put("penetration_m", cf.penetration.max(0.0));
        out.put("normal_force_n", cf.normal_force);
        out.put("friction_force_n", cf.friction_force);
        out.put("race_speed_rpm", spin_sign * at.y[self.states.race] / RPM);
        out.put("contact", f64::from(u8::from(cf.in_contact)));
        if !self.params.housing.rigid {
            let [hx, hy] = self.states.housing_position;
            out.put("housing_x_m", at.y[hx]);
            out.put("housing_y_m", at.y[hy]);
        }
    }

    fn record(&mut self, _t: f64) {
        let p = &mut self.peaks;
        p.penetration = p.penetration.max(self.last.penetration);
        p.normal_force = p.normal_force.max(self.last.normal_force);
    }

    fn figures(&self, at: &Point<'_>, spin_sign: f64, out: &mut Figures) {
        out.owner(Owner::bearing(&self.name));
        out.number(&MAX_PENETRATION, Some(self.peaks.penetration));
        out.number(&PEAK_CONTACT_FORCE, Some(self.peaks.normal_force));
        out.number(&FINAL_RACE_SPEED, Some(spin_sign * at.y[self.states.race] / RPM));
    }
}
