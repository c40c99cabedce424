//! Campbell diagram (damped natural frequencies against spin speed) and critical speeds
//! (crossings of a branch with an excitation line ω = order·Ω).

use super::modal::{ModalAnalysis, ModalResult, Whirl};
use crate::error::AnalysisError;

/// Modes at each speed of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Campbell {
    /// Results per speed, in sweep order.
    pub results: Vec<ModalResult>,
}

/// One branch of the diagram: the k-th forward (or backward, or unclassified) mode at each speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Forward, backward, or `None` (non-whirling, e.g. at rest).
    pub whirl: Whirl,
    /// Rank among modes of this whirl at each speed (0 = lowest).
    pub index: usize,
    /// Speed (rad/s) and damped frequency (rad/s) and damping ratio, where the branch exists.
    pub points: Vec<(f64, f64, f64)>,
}

/// A crossing of a branch with ω = order·|Ω|.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeed {
    /// Spin speed at the crossing, rad/s (absolute value).
    pub speed: f64,
    /// Whirl of the branch.
    pub whirl: Whirl,
    /// Branch index within its whirl.
    pub branch: usize,
    /// Damping ratio interpolated at the crossing.
    pub damping_ratio: f64,
}

impl Campbell {
    /// Runs the modal analysis at each speed (rad/s).
    pub fn compute(analysis: &ModalAnalysis, speeds: &[f64]) -> Result<Campbell, AnalysisError> {
        Self::compute_with_progress(analysis, speeds, |_| {})
    }

    /// As [`Campbell::compute`], calling `progress(i)` after each speed.
    pub fn compute_with_progress(
        analysis: &ModalAnalysis,
        speeds: &[f64],
        mut progress: impl FnMut(usize),
    ) -> Result<Campbell, AnalysisError> {
        let mut results = Vec::with_capacity(speeds.len());
        for (i, &s) in speeds.iter().enumerate() {
            results.push(analysis.at_speed(s)?);
            progress(i);
        }
        Ok(Campbell { results })
    }

    /// Branches: oscillating, non-rigid modes grouped by whirl and ranked by frequency at each
    /// speed. Modes at zero speed (whirl `None`) are attached to both the forward and the
    /// backward branch of the same rank, so branches start at Ω = 0.
    pub fn branches(&self) -> Vec<Branch> {
        let mut out: Vec<Branch> = Vec::new();
        let mut push =
            |w: Whirl, idx: usize, p: (f64, f64, f64)| match out.iter_mut().find(|b| b.whirl == w && b.index == idx) {
                Some(b) => b.points.push(p),
                None => out.push(Branch { whirl: w, index: idx, points: vec![p] }),
            };
        for r in &self.results {
            let osc: Vec<_> = r.modes.iter().filter(|m| !m.rigid_body && !m.overdamped).collect();
            let at_rest = osc.iter().all(|m| m.whirl == Whirl::None);
            if at_rest {
                // degenerate pairs at rest: the 2k-th and (2k+1)-th modes start the k-th
                // backward and forward branches (for isotropic supports they coincide)
                for (k, pair) in osc.chunks(2).enumerate() {
                    let s = r.speed.abs();
                    push(Whirl::Backward, k, (s, pair[0].damped_frequency, pair[0].damping_ratio.unwrap_or(0.0)));
                    let f = pair.get(1).unwrap_or(&pair[0]);
                    push(Whirl::Forward, k, (s, f.damped_frequency, f.damping_ratio.unwrap_or(0.0)));
                }
                continue;
            }
            for w in [Whirl::Forward, Whirl::Backward, Whirl::None] {
                for (k, m) in osc.iter().filter(|m| m.whirl == w).enumerate() {
                    push(w, k, (r.speed.abs(), m.damped_frequency, m.damping_ratio.unwrap_or(0.0)));
                }
            }
        }
        out
    }

    /// Speeds where a branch crosses ω = order·|Ω| (linear interpolation between sweep speeds).
    pub fn critical_speeds(&self, order: f64) -> Vec<CriticalSpeed> {
        let mut out = Vec::new();
        for b in self.branches() {
            for w in b.points.windows(2) {
                let (s0, f0, z0) = w[0];
                let (s1, f1, z1) = w[1];
                let d0 = f0 - order * s0;
                let d1 = f1 - order * s1;
                if d0 == 0.0 && s0 > 0.0 {
                    out.push(CriticalSpeed { speed: s0, whirl: b.whirl, branch: b.index, damping_ratio: z0 });
                } else if d0 * d1 < 0.0 {
                    let t = d0 / (d0 - d1);
                    out.push(CriticalSpeed {
                        speed: s0 + t * (s1 - s0),
                        whirl: b.whirl,
                        branch: b.index,
                        damping_ratio: z0 + t * (z1 - z0),
                    });
                }
            }
        }
        out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        out
    }
}
