//! Unbalance planes (thesis section 4.4).

use crate::plausible::Plausible;

/// An unbalance m·e at a node with a phase relative to the rotor's angle reference.
///
/// The force on the rotor with ψ = θ + φ (θ = ∫Ω dt) is the d'Alembert force of the eccentric
/// mass, −m·d²/dt²[e(cos ψ, sin ψ)] = m·e·(Ω²cos ψ + Ω̇ sin ψ, Ω² sin ψ − Ω̇ cos ψ)
/// (docs/physics.md#unbalance; the design notes that page restates printed the Ω̇ term with the
/// opposite sign; this form is the one that conserves the momentum of rotor plus unbalance mass,
/// checked in the tests.)
#[derive(Debug, Clone, PartialEq)]
pub struct Unbalance {
    /// Node index.
    pub node: usize,
    /// Magnitude m·e, kg·m (thesis rig: 163 g·mm at bearing 1, 128 g·mm at bearing 2).
    pub magnitude: f64,
    /// Phase φ, rad (thesis rig: 29.71° between the two planes).
    pub phase: f64,
    /// Sudden unbalance (blade loss): the time it appears, s; `None`, present from the start.
    /// Default `None`.
    pub start_time: Option<f64>,
}

impl Unbalance {
    /// Magnitude m·e: 0 … 1 000 kg·m; typically up to 10 kg·m (a 10 t rotor's blade loss at
    /// 1 mm). Beyond it no rotor holds together.
    pub const MAGNITUDE: Plausible =
        Plausible { what: "an unbalance", unit: ("g*mm", 1e-6), min: 0.0, max: 1e3, typical: (0.0, 10.0) };

    /// Force (x, y) on the rotor, N, at rotor angle θ, speed Ω and acceleration Ω̇.
    #[inline]
    pub fn force(&self, angle: f64, speed: f64, acceleration: f64) -> [f64; 2] {
        self.force_at((angle + self.phase).sin_cos(), speed, acceleration)
    }

    /// [`force`](Self::force) from (sin ψ, cos ψ) of ψ = θ + φ, found by the caller (who may
    /// turn one sin/cos of θ by each plane's phase).
    #[inline]
    pub fn force_at(&self, (s, c): (f64, f64), speed: f64, acceleration: f64) -> [f64; 2] {
        let me = self.magnitude;
        [me * (speed * speed * c + acceleration * s), me * (speed * speed * s - acceleration * c)]
    }

    /// Derivatives of [`force`](Self::force) with respect to the speed Ω and to the
    /// acceleration Ω̇: (∂F/∂Ω, ∂F/∂Ω̇), N·s and N·s².
    #[inline]
    pub fn force_derivatives(&self, angle: f64, speed: f64) -> ([f64; 2], [f64; 2]) {
        let (s, c) = (angle + self.phase).sin_cos();
        let me = self.magnitude;
        ([2.0 * me * speed * c, 2.0 * me * speed * s], [me * s, -me * c])
    }
}
