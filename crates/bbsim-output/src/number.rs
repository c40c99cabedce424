//! Numbers as the terminal shows them.

/// `v` with `decimals` decimals, without the sign of a value that rounds to zero ("-0" is
/// "0": a coasted-out rotor at −1e-9 rpm, a length of −0.0 mm).
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A severity figure: whole numbers from 10 up, two significant digits below (an RDQ of 0.35
/// is not "0").
pub fn figure(v: f64) -> String {
    if v.abs() >= 10.0 || v == 0.0 {
        fixed(v, 0)
    } else {
        let decimals = (1.0 - v.abs().log10().floor()).clamp(0.0, 12.0) as usize;
        fixed(v, decimals)
    }
}

/// `v` with `digits` significant digits (fixed notation from 1e-3 to 1e6, else scientific).
pub fn significant(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.*e}", digits.saturating_sub(1));
    }
    let decimals = (digits as i32 - 1 - a.log10().floor() as i32).clamp(0, 12) as usize;
    fixed(v, decimals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_negative_zero_and_small_figures_keep_their_digits() {
        assert_eq!(fixed(-1e-9, 0), "0");
        assert_eq!(fixed(-0.04, 1), "0.0");
        assert_eq!(fixed(-0.06, 1), "-0.1");
        assert_eq!(fixed(4119.4, 0), "4119");
        assert_eq!(figure(0.35), "0.35");
        assert_eq!(figure(0.0123), "0.012");
        assert_eq!(figure(4.449), "4.4");
        assert_eq!(figure(66.4), "66");
        assert_eq!(figure(0.0), "0");
    }
}
