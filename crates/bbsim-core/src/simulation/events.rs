//! The roots a drop stops at, as one event function over the last accepted step: contact
//! onsets (a penetration crossing zero upwards), kinks of the contact force inside a contact
//! (K·δ + C·δ̇ crossing zero while δ > 0: the rotor leaving, or coming back while still
//! inside), and the delevitation angle (section 7.2: the rotor centre at a bearing passing
//! an angle, g = sin(φ − φ_target) crossing zero with cos > 0). The finder owns its buffers
//! and returns the earliest root after each step (diffsol's root finder is the model).

use crate::integrate::{locate_root, Stepper};
use crate::model::Failure;

use super::system::DropSystem;

/// Which root was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A contact starts at bearing `b`.
    ContactOnset(usize),
    /// The contact force of bearing `b` has a kink (separation or re-contact inside).
    ContactKink(usize),
    /// The rotor passes the delevitation angle: the AMBs fail.
    FailureAngle,
}

/// The delevitation angle of `Failure::AtAngle`.
#[derive(Debug, Clone, Copy)]
struct AngleEvent {
    bearing: usize,
    target: f64,
    not_before: f64,
}

/// The event functions at the start and the end of the current step, and scratch buffers.
pub struct Roots {
    /// Penetration per bearing at the step's start and end.
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    /// (K·δ + C·δ̇, δ) per bearing at the step's start and end.
    sw_old: Vec<(f64, f64)>,
    sw_new: Vec<(f64, f64)>,
    angle: Option<AngleEvent>,
    g_angle_old: f64,
    y: Vec<f64>,
    g: Vec<f64>,
    sw: Vec<(f64, f64)>,
}

impl Roots {
    /// The event functions of `sys` at the initial state `y0`.
    pub fn new(sys: &DropSystem, failure: &Failure, y0: &[f64]) -> Self {
        let nb = sys.bearings.len();
        let angle = match *failure {
            Failure::AtAngle { bearing, angle, not_before } if bearing < nb => {
                Some(AngleEvent { bearing, target: angle, not_before })
            }
            _ => None,
        };
        let mut r = Roots {
            g_old: vec![0.0; nb],
            g_new: vec![0.0; nb],
            sw_old: vec![(0.0, 0.0); nb],
            sw_new: vec![(0.0, 0.0); nb],
            angle,
            g_angle_old: 0.0,
            y: vec![0.0; y0.len()],
            g: vec![0.0; nb],
            sw: vec![(0.0, 0.0); nb],
        };
        sys.penetrations(y0, &mut r.g_old);
        sys.contact_switches(y0, &mut r.sw_old);
        if let Some(a) = r.angle {
            r.g_angle_old = angle_g(sys, y0, a).0;
        }
        r
    }

    /// Evaluates the event functions at the end `y` of an accepted step (the contacts of the
    /// last right-hand side are those of the step's end); returns the penetrations there.
    pub fn step_ended(&mut self, sys: &DropSystem, y: &[f64]) -> &[f64] {
        sys.penetrations(y, &mut self.g_new);
        sys.last_contact_switches(&mut self.sw_new);
        &self.g_new
    }

    /// The earliest root in the last accepted step [t0, t1] of `ig` (ties: onsets, then kinks,
    /// then the angle).
    pub fn earliest<I: Stepper<DropSystem>>(
        &mut self,
        sys: &DropSystem,
        ig: &I,
        t0: f64,
        t1: f64,
    ) -> Option<(f64, EventKind)> {
        let tol = 1e-12_f64.max(1e-9 * (t1 - t0));
        let mut first: Option<(f64, EventKind)> = None;
        let earlier = |t: f64, first: &Option<(f64, EventKind)>| first.is_none_or(|(tf, _)| t < tf);
        for b in 0..self.g_old.len() {
            let (g0, g1) = (self.g_old[b], self.g_new[b]);
            if g0 < 0.0 && g1 >= 0.0 {
                let (y, g) = (&mut self.y, &mut self.g);
                let tc = locate_root(
                    |t| {
                        ig.dense(t, y);
                        sys.penetrations(y, g);
                        g[b]
                    },
                    t0,
                    t1,
                    g0,
                    g1,
                    tol,
                );
                if earlier(tc, &first) {
                    first = Some((tc, EventKind::ContactOnset(b)));
                }
            }
        }
        for b in 0..self.sw_old.len() {
            let ((g0, d0), (g1, d1)) = (self.sw_old[b], self.sw_new[b]);
            if (g0 > 0.0 && g1 <= 0.0 || g0 < 0.0 && g1 >= 0.0) && (d0 > 0.0 || d1 > 0.0) {
                let (y, sw) = (&mut self.y, &mut self.sw);
                // the root on the far side of the kink: the sign g takes after it
                let sign = if g1 > 0.0 { 1.0 } else { -1.0 };
                let tk = locate_root(
                    |t| {
                        ig.dense(t, y);
                        sys.contact_switches(y, sw);
                        sign * sw[b].0
                    },
                    t0,
                    t1,
                    sign * g0,
                    sign * g1,
                    tol,
                );
                ig.dense(tk, y);
                sys.contact_switches(y, sw);
                let inside = sw[b].1 > 0.0;
                if inside && earlier(tk, &first) && tk < t1 {
                    first = Some((tk, EventKind::ContactKink(b)));
                }
            }
        }
        if let Some(tc) = self.angle_root(sys, ig, t0, t1) {
            if earlier(tc, &first) {
                first = Some((tc, EventKind::FailureAngle));
            }
        }
        first
    }

    /// The crossing of the delevitation angle in [t0, t1], before the failure; it counts only
    /// at or after `not_before` (in the step that straddles it, from the state there).
    fn angle_root<I: Stepper<DropSystem>>(&mut self, sys: &DropSystem, ig: &I, t0: f64, t1: f64) -> Option<f64> {
        let a = self.angle.filter(|_| !sys.failed())?;
        let (g1, c1) = angle_g(sys, ig.y(), a);
        let (mut t_prev, mut g_prev) = (t0, self.g_angle_old);
        if t_prev < a.not_before && a.not_before <= t1 {
            ig.dense(a.not_before, &mut self.y);
            (t_prev, g_prev) = (a.not_before, angle_g(sys, &self.y, a).0);
        }
        if t1 < a.not_before || g_prev * g1 >= 0.0 || c1 <= 0.0 {
            return None;
        }
        let y = &mut self.y;
        Some(locate_root(
            |t| {
                ig.dense(t, y);
                angle_g(sys, y, a).0
            },
            t_prev,
            t1,
            g_prev,
            g1,
            1e-12,
        ))
    }

    /// The step was accepted whole: its end is the next step's start.
    pub fn accept(&mut self, sys: &DropSystem, y: &[f64]) {
        self.g_old.copy_from_slice(&self.g_new);
        self.sw_old.copy_from_slice(&self.sw_new);
        self.update_angle(sys, y);
    }

    /// The run restarts at `y` after the root `kind`: the event functions start there (the
    /// root's own function on its far side).
    pub fn restart(&mut self, sys: &DropSystem, y: &[f64], kind: EventKind) {
        sys.penetrations(y, &mut self.g_old);
        sys.contact_switches(y, &mut self.sw_old);
        match kind {
            EventKind::ContactOnset(b) => self.g_old[b] = self.g_old[b].max(0.0),
            EventKind::ContactKink(b) => self.sw_old[b].0 = 0.0,
            EventKind::FailureAngle => {}
        }
        self.update_angle(sys, y);
    }

    fn update_angle(&mut self, sys: &DropSystem, y: &[f64]) {
        if let Some(a) = self.angle {
            self.g_angle_old = angle_g(sys, y, a).0;
        }
    }
}

/// sin and cos of the rotor centre's angle at the bearing past the target.
fn angle_g(sys: &DropSystem, y: &[f64], a: AngleEvent) -> (f64, f64) {
    let (e, _) = sys.bearing_kinematics(a.bearing, y);
    let phi = e[1].atan2(e[0]) - a.target;
    (phi.sin(), phi.cos())
}
