//! Backup-bearing parameters: clearance, contact law, friction, race and housing
//! (thesis 3.1–3.21, Figure 8; docs/physics.md).
//!
//! Thesis-rig values come from the thesis where it gives them; the rest are marked \[assumed\].
//! The thesis never states the contact stiffness and damping ("could not be measured
//! accurately", §6.2; the §7.1 sweeps vary them over ranges the text does not give), the race
//! inertia (varied in §7.4), the journal and race radii, or any Palmgren constant except Z.

use crate::contact::{ContactParams, NormalLaw, Separation};
use crate::model::drag::{DragTorque, RaceDrag};

/// Housing (stator) of one backup bearing (§3.3.2, Figure 8): a mass on a spring and damper to
/// ground in x and y, or fixed to ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Housing {
    /// Housing fixed to ground (no housing DOF); the other fields are then unused. Default true.
    pub rigid: bool,
    /// Housing mass m_h (moves in x and y), kg. Default 1 kg \[assumed\].
    pub mass: f64,
    /// Mount stiffness k_h in x and y, N/m. Default 5e7 N/m \[assumed\].
    pub stiffness: [f64; 2],
    /// Mount damping c_h in x and y, N·s/m. Default 2e3 N·s/m \[assumed\].
    pub damping: [f64; 2],
}

impl Default for Housing {
    fn default() -> Self {
        Housing { rigid: true, mass: 1.0, stiffness: [5e7; 2], damping: [2e3; 2] }
    }
}

impl Housing {
    /// Force of the mount on the housing at displacement `q` (m) and velocity `q_dot` (m/s):
    /// −k_h·q − c_h·q̇ per axis (3.8, 3.9); zero for a rigid housing.
    #[inline]
    pub fn mount_force(&self, q: [f64; 2], q_dot: [f64; 2]) -> [f64; 2] {
        if self.rigid {
            return [0.0; 2];
        }
        [-self.stiffness[0] * q[0] - self.damping[0] * q_dot[0], -self.stiffness[1] * q[1] - self.damping[1] * q_dot[1]]
    }
}

/// One backup bearing. `Default` is [`BackupBearing::thesis_rig_bb1`].
#[derive(Debug, Clone, PartialEq)]
pub struct BackupBearing {
    /// Name, also the station it sits at (e.g. `bb1`). Default `"bb1"`.
    pub name: String,
    /// Radial clearance c, m. Default 290 µm (thesis §4.2).
    pub clearance: f64,
    /// Contact stiffness K of bearing and mount at the contact, N/m (N/mⁿ for Hunt–Crossley)
    /// (3.1). Default 1e7 N/m \[assumed\].
    pub stiffness: f64,
    /// Contact damping C, N·s/m (3.1). Default 1e3 N·s/m \[assumed\]: ζ ≈ 0.08 for the 3.5 kg
    /// share of the 7 kg rotor.
    pub damping: f64,
    /// Normal-force law. Default linear, Fn = K·δ + C·δ̇ (3.1).
    pub normal_law: NormalLaw,
    /// Centre offset (misalignment) of the bearing from the nominal axis, (x, y) m. Default 0.
    pub offset: [f64; 2],
    /// Coulomb friction coefficient μ rotor/inner race. Default 0.204 (thesis §4.3).
    pub friction: f64,
    /// Slip regularisation speed v_reg, m/s ([`crate::contact::smooth_sign`]). Default 1e-3.
    pub slip_regularisation: f64,
    /// Include the whirl term ė·t in the slip velocity (docs/physics.md#friction). Default true.
    pub whirl_slip: bool,
    /// Rotor journal radius R_rotor, m. Default 12.21 mm \[assumed: 25 mm bore minus the
    /// clearance, as in examples/thesis_rig.toml].
    pub journal_radius: f64,
    /// Race contact (bore) radius R_race, m. Default 12.5 mm \[assumed: 25 mm bore].
    pub race_radius: f64,
    /// Polar inertia of inner race and balls J_race, kg·m² (3.16). Default 2e-5 kg·m²
    /// \[assumed: a back-to-back pair of 7205-size angular-contact bearings, inner rings plus
    /// ball sets at cage speed].
    pub race_inertia: f64,
    /// Race drag model. Default [`RaceDrag::thesis_rig`]: Palmgren (3.18) with Z = 0.001
    /// (thesis) and \[assumed\] 7205-pair data; 1.2e-3 N·m under the rig's 34.7 N static load,
    /// against the 0.086 N·m friction torque that load lets the contact transmit.
    pub race_drag: RaceDrag,
    /// Regularisation speed ω_reg of the race drag, rad/s. Default 0.1 rad/s.
    pub race_speed_regularisation: f64,
    /// Housing. Default rigid \[assumed: the thesis' stator model "still needs to be
    /// implemented", Table 7].
    pub housing: Housing,
    /// Rated speed of the bearing Ω_rated, rad/s, for the speed factor of RDQ (5.7). Default
    /// 14 000 rpm \[assumed: the reference speed of a 7205-size angular-contact ball bearing;
    /// the thesis gives none].
    pub rated_speed: f64,
    /// F_max of the bearing for RDQ (5.8), N. Default 10 kN \[assumed: the static load rating
    /// C0 of one 7205-size angular-contact ball bearing; the thesis gives none].
    pub max_force: f64,
    /// Scale of RDQ onto the thesis' Table 5 (`crate::metrics::RdqParams::scale`). Default
    /// 20 \[assumed\]: reconstructed from the classes of the thesis' own drops for F_max = C0
    /// and Ω_rated = the reference speed (docs/severity.md#rdq).
    pub rdq_scale: f64,
}

impl Default for BackupBearing {
    fn default() -> Self {
        BackupBearing::thesis_rig_bb1()
    }
}

impl BackupBearing {
    /// BB1 (left, beside AMB1) of the thesis rig: two back-to-back angular-contact ball
    /// bearings (§4.1), clearance 290 µm (§4.2), μ = 0.204 (§4.3), race drag by the Palmgren
    /// law (3.18) of BBSim's race equation (§3.4.2); the rest \[assumed\] as documented on the
    /// fields. (4.8) is a rotor-level measurement, not a per-race law (docs/physics.md#race).
    pub fn thesis_rig_bb1() -> Self {
        BackupBearing {
            name: "bb1".into(),
            clearance: 290e-6,
            stiffness: 1e7,
            damping: 1e3,
            normal_law: NormalLaw::Linear,
            offset: [0.0; 2],
            friction: 0.204,
            slip_regularisation: 1e-3,
            whirl_slip: true,
            journal_radius: 12.21e-3,
            race_radius: 12.5e-3,
            race_inertia: 2e-5,
            race_drag: RaceDrag::thesis_rig(),
            race_speed_regularisation: 0.1,
            housing: Housing::default(),
            rated_speed: 14_000.0 * crate::units::RPM,
            max_force: 10_000.0,
            rdq_scale: crate::metrics::RdqParams::TABLE5_SCALE,
        }
    }

    /// BB2 (right, beside AMB2) of the thesis rig: as BB1 with clearance 268 µm (§4.2) and
    /// journal radius 12.232 mm \[assumed: 25 mm bore minus the clearance].
    pub fn thesis_rig_bb2() -> Self {
        BackupBearing {
            name: "bb2".into(),
            clearance: 268e-6,
            journal_radius: 12.232e-3,
            ..BackupBearing::thesis_rig_bb1()
        }
    }

    /// What is physically impossible in these parameters: per key (as in the model file), what
    /// was expected. Empty when they are consistent. The geometry: the clearance is a gap
    /// between the journal and the race, so it is smaller than the journal radius, and the
    /// journal sits inside the race (R_journal < R_race, the rolling ratio of the race
    /// speed); the dampings dissipate (≥ 0: a negative one feeds energy into every contact);
    /// the friction coefficient lies in [0, 2].
    pub fn validate(&self) -> Vec<(&'static str, String)> {
        let mut errors = Vec::new();
        let m = |v: f64| format!("{v:e} m");
        if self.clearance.partial_cmp(&self.journal_radius) != Some(std::cmp::Ordering::Less) {
            errors.push((
                "clearance",
                format!(
                    "a radial clearance smaller than the journal radius ({}): the gap between journal and race",
                    m(self.journal_radius)
                ),
            ));
        }
        if self.journal_radius.partial_cmp(&self.race_radius) != Some(std::cmp::Ordering::Less) {
            errors.push((
                "journal_radius",
                format!(
                    "a journal radius smaller than the race radius ({}): the journal runs inside the race",
                    m(self.race_radius)
                ),
            ));
        }
        if self.damping.is_nan() || self.damping < 0.0 {
            errors.push((
                "damping",
                "a contact damping that is not negative (a negative one feeds energy into every contact)".into(),
            ));
        }
        if !(0.0..=2.0).contains(&self.friction) {
            errors.push(("friction", "expected a friction coefficient from 0 to 2".into()));
        }
        if !self.housing.rigid && !self.housing.damping.iter().all(|c| *c >= 0.0) {
            errors.push(("housing", "a housing damping that is not negative".into()));
        }
        errors
    }

    /// The contact-law parameters of this bearing (physical separation criterion).
    #[inline]
    pub fn contact_params(&self) -> ContactParams {
        ContactParams {
            clearance: self.clearance,
            stiffness: self.stiffness,
            damping: self.damping,
            normal_law: self.normal_law,
            separation: Separation::ForceZero,
            friction: self.friction,
            slip_regularisation: self.slip_regularisation,
            whirl_slip: self.whirl_slip,
            journal_radius: self.journal_radius,
            race_radius: self.race_radius,
        }
    }

    /// The contact-law input e: rotor centre `rotor` at the BB node minus housing displacement
    /// `housing` minus [`BackupBearing::offset`], (x, y) m.
    #[inline]
    pub fn relative_position(&self, rotor: [f64; 2], housing: [f64; 2]) -> [f64; 2] {
        [rotor[0] - housing[0] - self.offset[0], rotor[1] - housing[1] - self.offset[1]]
    }

    /// Whether the race is locked at zero speed (plain bush bearing).
    #[inline]
    pub fn race_locked(&self) -> bool {
        self.race_drag.is_locked()
    }

    /// Race drag torque at race speed `race_speed` (rad/s) and normal force `normal_force` (N).
    #[inline]
    pub fn race_drag_torque(&self, race_speed: f64, normal_force: f64) -> DragTorque {
        self.race_drag.torque(race_speed, normal_force, self.race_speed_regularisation)
    }
}
