//! The trend of a figure over a series of records or drops (thesis §5.2.3.1: "a rising RDQ
//! means the bearings degrade"), as `bbsim analyze` and a campaign flag it.

/// Least-squares slope of `v` against the index, and the rise it makes over the series
/// relative to its mean: `(slope, rise, upward)`. An upward trend: three values or more, a
/// positive slope, and a rise of at least 10 % of the mean. `None` for fewer than two values.
pub fn trend(v: &[f64]) -> Option<(f64, f64, bool)> {
    let n = v.len();
    if n < 2 {
        return None;
    }
    let mean_i = (n - 1) as f64 / 2.0;
    let mean_v = v.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, vi) in v.iter().enumerate() {
        let dx = i as f64 - mean_i;
        sxy += dx * (vi - mean_v);
        sxx += dx * dx;
    }
    let slope = sxy / sxx;
    let rise = if mean_v.abs() > 0.0 { slope * (n - 1) as f64 / mean_v.abs() } else { 0.0 };
    Some((slope, rise, n >= 3 && slope > 0.0 && rise >= 0.10))
}

#[cfg(test)]
mod tests {
    use super::trend;

    /// A line rises by its slope × (n − 1) over its mean; two values are never a trend.
    #[test]
    fn a_line_rises_by_its_slope() {
        let (slope, rise, up) = trend(&[10.0, 11.0, 12.0, 13.0]).unwrap();
        assert!((slope - 1.0).abs() < 1e-12 && (rise - 3.0 / 11.5).abs() < 1e-12 && up);
        assert!(!trend(&[10.0, 12.0]).unwrap().2);
        assert!(!trend(&[10.0, 10.1, 10.2]).unwrap().2, "1 % is no trend");
        assert!(trend(&[1.0]).is_none());
    }
}
