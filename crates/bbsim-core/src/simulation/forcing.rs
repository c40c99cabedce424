//! The forcing of the rotor, as a [`SubModel`] without states: external loads, static or
//! harmonic (§8.2.1), and unbalance planes, from the start or sudden (blade loss), with the
//! force m·e·(Ω²·(cos θ, sin θ) + Ω̇·(−sin θ, cos θ)) of each plane.

use std::ops::Range;

use crate::model::load::ExternalLoad;
use crate::model::Unbalance;

use super::submodel::{Jac, Point, Stage, SubModel};

/// The loads and unbalance planes, each with its probe index.
#[derive(Debug, Clone, Default)]
pub struct Forcing {
    /// Unbalance planes with their probe index (set by [`Forcing::new`], with their phases).
    unbalance: Vec<(usize, Unbalance)>,
    /// Whether each unbalance plane acts now (a sudden one from its start time on).
    pub unbalance_active: Vec<bool>,
    /// External loads, static or harmonic, with their probe index.
    pub loads: Vec<(usize, ExternalLoad)>,
    /// (sin φ, cos φ) of each plane's phase, so that a right-hand side takes one sin/cos (of θ)
    /// for all planes.
    phase: Vec<(f64, f64)>,
}

impl Forcing {
    /// Planes acting from the start (no start time, or one at or before 0) are active.
    pub fn new(unbalance: Vec<(usize, Unbalance)>, loads: Vec<(usize, ExternalLoad)>) -> Self {
        let unbalance_active = unbalance.iter().map(|(_, u)| u.start_time.is_none_or(|t| t <= 0.0)).collect();
        let phase = unbalance.iter().map(|(_, u)| u.phase.sin_cos()).collect();
        Forcing { unbalance, unbalance_active, loads, phase }
    }

    /// The active planes with their probes.
    fn active(&self) -> impl Iterator<Item = &(usize, Unbalance)> {
        self.unbalance.iter().zip(&self.unbalance_active).filter(|(_, on)| **on).map(|(u, _)| u)
    }

    /// The start times of the sudden planes not yet active.
    pub fn pending_starts(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.unbalance
            .iter()
            .zip(&self.unbalance_active)
            .enumerate()
            .filter_map(|(i, ((_, u), on))| u.start_time.filter(|_| !on).map(|t| (i, t)))
    }
}

impl SubModel for Forcing {
    fn label(&self) -> String {
        "the loads and unbalance".into()
    }

    fn states(&self) -> Range<usize> {
        0..0
    }

    /// The loads at t, then the unbalance (it reads Ω̇ from the rotor-speed stage).
    fn rhs(&mut self, x: &mut Stage<'_>) {
        let (t, spin, angle) = (x.at.t, x.at.spin(), x.at.angle());
        for (p, l) in &self.loads {
            x.add_force(*p, l.force_at(t));
        }
        let acc = x.spin_acceleration;
        if self.unbalance_active.iter().any(|on| *on) {
            let (st, ct) = angle.sin_cos();
            for (((p, u), on), (sp, cp)) in self.unbalance.iter().zip(&self.unbalance_active).zip(&self.phase) {
                if *on {
                    // ψ = θ + φ: sin ψ = sin θ cos φ + cos θ sin φ, cos ψ = cos θ cos φ − sin θ sin φ
                    x.add_force(*p, u.force_at((st * cp + ct * sp, ct * cp - st * sp), spin, acc));
                }
            }
        }
    }

    /// The unbalance's derivatives with respect to Ω and, through Ω̇, to everything Ω̇
    /// depends on: the spin row, which must be complete (the contacts' torques added) before
    /// this stage. Its dependence on θ is left out (explicit, not stiff).
    fn jacobian(&self, at: &Point<'_>, jm: &mut Jac<'_>) {
        let (r, n, k) = (at.rotor, at.rotor.n, jm.k);
        let (vi, si) = (n, 2 * n);
        let (spin, angle) = (at.spin(), at.angle());
        let p = &mut *jm.p;
        p.fill(0.0); // Σ over planes of M⁻¹Φᵀ·∂F/∂Ω̇, per rotor row
        for (pr, u) in self.active() {
            let (d_speed, d_acc) = u.force_derivatives(angle, spin);
            let [fx, fy] = &r.probe_forces[*pr];
            for i in 0..n {
                jm.a[(vi + i) * k + si] += fx[i] * d_speed[0] + fy[i] * d_speed[1];
                p[i] += fx[i] * d_acc[0] + fy[i] * d_acc[1];
            }
        }
        if at.spin_free && !self.unbalance.is_empty() {
            let (head, tail) = jm.a.split_at_mut(si * k);
            let spin_row = &tail[..k];
            // p·(spin row): at the rotor's columns a rank-one term of the structured rows when
            // the system offers them
            let first = if let Some(b) = jm.block.as_deref_mut() {
                b.push(p, false, &spin_row[..n]);
                b.push(p, true, &spin_row[n..2 * n]);
                2 * n
            } else {
                0
            };
            for (i, w) in p.iter().enumerate() {
                if *w != 0.0 {
                    let row = &mut head[(vi + i) * k + first..(vi + i + 1) * k];
                    for (x, s) in row.iter_mut().zip(&spin_row[first..]) {
                        *x += w * s;
                    }
                }
            }
        }
    }
}
