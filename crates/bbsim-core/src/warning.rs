//! Warnings: a doubt about a model or a result that does not stop it (a value near the edge of
//! its plausible range, a drop above the bearing's rated speed, a rotor deep in its bearing).
//!
//! Every warning has a stable `code` that scripts can test, a sentence for people, and the
//! model-file key it concerns when there is one. `bbsim check` prints the model's; `bbsim run`
//! prints the model's and the run's, and writes both to `summary.json["warnings"]` and
//! report.html.

/// One warning (docs/warnings.md lists the codes).
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// Stable machine-readable code, e.g. `deep-penetration`.
    pub code: &'static str,
    /// What was found and why it is doubtful, as a sentence.
    pub message: String,
    /// The model-file key path it concerns (`backup_bearings[0].stiffness`), if any.
    pub key: Option<String>,
}

impl Warning {
    /// A warning about the value at `key`.
    pub fn at(code: &'static str, key: impl Into<String>, message: impl Into<String>) -> Self {
        Warning { code, message: message.into(), key: Some(key.into()) }
    }

    /// A warning about the model or the run as a whole.
    pub fn general(code: &'static str, message: impl Into<String>) -> Self {
        Warning { code, message: message.into(), key: None }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.key {
            Some(k) => write!(f, "{k}: {} [{}]", self.message, self.code),
            None => write!(f, "{} [{}]", self.message, self.code),
        }
    }
}

/// The codes, one constant each, so that producers and tests cannot misspell them.
pub mod codes {
    /// A parameter lies outside its typical range but inside the plausible one.
    pub const NEAR_RANGE_EDGE: &str = "near-range-edge";
    /// The drop speed is above a backup bearing's rated speed.
    pub const ABOVE_RATED_SPEED: &str = "above-rated-speed";
    /// A race's drag torque exceeds the friction torque the static load lets the contact
    /// transmit: the rotor cannot spin the race up.
    pub const RACE_DRAG_EXCEEDS_FRICTION: &str = "race-drag-exceeds-friction";
    /// The rotor went deeper into a backup bearing than the stated fraction of its clearance.
    pub const DEEP_PENETRATION: &str = "deep-penetration";
    /// A backup bearing was touched while the AMBs still levitated the rotor.
    pub const CONTACT_WHILE_LEVITATED: &str = "contact-while-levitated";
    /// The windage (or race-drag) polynomial's guard fired: it would have accelerated the
    /// rotor and was held at zero.
    pub const DRAG_GUARD: &str = "drag-guard";
    /// The run ended before `event.end_time`.
    pub const CUT_SHORT: &str = "cut-short";
    /// The drop's setup (the rotor's dense assembly and modal reduction) is estimated to take
    /// seconds: many shaft elements.
    pub const SLOW_SETUP: &str = "slow-setup";
}
