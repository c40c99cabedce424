//! Heat in the backup bearings (thesis §8.3.3, "one of the major limitations of BBSim"): per
//! backup bearing a lumped thermal network (docs/physics.md#thermal), driven by the heat its
//! contact and race produce, integrated with the drop.
//!
//! - **Sources** ([`BearingHeat`](crate::contact::BearingHeat), offered by the bearing's stage):
//!   friction −F_t·v_s and the contact's damping loss (Fn − F_elastic)·δ̇, split between the
//!   journal and the inner race by the effusivity partition; the race drag −τ_d·ω, split
//!   between the inner race and the balls.
//! - **Network** ([`network`]): journal layer — rotor section, inner race — balls — outer race
//!   — housing; the rotor section and the housing lose heat to the ambient by conduction,
//!   convection and radiation. Advanced after each accepted step from the heat the drop
//!   integrates ([`BearingThermal`]).
//! - **Growth** ([`Growth`]): the journal and the races expand by α·ΔT·r, which changes the
//!   clearance the contact law sees and the pair's preload, handed to the bearing between steps
//!   (`SubModel::adjust`); a clearance closed to zero stops the run as a seizure
//!   (`SubModel::stop`). With `growth = false` the drop stays the same, bit for bit, with the
//!   network or without.
//! - **Parameters** ([`ThermalParams`], read by [`read_thermal`] from the bearing's `thermal`
//!   key): the rig's from its bearings' geometry and steel data, every one \[assumed].
//!
//! This folder is the whole feature: its parameters, read and validated ([`params`],
//! [`read`]), its states and equations, channels and figures ([`BearingThermal`]); outside it
//! are one field of [`BackupBearing`](crate::model::backup_bearing::BackupBearing), one line of
//! the model-file reader and one of `Simulation::new` ([`place`]).

pub mod bearing_thermal;
pub mod network;
pub mod params;
pub mod read;

pub use bearing_thermal::{
    BearingThermal, HEAT, HEAT_LOST, MAX_JOURNAL_TEMP, MAX_PRELOAD, MAX_RACE_TEMP, MIN_CLEARANCE,
};
pub use network::{loss_to_ambient, temperature_rates};
pub use params::{Growth, Node, PairGeometry, Surface, ThermalParams, NODES};
pub use read::read_thermal;

use crate::model::Model;
use crate::simulation::system::DropSystem;

/// Places the thermal network of every backup bearing of `model` that has one, after the
/// system's other sub-models (the registration line of `Simulation::new`).
pub fn place(model: &Model, system: &mut DropSystem) {
    for (b, (_, bb)) in model.backup_bearings.iter().enumerate() {
        if let Some(p) = &bb.thermal {
            let th = BearingThermal::new(b, bb, p.clone(), &mut system.layout);
            system.add_submodel(Box::new(th));
        }
    }
}
