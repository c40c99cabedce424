//! One evaluation: the model at a parameter vector and every observation's simulated figure.
//! Observations asking for the same levitated run (speed, settle, duration) share one
//! simulation; all drop observations share one drop.

use super::levitated::{unbalance_figure, LevitatedRecord, LevitatedRun, OrbitFigure};
use super::observation::{Observation, ObservationKind};
use super::spec::CalibrationSpec;
use crate::simulation::Simulation;

/// Each observation's figure (SI) at parameter `values` (in each parameter's unit), or why
/// there is none. Never panics; the same values give the same figures bit for bit.
pub fn evaluate(spec: &CalibrationSpec, values: &[f64]) -> Vec<Result<f64, String>> {
    let n = spec.observations.len();
    let model = match spec.model(values) {
        Ok(m) => m,
        Err(e) => return vec![Err(format!("the model: {e}")); n],
    };
    // the distinct levitated runs, in the order the observations first ask for them
    let mut runs: Vec<LevitatedRun> = Vec::new();
    for o in &spec.observations {
        let asked: Vec<LevitatedRun> = match &o.kind {
            ObservationKind::LevitatedOrbit { run, .. } => vec![*run],
            ObservationKind::Unbalance { runs, .. } => runs.clone(),
            _ => vec![],
        };
        for r in asked {
            if !runs.iter().any(|x| x.key() == r.key()) {
                runs.push(r);
            }
        }
    }
    let records: Vec<Result<LevitatedRecord, String>> = runs.iter().map(|r| r.simulate(&model)).collect();
    let record = |r: &LevitatedRun| -> Result<&LevitatedRecord, String> {
        let i = runs.iter().position(|x| x.key() == r.key()).ok_or("no such run")?;
        records[i].as_ref().map_err(|e| e.clone())
    };
    let mut drop: Option<Result<crate::simulation::RunSummary, String>> = None;
    spec.observations
        .iter()
        .map(|o| {
            let v = match &o.kind {
                ObservationKind::LevitatedOrbit { station, run, figure } => record(run).and_then(|rec| match figure {
                    OrbitFigure::Forward => rec.orbit(station).map(|orbit| orbit.forward.norm()),
                    OrbitFigure::MaxRadius => rec.max_radius(station),
                }),
                ObservationKind::Unbalance { runs, balance, figure } => runs
                    .iter()
                    .map(record)
                    .collect::<Result<Vec<_>, _>>()
                    .and_then(|recs| unbalance_figure(&model, &recs, *balance, figure)),
                ObservationKind::CoastDown(c) => c.bearing_torque(&model),
                ObservationKind::Drop { figure } => {
                    let s = drop.get_or_insert_with(|| {
                        Simulation::new(&model)
                            .map_err(|e| e.to_string())
                            .and_then(|mut sim| sim.run(|_| {}, |_, _| {}).map_err(|e| format!("the drop: {e}")))
                    });
                    s.as_ref()
                        .map_err(|e| e.clone())
                        .and_then(|s| super::drop::figure(s, figure).ok_or_else(|| format!("the drop has no {figure}")))
                }
                ObservationKind::Record(r) => r.rms(&model),
            };
            v.and_then(|v| if v.is_finite() { Ok(v) } else { Err("not a finite number".into()) })
        })
        .collect()
}

impl Observation {
    /// The normalised residual (value − target)/tolerance; an angle's difference wrapped into
    /// (−π, π].
    pub fn residual(&self, value: f64) -> f64 {
        let mut d = value - self.target;
        if let ObservationKind::Unbalance { figure: super::levitated::UnbalanceFigure::PhaseDifference, .. } = self.kind
        {
            let tau = std::f64::consts::TAU;
            d -= tau * (d / tau).round();
        }
        d / self.tolerance
    }
}
