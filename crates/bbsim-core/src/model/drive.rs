//! The drive motor: what sets the rotor speed Ω (thesis section 3.5: the rig's motor holds the
//! speed while the rotor is levitated and is released at the failure; Table 7 lists
//! steady-state runs at constant speed). Independent of the AMBs: their failure turns the AMBs
//! off and changes the speed only for [`Drive::UntilFailure`].

/// How the rotor speed is set.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Drive {
    /// The motor holds `event.drop_speed` until the AMBs fail; then nothing drives the rotor and
    /// Ip·Ω̇ = Σ contact torques + drag (3.19, 4.6). The thesis rig's event; the default. A
    /// model without AMBs fails at t = 0, so its speed is free from the start.
    #[default]
    UntilFailure,
    /// Nothing drives the rotor from t = 0: it starts at `event.drop_speed` and Ip·Ω̇ = Σ
    /// contact torques + drag throughout.
    Free,
    /// Ω(t) is prescribed for the whole run, whatever the AMBs and the contacts do (an ideal
    /// motor: the torque it takes is not limited).
    Profile(SpeedProfile),
}

impl Drive {
    /// Whether Ω is a free state (its equation 3.19) with the AMBs `failed` or not.
    pub fn spin_free(&self, failed: bool) -> bool {
        match self {
            Drive::UntilFailure => failed,
            Drive::Free => true,
            Drive::Profile(_) => false,
        }
    }

    /// The same drive with a profile's speeds multiplied by `sign` (−1: clockwise spin, Ω < 0).
    pub fn signed(&self, sign: f64) -> Drive {
        match self {
            Drive::Profile(p) => Drive::Profile(SpeedProfile {
                times: p.times.clone(),
                speeds: p.speeds.iter().map(|w| sign * w).collect(),
            }),
            other => other.clone(),
        }
    }

    /// The prescribed speed profile, if any.
    pub fn profile(&self) -> Option<&SpeedProfile> {
        match self {
            Drive::Profile(p) => Some(p),
            _ => None,
        }
    }
}

/// A prescribed speed: piecewise linear through (time, speed) points, held at the first speed
/// before the first time and at the last after the last. One point is a constant speed; two a
/// ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    /// Times of the points, s, strictly increasing.
    pub times: Vec<f64>,
    /// Speeds at those times, rad/s, ≥ 0, in the model's spin direction (magnitudes, like
    /// `event.drop_speed`).
    pub speeds: Vec<f64>,
}

impl SpeedProfile {
    /// A constant speed, rad/s.
    pub fn constant(speed: f64) -> Self {
        SpeedProfile { times: vec![0.0], speeds: vec![speed] }
    }

    /// The segment of `t`: `Some(k)` when t_k ≤ t < t_{k+1}, `None` outside the points.
    fn segment(&self, t: f64) -> Option<usize> {
        let n = self.times.len();
        if n < 2 || t < self.times[0] || t >= self.times[n - 1] {
            return None;
        }
        Some(self.times.partition_point(|&tk| tk <= t) - 1)
    }

    /// Speed at `t`, rad/s.
    pub fn speed(&self, t: f64) -> f64 {
        let (ts, ws) = (&self.times, &self.speeds);
        match self.segment(t) {
            Some(k) => ws[k] + (t - ts[k]) * self.slope(k),
            None if t < ts[0] => ws[0],
            None => ws[ws.len() - 1],
        }
    }

    /// dΩ/dt at `t`, rad/s² (the slope of the segment that starts at or before `t`; 0 outside).
    pub fn acceleration(&self, t: f64) -> f64 {
        self.segment(t).map_or(0.0, |k| self.slope(k))
    }

    fn slope(&self, k: usize) -> f64 {
        (self.speeds[k + 1] - self.speeds[k]) / (self.times[k + 1] - self.times[k])
    }

    /// The times where the acceleration jumps (the integrator ends a step there).
    pub fn kinks(&self) -> &[f64] {
        if self.times.len() < 2 {
            &[]
        } else {
            &self.times
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_is_held_outside_and_linear_inside() {
        let p = SpeedProfile { times: vec![1.0, 3.0], speeds: vec![100.0, 300.0] };
        assert_eq!(p.speed(0.0), 100.0);
        assert_eq!(p.speed(2.0), 200.0);
        assert_eq!(p.speed(5.0), 300.0);
        assert_eq!(p.acceleration(0.5), 0.0);
        assert_eq!(p.acceleration(1.0), 100.0);
        assert_eq!(p.acceleration(3.0), 0.0);
        let c = SpeedProfile::constant(42.0);
        assert_eq!((c.speed(7.0), c.acceleration(7.0)), (42.0, 0.0));
        assert!(c.kinks().is_empty());
    }
}
