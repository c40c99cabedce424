//! The lumped network's equations: per node i, C_i·Ṫ_i = q_i + Σ_j G_ij·(T_j − T_i) − loss_i,
//! with the heat sources q split by the partition shares and the losses of the rotor section and
//! the housing to the ambient (conduction to a sink at T_a, convection h·A·(T − T_a), radiation
//! ε·σ·A·(T⁴ − T_a⁴)).

use crate::contact::BearingHeat;
use crate::integrate::{Dopri5, OdeSystem, StepEnd, StepSettings};

use super::params::{Node, Surface, ThermalParams, NODES, STEFAN_BOLTZMANN};

/// Loss of a surface at `t` (K) to the ambient `ta` (K), W.
#[inline]
fn surface_loss(s: &Surface, t: f64, ta: f64) -> f64 {
    let convection = s.film * s.area * (t - ta);
    if s.emissivity == 0.0 {
        return convection;
    }
    convection + s.emissivity * STEFAN_BOLTZMANN * s.area * (t.powi(4) - ta.powi(4))
}

/// Ṫ of every node at temperatures `t` (K) with the heat `q` coming in, into `dt` (K/s).
#[inline]
pub fn temperature_rates(p: &ThermalParams, t: &[f64], q: &BearingHeat, dt: &mut [f64]) {
    use Node::*;
    let contact = q.friction + q.damping;
    let mut flow = [0.0; NODES];
    flow[Journal as usize] = p.journal_share * contact;
    flow[InnerRace as usize] = (1.0 - p.journal_share) * contact + p.race_drag_share * q.race_drag;
    flow[Balls as usize] = (1.0 - p.race_drag_share) * q.race_drag;
    for (a, b, g) in [
        (Journal, Rotor, p.journal_rotor),
        (InnerRace, Balls, p.inner_race_balls),
        (Balls, OuterRace, p.balls_outer_race),
        (OuterRace, Housing, p.outer_race_housing),
    ] {
        let h = g * (t[a as usize] - t[b as usize]);
        flow[a as usize] -= h;
        flow[b as usize] += h;
    }
    let ta = p.ambient;
    let r = Rotor as usize;
    flow[r] -= p.rotor_shaft * (t[r] - ta) + surface_loss(&p.rotor_surface, t[r], ta);
    let h = Housing as usize;
    flow[h] -= p.housing_frame * (t[h] - ta) + surface_loss(&p.housing_surface, t[h], ta);
    for ((d, f), c) in dt.iter_mut().zip(flow).zip(p.capacity) {
        *d = f / c;
    }
}

/// The heat the network loses to the ambient at temperatures `t`, W (the terms of
/// [`temperature_rates`] that leave it).
pub fn loss_to_ambient(p: &ThermalParams, t: &[f64]) -> f64 {
    let (r, h, ta) = (Node::Rotor as usize, Node::Housing as usize, p.ambient);
    p.rotor_shaft * (t[r] - ta)
        + surface_loss(&p.rotor_surface, t[r], ta)
        + p.housing_frame * (t[h] - ta)
        + surface_loss(&p.housing_surface, t[h], ta)
}

/// The network alone, fed a constant heat `q` and the heat `rotor(t)` (W) into its rotor
/// section: for the time between drops and the closed forms.
struct Alone<'a, R> {
    p: &'a ThermalParams,
    q: BearingHeat,
    rotor: R,
}

impl<R: Fn(f64) -> f64> OdeSystem for Alone<'_, R> {
    fn dim(&self) -> usize {
        NODES
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        temperature_rates(self.p, y, &self.q, dy);
        let r = Node::Rotor as usize;
        dy[r] += (self.rotor)(t) / self.p.capacity[r];
    }
}

/// Advances the temperatures `t` (K) of network `p` over `duration` (s) with no heat coming in:
/// the cooling between two drops of a campaign, by Dopri5 to 1e-10 relative (3e-8 K at
/// 300 K; the network's fastest time constant, 0.32 s on the rig, limits its steps, some 10⁴ an
/// hour). A duration of 0 leaves `t` as it is.
pub fn cool(p: &ThermalParams, t: &mut [f64; NODES], duration: f64) {
    advance(p, t, duration, |_| 0.0);
}

/// [`cool`] with the heat `rotor(s)` (W) coming into the rotor section at time `s` from the
/// start, smooth over the whole `duration` (a kink in it is a separate call).
pub fn advance(p: &ThermalParams, t: &mut [f64; NODES], duration: f64, rotor: impl Fn(f64) -> f64) {
    if duration <= 0.0 {
        return;
    }
    let settings = StepSettings { rtol: 1e-10, atol: vec![1e-8; NODES], h_max: duration, ..StepSettings::default() };
    let mut ig = Dopri5::new(settings, 0.0, t.as_slice());
    let mut sys = Alone { p, q: BearingHeat::default(), rotor };
    // the network is smooth and its rates bounded: a step error cannot happen on valid params;
    // should one, the temperatures reached so far are kept
    while let Ok(StepEnd::Accepted { .. }) = ig.step(&mut sys, duration) {}
    t.copy_from_slice(&ig.y);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn isolated() -> ThermalParams {
        let off = Surface { area: 0.0, film: 0.0, emissivity: 0.0 };
        ThermalParams {
            journal_rotor: 0.0,
            rotor_shaft: 0.0,
            inner_race_balls: 0.0,
            balls_outer_race: 0.0,
            outer_race_housing: 0.0,
            housing_frame: 0.0,
            rotor_surface: off,
            housing_surface: off,
            ..ThermalParams::default()
        }
    }

    fn integrate<R: Fn(f64) -> f64>(sys: &mut Alone<R>, y0: [f64; NODES], t1: f64) -> Vec<f64> {
        let settings = StepSettings { rtol: 1e-10, atol: vec![1e-10; NODES], h_max: 10.0, ..StepSettings::default() };
        let mut ig = Dopri5::new(settings, 0.0, &y0);
        while let StepEnd::Accepted { .. } = ig.step(sys, t1).expect("integrates") {}
        ig.y.clone()
    }

    /// One node, the housing (C 460 J/K) on its frame (G 2 W/K), its frame's sink raised by
    /// P/G (the same equation as a power P = 10 W into it): T(t) = T_a + P/G·(1 − e^(−t·G/C)).
    #[test]
    fn one_node_heats_to_its_closed_form() {
        let (c, g, power) = (460.0, 2.0, 10.0);
        let mut p = isolated();
        p.capacity[Node::Housing as usize] = c;
        p.housing_frame = g;
        let ta = p.ambient;
        p.ambient = ta + power / g;
        let mut sys = Alone { p: &p, q: BearingHeat::default(), rotor: |_| 0.0 };
        for t in [10.0, 230.0, 1000.0] {
            let y = integrate(&mut sys, [ta; NODES], t);
            let want = ta + power / g * (1.0 - (-t * g / c).exp());
            // 1e-7 K: the integrator's tolerance 1e-10 (relative to 300 K) and its growth over
            // the run
            let got = y[Node::Housing as usize];
            assert!((got - want).abs() < 1e-7, "t {t}: {got} K against {want} K");
        }
    }

    /// Two nodes joined by G, isolated: they meet at the capacity-weighted mean with the rate
    /// G·(1/C₁ + 1/C₂), T₁ − T₂ = ΔT₀·e^(−t·G·(1/C₁+1/C₂)), and the energy Σ C·T is kept.
    #[test]
    fn two_nodes_relax_to_their_mean() {
        let mut p = isolated();
        p.journal_rotor = 47.4;
        let (c1, c2) = (p.capacity[0], p.capacity[1]);
        let mut sys = Alone { p: &p, q: BearingHeat::default(), rotor: |_| 0.0 };
        let mut y0 = [293.15; NODES];
        y0[0] = 393.15;
        for t in [0.05, 0.3, 2.0] {
            let y = integrate(&mut sys, y0, t);
            let rate = 47.4 * (1.0 / c1 + 1.0 / c2);
            let want = 100.0 * (-rate * t).exp();
            // 1e-6 K: rtol 1e-10 on states of 300–400 K is 4e-8 K a step, over some 30 steps
            assert!(((y[0] - y[1]) - want).abs() < 1e-6, "t {t}: ΔT {} against {want}", y[0] - y[1]);
            let energy = c1 * (y[0] - 293.15) + c2 * (y[1] - 293.15);
            assert!((energy - c1 * 100.0).abs() < 1e-6 * c1 * 100.0, "energy {energy}");
        }
    }

    /// Every source enters, split by the shares: with every link open each node's Ṫ is its
    /// share over its capacity.
    #[test]
    fn sources_split_by_their_shares() {
        let mut p = isolated();
        p.journal_share = 0.3;
        p.race_drag_share = 0.8;
        let q = BearingHeat { friction: 10.0, race_drag: 5.0, damping: 2.0 };
        let mut dt = [0.0; NODES];
        temperature_rates(&p, &[300.0; NODES], &q, &mut dt);
        let c = p.capacity;
        let want = [0.3 * 12.0 / c[0], 0.0, (0.7 * 12.0 + 0.8 * 5.0) / c[2], 0.2 * 5.0 / c[3], 0.0, 0.0];
        for (g, w) in dt.iter().zip(want) {
            assert!((g - w).abs() <= 1e-15 * w.abs().max(1.0), "{dt:?} against {want:?}");
        }
        let heat: f64 = dt.iter().zip(c).map(|(d, c)| d * c).sum();
        assert!((heat - q.total()).abs() < 1e-12, "all of the {} W enters", q.total());
    }

    /// Radiation: ε·σ·A·(T⁴ − T_a⁴), 15.6 W for ε 0.5, 0.01 m², 500 K against 293.15 K.
    #[test]
    fn radiation_is_stefan_boltzmann() {
        let mut p = isolated();
        p.housing_surface = Surface { area: 0.01, film: 0.0, emissivity: 0.5 };
        let mut t = [293.15; NODES];
        t[Node::Housing as usize] = 500.0;
        let want = 0.5 * STEFAN_BOLTZMANN * 0.01 * (500.0f64.powi(4) - 293.15f64.powi(4));
        assert!((loss_to_ambient(&p, &t) - want).abs() < 1e-12 * want);
        assert!((want - 15.63).abs() < 0.01, "{want}");
    }
}
