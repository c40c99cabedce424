//! Linear supports: bearings or seals as 2×2 stiffness and damping at a node, optionally
//! tabulated against rotor speed.

/// How coefficients between table speeds are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Piecewise linear.
    Linear,
    /// Monotone piecewise cubic Hermite (PCHIP, Fritsch–Carlson with scipy's end slopes, as
    /// ROSS's default): no overshoot between points.
    Pchip,
}

/// What happens outside the table's speed range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extrapolation {
    /// Hold the end values (the bbsim default: a table says nothing beyond its ends).
    Hold,
    /// Continue with the end slope (ROSS's behaviour).
    Linear,
}

/// One tabulated coefficient against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    /// Values at the table speeds.
    pub values: Vec<f64>,
    /// Slopes at the knots (dv/dΩ) of the interpolant.
    slopes: Vec<f64>,
}

impl Table1 {
    fn new(x: &[f64], values: Vec<f64>, interp: Interpolation) -> Self {
        let n = x.len();
        let secant = |k: usize| (values[k + 1] - values[k]) / (x[k + 1] - x[k]);
        let slopes = if n < 2 {
            vec![0.0; n]
        } else if interp == Interpolation::Linear || n == 2 {
            // slope of the adjacent segment (used only for extrapolation)
            let mut d: Vec<f64> = (0..n - 1).map(secant).collect();
            d.push(d[n - 2]);
            d
        } else {
            pchip_slopes(x, &values)
        };
        Table1 { values, slopes }
    }

    fn eval(&self, x: &[f64], s: f64, interp: Interpolation, extrap: Extrapolation) -> f64 {
        let n = x.len();
        let y = &self.values;
        if n == 1 {
            return y[0];
        }
        if s <= x[0] {
            return match extrap {
                Extrapolation::Hold => y[0],
                Extrapolation::Linear => y[0] + (s - x[0]) * self.slopes[0],
            };
        }
        if s >= x[n - 1] {
            return match extrap {
                Extrapolation::Hold => y[n - 1],
                Extrapolation::Linear => {
                    // linear tables continue the last segment; PCHIP its end derivative
                    let d =
                        if interp == Interpolation::Linear || n == 2 { self.slopes[n - 2] } else { self.slopes[n - 1] };
                    y[n - 1] + (s - x[n - 1]) * d
                }
            };
        }
        let k = match x.binary_search_by(|p| p.total_cmp(&s)) {
            Ok(i) => return y[i],
            Err(i) => i - 1,
        };
        let h = x[k + 1] - x[k];
        let t = (s - x[k]) / h;
        if interp == Interpolation::Linear || n == 2 {
            return y[k] + t * (y[k + 1] - y[k]);
        }
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * y[k]
            + (t3 - 2.0 * t2 + t) * h * self.slopes[k]
            + (-2.0 * t3 + 3.0 * t2) * y[k + 1]
            + (t3 - t2) * h * self.slopes[k + 1]
    }
}

/// PCHIP knot slopes as scipy's `PchipInterpolator` (weighted harmonic mean inside, one-sided
/// three-point formula with shape guard at the ends); n ≥ 3.
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = (0..n - 1).map(|k| x[k + 1] - x[k]).collect();
    let m: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        if m[k - 1] == 0.0 || m[k] == 0.0 || m[k - 1].signum() != m[k].signum() {
            d[k] = 0.0;
        } else {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
        }
    }
    // numpy's sign: −1, 0 or +1
    let sgn = |v: f64| {
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let edge = |h0: f64, h1: f64, m0: f64, m1: f64| {
        let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
        if sgn(d) != sgn(m0) {
            0.0
        } else if sgn(m0) != sgn(m1) && d.abs() > 3.0 * m0.abs() {
            3.0 * m0
        } else {
            d
        }
    };
    d[0] = edge(h[0], h[1], m[0], m[1]);
    d[n - 1] = edge(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
    d
}

/// Index of each coefficient in [`SupportCoefficients`] arrays: xx, xy, yx, yy.
pub const XX: usize = 0;
pub const XY: usize = 1;
pub const YX: usize = 2;
pub const YY: usize = 3;

/// Where the first end of a support is attached.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attachment {
    /// A shaft node (index).
    Node(usize),
    /// A pedestal (index into [`super::Rotor::pedestals`]).
    Pedestal(usize),
}

/// A linear support (bearing, seal, foundation spring) between its attachment (a shaft node or
/// a pedestal) and ground or a pedestal, acting on the relative motion d = u_at − u_to:
/// f_at = −K(Ω)·d − C(Ω)·ḋ, f_to = −f_at.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSupport {
    /// Name (for summaries).
    pub name: String,
    /// First end.
    pub at: Attachment,
    /// Second end: a pedestal, or ground when `None`. Default ground.
    pub to: Option<usize>,
    /// Table speeds, rad/s, increasing (one entry for constant coefficients).
    pub speeds: Vec<f64>,
    /// Interpolation between table speeds.
    pub interpolation: Interpolation,
    /// Behaviour outside the table.
    pub extrapolation: Extrapolation,
    /// Stiffness kxx, kxy, kyx, kyy, N/m.
    k: [Table1; 4],
    /// Damping cxx, cxy, cyx, cyy, N·s/m.
    c: [Table1; 4],
}

impl LinearSupport {
    /// A support with constant coefficients `k = [kxx, kxy, kyx, kyy]`, `c` likewise.
    pub fn constant(name: impl Into<String>, node: usize, k: [f64; 4], c: [f64; 4]) -> Self {
        Self::tabulated(
            name,
            node,
            vec![0.0],
            k.map(|v| vec![v]),
            c.map(|v| vec![v]),
            Interpolation::Linear,
            Extrapolation::Hold,
        )
    }

    /// A support with coefficients tabulated at `speeds` (rad/s, increasing).
    pub fn tabulated(
        name: impl Into<String>,
        node: usize,
        speeds: Vec<f64>,
        k: [Vec<f64>; 4],
        c: [Vec<f64>; 4],
        interpolation: Interpolation,
        extrapolation: Extrapolation,
    ) -> Self {
        let k = k.map(|v| Table1::new(&speeds, v, interpolation));
        let c = c.map(|v| Table1::new(&speeds, v, interpolation));
        LinearSupport {
            name: name.into(),
            at: Attachment::Node(node),
            to: None,
            speeds,
            interpolation,
            extrapolation,
            k,
            c,
        }
    }

    /// The same support between other ends.
    pub fn between(self, at: Attachment, to: Option<usize>) -> Self {
        LinearSupport { at, to, ..self }
    }

    /// The shaft node it is attached to, if any.
    pub fn node(&self) -> Option<usize> {
        match self.at {
            Attachment::Node(n) => Some(n),
            Attachment::Pedestal(_) => None,
        }
    }

    /// Stiffness [[kxx, kxy], [kyx, kyy]] at speed Ω (rad/s), N/m. Tables are looked up at
    /// |Ω|: they give the coefficients for the model's own spin direction.
    pub fn stiffness(&self, speed: f64) -> [[f64; 2]; 2] {
        let speed = speed.abs();
        let v = |i: usize| self.k[i].eval(&self.speeds, speed, self.interpolation, self.extrapolation);
        [[v(XX), v(XY)], [v(YX), v(YY)]]
    }

    /// Damping [[cxx, cxy], [cyx, cyy]] at speed Ω (rad/s), N·s/m, looked up at |Ω|.
    pub fn damping(&self, speed: f64) -> [[f64; 2]; 2] {
        let speed = speed.abs();
        let v = |i: usize| self.c[i].eval(&self.speeds, speed, self.interpolation, self.extrapolation);
        [[v(XX), v(XY)], [v(YX), v(YY)]]
    }

    /// The tabulated stiffness values (xx, xy, yx, yy).
    pub fn stiffness_table(&self) -> [&[f64]; 4] {
        [&self.k[0].values, &self.k[1].values, &self.k[2].values, &self.k[3].values]
    }

    /// The tabulated damping values (xx, xy, yx, yy).
    pub fn damping_table(&self) -> [&[f64]; 4] {
        [&self.c[0].values, &self.c[1].values, &self.c[2].values, &self.c[3].values]
    }

    /// Whether any coefficient changes with speed.
    pub fn is_speed_dependent(&self) -> bool {
        self.speeds.len() > 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn support(values: Vec<f64>, interp: Interpolation, extrap: Extrapolation) -> LinearSupport {
        let n = values.len();
        let speeds: Vec<f64> = (0..n).map(|i| 100.0 * (i + 1) as f64).collect();
        LinearSupport::tabulated(
            "b",
            0,
            speeds,
            [values, vec![0.0; n], vec![0.0; n], vec![2.0; n]],
            [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            interp,
            extrap,
        )
    }

    #[test]
    fn linear_table_interpolates_and_holds_or_extends_ends() {
        // table at 100, 200, 300 rad/s
        let s = support(vec![1.0, 3.0, 7.0], Interpolation::Linear, Extrapolation::Hold);
        assert_eq!(s.stiffness(150.0)[0][0], 2.0);
        assert_eq!(s.stiffness(250.0)[0][0], 5.0);
        assert_eq!(s.stiffness(50.0)[0][0], 1.0);
        assert_eq!(s.stiffness(1e9)[0][0], 7.0);
        // looked up at |Ω|
        assert_eq!(s.stiffness(-250.0)[0][0], 5.0);
        let s = support(vec![1.0, 3.0, 7.0], Interpolation::Linear, Extrapolation::Linear);
        assert_eq!(s.stiffness(50.0)[0][0], 0.0);
        assert_eq!(s.stiffness(350.0)[0][0], 9.0);
    }

    #[test]
    fn pchip_is_monotone_and_exact_at_knots() {
        let vals = vec![1.0, 1.2, 5.0, 5.1, 9.0];
        let s = support(vals.clone(), Interpolation::Pchip, Extrapolation::Hold);
        for (i, v) in vals.iter().enumerate() {
            assert!((s.stiffness(100.0 * (i + 1) as f64)[0][0] - v).abs() < 1e-15);
        }
        let mut prev = s.stiffness(100.0)[0][0];
        for i in 101..=500 {
            let v = s.stiffness(i as f64)[0][0];
            assert!(v >= prev - 1e-12, "PCHIP must not overshoot a monotone table");
            prev = v;
        }
        // reproduces a straight line exactly
        let s = support(vec![0.0, 2.0, 4.0, 6.0], Interpolation::Pchip, Extrapolation::Linear);
        assert!((s.stiffness(237.0)[0][0] - 2.74).abs() < 1e-12);
        assert!((s.stiffness(500.0)[0][0] - 8.0).abs() < 1e-12);
    }
}
