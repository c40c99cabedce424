//! The approximate Jacobian of the drop equations for the linearly implicit integrator,
//! assembled from its parts instead of differencing the whole right-hand side.
//!
//! Implicit states: the rotor coordinates and velocities, the spin Ω, each free race speed,
//! each flexible housing, and each working controller AMB's states; the rotor angle θ (which
//! enters through the unbalance alone) and the states of switched-off AMBs are advanced
//! explicitly. The parts, each in its sub-model's [`SubModel::jacobian`]:
//!
//! - rotor (here): exact, ∂q̈/∂q = −M⁻¹K, ∂q̈/∂q̇ = −M⁻¹(C + ΩG), ∂q̈/∂Ω = −M⁻¹G·q̇;
//! - rotor speed: the derivative of windage and braking torque with respect to Ω;
//! - each backup bearing: the exact derivatives of the contact law and central differences of
//!   the race drag, mapped to the states through the probe rows and forces; this is where the
//!   stiffness of the contact and of the regularised friction lives;
//! - unbalance: its derivatives with respect to Ω and, through Ω̇, to everything Ω̇ depends on;
//! - each AMB: forward differences of its state derivatives and force with respect to its
//!   states and to the rotor position and velocity at its sensor and actuator.
//!
//! Left out (not stiff): the unbalance force's dependence on θ, which is explicit. The
//! integrator is a W-method, so this omission and the differencing error cost nothing in order.
//!
//! A rotor of [`STRUCTURED_MIN_MODES`](super::system::STRUCTURED_MIN_MODES) modes or more
//! offers its velocity rows in structured form ([`SecondOrderBlock`]): the diagonals of −M⁻¹K
//! and −M⁻¹(C + ΩG) and the sub-models' rank-one terms, leaving out the rotor's own
//! off-diagonal coupling (gyroscopic, seals, supports), and does not write those rows at the
//! rotor's columns. The integrator then factors the iteration matrix by blocks
//! ([`crate::integrate::BorderedLu`]) instead of densely.

use crate::integrate::{LinearlyImplicit, SecondOrderBlock};

use super::submodel::{Jac, SubModel, EXPLICIT};
use super::system::DropSystem;

impl DropSystem {
    /// Offers the structured velocity rows to the implicit integrator, or stops offering them
    /// (the default: offered from [`STRUCTURED_MIN_MODES`](super::system::STRUCTURED_MIN_MODES)
    /// modes).
    pub fn set_structured_jacobian(&mut self, on: bool) {
        self.block = on.then(SecondOrderBlock::default);
    }

    /// The implicit states (see the module docs) and, per state, its position among them.
    pub(super) fn implicit_layout(&self) -> (Vec<usize>, Vec<usize>) {
        let n = self.rotor.n;
        let mut implicit: Vec<usize> = (0..2 * n).collect();
        for m in self.submodels() {
            m.implicit_states(self.failed, &mut implicit);
        }
        let mut pos = vec![EXPLICIT; self.dim_states()];
        for (k, &i) in implicit.iter().enumerate() {
            pos[i] = k;
        }
        (implicit, pos)
    }
}

impl LinearlyImplicit for DropSystem {
    fn implicit_states(&self) -> Vec<usize> {
        self.implicit.clone()
    }

    /// The rotor coordinates q come first, then their velocities.
    fn second_order(&self) -> usize {
        self.rotor.n
    }

    fn second_order_block(&self) -> Option<&SecondOrderBlock> {
        self.block.as_ref()
    }

    /// The stages, in this order: the rotor (exact); the rotor speed's drag; the backup
    /// bearings; the unbalance (it reads the spin row the bearings complete); the AMBs.
    fn jacobian(&mut self, t: f64, y: &[f64], _f: &[f64], jac: &mut [f64]) {
        let n = self.rotor.n;
        let spin = y[2 * n];
        let k = self.implicit.len();
        assert_eq!(
            jac.len(),
            k * k,
            "the integrator's implicit states are those of the system (reset after set_failed)"
        );
        debug_assert!(self.implicit[..2 * n + 1].iter().enumerate().all(|(i, &s)| i == s));
        // the integrator eliminates the position rows (q̇ = v is known): only rows n.. are read,
        // and with the structured block not the rotor's columns of the rotor rows
        if self.block.is_some() {
            for i in n..2 * n {
                jac[i * k + 2 * n..(i + 1) * k].fill(0.0);
            }
            jac[2 * n * k..].fill(0.0);
        } else {
            jac[n * k..].fill(0.0);
        }
        let mut p = std::mem::take(&mut self.jac_scratch);
        p.resize(n, 0.0);
        let r = &self.rotor;
        let vi = n; // first velocity index
        let mut block = self.block.take();
        for i in 0..n {
            // ∂q̈/∂Ω = −M⁻¹G·q̇, a border column
            jac[(vi + i) * k + 2 * n] = -r.mg.row_dot(i, &y[vi..vi + n]);
        }
        if let Some(b) = block.as_mut() {
            // the rotor's own rows by their diagonals (the sub-models add the rank-one terms)
            b.clear(n);
            for i in 0..n {
                b.dq[i] = -r.mk.diagonal(i);
                b.dv[i] = -r.mc.diagonal(i) - spin * r.mg.diagonal(i);
            }
        } else {
            // rotor: q̇ = v, q̈ = −MK q − (MC + Ω MG) q̇ + ...
            for i in 0..n {
                let row = &mut jac[(vi + i) * k..(vi + i) * k + 2 * n];
                r.mk.for_row(i, |j, a| row[j] = -a);
                r.mc.for_row(i, |j, a| row[n + j] = -a);
                r.mg.for_row(i, |j, a| row[n + j] -= spin * a);
            }
        }
        let at = self.point(t, y);
        let mut jm = Jac {
            k,
            n,
            pos: &self.pos,
            a: jac,
            p: &mut p,
            inverse_polar_inertia: 1.0 / self.speed.polar_inertia,
            block: block.as_mut(),
        };
        self.speed.jacobian(&at, &mut jm);
        for b in &self.bearings {
            b.jacobian(&at, &mut jm);
        }
        self.forcing.jacobian(&at, &mut jm);
        for a in &self.ambs {
            a.jacobian(&at, &mut jm);
        }
        for m in &self.later {
            m.jacobian(&at, &mut jm);
        }
        self.block = block;
        self.jac_scratch = p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::OdeSystem;
    use crate::simulation::Simulation;

    /// The structured velocity rows against the dense Jacobian on the rig pressed into both
    /// bearings (the rank-one terms of two contacts and of the unbalance through Ω̇): they
    /// differ by the rotor's own off-diagonal −M⁻¹K and −M⁻¹(C + ΩG) alone (to 1e-12 of the
    /// row), and the rest of the Jacobian (the border) is the same.
    #[test]
    fn structured_rows_are_the_dense_rows_without_the_rotors_own_coupling() {
        let model = crate::io::parse_model(crate::THESIS_RIG_TOML, "rig").unwrap();
        let mut sim = Simulation::new(&model).unwrap();
        let sys = &mut sim.system;
        assert!(sys.second_order_block().is_none(), "12 modes: dense");
        sys.set_failed(true);
        let n = sys.rotor.n;
        let mut y = sim.y0.clone();
        for i in 0..n {
            y[i] = 300e-6 * (0.8 * sys.rotor.translation[0][i] - 0.6 * sys.rotor.translation[1][i]);
            y[n + i] = 0.001 * sys.rotor.translation[0][i];
        }
        let mut f = vec![0.0; sys.dim()];
        sys.rhs(0.0, &y, &mut f);
        assert!(sys.last_contacts().iter().all(|c| c.normal_force > 0.0));
        let k = sys.implicit.len();
        let mut dense = vec![0.0; k * k];
        sys.jacobian(0.0, &y, &f, &mut dense);
        sys.set_structured_jacobian(true);
        let mut jac = vec![f64::NAN; k * k];
        sys.jacobian(0.0, &y, &f, &mut jac);
        let b = sys.second_order_block().unwrap().clone();
        assert!(b.rows() == n && b.terms() >= 8, "four terms per bearing in contact: {}", b.terms());
        let spin = y[2 * n];
        let r = &sys.rotor;
        for i in 0..n {
            let row = &dense[(n + i) * k..(n + i + 1) * k];
            let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for j in 0..n {
                let own_q = if i == j { 0.0 } else { -r.mk.get(i, j) };
                let own_v = if i == j { 0.0 } else { -(r.mc.get(i, j) + spin * r.mg.get(i, j)) };
                let (mut bq, mut bv) = if i == j { (b.dq[i], b.dv[i]) } else { (0.0, 0.0) };
                for t in 0..b.terms() {
                    let (u, p, velocity) = b.term(t);
                    if velocity {
                        bv += u[i] * p[j];
                    } else {
                        bq += u[i] * p[j];
                    }
                }
                assert!((row[j] - bq - own_q).abs() <= 1e-12 * scale, "position column: row {i}, col {j}");
                assert!((row[n + j] - bv - own_v).abs() <= 1e-12 * scale, "velocity column: row {i}, col {j}");
            }
        }
        // the border: the rotor rows at the other columns, and the other rows, as dense
        for ri in n..k {
            for cj in 0..k {
                if ri < 2 * n && cj < 2 * n {
                    continue;
                }
                assert_eq!(jac[ri * k + cj], dense[ri * k + cj], "row {ri}, column {cj}");
            }
        }
    }

    /// The assembled Jacobian against central differences of the whole right-hand side, on
    /// the thesis rig (flexible rotor, controller AMBs) with the rotor pressed into both
    /// backup bearings, sliding and whirling, before and after the failure. Entries agree to
    /// 1e-6 of their row's largest entry (leaving out the unbalance Ω̇ term alone would show
    /// as 1e-4).
    #[test]
    fn assembled_jacobian_matches_differences_of_the_rhs() {
        for failed in [false, true] {
            let model = crate::io::parse_model(crate::THESIS_RIG_TOML, "rig").unwrap();
            let mut sim = Simulation::new(&model).unwrap();
            // each state's scale: its absolute tolerance over the relative one
            let scale: Vec<f64> = sim.atol.iter().map(|a| a / model.solver.rtol).collect();
            let sys = &mut sim.system;
            sys.set_failed(failed);
            let n = sys.rotor.n;
            let mut y = sim.y0.clone();
            // push the rotor 20 µm into the bearings, moving outwards and sideways
            let c = 300e-6;
            for i in 0..n {
                y[i] = c * (0.8 * sys.rotor.translation[0][i] - 0.6 * sys.rotor.translation[1][i]);
                y[n + i] = 0.001 * sys.rotor.translation[0][i] + 0.002 * sys.rotor.translation[1][i];
            }
            let (o, o2) = (sys.bearings[0].states.race, sys.bearings[1].states.race);
            // bb1's race far slower than the rotor surface (sliding); bb2's nearly rolling, in the
            // smooth zone of the friction law
            let spin = y[2 * n];
            y[o] = 0.2 * spin;
            let (rj, rr) = (sys.bearings[1].contact.journal_radius, sys.bearings[1].contact.race_radius);
            y[o2] = spin * rj / rr;
            let dim = sys.dim();
            let mut f0 = vec![0.0; dim];
            sys.rhs(0.0, &y, &mut f0);
            assert!(sys.last_contacts().iter().all(|c| c.normal_force > 0.0), "both bearings in contact");
            let v_reg = sys.bearings[1].contact.slip_regularisation;
            let (s0, s1) = (sys.last_contacts()[0].slip_velocity, sys.last_contacts()[1].slip_velocity);
            assert!(s0.abs() > v_reg && s1.abs() < v_reg, "bb1 sliding, bb2 in the smooth zone: {s0}, {s1}");
            // the outputs' light evaluation sees what the right-hand side saw, bit for bit
            let (contacts, amb_forces) = (sys.last_contacts().clone(), sys.last_amb_forces().clone());
            sys.observe(&y);
            assert_eq!(sys.last_contacts(), contacts);
            assert_eq!(sys.last_amb_forces(), amb_forces);
            let k = sys.implicit.len();
            let mut jac = vec![0.0; k * k];
            sys.jacobian(0.0, &y, &f0, &mut jac);
            let mut fp = vec![0.0; dim];
            let mut fm = vec![0.0; dim];
            let mut fd = vec![0.0; k * k];
            let implicit = sys.implicit.clone();
            for (cj, &j) in implicit.iter().enumerate() {
                let h = 1e-6 * y[j].abs().max(scale[j]);
                let mut yp = y.clone();
                yp[j] += h;
                sys.rhs(0.0, &yp, &mut fp);
                yp[j] -= 2.0 * h;
                sys.rhs(0.0, &yp, &mut fm);
                for (ri, &i) in implicit.iter().enumerate() {
                    fd[ri * k + cj] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
            // the position rows (q̇ = v) are known to the integrator and not assembled
            for ri in n..k {
                let row = &fd[ri * k..(ri + 1) * k];
                let scale = row.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                for cj in 0..k {
                    let (a, b) = (jac[ri * k + cj], row[cj]);
                    assert!(
                        (a - b).abs() <= 1e-6 * scale + 1e-9,
                        "failed = {failed}: state {} × state {}: assembled {a:e}, differences {b:e} (row scale {scale:e})",
                        implicit[ri],
                        implicit[cj]
                    );
                }
            }
        }
    }
}
