//! The full spectrum of an orbit against time (a full-spectrum cascade: Bently Nevada's full
//! spectrum; Goldman & Muszynska): the short-time spectrum of the complex position
//! z = x + i·s·y, s = +1 for a counter-clockwise spin and −1 for a clockwise one, so that a
//! whirl **with** the spin (forward) sits at a positive frequency and one against it
//! (backward) at a negative frequency, on one axis.
//!
//! Each segment of `segment` samples (Hann window, `overlap` between segments) has its mean
//! removed (the static position is not a whirl) and is transformed; the amplitude of bin k is
//! |Z_k|/Σw, so that a circular orbit of radius r at +f shows r at +f. A batch analysis of a
//! uniformly sampled record: a simulated drop's samples or a measured one's.

use std::f64::consts::TAU;

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;

/// Fewest samples in a segment (and in a record).
pub const MIN_SEGMENT: usize = 64;
/// Most samples in a segment (2¹⁶).
pub const MAX_SEGMENT: usize = 1 << 16;
/// The sample times' spread that still counts as uniform: the largest interval within this
/// fraction of the mean.
pub const UNIFORM: f64 = 1e-3;

/// How the spectrum is cut into segments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumSettings {
    /// Samples per segment, a power of two from 64 to 65 536; `None`: from the record, the
    /// largest power of two within an eighth of the record and within one second (a
    /// resolution of at least 1 Hz; [`SpectrumSettings::segment_for`]).
    pub segment: Option<usize>,
    /// Overlap of neighbouring segments, a fraction in [0, 0.95]. Default 0.75.
    pub overlap: f64,
}

impl Default for SpectrumSettings {
    fn default() -> Self {
        SpectrumSettings { segment: None, overlap: 0.75 }
    }
}

impl SpectrumSettings {
    /// The default segment of a record of `n` samples at `fs` Hz (see [`SpectrumSettings::segment`]).
    pub fn segment_for(n: usize, fs: f64) -> usize {
        let cap = ((n / 8) as f64).min(fs.max(1.0)).max(MIN_SEGMENT as f64) as usize;
        let mut s = MIN_SEGMENT;
        while s * 2 <= cap && s * 2 <= MAX_SEGMENT {
            s *= 2;
        }
        s
    }
}

/// Why no spectrum.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    #[error("the record has {got} samples: a full spectrum needs at least {needed}")]
    TooShort { needed: usize, got: usize },
    #[error("the samples are not uniform in time (interval {min:.3e}–{max:.3e} s): resample the record first")]
    NotUniform { min: f64, max: f64 },
    #[error("sample {index} is not finite")]
    NotFinite { index: usize },
    #[error("{what} = {value}: expected {expected}")]
    Invalid { what: &'static str, value: String, expected: String },
}

/// The full spectrum of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct FullSpectrum {
    /// The centre of each segment, s.
    pub times: Vec<f64>,
    /// Signed frequencies, ascending, Hz: −fs/2 … fs/2 − Δf (positive: with the spin).
    pub frequencies: Vec<f64>,
    /// amplitude[segment][bin]: the radius of a circular whirl at that frequency, in the
    /// record's length unit.
    pub amplitude: Vec<Vec<f64>>,
    /// Samples per segment.
    pub segment: usize,
    /// Overlap between segments (fraction).
    pub overlap: f64,
    /// Frequency resolution fs/segment, Hz.
    pub resolution: f64,
    /// Sample rate, Hz.
    pub sample_rate: f64,
    /// The spin sign s of z = x + i·s·y.
    pub spin_sign: f64,
}

impl FullSpectrum {
    /// The spectrum of (`x`, `y`) sampled at the times `t` (uniform), for a rotor whose spin
    /// sign is `spin_sign` (+1 counter-clockwise, −1 clockwise).
    pub fn of(
        t: &[f64],
        x: &[f64],
        y: &[f64],
        spin_sign: f64,
        settings: &SpectrumSettings,
    ) -> Result<FullSpectrum, SpectrumError> {
        let n = t.len().min(x.len()).min(y.len());
        if n < MIN_SEGMENT {
            return Err(SpectrumError::TooShort { needed: MIN_SEGMENT, got: n });
        }
        if let Some(i) = (0..n).find(|&i| !(t[i].is_finite() && x[i].is_finite() && y[i].is_finite())) {
            return Err(SpectrumError::NotFinite { index: i });
        }
        let (lo, hi) =
            t[..n].windows(2).map(|w| w[1] - w[0]).fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(d), b.max(d)));
        let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
        if !(dt > 0.0) || lo <= 0.0 || (hi - lo) > UNIFORM * dt {
            return Err(SpectrumError::NotUniform { min: lo, max: hi });
        }
        if !(0.0..=0.95).contains(&settings.overlap) {
            return Err(SpectrumError::Invalid {
                what: "overlap",
                value: format!("{}", settings.overlap),
                expected: "a fraction from 0 to 0.95".into(),
            });
        }
        let fs = 1.0 / dt;
        let segment = match settings.segment {
            Some(s) if s.is_power_of_two() && (MIN_SEGMENT..=MAX_SEGMENT).contains(&s) && s <= n => s,
            Some(s) => {
                return Err(SpectrumError::Invalid {
                    what: "segment",
                    value: format!("{s} samples"),
                    expected: format!(
                        "a power of two from {MIN_SEGMENT} to {} (the record's length)",
                        n.min(MAX_SEGMENT)
                    ),
                })
            }
            None => SpectrumSettings::segment_for(n, fs),
        };
        let hop = (((1.0 - settings.overlap) * segment as f64).round() as usize).max(1);
        let s = if spin_sign < 0.0 { -1.0 } else { 1.0 };
        let window: Vec<f64> = (0..segment).map(|k| 0.5 - 0.5 * (TAU * k as f64 / segment as f64).cos()).collect();
        let wsum: f64 = window.iter().sum();
        let fft = FftPlanner::new().plan_fft_forward(segment);
        let half = segment / 2;
        let frequencies: Vec<f64> = (0..segment).map(|j| (j as f64 - half as f64) * fs / segment as f64).collect();
        let (mut times, mut amplitude) = (Vec::new(), Vec::new());
        let mut buf = vec![Complex64::new(0.0, 0.0); segment];
        let mut start = 0;
        while start + segment <= n {
            let (mx, my) = (
                x[start..start + segment].iter().sum::<f64>() / segment as f64,
                y[start..start + segment].iter().sum::<f64>() / segment as f64,
            );
            for k in 0..segment {
                let i = start + k;
                buf[k] = Complex64::new((x[i] - mx) * window[k], s * (y[i] - my) * window[k]);
            }
            fft.process(&mut buf);
            // bins 0 … N−1 hold 0 … fs − Δf; shifted so that −fs/2 comes first
            amplitude.push((0..segment).map(|j| buf[(j + half) % segment].norm() / wsum).collect());
            times.push(0.5 * (t[start] + t[start + segment - 1]));
            start += hop;
        }
        Ok(FullSpectrum {
            times,
            frequencies,
            amplitude,
            segment,
            overlap: settings.overlap,
            resolution: fs / segment as f64,
            sample_rate: fs,
            spin_sign: s,
        })
    }

    /// The strongest bin of segment `i` within |f| ≤ `f_max` (and not within one resolution of
    /// 0): (frequency Hz, amplitude).
    pub fn peak(&self, i: usize, f_max: f64) -> Option<(f64, f64)> {
        let row = self.amplitude.get(i)?;
        self.frequencies
            .iter()
            .zip(row)
            .filter(|(f, _)| f.abs() <= f_max && f.abs() > self.resolution)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(&f, &a)| (f, a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(fs: f64, secs: f64, z: impl Fn(f64) -> (f64, f64)) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = (fs * secs) as usize;
        let t: Vec<f64> = (0..n).map(|k| k as f64 / fs).collect();
        let (x, y) = t.iter().map(|&t| z(t)).unzip();
        (t, x, y)
    }

    /// A forward circular orbit of radius r at f peaks at +f with r (to the Hann window's
    /// scalloping, at most 15 % between bins; here f sits on a bin: 0.1 %), a backward one at
    /// −f; a clockwise rotor's forward orbit (x + i·y turning clockwise) is also at +f.
    #[test]
    fn circular_orbits_sit_at_plus_and_minus_f() {
        let (fs, f, r) = (2048.0, 40.0, 50e-6);
        for (dir, spin, expect) in [(1.0, 1.0, f), (-1.0, 1.0, -f), (-1.0, -1.0, f)] {
            let (t, x, y) = record(fs, 4.0, |t| (r * (TAU * f * t).cos() + 10e-6, dir * r * (TAU * f * t).sin()));
            let s = FullSpectrum::of(&t, &x, &y, spin, &SpectrumSettings::default()).unwrap();
            assert_eq!(s.segment, 1024, "an eighth of 8 192 samples");
            assert!((s.resolution - 2.0).abs() < 1e-12);
            for i in 0..s.times.len() {
                let (pf, pa) = s.peak(i, 500.0).unwrap();
                assert!((pf - expect).abs() < 1e-9, "dir {dir} spin {spin}: peak at {pf}");
                assert!((pa / r - 1.0).abs() < 1e-3, "{pa}");
            }
        }
    }

    /// A ½× subharmonic shows at half the running speed beside its 1×; bad records are errors.
    #[test]
    fn a_half_x_subharmonic_and_bad_records() {
        let (fs, f1) = (4096.0, 64.0);
        let (t, x, y) = record(fs, 2.0, |t| {
            let (a, b) = (TAU * f1 * t, TAU * 0.5 * f1 * t);
            (20e-6 * a.cos() + 40e-6 * b.cos(), 20e-6 * a.sin() + 40e-6 * b.sin())
        });
        let s = FullSpectrum::of(&t, &x, &y, 1.0, &SpectrumSettings::default()).unwrap();
        let (pf, _) = s.peak(0, 200.0).unwrap();
        assert!((pf - 32.0).abs() < 1e-9, "{pf}");
        let bin = |f: f64| s.frequencies.iter().position(|&g| (g - f).abs() < 1e-9).unwrap();
        assert!((s.amplitude[0][bin(64.0)] / 20e-6 - 1.0).abs() < 1e-3);
        assert!(matches!(
            FullSpectrum::of(&t[..10], &x, &y, 1.0, &SpectrumSettings::default()),
            Err(SpectrumError::TooShort { .. })
        ));
        let mut bent = t.clone();
        bent[100] += 1e-4;
        assert!(matches!(
            FullSpectrum::of(&bent, &x, &y, 1.0, &SpectrumSettings::default()),
            Err(SpectrumError::NotUniform { .. })
        ));
        let odd = SpectrumSettings { segment: Some(1000), ..Default::default() };
        assert!(matches!(FullSpectrum::of(&t, &x, &y, 1.0, &odd), Err(SpectrumError::Invalid { .. })));
    }
}
