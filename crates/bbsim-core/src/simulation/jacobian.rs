//! The approximate Jacobian of the drop equations for the linearly implicit integrator.
//!
//! Implicit states: the rotor coordinates and velocities, the spin Ω, each free race speed,
//! each flexible housing, and each working controller AMB's states; the rotor angle θ (which
//! enters through the unbalance alone) and the states of switched-off AMBs are advanced
//! explicitly. The Jacobian is assembled from
//! its parts instead of differencing the whole right-hand side:
//!
//! - rotor: exact, ∂q̈/∂q = −M⁻¹K, ∂q̈/∂q̇ = −M⁻¹(C + ΩG), ∂q̈/∂Ω = −M⁻¹G·q̇;
//! - each backup bearing: the exact derivatives of the contact law
//!   ([`contact_jacobian`]) and central differences of the race drag, with respect to their
//!   six inputs (e, ė, Ω, ω_race), mapped to the states through the probe
//!   rows (e = Φ_b·q − h, ė = Φ_b·q̇ − ḣ) and forces (M⁻¹Φ_bᵀ); this is where the stiffness
//!   of the contact and of the regularised friction (slope 15·μ·Fn/(8·v_reg)) lives;
//! - each AMB: forward differences of its state derivatives and force with respect to its
//!   states and to the rotor position and velocity at its sensor and actuator;
//! - rotor drag: the derivative of windage and braking torque with respect to Ω.
//!
//! - unbalance: its derivatives with respect to Ω and, through Ω̇, to everything Ω̇ depends on.
//!
//! Left out (not stiff): the unbalance force's dependence on θ, which is explicit. The
//! integrator is a W-method, so this omission and the differencing error cost nothing in order.

use crate::contact::contact_jacobian_with_runout;
use crate::integrate::LinearlyImplicit;

use super::system::{DropSystem, BB_STATES};

/// Forward-difference Jacobian ∂g/∂x (M×N) of `g` at `x0`, with `g0 = g(x0)` and per-input
/// steps `dx` (a zero step leaves its column zero).
fn forward_jacobian<const N: usize, const M: usize>(
    x0: [f64; N],
    dx: [f64; N],
    g0: [f64; M],
    mut g: impl FnMut(&[f64; N]) -> [f64; M],
) -> [[f64; N]; M] {
    let mut d = [[0.0; N]; M];
    for j in 0..N {
        if dx[j] == 0.0 {
            continue; // not wanted: left zero
        }
        let mut x = x0;
        x[j] += dx[j];
        let h = x[j] - x0[j];
        let gj = g(&x);
        for i in 0..M {
            d[i][j] = (gj[i] - g0[i]) / h;
        }
    }
    d
}

/// Marker for a state outside the implicit set.
pub(super) const EXPLICIT: usize = usize::MAX;

impl DropSystem {
    /// The implicit states (see the module docs) and, per state, its position among them.
    pub(super) fn implicit_layout(&self) -> (Vec<usize>, Vec<usize>) {
        let n = self.rotor.n;
        let mut implicit: Vec<usize> = (0..2 * n + 1).collect();
        for (b, bb) in self.bearings.iter().enumerate() {
            let o = self.bb_offset + BB_STATES * b;
            if !bb.params.race_locked() {
                implicit.push(o);
            }
            if !bb.params.housing.rigid {
                implicit.extend(o + 1..o + 5);
            }
        }
        // a switched-off AMB's states (decaying coil currents, a controller acting on nothing)
        // are not stiff enough to matter: explicit
        for (a, amb) in self.ambs.iter().enumerate() {
            if !(self.failed && self.failure_switches.get(a).is_none_or(|s| s.all_off())) {
                let o = self.amb_offset[a];
                implicit.extend(o..o + amb.model.n_states());
            }
        }
        let mut pos = vec![EXPLICIT; self.dim_states()];
        for (k, &i) in implicit.iter().enumerate() {
            pos[i] = k;
        }
        (implicit, pos)
    }
}

/// Row-major k×k Jacobian over the implicit states, addressed by state index. The layout
/// starts with q (n), q̇ (n), Ω, so these states are their own positions.
struct Jac<'a> {
    k: usize,
    n: usize,
    pos: &'a [usize],
    a: &'a mut [f64],
}

impl Jac<'_> {
    /// Adds `v` at (row state i, column state j) when both are implicit.
    #[inline]
    fn add(&mut self, i: usize, j: usize, v: f64) {
        let (r, c) = (self.pos[i], self.pos[j]);
        if r != EXPLICIT && c != EXPLICIT {
            self.a[r * self.k + c] += v;
        }
    }

    /// Adds the rank-one block u·pᵀ to the rotor acceleration rows at the columns of q
    /// (`velocity` false) or q̇ (true).
    #[inline]
    fn add_rotor_outer(&mut self, u: &[f64], velocity: bool, p: &[f64]) {
        let (k, n) = (self.k, self.n);
        let c0 = if velocity { n } else { 0 };
        for (i, ui) in u.iter().enumerate() {
            if *ui == 0.0 {
                continue;
            }
            let row = &mut self.a[(n + i) * k + c0..(n + i) * k + c0 + n];
            for (x, pj) in row.iter_mut().zip(p) {
                *x += ui * pj;
            }
        }
    }

    /// Adds p to one row (state i, if implicit) at the columns of q (`velocity` false) or q̇.
    #[inline]
    fn add_row(&mut self, i: usize, velocity: bool, scale: f64, p: &[f64]) {
        let r = self.pos[i];
        if r == EXPLICIT || scale == 0.0 {
            return;
        }
        let c0 = if velocity { self.n } else { 0 };
        let row = &mut self.a[r * self.k + c0..r * self.k + c0 + self.n];
        for (x, pj) in row.iter_mut().zip(p) {
            *x += scale * pj;
        }
    }
}

/// p = a·x + b·y, elementwise into `out`.
#[inline]
fn combine(out: &mut [f64], a: f64, x: &[f64], b: f64, y: &[f64]) {
    for ((o, xi), yi) in out.iter_mut().zip(x).zip(y) {
        *o = a * xi + b * yi;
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

    fn jacobian(&mut self, _t: f64, y: &[f64], _f: &[f64], jac: &mut [f64]) {
        let n = self.rotor.n;
        let spin = y[2 * n];
        let k = self.implicit.len();
        assert_eq!(
            jac.len(),
            k * k,
            "the integrator's implicit states are those of the system (reset after set_failed)"
        );
        debug_assert!(self.implicit[..2 * n + 1].iter().enumerate().all(|(i, &s)| i == s));
        // the integrator eliminates the position rows (q̇ = v is known): only rows n.. are read
        jac[n * k..].fill(0.0);
        let mut p = std::mem::take(&mut self.jac_scratch);
        p.resize(n, 0.0);
        let mut jm = Jac { k, n, pos: &self.pos, a: jac };
        let r = &self.rotor;
        let (vi, si) = (n, 2 * n); // first velocity index, spin index
        let failed = self.failed;

        // rotor: q̇ = v, q̈ = −MK q − (MC + Ω MG) q̇ + ...
        for i in 0..n {
            let src = i * n;
            let row = &mut jm.a[(vi + i) * k..(vi + i) * k + 2 * n + 1];
            let mut g_v = 0.0;
            for j in 0..n {
                row[j] = -r.mk[src + j];
                row[n + j] = -(r.mc[src + j] + spin * r.mg[src + j]);
                g_v += r.mg[src + j] * y[vi + j];
            }
            row[2 * n] = -g_v;
        }
        if failed {
            let ip = self.polar_inertia;
            let dw = 1e-6 * spin.abs().max(1.0);
            let d = (self.drag.torque(ip, spin + dw).torque - self.drag.torque(ip, spin).torque) / dw;
            jm.add(si, si, d / ip);
        }

        // backup bearings: outputs (fx, fy, τ_rotor, τ_race incl. drag) of inputs (e, ė, Ω, ω)
        for b in 0..self.bearings.len() {
            let bb = &self.bearings[b];
            let o = self.bb_offset + BB_STATES * b;
            let (e, ev) = self.bearing_kinematics(b, y);
            let par = &bb.params;
            let (ro, ro_rate) = self.contact_runout(b, e, ev, y);
            let (cf, cj) = contact_jacobian_with_runout(&bb.contact, e, ev, spin, y[o], ro, ro_rate);
            // race drag τ_d(ω, Fn): its slopes by central differences
            let (w0, dw) = (y[o], 1e-6 * y[o].abs().max(1.0));
            let dfn = 1e-6 * cf.normal_force.abs().max(1.0);
            let drag = |w: f64, f: f64| par.race_drag_torque(w, f).torque;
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
            let d = [cj.force[0], cj.force[1], cj.torque_on_rotor, race_row];
            if d.iter().all(|row| row.iter().all(|v| *v == 0.0)) {
                continue; // out of contact, no drag slope
            }
            let [rx, ry] = &r.probe_rows[bb.probe];
            let [fx, fy] = &r.probe_forces[bb.probe];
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
            let mut rows = vec![(o, 3, if par.race_locked() { 0.0 } else { 1.0 / par.race_inertia })];
            if failed {
                rows.push((si, 2, 1.0 / self.polar_inertia));
            }
            if !rigid {
                let h = &par.housing;
                for c in 0..2 {
                    let acc_row = o + 3 + c;
                    jm.add(o + 1 + c, acc_row, 1.0);
                    jm.add(acc_row, o + 1 + c, -h.stiffness[c] / h.mass);
                    jm.add(acc_row, acc_row, -h.damping[c] / h.mass);
                    rows.push((acc_row, c, -1.0 / h.mass));
                }
            }
            for (row, out, scale) in rows {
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
        }

        // unbalance: F(θ, Ω, Ω̇) with Ω̇ itself a function of the state (the spin row above)
        let angle = y[2 * n + 1];
        p.fill(0.0); // Σ over planes of M⁻¹Φᵀ·∂F/∂Ω̇, per rotor row
        for ((pr, u), _) in self.unbalance.iter().zip(&self.unbalance_active).filter(|(_, on)| **on) {
            let (d_speed, d_acc) = u.force_derivatives(angle, spin);
            let [fx, fy] = &r.probe_forces[*pr];
            for i in 0..n {
                jm.a[(vi + i) * k + si] += fx[i] * d_speed[0] + fy[i] * d_speed[1];
                p[i] += fx[i] * d_acc[0] + fy[i] * d_acc[1];
            }
        }
        if failed && !self.unbalance.is_empty() {
            let (head, tail) = jm.a.split_at_mut(si * k);
            let spin_row = &tail[..k];
            for (i, w) in p.iter().enumerate() {
                if *w != 0.0 {
                    let row = &mut head[(vi + i) * k..(vi + i + 1) * k];
                    for (x, s) in row.iter_mut().zip(spin_row) {
                        *x += w * s;
                    }
                }
            }
        }

        // AMBs, axis by axis (the axes do not interact): outputs (4 state derivatives, force) of
        // inputs (4 states, sensor position and velocity, actuator position and velocity)
        for a in 0..self.ambs.len() {
            if self.amb_dormant(a, y) {
                continue; // no force, no state derivatives: no terms
            }
            let switches = self.amb_switches(a);
            let amb = &self.ambs[a];
            let ns = amb.model.axis_states();
            // (run-out shifts the readings; its slopes in θ and Ω are left out)
            let kin = self.amb_inputs(a, y);
            let probes = [amb.sensor, amb.sensor, amb.actuator, amb.actuator];
            let [fx, fy] = &r.probe_forces[amb.actuator];
            for ax in 0..2 {
                let o = self.amb_offset[a] + ax * ns;
                let mut x0 = [0.0; 8];
                x0[..ns].copy_from_slice(&y[o..o + ns]);
                for c in 0..4 {
                    x0[4 + c] = kin[c][ax];
                }
                let g = |x: &[f64; 8]| {
                    let mut out = [0.0; 5];
                    let (ds, f) = out.split_at_mut(4);
                    f[0] = amb.model.axis_derivatives(ax, &x[..ns], switches, x[4], x[5], x[6], x[7], &mut ds[..ns]);
                    out
                };
                let mut dx = [0.0; 8];
                for j in 0..ns {
                    dx[j] = 1e-7 * x0[j].abs().max(1e-3);
                }
                dx[4..].copy_from_slice(&[1e-9, 1e-6, 1e-9, 1e-6]);
                // explicit states: only the force's dependence on the rotor at the actuator
                let states_implicit = ns > 0 && self.pos[o] != EXPLICIT;
                if !states_implicit {
                    dx[..6].fill(0.0);
                }
                if !amb.model.force_depends_on_velocity() {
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
        }
        self.jac_scratch = p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::OdeSystem;
    use crate::simulation::Simulation;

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
            let o = sys.bb_offset;
            // bb1's race far slower than the rotor surface (sliding); bb2's nearly rolling, in the
            // smooth zone of the friction law
            let spin = y[2 * n];
            y[o] = 0.2 * spin;
            let (rj, rr) = (sys.bearings[1].contact.journal_radius, sys.bearings[1].contact.race_radius);
            y[o + BB_STATES] = spin * rj / rr;
            let dim = sys.dim();
            let mut f0 = vec![0.0; dim];
            sys.rhs(0.0, &y, &mut f0);
            assert!(sys.last_contacts.iter().all(|c| c.normal_force > 0.0), "both bearings in contact");
            let v_reg = sys.bearings[1].contact.slip_regularisation;
            let (s0, s1) = (sys.last_contacts[0].slip_velocity, sys.last_contacts[1].slip_velocity);
            assert!(s0.abs() > v_reg && s1.abs() < v_reg, "bb1 sliding, bb2 in the smooth zone: {s0}, {s1}");
            // the outputs' light evaluation sees what the right-hand side saw, bit for bit
            let (contacts, amb_forces) = (sys.last_contacts.clone(), sys.last_amb_forces.clone());
            sys.observe(&y);
            assert_eq!(sys.last_contacts, contacts);
            assert_eq!(sys.last_amb_forces, amb_forces);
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
