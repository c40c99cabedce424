//! Linear supports: bearings or seals as 2×2 stiffness and damping at a node, optionally
//! tabulated against rotor speed.

/// How coefficients between table speeds are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Piecewise linear; outside the table the end values are held.
    Linear,
    /// Natural cubic spline through the points (as `scipy.interpolate.interp1d(kind="cubic")`
    /// is used by ROSS for four or more points); outside the table the end values are held.
    Cubic,
}

/// One tabulated coefficient against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    /// Values at the table speeds.
    pub values: Vec<f64>,
    /// Second derivatives at the knots (cubic spline), empty for linear interpolation.
    second: Vec<f64>,
}

impl Table1 {
    fn new(speeds: &[f64], values: Vec<f64>, interp: Interpolation) -> Self {
        let second = if interp == Interpolation::Cubic && speeds.len() >= 3 {
            not_a_knot_second_derivatives(speeds, &values)
        } else {
            Vec::new()
        };
        Table1 { values, second }
    }

    fn eval(&self, speeds: &[f64], s: f64) -> f64 {
        let n = speeds.len();
        if n == 1 || s <= speeds[0] {
            return self.values[0];
        }
        if s >= speeds[n - 1] {
            return self.values[n - 1];
        }
        let i = match speeds.binary_search_by(|p| p.total_cmp(&s)) {
            Ok(i) => return self.values[i],
            Err(i) => i - 1,
        };
        let (x0, x1) = (speeds[i], speeds[i + 1]);
        let h = x1 - x0;
        let (a, b) = ((x1 - s) / h, (s - x0) / h);
        let lin = a * self.values[i] + b * self.values[i + 1];
        if self.second.is_empty() {
            lin
        } else {
            lin + ((a * a * a - a) * self.second[i] + (b * b * b - b) * self.second[i + 1]) * h * h / 6.0
        }
    }
}

/// Second derivatives of the not-a-knot cubic spline (scipy's `interp1d(kind="cubic")` default
/// boundary condition), solved as a tridiagonal-plus-corners system by dense elimination.
fn not_a_knot_second_derivatives(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n == 3 {
        // Not-a-knot with three points is the interpolating parabola: constant second derivative.
        let d0 = (y[1] - y[0]) / (x[1] - x[0]);
        let d1 = (y[2] - y[1]) / (x[2] - x[1]);
        let m = 2.0 * (d1 - d0) / (x[2] - x[0]);
        return vec![m; 3];
    }
    let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    let mut a = vec![vec![0.0; n]; n];
    let mut r = vec![0.0; n];
    // Not-a-knot: third derivative continuous at x[1] and x[n-2].
    a[0][0] = h[1];
    a[0][1] = -(h[0] + h[1]);
    a[0][2] = h[0];
    a[n - 1][n - 3] = h[n - 2];
    a[n - 1][n - 2] = -(h[n - 3] + h[n - 2]);
    a[n - 1][n - 1] = h[n - 3];
    for i in 1..n - 1 {
        a[i][i - 1] = h[i - 1];
        a[i][i] = 2.0 * (h[i - 1] + h[i]);
        a[i][i + 1] = h[i];
        r[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    }
    solve_dense(a, r)
}

/// Gaussian elimination with partial pivoting on a small dense system.
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        let d = a[c][c];
        if d == 0.0 {
            continue;
        }
        for r in c + 1..n {
            let f = a[r][c] / d;
            if f != 0.0 {
                for k in c..n {
                    a[r][k] -= f * a[c][k];
                }
                b[r] -= f * b[c];
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = if a[r][r] != 0.0 { (b[r] - s) / a[r][r] } else { 0.0 };
    }
    x
}

/// Index of each coefficient in [`SupportCoefficients`] arrays: xx, xy, yx, yy.
pub const XX: usize = 0;
pub const XY: usize = 1;
pub const YX: usize = 2;
pub const YY: usize = 3;

/// A linear support (bearing, seal, foundation spring) between a rotor node and ground:
/// f = −K(Ω)·(x, y) − C(Ω)·(ẋ, ẏ).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSupport {
    /// Name (for summaries).
    pub name: String,
    /// Node index.
    pub node: usize,
    /// Table speeds, rad/s, increasing (one entry for constant coefficients).
    pub speeds: Vec<f64>,
    /// Interpolation between table speeds.
    pub interpolation: Interpolation,
    /// Stiffness kxx, kxy, kyx, kyy, N/m.
    k: [Table1; 4],
    /// Damping cxx, cxy, cyx, cyy, N·s/m.
    c: [Table1; 4],
}

impl LinearSupport {
    /// A support with constant coefficients `k = [kxx, kxy, kyx, kyy]`, `c` likewise.
    pub fn constant(name: impl Into<String>, node: usize, k: [f64; 4], c: [f64; 4]) -> Self {
        Self::tabulated(name, node, vec![0.0], k.map(|v| vec![v]), c.map(|v| vec![v]), Interpolation::Linear)
    }

    /// A support with coefficients tabulated at `speeds` (rad/s, increasing).
    pub fn tabulated(
        name: impl Into<String>,
        node: usize,
        speeds: Vec<f64>,
        k: [Vec<f64>; 4],
        c: [Vec<f64>; 4],
        interpolation: Interpolation,
    ) -> Self {
        let k = k.map(|v| Table1::new(&speeds, v, interpolation));
        let c = c.map(|v| Table1::new(&speeds, v, interpolation));
        LinearSupport { name: name.into(), node, speeds, interpolation, k, c }
    }

    /// Stiffness [[kxx, kxy], [kyx, kyy]] at speed Ω (rad/s), N/m.
    pub fn stiffness(&self, speed: f64) -> [[f64; 2]; 2] {
        let v = |i: usize| self.k[i].eval(&self.speeds, speed);
        [[v(XX), v(XY)], [v(YX), v(YY)]]
    }

    /// Damping [[cxx, cxy], [cyx, cyy]] at speed Ω (rad/s), N·s/m.
    pub fn damping(&self, speed: f64) -> [[f64; 2]; 2] {
        let v = |i: usize| self.c[i].eval(&self.speeds, speed);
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

    #[test]
    fn linear_table_interpolates_and_holds_ends() {
        let s = LinearSupport::tabulated(
            "b",
            0,
            vec![0.0, 100.0, 200.0],
            [vec![1.0, 3.0, 7.0], vec![0.0; 3], vec![0.0; 3], vec![2.0, 2.0, 2.0]],
            [vec![0.0; 3], vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]],
            Interpolation::Linear,
        );
        assert_eq!(s.stiffness(50.0)[0][0], 2.0);
        assert_eq!(s.stiffness(150.0)[0][0], 5.0);
        assert_eq!(s.stiffness(-5.0)[0][0], 1.0);
        assert_eq!(s.stiffness(1e9)[0][0], 7.0);
    }

    #[test]
    fn cubic_spline_reproduces_a_cubic() {
        // Not-a-knot splines are exact for cubic polynomials.
        let f = |x: f64| 1.0 + 2.0 * x - 0.5 * x * x + 0.1 * x * x * x;
        let xs = vec![0.0, 1.0, 2.5, 3.0, 4.5, 6.0];
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let t = Table1::new(&xs, ys, Interpolation::Cubic);
        for x in [0.3, 1.7, 2.9, 4.0, 5.9] {
            assert!((t.eval(&xs, x) - f(x)).abs() < 1e-12, "x = {x}");
        }
    }
}
