//! A drop's summary figures by name, as a sweep's results columns name them (`bb1_vval`,
//! `final_speed_rpm`): the run's [`Figures`](crate::figures::Figures), numbers only.

use crate::simulation::{RunSummary, Simulation};

/// The names of the numeric figures a drop of `sim` reports.
pub fn figure_names(sim: &Simulation) -> Vec<String> {
    sim.figures().iter().filter(|e| !e.figure.is_class()).map(|e| e.name()).collect()
}

/// The figure `name` of a run (`None`: not a figure, or none in this run, e.g. no contact).
pub fn figure(s: &RunSummary, name: &str) -> Option<f64> {
    s.figure(name)
}
