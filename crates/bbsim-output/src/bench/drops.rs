//! `bbsim bench --drops`: whole thesis-rig drops (1 s levitated, 6 s of drop) at the chapter 6
//! speeds and the default 4 119 rpm, on one core, the samples discarded.

use std::time::Instant;

use anyhow::{bail, Result};
use bbsim_core::model::Model;
use bbsim_core::simulation::{RunSummary, Simulation};
use bbsim_core::units::RPM;

/// The drop speeds timed, rpm.
pub const BENCH_SPEEDS_RPM: [f64; 7] = [1173.0, 2201.0, 4119.0, 4589.0, 5097.0, 5547.0, 5883.0];

/// One speed's timing: the median wall time of its runs and the last run's summary.
pub struct DropTiming {
    pub rpm: f64,
    pub wall_s: f64,
    pub summary: RunSummary,
}

/// The timings of `repeat` drops of the thesis rig (with the model-key overrides `sets`, as
/// `--set` writes them) at each of [`BENCH_SPEEDS_RPM`], one speed at a time as the iterator is
/// advanced (the arguments and the rig are checked at once).
pub fn bench_drops(repeat: usize, sets: &[String]) -> Result<impl Iterator<Item = Result<DropTiming>>> {
    if repeat == 0 {
        bail!("expected --repeat ≥ 1");
    }
    let text = bbsim_core::io::overrides::apply_overrides(bbsim_core::THESIS_RIG_TOML, sets)
        .map_err(|e| anyhow::anyhow!("--set: {e}"))?;
    let base = bbsim_core::io::parse_model(&text, "thesis_rig").map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(BENCH_SPEEDS_RPM.into_iter().map(move |rpm| time_speed(&base, rpm, repeat)))
}

/// `repeat` drops of `base` at `rpm`.
fn time_speed(base: &Model, rpm: f64, repeat: usize) -> Result<DropTiming> {
    let mut model = base.clone();
    model.event.drop_speed = rpm * RPM;
    let mut walls = Vec::new();
    let mut last = None;
    for _ in 0..repeat {
        let mut sim = Simulation::new(&model).map_err(|e| anyhow::anyhow!("{e}"))?;
        let t = Instant::now();
        let s = sim.run(|_| {}, |_, _| {}).map_err(|e| anyhow::anyhow!("{rpm} rpm: {e}"))?;
        walls.push(t.elapsed().as_secs_f64());
        last = Some(s);
    }
    let summary = last.ok_or_else(|| anyhow::anyhow!("expected --repeat ≥ 1"))?;
    Ok(DropTiming { rpm, wall_s: super::median(walls), summary })
}
