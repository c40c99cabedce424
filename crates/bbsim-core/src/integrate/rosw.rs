//! The Rosenbrock-W method ROS34PW2 (Rang & Angermann, BIT 45, 2005): four stages, order 3
//! with an embedded order-2 solution, L-stable, stiffly accurate, and a *W*-method: its order
//! holds for any approximation A of the Jacobian, so A may leave out whatever is not stiff.
//!
//! One step from (t, y) with h, in the transformed form of Hairer & Wanner (*Solving ODEs II*,
//! IV.7, eq. 7.4'):
//!
//! ```text
//! (I/(hγ) − A)·u_i = f(t + α_i·h, y + Σ_{j<i} a_ij·u_j) + Σ_{j<i} (c_ij/h)·u_j,    i = 1..4
//! y_new = y + Σ m_j·u_j,    error estimate Σ (m_j − m̂_j)·u_j
//! ```
//!
//! with a = α·Γ⁻¹, c = diag(1/γ) − Γ⁻¹, m = b·Γ⁻¹, m̂ = b̂·Γ⁻¹ computed from the published
//! α, Γ, b, b̂, and α_i the row sums of α. A time-dependent f needs no γ_i·h·∂f/∂t term: with t
//! as a state, ∂f/∂t is one more Jacobian column, which a W-method may leave out (on the
//! time-dependent test problem, adding the term changed the solution by 1e-15). A is the system's [`LinearlyImplicit::jacobian`] on its implicit states and
//! zero elsewhere, so each stage solves one small dense system (one LU per step) and the other
//! states are advanced explicitly. With second-order structure (m position states whose
//! derivatives are the next m states, [`LinearlyImplicit::second_order`]) the position rows
//! are eliminated: u_p = hγ·(r_p + u_v), and the system left has order k − m,
//! (I/(hγ) − A_ss − hγ·A_sp·E)·u_s = r_s + hγ·A_sp·r_p (E picks the velocities of u_s).
//!
//! Dense output: the cubic Hermite interpolant of y and f at both ends of the step (third
//! order, like the method); f at the new point is the next step's first stage (first same as
//! last).

// The coefficients keep the published digits.
#![allow(clippy::excessive_precision)]

use super::step_control::{check_finite, error_norm, Trial, Verdict};
use super::{
    BorderedLu, LinearlyImplicit, SecondOrderBlock, SmallLu, StepEnd, StepError, StepSettings, StepStats, Stepper,
};

/// γ, the diagonal of Γ.
const GAMMA: f64 = 0.435_866_521_508_459;
/// α_ij (i > j) of ROS34PW2.
const ALPHA: [[f64; 4]; 4] = [
    [0.0; 4],
    [0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [0.844_570_600_153_694_23, -0.112_990_642_364_841_85, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];
/// γ_ij (i > j) of ROS34PW2.
const GAMMA_IJ: [[f64; 4]; 4] = [
    [0.0; 4],
    [-0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [-0.903_380_570_130_440_82, 0.054_180_672_388_095_326, 0.0, 0.0],
    [0.242_123_807_060_953_46, -1.223_250_583_904_514_7, 0.545_260_255_335_102_14, 0.0],
];
/// Weights of the order-3 solution.
const B: [f64; 4] = [0.242_123_807_060_953_46, -1.223_250_583_904_514_7, 1.545_260_255_335_102_0, GAMMA];
/// Weights of the embedded order-2 solution.
const B_HAT: [f64; 4] = [0.378_109_031_458_193_69, -0.096_042_292_212_423_178, 0.5, 0.217_933_260_754_229_5];

/// The method's coefficients in the transformed variables.
#[derive(Debug, Clone, Copy)]
struct Tableau {
    a: [[f64; 4]; 4],
    c: [[f64; 4]; 4],
    m: [f64; 4],
    m_err: [f64; 4],
    /// Stage times α_i = Σ_j α_ij.
    alpha: [f64; 4],
}

impl Tableau {
    fn ros34pw2() -> Tableau {
        // Γ⁻¹ of the lower-triangular Γ (diagonal γ) by forward substitution
        let mut gi = [[0.0; 4]; 4];
        for i in 0..4 {
            gi[i][i] = 1.0 / GAMMA;
            for j in 0..i {
                let s: f64 = (j..i).map(|k| GAMMA_IJ[i][k] * gi[k][j]).sum();
                gi[i][j] = -s / GAMMA;
            }
        }
        let mut t = Tableau {
            a: [[0.0; 4]; 4],
            c: [[0.0; 4]; 4],
            m: [0.0; 4],
            m_err: [0.0; 4],
            alpha: std::array::from_fn(|i| ALPHA[i].iter().sum()),
        };
        for i in 0..4 {
            for j in 0..i {
                t.a[i][j] = (0..4).map(|k| ALPHA[i][k] * gi[k][j]).sum();
                t.c[i][j] = -gi[i][j];
            }
        }
        for j in 0..4 {
            t.m[j] = (0..4).map(|i| B[i] * gi[i][j]).sum();
            t.m_err[j] = t.m[j] - (0..4).map(|i| B_HAT[i] * gi[i][j]).sum::<f64>();
        }
        t
    }
}

/// The integrator state: current point, last step for dense output, stage and matrix buffers.
///
/// A stiff linear system, y₁' = −10⁶·y₁ + (10⁶ − 1)·y₂, y₂' = −y₂, with its exact Jacobian: from
/// y(0) = (2, 1), y₁ = e^(−t) + e^(−10⁶·t) and y₂ = e^(−t). The fast mode (10⁶ 1/s) does not
/// limit the step.
///
/// ```
/// use bbsim_core::integrate::{LinearlyImplicit, OdeSystem, RosW, StepEnd, StepSettings};
///
/// struct Stiff;
/// impl OdeSystem for Stiff {
///     fn dim(&self) -> usize {
///         2
///     }
///     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
///         dy[0] = -1e6 * y[0] + (1e6 - 1.0) * y[1];
///         dy[1] = -y[1];
///     }
/// }
/// impl LinearlyImplicit for Stiff {
///     fn implicit_states(&self) -> Vec<usize> {
///         vec![0, 1]
///     }
///     fn jacobian(&mut self, _t: f64, _y: &[f64], _f: &[f64], jac: &mut [f64]) {
///         jac.copy_from_slice(&[-1e6, 1e6 - 1.0, 0.0, -1.0]);
///     }
/// }
///
/// let settings = StepSettings { atol: vec![1e-10; 2], h_max: 1.0, ..StepSettings::default() };
/// let mut ig = RosW::new(settings, 0.0, &[2.0, 1.0], Stiff.implicit_states(), Stiff.second_order());
/// while let StepEnd::Accepted { .. } = ig.step(&mut Stiff, 1.0).unwrap() {}
/// assert_eq!(ig.t, 1.0);
/// let e = (-1.0f64).exp();
/// assert!((ig.y[0] - e).abs() < 1e-5 && (ig.y[1] - e).abs() < 1e-5);
/// // an explicit method would need some 300 000 steps for stability alone (DOPRI5: h < 3.3·10⁻⁶)
/// assert!(ig.stats.accepted < 300, "{:?}", ig.stats);
/// ```
pub struct RosW {
    pub settings: StepSettings,
    pub stats: StepStats,
    /// Current time and state.
    pub t: f64,
    pub y: Vec<f64>,
    h: f64,
    tab: Tableau,
    implicit: Vec<usize>,
    /// Number of leading implicit states eliminated as positions (q̇ = v).
    m: usize,
    jac: Vec<f64>,
    lu: SmallLu,
    /// The system's structured velocity rows of the last Jacobian, when it offered them.
    block: Option<SecondOrderBlock>,
    bordered: BorderedLu,
    /// The current factorisation is `bordered`'s, not `lu`'s.
    structured: bool,
    u: [Vec<f64>; 4],
    /// f(t, y) at the current point.
    f: Vec<f64>,
    f_stage: Vec<f64>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    f_new: Vec<f64>,
    small: Vec<f64>,
    /// Scratch of the velocity rows' length (the structured solve).
    block_product: Vec<f64>,
    // dense output of the last accepted step [t_old, t_old + h_old]
    t_old: f64,
    h_old: f64,
    y_old: Vec<f64>,
    f_old: Vec<f64>,
    f_valid: bool,
    jac_valid: bool,
}

impl RosW {
    /// An integrator at (t0, y0) for a system whose implicit states are `implicit`, the first
    /// `m` of them positions of the next `m` (from [`LinearlyImplicit::implicit_states`] and
    /// [`LinearlyImplicit::second_order`]).
    pub fn new(settings: StepSettings, t0: f64, y0: &[f64], implicit: Vec<usize>, m: usize) -> Self {
        let n = y0.len();
        assert_eq!(settings.atol.len(), n, "one absolute tolerance per state");
        assert!(implicit.iter().all(|&i| i < n), "implicit states inside the state");
        let k = implicit.len();
        assert!(2 * m <= k, "positions and their velocities among the implicit states");
        let z = || vec![0.0; n];
        RosW {
            h: settings.h_initial,
            settings,
            stats: StepStats::default(),
            t: t0,
            y: y0.to_vec(),
            tab: Tableau::ros34pw2(),
            jac: vec![0.0; k * k],
            lu: SmallLu::new(k - m),
            block: None,
            bordered: BorderedLu::default(),
            structured: false,
            implicit,
            m,
            u: [z(), z(), z(), z()],
            f: z(),
            f_stage: z(),
            y_stage: z(),
            y_new: z(),
            f_new: z(),
            small: vec![0.0; k],
            block_product: Vec::new(),
            t_old: t0,
            h_old: 0.0,
            y_old: y0.to_vec(),
            f_old: z(),
            f_valid: false,
            jac_valid: false,
        }
    }

    /// The current step-size proposal, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Sets the next step's trial size, s (a hand-over from another integrator).
    pub fn set_step_size(&mut self, h: f64) {
        if h.is_finite() && h > 0.0 {
            self.h = h;
        }
    }

    /// Changes the implicit states (the first `m` of them positions of the next `m`).
    pub fn set_implicit(&mut self, implicit: Vec<usize>, m: usize) {
        let k = implicit.len();
        assert!(implicit.iter().all(|&i| i < self.y.len()) && 2 * m <= k, "implicit states inside the state");
        self.jac = vec![0.0; k * k];
        self.lu = SmallLu::new(k - m);
        self.small = vec![0.0; k];
        self.implicit = implicit;
        self.m = m;
        self.jac_valid = false;
    }

    /// Forms I/(hγ) − A (positions eliminated) and factors it: by blocks when the system
    /// offers its structured velocity rows, densely otherwise.
    fn factor(&mut self, h: f64) -> bool {
        let (k, m) = (self.implicit.len(), self.m);
        let kr = k - m;
        let hg = h * GAMMA;
        self.structured = self.block.as_ref().is_some_and(|b| b.rows() == m && m > 0);
        if self.structured {
            return self.factor_structured(hg);
        }
        let mat = self.lu.matrix_mut();
        for r in 0..kr {
            let src = &self.jac[(m + r) * k..(m + r + 1) * k];
            let dst = &mut mat[r * kr..(r + 1) * kr];
            for c in 0..kr {
                dst[c] = -src[m + c];
            }
            // velocity columns: − hγ·A_sp
            for c in 0..m {
                dst[c] -= hg * src[c];
            }
            dst[r] += 1.0 / hg;
        }
        self.stats.factorisations += 1;
        self.lu.factor().is_ok()
    }

    /// The block form of I/(hγ) − Ã with the velocity rows of Ã from the structured block
    /// ([`BorderedLu`]: D = 1/(hγ) − dv − hγ·dq, w_j = −p_j at the velocity columns and −hγ·p_j
    /// at the position columns) and the border (the other implicit states' rows and columns)
    /// from the dense Jacobian.
    fn factor_structured(&mut self, hg: f64) -> bool {
        let (k, m) = (self.implicit.len(), self.m);
        let Some(block) = self.block.as_ref() else { return false };
        let (n, o, r) = (m, k - 2 * m, block.terms());
        let jac = &self.jac;
        let inp = self.bordered.inputs(n, o, r);
        for i in 0..n {
            inp.d[i] = 1.0 / hg - block.dv[i] - hg * block.dq[i];
        }
        for j in 0..r {
            let (u, p, velocity) = block.term(j);
            let scale = if velocity { -1.0 } else { -hg };
            inp.u[j * n..(j + 1) * n].copy_from_slice(u);
            for (w, pi) in inp.w[j * n..(j + 1) * n].iter_mut().zip(p) {
                *w = scale * pi;
            }
        }
        // rotor rows at the border columns; border rows at every column (as in `factor`)
        for c in 0..o {
            for i in 0..n {
                inp.b[c * n + i] = -jac[(m + i) * k + 2 * m + c];
            }
        }
        for i in 0..o {
            let src = &jac[(2 * m + i) * k..(2 * m + i + 1) * k];
            for j in 0..n {
                inp.c[i * n + j] = -src[m + j] - hg * src[j];
            }
            for c in 0..o {
                inp.e[i * o + c] = -src[2 * m + c] + if i == c { 1.0 / hg } else { 0.0 };
            }
        }
        self.stats.factorisations += 1;
        self.bordered.factor().is_ok()
    }

    /// Solves (I/(hγ) − A)·u = r on the implicit states; `small` holds r (length k) on entry
    /// and u on exit.
    fn solve(&mut self, hg: f64) {
        let (k, m) = (self.implicit.len(), self.m);
        if self.structured {
            self.solve_structured(hg);
            return;
        }
        if m > 0 {
            let (rp, rs) = self.small.split_at_mut(m);
            add_position_columns(&self.jac, k, m, rp, rs, hg);
        }
        self.lu.solve_in_place(&mut self.small[m..]);
        positions_from_velocities(&mut self.small, m, hg);
    }

    /// `Err(NotFinite)` for a NaN or infinity among the entries of the Jacobian the step reads
    /// (the velocity and other rows; with the structured block, its terms and the border
    /// instead of the rotor rows at the rotor's columns), naming the row's state.
    fn check_jacobian(&self) -> Result<(), StepError> {
        let (k, m) = (self.implicit.len(), self.m);
        let t = self.t;
        match self.block.as_ref().filter(|b| b.rows() == m && m > 0) {
            None => check_finite(t, &self.jac[m * k..], |p| self.implicit[m + p / k]),
            Some(b) => {
                for r in m..2 * m {
                    check_finite(t, &self.jac[r * k + 2 * m..(r + 1) * k], |_| self.implicit[r])?;
                }
                check_finite(t, &self.jac[2 * m * k..], |p| self.implicit[2 * m + p / k])?;
                check_finite(t, &b.dq, |i| self.implicit[m + i])?;
                check_finite(t, &b.dv, |i| self.implicit[m + i])?;
                for j in 0..b.terms() {
                    let (u, p, _) = b.term(j);
                    check_finite(t, u, |i| self.implicit[m + i])?;
                    check_finite(t, p, |i| self.implicit[m + i])?;
                }
                Ok(())
            }
        }
    }

    /// [`solve`](Self::solve) with the factorisation of [`factor_structured`](Self::factor_structured):
    /// the position columns' term hγ·Ã_sp·r_p of the velocity rows from the block.
    fn solve_structured(&mut self, hg: f64) {
        let (k, m) = (self.implicit.len(), self.m);
        let Some(block) = self.block.as_ref() else { return };
        let (rp, rs) = self.small.split_at_mut(m);
        let (rv, ro) = rs.split_at_mut(m);
        // hγ·Ã_vq·r_p into the velocity rows
        let mut acc = std::mem::take(&mut self.block_product);
        acc.clear();
        acc.resize(m, 0.0);
        block.add_position_product(rp, &mut acc);
        for (x, a) in rv.iter_mut().zip(&acc) {
            *x += hg * a;
        }
        self.block_product = acc;
        add_position_columns(&self.jac, k, 2 * m, rp, ro, hg);
        self.bordered.solve_in_place(&mut self.small[m..]);
        positions_from_velocities(&mut self.small, m, hg);
    }

    /// Takes one accepted step of at most `t_limit − t`; says where it ended.
    pub fn step<S: LinearlyImplicit>(&mut self, sys: &mut S, t_limit: f64) -> Result<StepEnd, StepError> {
        let n = self.y.len();
        if !self.f_valid {
            sys.rhs(self.t, &self.y, &mut self.f);
            self.stats.rhs_evaluations += 1;
            check_finite(self.t, &self.f, |i| i)?;
            self.f_valid = true;
        }
        if !self.jac_valid {
            sys.jacobian(self.t, &self.y, &self.f, &mut self.jac);
            match (sys.second_order_block(), &mut self.block) {
                (Some(b), Some(mine)) => mine.clone_from(b),
                (Some(b), mine) => *mine = Some(b.clone()),
                (None, mine) => *mine = None,
            }
            self.stats.jacobians += 1;
            self.check_jacobian()?;
            self.jac_valid = true;
        }
        loop {
            let trial = Trial::new(&self.settings, self.h, self.t, t_limit)?;
            let (t, h) = (trial.t, trial.h);
            if !self.factor(h) {
                // 1/(hγ) is an eigenvalue of A (a fast unstable mode): a smaller step moves it away
                self.stats.rejected += 1;
                self.h = h * self.settings.singular_shrink;
                continue;
            }
            let tab = self.tab;
            let hg = h * GAMMA;
            let c_h: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| tab.c[i][j] / h));
            for i in 0..4 {
                // stage derivative at y + Σ a_ij·u_j
                let fs: &[f64] = if i == 0 {
                    &self.f
                } else {
                    self.y_stage.copy_from_slice(&self.y);
                    for j in 0..i {
                        axpy(&mut self.y_stage, tab.a[i][j], &self.u[j]);
                    }
                    sys.rhs(t + tab.alpha[i] * h, &self.y_stage, &mut self.f_stage);
                    self.stats.rhs_evaluations += 1;
                    &self.f_stage
                };
                // right-hand side f + Σ (c_ij/h)·u_j, then the solve (explicit rows: ×hγ)
                let (done, rest) = self.u.split_at_mut(i);
                let ui = &mut rest[0];
                ui.copy_from_slice(fs);
                for (j, uj) in done.iter().enumerate() {
                    axpy(ui, c_h[i][j], uj);
                }
                for (s, &r) in self.small.iter_mut().zip(&self.implicit) {
                    *s = ui[r];
                }
                for x in ui.iter_mut() {
                    *x *= hg;
                }
                self.solve(hg);
                let ui = &mut self.u[i];
                for (s, &r) in self.small.iter().zip(&self.implicit) {
                    ui[r] = *s;
                }
            }
            // new point and error estimate
            self.y_new.copy_from_slice(&self.y);
            self.f_stage.fill(0.0);
            for j in 0..4 {
                axpy(&mut self.y_new, tab.m[j], &self.u[j]);
                axpy(&mut self.f_stage, tab.m_err[j], &self.u[j]);
            }
            let finite = self.y_new.iter().all(|v| v.is_finite());
            let e = &self.f_stage;
            let mut err = error_norm(&self.settings, &self.y, &self.y_new, |r| e[r]);
            if finite && err <= 1.0 {
                sys.rhs(t + h, &self.y_new, &mut self.f_new);
                self.stats.rhs_evaluations += 1;
                if self.f_new.iter().any(|v| !v.is_finite()) {
                    err = f64::INFINITY;
                }
            }
            // embedded order 2: the estimate scales with h³
            match trial.judge(&self.settings, 3.0, err, finite, &mut self.h, &mut self.stats) {
                Verdict::Accepted => {}
                Verdict::Rejected => continue,
                Verdict::Diverged => {
                    let i = self.y_new.iter().chain(&self.f_new).position(|v| !v.is_finite()).unwrap_or(0) % n;
                    return Err(StepError::NotFinite { t, index: i });
                }
            }
            std::mem::swap(&mut self.y_old, &mut self.y);
            std::mem::swap(&mut self.y, &mut self.y_new);
            std::mem::swap(&mut self.f_old, &mut self.f);
            std::mem::swap(&mut self.f, &mut self.f_new);
            self.t_old = t;
            self.h_old = h;
            let end = trial.end();
            self.t = end.t();
            self.jac_valid = false;
            return Ok(end);
        }
    }

    /// The state at time `t` inside the last accepted step (cubic Hermite interpolant).
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        if self.h_old <= 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let h = self.h_old;
        let th = ((t - self.t_old) / h).clamp(0.0, 1.0);
        let (a, b) = (1.0 - th, th * (th - 1.0));
        for (i, o) in out.iter_mut().enumerate() {
            let (y0, y1) = (self.y_old[i], self.y[i]);
            *o = a * y0
                + th * y1
                + b * ((1.0 - 2.0 * th) * (y1 - y0) + (th - 1.0) * h * self.f_old[i] + th * h * self.f[i]);
        }
    }

    /// Restarts from a new point (after an event or a change of the equations).
    pub fn reset(&mut self, t: f64, y: &[f64]) {
        self.t = t;
        self.y.copy_from_slice(y);
        self.f_valid = false;
        self.jac_valid = false;
    }

    /// Start of the last accepted step.
    pub fn last_step_start(&self) -> f64 {
        self.t_old
    }
}

/// The position columns' term of the rows after the positions: `rows[r] += hγ·J[first + r, ..m]·r_p`
/// (`jac` row-major with `k` columns, the positions its first `m`), summed in column order.
#[inline]
fn add_position_columns(jac: &[f64], k: usize, first: usize, rp: &[f64], rows: &mut [f64], hg: f64) {
    let m = rp.len();
    for (r, x) in rows.iter_mut().enumerate() {
        let row = &jac[(first + r) * k..(first + r) * k + m];
        let mut s = 0.0;
        for (a, b) in row.iter().zip(rp) {
            s += a * b;
        }
        *x += hg * s;
    }
}

/// The positions from the solved velocities: `k_p = hγ·(r_p + k_v)` for the first `m` entries.
#[inline]
fn positions_from_velocities(small: &mut [f64], m: usize, hg: f64) {
    let (rp, rs) = small.split_at_mut(m);
    for (p, v) in rp.iter_mut().zip(rs.iter()) {
        *p = hg * (*p + v);
    }
}

/// y += a·x.
#[inline]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

impl<S: LinearlyImplicit> Stepper<S> for RosW {
    fn t(&self) -> f64 {
        self.t
    }
    fn y(&self) -> &[f64] {
        &self.y
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
    fn step(&mut self, sys: &mut S, t_limit: f64) -> Result<StepEnd, StepError> {
        RosW::step(self, sys, t_limit)
    }
    fn dense(&self, t: f64, out: &mut [f64]) {
        RosW::dense(self, t, out)
    }
    fn reset(&mut self, sys: &S, t: f64, y: &[f64]) {
        let implicit = sys.implicit_states();
        if implicit != self.implicit || sys.second_order() != self.m {
            self.set_implicit(implicit, sys.second_order());
        }
        RosW::reset(self, t, y)
    }
    fn last_step_start(&self) -> f64 {
        RosW::last_step_start(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::OdeSystem;

    /// y1' = y2, y2' = −w²·y1 − 2ζw·y2, plus a stiff decaying state y3' = −λ(y3 − cos y1).
    /// `scale` multiplies the Jacobian handed to the method (0: explicit; 1: exact).
    struct Stiff {
        w: f64,
        zeta: f64,
        lambda: f64,
        scale: f64,
        implicit: Vec<usize>,
        /// Leading implicit states eliminated as positions.
        m: usize,
    }
    impl OdeSystem for Stiff {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -self.w * self.w * y[0] - 2.0 * self.zeta * self.w * y[1];
            dy[2] = -self.lambda * (y[2] - y[0].cos());
        }
    }
    impl LinearlyImplicit for Stiff {
        fn implicit_states(&self) -> Vec<usize> {
            self.implicit.clone()
        }
        fn second_order(&self) -> usize {
            self.m
        }
        fn jacobian(&mut self, _t: f64, y: &[f64], _f: &[f64], jac: &mut [f64]) {
            let full = [
                [0.0, 1.0, 0.0],
                [-self.w * self.w, -2.0 * self.zeta * self.w, 0.0],
                [-self.lambda * y[0].sin(), 0.0, -self.lambda],
            ];
            let k = self.implicit.len();
            for (a, &i) in self.implicit.iter().enumerate() {
                for (b, &j) in self.implicit.iter().enumerate() {
                    jac[a * k + b] = self.scale * full[i][j];
                }
            }
        }
    }

    /// Tolerances so loose that every step is accepted: steps of h (and a last one to the end).
    fn fixed_step(h: f64) -> StepSettings {
        StepSettings { rtol: 1e9, atol: vec![1e9; 3], h_max: h, h_initial: h, ..Default::default() }
    }

    fn fixed_step_error(sys: &mut Stiff, h: f64, t_end: f64, reference: &[f64]) -> f64 {
        let mut ig = RosW::new(fixed_step(h), 0.0, &[1.0, 0.0, 1.0], sys.implicit_states(), sys.m);
        while ig.t < t_end - 1e-12 {
            ig.step(sys, t_end).unwrap();
        }
        (0..3).map(|i| (ig.y[i] - reference[i]).abs()).fold(0.0, f64::max)
    }

    fn reference(sys: &mut Stiff, t_end: f64) -> Vec<f64> {
        let settings = StepSettings { rtol: 1e-13, atol: vec![1e-15; 3], h_min: 1e-16, ..Default::default() };
        let mut ig = RosW::new(settings, 0.0, &[1.0, 0.0, 1.0], vec![0, 1, 2], 0);
        let scale = sys.scale;
        sys.scale = 1.0;
        while ig.t < t_end {
            ig.step(sys, t_end).unwrap();
        }
        sys.scale = scale;
        ig.y.clone()
    }

    /// The W property: third order whatever the Jacobian (exact, halved, or none at all).
    #[test]
    fn third_order_for_any_jacobian() {
        let cases = [
            (1.0, vec![0, 1, 2], 0),
            (1.0, vec![0, 1, 2], 1),
            (0.5, vec![0, 1, 2], 1),
            (1.0, vec![2], 0),
            (0.0, vec![], 0),
        ];
        for (scale, implicit, m) in cases {
            let mut sys = Stiff { w: 3.0, zeta: 0.05, lambda: 2.0, scale, implicit, m };
            let r = reference(&mut sys, 2.0);
            let e1 = fixed_step_error(&mut sys, 0.02, 2.0, &r);
            let e2 = fixed_step_error(&mut sys, 0.01, 2.0, &r);
            let e3 = fixed_step_error(&mut sys, 0.005, 2.0, &r);
            let p1 = (e1 / e2).log2();
            let p2 = (e2 / e3).log2();
            // asymptotic order 3: observed 2.7–3.3 on these steps
            assert!((2.7..3.4).contains(&p1) && (2.7..3.4).contains(&p2), "scale {scale}: orders {p1}, {p2}");
        }
    }

    /// A stiff component (λ = 10⁷) treated implicitly does not limit the step: steps stay set by
    /// the slow oscillator, and the stiff state follows its quasi-static value cos(y1).
    #[test]
    fn stiff_state_does_not_limit_the_step() {
        let mut sys = Stiff { w: 3.0, zeta: 0.0, lambda: 1e7, scale: 1.0, implicit: vec![2], m: 0 };
        let settings = StepSettings { atol: vec![1e-9; 3], h_max: 1.0, ..Default::default() };
        let mut ig = RosW::new(settings, 0.0, &[1.0, 0.0, 1.0], sys.implicit_states(), sys.m);
        while ig.t < 10.0 {
            ig.step(&mut sys, 10.0).unwrap();
        }
        let exact = (3.0 * 10.0f64).cos();
        assert!((ig.y[0] - exact).abs() < 1e-4, "{} vs {exact}", ig.y[0]);
        assert!((ig.y[2] - ig.y[0].cos()).abs() < 1e-6);
        // explicitly, stability alone would need 10 s · 10⁷ / 3 ≈ 3·10⁷ steps
        assert!(ig.stats.accepted < 20_000, "{:?}", ig.stats);
    }

    #[test]
    fn dense_output_is_third_order_accurate() {
        let mut sys = Stiff { w: 3.0, zeta: 0.0, lambda: 1.0, scale: 1.0, implicit: vec![0, 1, 2], m: 1 };
        let worst = |h: f64, sys: &mut Stiff| {
            let mut ig = RosW::new(fixed_step(h), 0.0, &[1.0, 0.0, 1.0], vec![0, 1, 2], 0);
            let mut out = [0.0; 3];
            let mut w: f64 = 0.0;
            while ig.t < 1.0 - 1e-12 {
                let (t0, y0) = (ig.t, ig.y[0]);
                ig.step(sys, 1.0).unwrap();
                // interpolation error relative to the step's own end points: compare with the
                // exact solution through the step's start
                for j in 1..8 {
                    let s = (ig.t - t0) * j as f64 / 8.0;
                    ig.dense(t0 + s, &mut out);
                    let v0 = {
                        // y1 from (y0, y0') over s for the undamped oscillator
                        let dy0 = ig.dense_start_derivative(0);
                        y0 * (3.0 * s).cos() + dy0 / 3.0 * (3.0 * s).sin()
                    };
                    w = w.max((out[0] - v0).abs());
                }
            }
            w
        };
        let w1 = worst(0.02, &mut sys);
        let w2 = worst(0.01, &mut sys);
        // local interpolation error O(h⁴)
        assert!(w1 < 1e-5 && (w1 / w2).log2() > 3.5, "{w1} {w2}");
    }

    /// A forced oscillator with a state pulled to a time-dependent target:
    /// y1' = y2, y2' = −9·y1 − 0.3·y2 + cos 5t, y3' = −2·(y3 − sin t).
    struct Forced;
    impl OdeSystem for Forced {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -9.0 * y[0] - 0.3 * y[1] + (5.0 * t).cos();
            dy[2] = -2.0 * (y[2] - t.sin());
        }
    }
    impl LinearlyImplicit for Forced {
        fn implicit_states(&self) -> Vec<usize> {
            vec![0, 1, 2]
        }
        fn second_order(&self) -> usize {
            1
        }
        fn jacobian(&mut self, _t: f64, _y: &[f64], _f: &[f64], jac: &mut [f64]) {
            jac.copy_from_slice(&[0.0, 1.0, 0.0, -9.0, -0.3, 0.0, 0.0, 0.0, -2.0]);
        }
    }

    /// A time-dependent right-hand side: the stages at t + α_i·h keep order 3 (with every
    /// stage at t + h, as for an autonomous system, it falls to 1).
    #[test]
    fn third_order_for_a_time_dependent_system() {
        let run = |h: f64, rtol: f64, h_max: f64| {
            let settings = StepSettings {
                rtol,
                atol: vec![rtol * 1e-2; 3],
                h_max,
                h_min: 1e-16,
                h_initial: h,
                ..Default::default()
            };
            let mut ig = RosW::new(settings, 0.0, &[1.0, 0.0, 0.0], Forced.implicit_states(), 1);
            while ig.t < 2.0 - 1e-12 {
                ig.step(&mut Forced, 2.0).unwrap();
            }
            ig.y.clone()
        };
        let reference = run(1e-6, 1e-13, 1e-3);
        let e: Vec<f64> = [0.02, 0.01, 0.005]
            .iter()
            .map(|&h| run(h, 1e9, h).iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
            .collect();
        let (p1, p2) = ((e[0] / e[1]).log2(), (e[1] / e[2]).log2());
        assert!((2.7..3.4).contains(&p1) && (2.7..3.4).contains(&p2), "orders {p1}, {p2} (errors {e:?})");
    }

    /// Two modes q (stiff, 300 and 3 000 rad/s) with a contact-like rank-one coupling
    /// u·(p_q·q + p_v·v), a coupling `g` between their velocities (a gyroscopic term, which the
    /// structured block may leave out), and one border state z (a race): z' = −λz + a·q + b·v.
    struct Modal {
        g: f64,
        /// Offer the structured block (which leaves out `g`).
        offer: bool,
        block: SecondOrderBlock,
    }
    const W2: [f64; 2] = [9e4, 9e6];
    const CD: [f64; 2] = [3.0, 30.0];
    const U: [f64; 2] = [1.0, -0.5];
    const PQ: [f64; 2] = [-2e6, 1e6];
    const PV: [f64; 2] = [-40.0, 20.0];
    impl OdeSystem for Modal {
        fn dim(&self) -> usize {
            5
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            let (q, v, z) = ([y[0], y[1]], [y[2], y[3]], y[4]);
            let s = PQ[0] * q[0] + PQ[1] * q[1] + PV[0] * v[0] + PV[1] * v[1];
            dy[0] = v[0];
            dy[1] = v[1];
            dy[2] = -W2[0] * q[0] - CD[0] * v[0] + U[0] * s + self.g * v[1] + 50.0 * z;
            dy[3] = -W2[1] * q[1] - CD[1] * v[1] + U[1] * s - self.g * v[0] - 20.0 * z;
            dy[4] = -1e4 * z + 3.0 * q[0] - 2.0 * v[1] + 1.0;
        }
    }
    impl LinearlyImplicit for Modal {
        fn implicit_states(&self) -> Vec<usize> {
            (0..5).collect()
        }
        fn second_order(&self) -> usize {
            2
        }
        fn jacobian(&mut self, _t: f64, _y: &[f64], _f: &[f64], jac: &mut [f64]) {
            let rows = [
                [0.0, 0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 1.0, 0.0],
                [-W2[0] + U[0] * PQ[0], U[0] * PQ[1], -CD[0] + U[0] * PV[0], U[0] * PV[1] + self.g, 50.0],
                [U[1] * PQ[0], -W2[1] + U[1] * PQ[1], U[1] * PV[0] - self.g, -CD[1] + U[1] * PV[1], -20.0],
                [3.0, 0.0, 0.0, -2.0, -1e4],
            ];
            for i in 0..5 {
                jac[i * 5..(i + 1) * 5].copy_from_slice(&rows[i]);
            }
            self.block.clear(2);
            self.block.dq.copy_from_slice(&[-W2[0], -W2[1]]);
            self.block.dv.copy_from_slice(&[-CD[0], -CD[1]]);
            self.block.push(&U, false, &PQ);
            self.block.push(&U, true, &PV);
        }
        fn second_order_block(&self) -> Option<&SecondOrderBlock> {
            self.offer.then_some(&self.block)
        }
    }

    fn run_modal(sys: &mut Modal, settings: StepSettings, t_end: f64) -> (Vec<f64>, StepStats) {
        let mut ig = RosW::new(settings, 0.0, &[1e-4, -2e-5, 0.0, 0.01, 0.0], (0..5).collect(), 2);
        while ig.t < t_end {
            ig.step(sys, t_end).unwrap();
        }
        (ig.y.clone(), ig.stats)
    }

    /// With nothing left out the block is the Jacobian itself: the structured solve takes the
    /// same adaptive steps as the dense one, to round-off.
    #[test]
    fn structured_solve_is_the_dense_solve_of_the_same_jacobian() {
        let settings = StepSettings { rtol: 1e-6, atol: vec![1e-9; 5], h_max: 1e-3, ..Default::default() };
        let mut dense = Modal { g: 0.0, offer: false, block: SecondOrderBlock::default() };
        let mut structured = Modal { g: 0.0, offer: true, block: SecondOrderBlock::default() };
        let (yd, sd) = run_modal(&mut dense, settings.clone(), 0.02);
        let (ys, ss) = run_modal(&mut structured, settings, 0.02);
        assert_eq!((sd.accepted, sd.rejected), (ss.accepted, ss.rejected));
        assert!(sd.accepted > 20, "{sd:?}");
        for i in 0..5 {
            assert!((yd[i] - ys[i]).abs() <= 1e-9 * yd[i].abs().max(1e-6), "state {i}: {} against {}", yd[i], ys[i]);
        }
    }

    /// With the velocity coupling left out of the block (a W-method's other approximation of
    /// the Jacobian), fixed steps keep third order.
    #[test]
    fn a_block_that_leaves_out_a_coupling_keeps_third_order() {
        let reference = {
            let settings = StepSettings { rtol: 1e-12, atol: vec![1e-16; 5], h_min: 1e-16, ..Default::default() };
            run_modal(&mut Modal { g: 300.0, offer: false, block: SecondOrderBlock::default() }, settings, 0.01).0
        };
        let fixed =
            |h: f64| StepSettings { rtol: 1e9, atol: vec![1e9; 5], h_max: h, h_initial: h, ..Default::default() };
        let e: Vec<f64> = [2e-4, 1e-4, 5e-5]
            .iter()
            .map(|&h| {
                let mut sys = Modal { g: 300.0, offer: true, block: SecondOrderBlock::default() };
                let y = run_modal(&mut sys, fixed(h), 0.01).0;
                (0..4).map(|i| (y[i] - reference[i]).abs() / reference[i].abs().max(1e-7)).fold(0.0, f64::max)
            })
            .collect();
        let (p1, p2) = ((e[0] / e[1]).log2(), (e[1] / e[2]).log2());
        assert!((2.6..3.5).contains(&p1) && (2.6..3.5).contains(&p2), "orders {p1}, {p2} (errors {e:?})");
    }

    impl RosW {
        fn dense_start_derivative(&self, i: usize) -> f64 {
            self.f_old[i]
        }
    }
}
