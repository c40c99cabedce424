//! The sleeved coast-down of thesis §4.6: the rotor closed into its backup bearings by a
//! sleeve (the clearances `sleeve_clearance`, no AMBs), the races rolling with it, held at
//! `speed` until `hold`, then released: the bearings' torque on the rotor is the total
//! deceleration torque (the rotor and its rolling races) minus the model's windage.

use super::observation::{quantity, quantity_or};
use super::spec::{err, CalibrationError};
use crate::model::event::Failure;
use crate::model::rotor::RotorKind;
use crate::model::Model;
use crate::simulation::Simulation;
use crate::units::Dim;

/// A sleeved coast-down from `speed` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoastDown {
    pub speed: f64,
    /// The clearance the sleeve leaves, m (default 1 µm).
    pub sleeve_clearance: f64,
    /// Held at the speed until this time (the races spin up by friction), s (default 0.2).
    pub hold: f64,
    /// The window after the release the deceleration is fitted over, s (default 0.5).
    pub window: f64,
    /// The rotor reduced to rigid-body motion (default true: the sleeve pins it).
    pub rigid: bool,
}

impl CoastDown {
    pub(super) fn parse(t: &toml::Table, path: &str) -> Result<Self, CalibrationError> {
        let speed = quantity(t, "speed", Dim::ANGULAR_SPEED, path)?.0;
        let sleeve_clearance = quantity_or(t, "sleeve_clearance", Dim::LENGTH, path, 1e-6)?;
        let hold = quantity_or(t, "hold", Dim::TIME, path, 0.2)?;
        let window = quantity_or(t, "window", Dim::TIME, path, 0.5)?;
        let rigid = match t.get("rigid") {
            None => true,
            Some(toml::Value::Boolean(b)) => *b,
            Some(v) => return Err(err(format!("{path}.rigid"), format!("`{v}`: expected true or false"))),
        };
        if speed.is_nan() || speed <= 0.0 {
            return Err(err(format!("{path}.speed"), format!("{speed} rad/s: expected a positive speed")));
        }
        if !(sleeve_clearance > 0.0 && sleeve_clearance < 1e-3) {
            return Err(err(
                format!("{path}.sleeve_clearance"),
                format!("{sleeve_clearance} m: expected 0 < c < 1 mm"),
            ));
        }
        if !(hold > 0.0 && window > 0.0 && hold + window <= 60.0) {
            return Err(err(
                format!("{path}.window"),
                format!("hold {hold} s, window {window} s: expected both positive, together at most 60 s"),
            ));
        }
        Ok(CoastDown { speed, sleeve_clearance, hold, window, rigid })
    }

    /// The sleeved model: no AMBs, every clearance the sleeve's, resting on the sleeve.
    pub fn model(&self, base: &Model) -> Result<Model, String> {
        if base.backup_bearings.is_empty() {
            return Err("a sleeved coast-down needs backup bearings".into());
        }
        let mut m = base.clone();
        if self.rigid {
            m.rotor.kind = RotorKind::Rigid;
        }
        m.ambs.clear();
        m.event.failing_ambs.clear();
        for (_, b) in &mut m.backup_bearings {
            b.contact.clearance = self.sleeve_clearance;
        }
        let g = [m.gravity[0], m.gravity[1]];
        let gn = g[0].hypot(g[1]);
        m.event.initial_position =
            if gn > 0.0 { [self.sleeve_clearance * g[0] / gn, self.sleeve_clearance * g[1] / gn] } else { [0.0, 0.0] };
        m.event.drop_speed = self.speed;
        m.event.failure = Failure::AtTime(self.hold);
        m.event.end_time = self.hold + self.window;
        Ok(m)
    }

    /// The bearings' torque on the rotor, N·m (positive: a drag), over the window.
    pub fn bearing_torque(&self, base: &Model) -> Result<f64, String> {
        let m = self.model(base)?;
        let mut sim = Simulation::new(&m).map_err(|e| e.to_string())?;
        let names = sim.channels();
        let c = names.iter().position(|n| n == "rotor_speed_rpm").ok_or("no rotor_speed_rpm channel")?;
        let from = self.hold + 0.2 * self.window;
        let (mut t, mut w) = (Vec::new(), Vec::new());
        sim.run(
            |row| {
                if row[0] >= from {
                    t.push(row[0]);
                    w.push(row[c].abs() * crate::units::RPM);
                }
            },
            |_, _| {},
        )
        .map_err(|e| format!("sleeved coast-down: {e}"))?;
        if t.len() < 10 {
            return Err(format!("sleeved coast-down: {} samples in the window", t.len()));
        }
        // ω = a + α·t by least squares
        let n = t.len() as f64;
        let (tm, wm) = (t.iter().sum::<f64>() / n, w.iter().sum::<f64>() / n);
        let (mut stw, mut stt) = (0.0, 0.0);
        for (ti, wi) in t.iter().zip(&w) {
            stw += (ti - tm) * (wi - wm);
            stt += (ti - tm) * (ti - tm);
        }
        let alpha = stw / stt;
        let ip = m.rotor.polar_inertia();
        let inertia = ip
            + m.backup_bearings
                .iter()
                .map(|(_, b)| b.race_inertia * (b.contact.journal_radius / b.contact.race_radius).powi(2))
                .sum::<f64>();
        let windage = m.rotor_drag.torque(ip, wm).torque;
        let torque = -(inertia * alpha - windage);
        if torque.is_finite() {
            Ok(torque)
        } else {
            Err("sleeved coast-down: no finite deceleration".into())
        }
    }
}
