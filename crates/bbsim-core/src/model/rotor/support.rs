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

/// One coefficient over the support's table: a [`Table1`] along the speeds for each knot of
/// the frequency axis (a single one for a table against speed only).
#[derive(Debug, Clone, PartialEq)]
struct Coefficient {
    /// `columns[j]`: the values against speed at frequency knot j.
    columns: Vec<Table1>,
}

impl Coefficient {
    /// From `rows[i][j]`: the value at speed i and frequency j.
    fn new(speeds: &[f64], rows: &[Vec<f64>], interp: Interpolation) -> Self {
        let nf = rows.first().map_or(1, |r| r.len());
        let columns = (0..nf).map(|j| Table1::new(speeds, rows.iter().map(|r| r[j]).collect(), interp)).collect();
        Coefficient { columns }
    }

    fn eval(&self, s: &LinearSupport, speed: f64, frequency: f64) -> f64 {
        let along_speed = |c: &Table1| c.eval(&s.speeds, speed, s.interpolation, s.extrapolation);
        if self.columns.len() == 1 {
            return along_speed(&self.columns[0]);
        }
        // ROSS's order: along the speeds first, then along the frequencies
        let row: Vec<f64> = self.columns.iter().map(along_speed).collect();
        Table1::new(&s.frequencies, row, s.interpolation).eval(
            &s.frequencies,
            frequency,
            s.interpolation,
            s.extrapolation,
        )
    }

    fn is_zero(&self) -> bool {
        self.columns.iter().all(|c| c.values.iter().all(|v| *v == 0.0))
    }

    /// `rows[i][j]`.
    fn rows(&self) -> Vec<Vec<f64>> {
        let ns = self.columns.first().map_or(0, |c| c.values.len());
        (0..ns).map(|i| self.columns.iter().map(|c| c.values[i]).collect()).collect()
    }
}

/// Index of each coefficient in the arrays of four: xx, xy, yx, yy.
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

/// The coefficients of a support as tables, `[xx, xy, yx, yy]` each `rows[i][j]`: the value
/// at speed i and at frequency j (one column for a table against speed only).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SupportTables {
    /// Stiffness, N/m.
    pub k: [Vec<Vec<f64>>; 4],
    /// Damping, N·s/m.
    pub c: [Vec<Vec<f64>>; 4],
    /// Added mass, kg (empty or zero: none).
    pub m: [Vec<Vec<f64>>; 4],
}

/// A linear support (bearing, seal, foundation spring) between its attachment (a shaft node or
/// a pedestal) and ground or a pedestal, acting on the relative motion d = u_at − u_to:
/// f_at = −K(Ω)·d − C(Ω)·ḋ − M_a(Ω)·d̈, f_to = −f_at (M_a the added mass of a fluid film or
/// seal, ROSS's mxx … myy).
///
/// Coefficients are tabulated against the rotor speed, or on a grid of speed × whirl
/// frequency (ROSS's 2-D seal and bearing tables). A grid is interpolated along the speeds
/// first, then along the frequencies, as ROSS's `BearingCoefficient`, and evaluated at
/// frequency = speed: the synchronous whirl, which is what ROSS's `run_modal` and time
/// responses use by default (bbsim's modal analysis, Campbell diagram and drops alike).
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
    /// Table whirl frequencies, rad/s, increasing, of a speed × frequency grid; empty for a
    /// table against speed only (the default).
    pub frequencies: Vec<f64>,
    /// Interpolation between table points (both axes).
    pub interpolation: Interpolation,
    /// Behaviour outside the table (both axes).
    pub extrapolation: Extrapolation,
    /// Stiffness kxx, kxy, kyx, kyy, N/m.
    k: [Coefficient; 4],
    /// Damping cxx, cxy, cyx, cyy, N·s/m.
    c: [Coefficient; 4],
    /// Added mass mxx, mxy, myx, myy, kg (symmetric: mxy = myx).
    m: [Coefficient; 4],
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
        let column = |v: Vec<f64>| v.into_iter().map(|x| vec![x]).collect::<Vec<_>>();
        let tables = SupportTables { k: k.map(column), c: c.map(column), m: Default::default() };
        Self::grid(name, node, speeds, Vec::new(), tables, interpolation, extrapolation)
    }

    /// A support tabulated on `speeds` × `frequencies` (rad/s, increasing; `frequencies`
    /// empty for a table against speed only). Each table has `speeds.len()` rows of
    /// `frequencies.len().max(1)` values; an empty mass table is no added mass.
    pub fn grid(
        name: impl Into<String>,
        node: usize,
        speeds: Vec<f64>,
        frequencies: Vec<f64>,
        tables: SupportTables,
        interpolation: Interpolation,
        extrapolation: Extrapolation,
    ) -> Self {
        let zeros = vec![vec![0.0; frequencies.len().max(1)]; speeds.len()];
        let coef = |rows: &Vec<Vec<f64>>| {
            Coefficient::new(&speeds, if rows.is_empty() { &zeros } else { rows }, interpolation)
        };
        let (k, c, m) = (tables.k.each_ref().map(coef), tables.c.each_ref().map(coef), tables.m.each_ref().map(coef));
        LinearSupport {
            name: name.into(),
            at: Attachment::Node(node),
            to: None,
            speeds,
            frequencies,
            interpolation,
            extrapolation,
            k,
            c,
            m,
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

    fn at_speed(&self, table: &[Coefficient; 4], speed: f64) -> [[f64; 2]; 2] {
        let speed = speed.abs();
        let v = |i: usize| table[i].eval(self, speed, speed);
        [[v(XX), v(XY)], [v(YX), v(YY)]]
    }

    /// Stiffness [[kxx, kxy], [kyx, kyy]] at speed Ω (rad/s), N/m. Tables are looked up at
    /// |Ω| (and a grid at frequency |Ω|): they give the coefficients for the model's own spin
    /// direction.
    pub fn stiffness(&self, speed: f64) -> [[f64; 2]; 2] {
        self.at_speed(&self.k, speed)
    }

    /// Damping [[cxx, cxy], [cyx, cyy]] at speed Ω (rad/s), N·s/m, looked up at |Ω|.
    pub fn damping(&self, speed: f64) -> [[f64; 2]; 2] {
        self.at_speed(&self.c, speed)
    }

    /// Added mass [[mxx, mxy], [myx, myy]] at speed Ω (rad/s), kg, looked up at |Ω|.
    pub fn added_mass(&self, speed: f64) -> [[f64; 2]; 2] {
        self.at_speed(&self.m, speed)
    }

    /// Whether the support has an added mass anywhere in its table.
    pub fn has_added_mass(&self) -> bool {
        self.m.iter().any(|c| !c.is_zero())
    }

    /// The tables, `rows[i][j]` at speed i and frequency j.
    pub fn tables(&self) -> SupportTables {
        SupportTables {
            k: self.k.each_ref().map(Coefficient::rows),
            c: self.c.each_ref().map(Coefficient::rows),
            m: self.m.each_ref().map(Coefficient::rows),
        }
    }

    /// Whether any coefficient changes with speed (or whirl frequency).
    pub fn is_speed_dependent(&self) -> bool {
        self.speeds.len() > 1 || self.frequencies.len() > 1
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

    /// A speed × frequency grid with linear interpolation reproduces a bilinear function
    /// exactly (each pass is exact on a function linear in its axis), on the diagonal
    /// frequency = speed, inside and (linear extrapolation) outside the grid.
    #[test]
    fn linear_grid_is_exact_for_bilinear_tables() {
        let f = |s: f64, w: f64| 3.0e5 + 200.0 * s - 150.0 * w + 0.25 * s * w;
        let (speeds, freqs) = (vec![100.0, 300.0, 700.0], vec![0.0, 250.0, 500.0, 1000.0]);
        let rows = |f: &dyn Fn(f64, f64) -> f64| -> Vec<Vec<f64>> {
            speeds.iter().map(|&s| freqs.iter().map(|&w| f(s, w)).collect()).collect()
        };
        let z = rows(&|_, _| 0.0);
        let tables = SupportTables {
            k: [rows(&f), z.clone(), z.clone(), rows(&|s, w| 2.0 * f(s, w))],
            c: [z.clone(), z.clone(), z.clone(), z.clone()],
            m: Default::default(),
        };
        let s = LinearSupport::grid(
            "g",
            0,
            speeds.clone(),
            freqs.clone(),
            tables,
            Interpolation::Linear,
            Extrapolation::Linear,
        );
        for w in [100.0, 180.0, 333.0, 650.0, 900.0] {
            let k = s.stiffness(w);
            assert!((k[0][0] - f(w, w)).abs() < 1e-9 * f(w, w).abs(), "{w}: {} vs {}", k[0][0], f(w, w));
            assert!((k[1][1] - 2.0 * f(w, w)).abs() < 1e-9 * f(w, w).abs());
        }
        assert!(!s.has_added_mass());
        assert_eq!(s.tables().k[0], rows(&f));
    }
}
