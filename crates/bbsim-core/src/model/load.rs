//! External loads on the rotor (load sharing between AMB and backup bearing, section 8.2.1).

/// A force on the rotor at a node, in the machine frame (x, y): static, e.g. a process load,
/// or harmonic, F(t) = F·cos(ω·t + φ), e.g. a vibrating foundation or a pulsating process load.
/// It acts throughout the run.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoad {
    /// Node index.
    pub node: usize,
    /// Force (x, y), N: the static force, or the amplitude of each component of a harmonic one.
    pub force: [f64; 2],
    /// Angular frequency ω of a harmonic load, rad/s; `None`, static. Default `None`.
    pub frequency: Option<f64>,
    /// Phase φ of a harmonic load at t = 0, rad; a second phase `phase_y` lets the y component
    /// lead x, so that two components of equal amplitude at ±90° make a rotating load. Default 0.
    pub phase: [f64; 2],
}

impl ExternalLoad {
    /// A static load.
    pub fn constant(node: usize, force: [f64; 2]) -> Self {
        ExternalLoad { node, force, frequency: None, phase: [0.0; 2] }
    }

    /// The force (x, y) at time `t`, N.
    #[inline]
    pub fn force_at(&self, t: f64) -> [f64; 2] {
        match self.frequency {
            None => self.force,
            Some(w) => [self.force[0] * (w * t + self.phase[0]).cos(), self.force[1] * (w * t + self.phase[1]).cos()],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_and_harmonic_forces() {
        let s = ExternalLoad::constant(3, [1.0, -2.0]);
        assert_eq!(s.force_at(0.7), [1.0, -2.0]);
        // a rotating load: x = F cos ωt, y = F cos(ωt − 90°) = F sin ωt
        let r = ExternalLoad {
            node: 0,
            force: [5.0, 5.0],
            frequency: Some(10.0),
            phase: [0.0, -std::f64::consts::FRAC_PI_2],
        };
        for k in 0..20 {
            let t = 0.031 * k as f64;
            let f = r.force_at(t);
            assert!((f[0] - 5.0 * (10.0 * t).cos()).abs() < 1e-12 && (f[1] - 5.0 * (10.0 * t).sin()).abs() < 1e-12);
        }
    }
}
