//! A model's Campbell diagram and its critical speeds (`bbsim campbell`): the modes over a
//! speed range, and their files: campbell.csv (one row per speed and mode),
//! critical_speeds.csv, campbell.png and campbell.svg.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use bbsim_core::analysis::{Campbell, CriticalSpeed, ModalAnalysis};
use bbsim_core::model::rotor::RotorMatrices;
use bbsim_core::model::Model;
use bbsim_core::units::RPM;

use crate::speed_arg::parse_speed_arg;

/// What a Campbell diagram is asked for: the speed range as the command line writes it (a
/// bare number is rpm), the number of speeds and of modes, the excitation order.
#[derive(Debug, Clone, Copy)]
pub struct CampbellRequest<'a> {
    pub from: &'a str,
    pub to: &'a str,
    /// Number of speeds (≥ 2).
    pub steps: usize,
    /// Number of modes to follow.
    pub num_modes: usize,
    /// Excitation order of the critical-speed line ω = order·Ω (1 = unbalance).
    pub order: f64,
}

/// A Campbell diagram with its critical speeds.
pub struct CampbellDiagram {
    pub campbell: Campbell,
    pub critical: Vec<CriticalSpeed>,
    pub order: f64,
    /// The speed range, rad/s (not signed).
    pub from: f64,
    pub to: f64,
    pub steps: usize,
    /// Wall time of the modes over the speeds, s.
    pub compute_s: f64,
}

impl CampbellDiagram {
    /// The modes of the levitated rotor of `model` at `request.steps` speeds (signed by the
    /// spin direction) and the critical speeds on the order line; `progress()` after each speed.
    pub fn compute(model: &Model, request: &CampbellRequest, mut progress: impl FnMut()) -> Result<CampbellDiagram> {
        let CampbellRequest { from, to, steps, num_modes, order } = *request;
        let (lo, hi) = (parse_speed_arg(from)?, parse_speed_arg(to)?);
        if steps < 2 {
            bail!("--steps {steps}: expected at least 2 speeds");
        }
        if hi <= lo {
            bail!("--to ({to}) must be above --from ({from})");
        }
        if !(order.is_finite() && order > 0.0) {
            bail!("--order {order}: expected a positive number");
        }
        let sign = model.spin_direction.sign();
        let speeds: Vec<f64> = (0..steps).map(|i| sign * (lo + (hi - lo) * i as f64 / (steps - 1) as f64)).collect();
        let mats = RotorMatrices::assemble(&model.levitated_rotor()).context("assembling the rotor")?;
        let analysis =
            ModalAnalysis::new(&mats, crate::modes::settings(num_modes, false, false)).context("modal analysis")?;
        let t0 = Instant::now();
        let campbell =
            Campbell::compute_with_progress(&analysis, &speeds, |_| progress()).context("Campbell diagram")?;
        let compute_s = t0.elapsed().as_secs_f64();
        let critical = campbell.critical_speeds(order);
        Ok(CampbellDiagram { campbell, critical, order, from: lo, to: hi, steps, compute_s })
    }

    /// campbell.csv: one row per (speed, mode).
    pub fn modes_csv(&self) -> String {
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut csv = String::from("speed_rpm,speed_rad_s,mode,whirl,natural_frequency_hz,damped_frequency_hz,natural_frequency_rad_s,damped_frequency_rad_s,damping_ratio,log_dec,rigid_body\n");
        for r in &self.campbell.results {
            for (i, m) in r.modes.iter().enumerate() {
                let opt = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
                let _ = writeln!(
                    csv,
                    "{},{},{},{},{:e},{:e},{:e},{:e},{},{},{}",
                    r.speed.abs() / RPM,
                    r.speed.abs(),
                    i + 1,
                    m.whirl.as_str(),
                    m.natural_frequency / two_pi,
                    m.damped_frequency / two_pi,
                    m.natural_frequency,
                    m.damped_frequency,
                    opt(m.damping_ratio),
                    opt(m.log_dec),
                    m.rigid_body
                );
            }
        }
        csv
    }

    /// critical_speeds.csv: one row per critical speed.
    pub fn critical_csv(&self) -> String {
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut ccsv = String::from("speed_rpm,speed_rad_s,frequency_hz,whirl,branch,damping_ratio\n");
        for c in &self.critical {
            let _ = writeln!(
                ccsv,
                "{},{},{},{},{},{}",
                c.speed / RPM,
                c.speed,
                self.order * c.speed / two_pi,
                c.whirl.as_str(),
                c.branch + 1,
                c.damping_ratio
            );
        }
        ccsv
    }

    /// Writes campbell.csv, critical_speeds.csv, campbell.png and campbell.svg in `out`; the
    /// files, in that order.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
        let files: Vec<PathBuf> = ["campbell.csv", "critical_speeds.csv", "campbell.png", "campbell.svg"]
            .iter()
            .map(|f| out.join(f))
            .collect();
        std::fs::write(&files[0], self.modes_csv())?;
        std::fs::write(&files[1], self.critical_csv())?;
        crate::plot::campbell::write_campbell(&self.campbell, &self.critical, self.order, &files[2], &files[3])?;
        Ok(files)
    }
}
