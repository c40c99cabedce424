//! The delevitation event (thesis section 7.1): settle levitated, fail, drop.

use crate::plausible::Plausible;

/// When the AMBs fail.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// At a time, s (thesis: after 1 s levitated).
    AtTime(f64),
    /// When the rotor centre at a backup bearing reaches a delevitation angle (section 7.2),
    /// measured counter-clockwise from +x in the bearing plane, not before `not_before` s.
    AtAngle { bearing: usize, angle: f64, not_before: f64 },
    /// Never (a levitated run).
    Never,
}

impl Event {
    /// A rotor speed (the drop speed, a drive's): 0 … 10⁶ rpm; typically up to 2·10⁵ rpm (small
    /// turbomachines run at 10⁵–5·10⁵ rpm, ultracentrifuges at 1.5·10⁵). Beyond it no rotor
    /// holds together, and the drop diverges at t = 0.
    pub const SPEED: Plausible = Plausible {
        what: "a rotor speed",
        unit: ("rpm", crate::units::RPM),
        min: 0.0,
        max: 1e6 * crate::units::RPM,
        typical: (0.0, 2e5 * crate::units::RPM),
    };
}

/// The event of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Rotor speed at the failure, rad/s, in the model's spin direction (magnitude). Default
    /// 4119 rpm (a thesis study speed, section 7.1).
    pub drop_speed: f64,
    /// When the AMBs fail. Default at 1 s.
    pub failure: Failure,
    /// How they fail: a mode of Table 8. Default mode 13, everything off (the thesis' drop).
    pub failure_mode: crate::model::amb::FailureMode,
    /// Which AMBs fail (indices into the model's AMBs); empty: all of them. The others keep
    /// working. Default all.
    pub failing_ambs: Vec<usize>,
    /// End of the run, s. Default 7 s (1 s levitated + 6 s drop).
    pub end_time: f64,
    /// Initial rotor centre (x, y) at every node, m, for a run without AMBs. Default (0, 0).
    pub initial_position: [f64; 2],
}

impl Default for Event {
    fn default() -> Self {
        Event {
            drop_speed: 4119.0 * crate::units::RPM,
            failure: Failure::AtTime(1.0),
            failure_mode: crate::model::amb::FailureMode::ALL_OFF,
            failing_ambs: Vec::new(),
            end_time: 7.0,
            initial_position: [0.0, 0.0],
        }
    }
}

/// The part of a run's record the severity figures and contact fractions cover (thesis
/// chapter 5 takes the drop's record from the failure on).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MetricsSpan {
    /// Start of the span, s. Default `None`: the failure instant when the AMBs fail during the
    /// run, else the whole record (a levitated run, a rub at steady speed).
    pub from: Option<f64>,
}

/// The time integrator of a drop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Linearly implicit Rosenbrock-W ROS34PW2 (order 3, L-stable): the stiff contact, friction
    /// and rotor terms do not limit its step.
    RosW,
    /// Explicit Dormand–Prince 5(4): stable only for steps below the fastest time constant
    /// (with stiff friction, about 1e-6 s in rolling contact); kept as a cross-check.
    Dopri5,
    /// Whichever of the two does less work, chosen while the drop runs
    /// ([`crate::integrate::Switching`]): DOPRI5 while the rotor bounces, RosW while it rolls in
    /// contact. The default.
    #[default]
    Auto,
}

/// Numerical settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Solver {
    /// Time integrator. Default [`Method::Auto`].
    pub method: Method,
    /// Relative tolerance of the adaptive integrator. Default 5e-6: the summary figures of the
    /// rig's 1 173 r/min drop (rocking) then agree with those at 5e-7 to within 1 %
    /// (tests/drop.rs). A bouncing drop is chaotic: its single-run figures move with the
    /// tolerance as with the failure instant, and only their spread converges (BENCHMARKS.md).
    pub rtol: f64,
    /// Sampling rate of the recorded time series, Hz. Default 10 kHz (the thesis rig).
    pub sample_rate: f64,
    /// Flexible rotor: keep the modes below this frequency, Hz. Default 3000.
    pub max_mode_frequency: f64,
    /// Largest integration step, s. Default 1e-4 s, one sample interval at 10 kHz and a
    /// seventh of the shortest contact of a drop (π·√(m/K) ≈ 0.7 ms on the thesis rig).
    /// Measured (issue 22, docs/validation.md#quality-bar): at 2e-4 s the implicit method's
    /// steps in rolling contact leave an error its estimate does not see (the rocking rotor at
    /// 1 173 r/min ends 0.4 r/min slower at every failure instant and its Vvala lands near 96
    /// instead of 80 at 3 to 5 of 8 instants, on both rigs); at 1e-4 s all 16 lie within 7 % of
    /// rtol 1e-7, for the same wall time over the six chapter 6 speeds.
    pub max_step: f64,
    /// Smallest integration step, s, below which the run stops as stuck
    /// ([`StepTooSmall`](crate::simulation::SimError::StepTooSmall)). Default 1e-13 s, a
    /// thousand times the rounding of t near 10 s.
    pub min_step: f64,
    /// First trial step, s, at the start and after each event (the controller adapts it from
    /// there). Default 1e-6 s, well inside the shortest contact (0.7 ms on the thesis rig).
    pub initial_step: f64,
}

impl Default for Solver {
    fn default() -> Self {
        Solver {
            method: Method::Auto,
            rtol: 5e-6,
            sample_rate: 10_000.0,
            max_mode_frequency: 3000.0,
            max_step: 1e-4,
            min_step: 1e-13,
            initial_step: 1e-6,
        }
    }
}
