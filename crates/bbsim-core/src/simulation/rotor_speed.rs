//! The rotor's speed Ω and angle θ, as a [`SubModel`]: set by the drive ([`Drive`]: held until
//! the failure, a prescribed Ω(t), or free), and where free Ip·Ω̇ = Σ contact torques + drag
//! (3.19, 4.6); θ̇ = Ω.

use std::ops::Range;

use crate::figures::{Figure, Figures, Owner};
use crate::model::drag::RotorDrag;
use crate::model::Drive;
use crate::units::RPM;

use super::submodel::{Channels, Jac, Point, Stage, StateLayout, SubModel, ToleranceScales};

/// The rotor speed at the start of the run, rpm, in its spin direction.
pub const INITIAL_SPEED: Figure = Figure::number("initial_speed_rpm", "rpm", "rotor speed at the start", 0);
/// The rotor speed at the end of the run, rpm, in its spin direction.
pub const FINAL_SPEED: Figure = Figure::number("final_speed_rpm", "rpm", "rotor speed at the end", 0);

/// The rotor speed and angle.
#[derive(Debug, Clone)]
pub struct RotorSpeed {
    /// Windage and braking.
    pub drag: RotorDrag,
    /// Polar moment of inertia of the rotor, kg·m².
    pub polar_inertia: f64,
    /// Speed at the start, rad/s (signed: negative for clockwise spin).
    pub initial_speed: f64,
    /// Index of Ω; θ follows it.
    pub spin: usize,
    /// What sets Ω; a profile's speeds are signed here (negative for clockwise spin).
    pub drive: Drive,
    /// The prescribed Ω̇ of the profile's segment the run is in, rad/s² ([`enter`](Self::enter)):
    /// fixed between its kinks, so that a step ending at a kink integrates the segment before
    /// it exactly.
    pub drive_acceleration: f64,
}

impl RotorSpeed {
    /// Ω and θ of `layout` (they follow the rotor's q and q̇).
    pub fn new(layout: &StateLayout, drag: RotorDrag, polar_inertia: f64, initial_speed: f64) -> Self {
        RotorSpeed {
            drag,
            polar_inertia,
            initial_speed,
            spin: layout.spin_and_angle().start,
            drive: Drive::default(),
            drive_acceleration: 0.0,
        }
    }
}

impl RotorSpeed {
    /// Enters the profile's segment at `t` (the run calls it at the start and at each kink).
    pub fn enter(&mut self, t: f64) {
        self.drive_acceleration = self.drive.profile().map_or(0.0, |p| p.acceleration(t));
    }
}

impl SubModel for RotorSpeed {
    fn label(&self) -> String {
        "the rotor speed".into()
    }

    fn states(&self) -> Range<usize> {
        self.spin..self.spin + 2
    }

    fn initial_state(&self, y0: &mut [f64]) {
        y0[self.spin] = self.initial_speed;
    }

    fn atol(&self, s: &ToleranceScales, atol: &mut [f64]) {
        atol[self.spin] = s.rtol * s.spin;
        atol[self.spin + 1] = s.rtol;
    }

    /// Ω is implicit (the friction torque is stiff in it); θ, which enters through the
    /// unbalance alone, is explicit.
    fn implicit_states(&self, _failed: bool, out: &mut Vec<usize>) {
        out.push(self.spin);
    }

    fn rhs(&mut self, x: &mut Stage<'_>) {
        let spin = x.at.spin();
        let spin_acc = if x.at.spin_free {
            (x.spin_torque + self.drag.torque(self.polar_inertia, spin).torque) / self.polar_inertia
        } else {
            self.drive_acceleration
        };
        x.dy[self.spin] = spin_acc;
        x.dy[self.spin + 1] = spin;
        x.spin_acceleration = spin_acc;
    }

    /// The drag's slope in Ω (forward difference); the contacts add their torques' slopes.
    fn jacobian(&self, at: &Point<'_>, jm: &mut Jac<'_>) {
        if at.spin_free {
            let (ip, spin) = (self.polar_inertia, at.spin());
            let dw = 1e-6 * spin.abs().max(1.0);
            let d = (self.drag.torque(ip, spin + dw).torque - self.drag.torque(ip, spin).torque) / dw;
            jm.add(self.spin, self.spin, d / ip);
        }
    }

    fn channels(&self, at: &Point<'_>, spin_sign: f64, out: &mut Channels<'_>) {
        out.prefix("");
        out.put("rotor_speed_rpm", spin_sign * at.spin() / RPM);
    }

    fn figures(&self, at: &Point<'_>, spin_sign: f64, out: &mut Figures) {
        out.owner(Owner::Run);
        out.number(&INITIAL_SPEED, Some(spin_sign * self.initial_speed / RPM));
        out.number(&FINAL_SPEED, Some(spin_sign * at.spin() / RPM));
    }
}
