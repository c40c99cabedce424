//! Backup-bearing parameters: clearance, contact law, friction, race and housing
//! (thesis 3.1–3.21, Figure 8; docs/physics.md).
//!
//! Thesis-rig values come from the thesis where it gives them; the rest are marked \[assumed\].
//! The thesis never states the contact stiffness and damping ("could not be measured
//! accurately", §6.2; the §7.1 sweeps vary them over ranges the text does not give), the race
//! inertia (varied in §7.4), the journal and race radii, or any Palmgren constant except Z.

use crate::contact::ContactParams;
use crate::model::drag::{DragTorque, RaceDrag};
use crate::plausible::{Issue, Plausible};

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
    /// The contact law: clearance, stiffness, damping, normal law, friction μ, slip
    /// regularisation, whirl slip, journal and race radii. Their one home is
    /// [`ContactParams`] (meaning, unit, default, range); default the rig's BB1 with
    /// `slip_regularisation` 1e-2 m/s.
    pub contact: ContactParams,
    /// Centre offset (misalignment) of the bearing from the nominal axis, (x, y) m. Default 0.
    pub offset: [f64; 2],
    /// Polar inertia of inner race and balls J_race, kg·m² (3.16), the kinetic-energy
    /// equivalent at the race speed. Default 1.7e-5 kg·m² \[from the geometry of a
    /// back-to-back 7205 pair (the type assumed): per bearing inner ring 5.6e-6, 13 balls at
    /// cage speed with their spin 2.7e-6, cage 0.3e-6; 1.3e-5 to 2.4e-5 over the dimensions'
    /// uncertainty, docs/validation.md#race-inertia].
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
    /// Its thermal network ([`crate::thermal`]), if modelled. Default none.
    pub thermal: Option<crate::thermal::params::ThermalParams>,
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
            contact: ContactParams::default(),
            offset: [0.0; 2],
            race_inertia: 1.7e-5,
            race_drag: RaceDrag::thesis_rig(),
            race_speed_regularisation: 0.1,
            housing: Housing::default(),
            rated_speed: 14_000.0 * crate::units::RPM,
            max_force: 10_000.0,
            rdq_scale: crate::metrics::RdqParams::TABLE5_SCALE,
            thermal: None,
        }
    }

    /// BB2 (right, beside AMB2) of the thesis rig: as BB1 with clearance 268 µm (§4.2) and
    /// journal radius 12.232 mm \[assumed: 25 mm bore minus the clearance].
    pub fn thesis_rig_bb2() -> Self {
        BackupBearing {
            name: "bb2".into(),
            contact: ContactParams { clearance: 268e-6, journal_radius: 12.232e-3, ..ContactParams::default() },
            ..BackupBearing::thesis_rig_bb1()
        }
    }

    /// Race inertia: 1e-9 … 1e3 kg·m²; typically 1e-7 (a 10 mm bearing) … 10 kg·m².
    pub const RACE_INERTIA: Plausible =
        Plausible { what: "a race inertia", unit: ("kg*m^2", 1.0), min: 1e-9, max: 1e3, typical: (1e-7, 10.0) };
    /// Housing mass: 1 g … 1e5 kg; typically 0.1 … 1e4 kg.
    pub const HOUSING_MASS: Plausible =
        Plausible { what: "a housing mass", unit: ("kg", 1.0), min: 1e-3, max: 1e5, typical: (0.1, 1e4) };
    /// Housing mount stiffness: as the contact's, [`ContactParams::STIFFNESS`].
    pub const HOUSING_STIFFNESS: Plausible = Plausible { what: "a mount stiffness", ..ContactParams::STIFFNESS };
    /// Housing mount damping: as the contact's, [`ContactParams::DAMPING`].
    pub const HOUSING_DAMPING: Plausible = Plausible { what: "a mount damping", ..ContactParams::DAMPING };

    /// What is impossible (errors) or unusual (warnings) in these parameters, per key as in
    /// the model file: the contact law's ([`ContactParams::validate`]), the race inertia and
    /// the housing, whose damping dissipates (≥ 0).
    pub fn validate(&self) -> Vec<Issue> {
        let mut issues = self.contact.validate();
        issues.extend(Self::RACE_INERTIA.check("race_inertia", self.race_inertia));
        if !self.housing.rigid {
            let h = &self.housing;
            issues.extend(Self::HOUSING_MASS.check("housing.mass", h.mass));
            issues.extend(Self::HOUSING_STIFFNESS.check("housing.stiffness", h.stiffness[0]));
            if !h.damping.iter().all(|c| *c >= 0.0) {
                issues.push(Issue::error("housing.damping", "a housing damping that is not negative"));
            } else {
                issues.extend(Self::HOUSING_DAMPING.check("housing.damping", h.damping[0]));
            }
        }
        issues
    }

    /// The contact-law parameters of this bearing.
    #[inline]
    pub fn contact_params(&self) -> ContactParams {
        self.contact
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
