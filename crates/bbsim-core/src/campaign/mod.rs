//! Campaigns of repeated drops (issue 24): a machine dropped `drops` times in a row, `interval`
//! apart, its backup bearings' heat carried from one drop to the next. Between drops the rotor
//! is re-levitated and spun up on its AMBs: no contact, so no heat into the backup bearings'
//! races, and the networks cool ([`crate::thermal::network::cool`]), their rotor sections fed
//! by the rotor's own losses where the campaign has a [`SpinUp`]
//! ([`crate::thermal::network::advance`]). Each drop is the model's drop
//! (its levitated settle, failure and drop), started from the temperatures the one before left.
//!
//! - [`CampaignParams`]: the `[campaign]` table of the model file, read and checked
//!   ([`read_campaign`]).
//! - [`Campaign`]: the runner. [`Campaign::run_drop`] runs one drop from a [`ThermalState`],
//!   [`Campaign::cool`] carries the state over the interval; a caller (the CLI's `bbsim
//!   campaign`, Python) journals each [`CampaignDrop`] and resumes from the last one.
//!
//! The core does no I/O: the table per drop, the trend flag, the plot and the journal are the
//! output layer's (`bbsim_output::campaign`).

pub mod campaign_runner;
pub mod params;

pub use campaign_runner::{
    Campaign, CampaignDrop, LimitPassed, ThermalState, DROPS_RUN, FIRST_OVER_LIMIT, PEAK_JOURNAL_TEMP, PEAK_RACE_TEMP, RDQ_RISE,
};
pub use params::{read_campaign, CampaignParams, SpinUp};
