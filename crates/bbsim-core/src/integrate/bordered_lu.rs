//! The solve of a bordered system whose leading block is a diagonal plus a low rank,
//!
//! ```text
//! [ D + U·Wᵀ   B ] [x₁]   [b₁]
//! [ C          E ] [x₂] = [b₂],      D n×n diagonal, U and W n×r, B n×o, C o×n, E o×o,
//! ```
//!
//! by the Woodbury identity for R = D + U·Wᵀ, R⁻¹ = D⁻¹ − D⁻¹U·(I + WᵀD⁻¹U)⁻¹·WᵀD⁻¹, and the
//! Schur complement S = E − C·R⁻¹B of the border: x₂ = S⁻¹(b₂ − C·R⁻¹b₁), x₁ = R⁻¹b₁ −
//! R⁻¹B·x₂. Factoring costs O(n·r² + n·r·o + n·o² + r³ + o³) instead of the dense LU's
//! (n + o)³/3, a solve O(n·(r + o)).

use super::small_lu::dot;
use super::{SingularPivot, SmallLu};

/// The factorisation, on buffers it owns; fill them through [`inputs`](Self::inputs).
#[derive(Debug, Clone, Default)]
pub struct BorderedLu {
    n: usize,
    o: usize,
    r: usize,
    /// D's diagonal; after factoring, its inverse.
    d: Vec<f64>,
    /// The r columns of U, one row of n each; after factoring D⁻¹U.
    u: Vec<f64>,
    /// The r columns of W, one row of n each.
    w: Vec<f64>,
    /// The o columns of B, one row of n each; after factoring R⁻¹B.
    b: Vec<f64>,
    /// C, o rows of n.
    c: Vec<f64>,
    /// E, o×o row-major; factored into `schur`.
    e: Vec<f64>,
    cap: SmallLu,
    schur: SmallLu,
    g: Vec<f64>,
}

/// The input buffers of a [`BorderedLu`], to fill before [`BorderedLu::factor`].
pub struct BorderedInputs<'a> {
    /// D's diagonal (n).
    pub d: &'a mut [f64],
    /// U by columns: column j is `u[j·n..(j + 1)·n]`.
    pub u: &'a mut [f64],
    /// W by columns, as U.
    pub w: &'a mut [f64],
    /// B by columns: column c is `b[c·n..(c + 1)·n]`.
    pub b: &'a mut [f64],
    /// C row-major (o rows of n).
    pub c: &'a mut [f64],
    /// E row-major (o×o).
    pub e: &'a mut [f64],
}

impl BorderedLu {
    /// Sizes the buffers for n, o and r and hands them out (their contents are stale).
    pub fn inputs(&mut self, n: usize, o: usize, r: usize) -> BorderedInputs<'_> {
        self.n = n;
        self.o = o;
        self.r = r;
        self.d.resize(n, 0.0);
        self.u.resize(r * n, 0.0);
        self.w.resize(r * n, 0.0);
        self.b.resize(o * n, 0.0);
        self.c.resize(o * n, 0.0);
        self.e.resize(o * o, 0.0);
        self.g.resize(r.max(o), 0.0);
        if self.cap.order() != r {
            self.cap = SmallLu::new(r);
        }
        if self.schur.order() != o {
            self.schur = SmallLu::new(o);
        }
        BorderedInputs {
            d: &mut self.d,
            u: &mut self.u,
            w: &mut self.w,
            b: &mut self.b,
            c: &mut self.c,
            e: &mut self.e,
        }
    }

    /// Order n + o.
    pub fn order(&self) -> usize {
        self.n + self.o
    }

    /// Factors the system filled in. A zero or non-finite entry of D, or a singular
    /// capacitance matrix I + WᵀD⁻¹U or Schur complement, is a [`SingularPivot`] (its index
    /// counts D's entries, then the capacitance's columns, then the border's).
    pub fn factor(&mut self) -> Result<(), SingularPivot> {
        let (n, o, r) = (self.n, self.o, self.r);
        for (i, d) in self.d.iter_mut().enumerate() {
            if *d == 0.0 || !d.is_finite() {
                return Err(SingularPivot { index: i });
            }
            *d = 1.0 / *d;
        }
        for j in 0..r {
            for (x, di) in self.u[j * n..(j + 1) * n].iter_mut().zip(&self.d) {
                *x *= di;
            }
        }
        // the capacitance matrix I + WᵀD⁻¹U
        let cap = self.cap.matrix_mut();
        for a in 0..r {
            for b in 0..r {
                let s = dot(&self.w[a * n..(a + 1) * n], &self.u[b * n..(b + 1) * n]);
                cap[a * r + b] = s + if a == b { 1.0 } else { 0.0 };
            }
        }
        self.cap.factor().map_err(|e| SingularPivot { index: n + e.index })?;
        // R⁻¹B, column by column, and the Schur complement E − C·R⁻¹B
        let mut col = std::mem::take(&mut self.b);
        for c in 0..o {
            self.apply_r_inverse(&mut col[c * n..(c + 1) * n]);
        }
        self.b = col;
        let s = self.schur.matrix_mut();
        for i in 0..o {
            for c in 0..o {
                s[i * o + c] = self.e[i * o + c] - dot(&self.c[i * n..(i + 1) * n], &self.b[c * n..(c + 1) * n]);
            }
        }
        self.schur.factor().map_err(|e| SingularPivot { index: n + r + e.index })
    }

    /// x ← R⁻¹x = D⁻¹x − D⁻¹U·(I + WᵀD⁻¹U)⁻¹·WᵀD⁻¹x, with R as factored.
    fn apply_r_inverse(&mut self, x: &mut [f64]) {
        let (n, r) = (self.n, self.r);
        for (xi, di) in x.iter_mut().zip(&self.d) {
            *xi *= di;
        }
        if r == 0 {
            return;
        }
        for a in 0..r {
            self.g[a] = dot(&self.w[a * n..(a + 1) * n], x);
        }
        self.cap.solve_in_place(&mut self.g[..r]);
        for b in 0..r {
            let gb = self.g[b];
            for (xi, zi) in x.iter_mut().zip(&self.u[b * n..(b + 1) * n]) {
                *xi -= zi * gb;
            }
        }
    }

    /// Solves the factored system in place: `x` holds (b₁, b₂) on entry, (x₁, x₂) on exit.
    pub fn solve_in_place(&mut self, x: &mut [f64]) {
        let (n, o) = (self.n, self.o);
        let (x1, x2) = x.split_at_mut(n);
        self.apply_r_inverse(x1);
        if o == 0 {
            return;
        }
        for (i, x2i) in x2.iter_mut().enumerate() {
            *x2i -= dot(&self.c[i * n..(i + 1) * n], x1);
        }
        self.schur.solve_in_place(x2);
        for (c, x2c) in x2.iter().enumerate() {
            for (xi, yi) in x1.iter_mut().zip(&self.b[c * n..(c + 1) * n]) {
                *xi -= yi * x2c;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bordered solve against the dense LU of the same matrix, on random systems of the
    /// shapes a drop has (the rig's 12 modes and the compressor's 128, two to six bearings or
    /// actuators, a border of 0 to 5 states): the solutions agree to 1e-11 of their size.
    #[test]
    fn matches_the_dense_lu_of_the_same_matrix() {
        let mut seed = 7u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for &(n, o, r) in &[(12, 3, 4), (12, 0, 8), (128, 3, 8), (128, 5, 24), (40, 1, 0), (5, 4, 2)] {
            let mut lu = BorderedLu::default();
            let inp = lu.inputs(n, o, r);
            // D like 1/(hγ) + c_ii + hγ·ω_i²: positive, spread over decades
            for (i, d) in inp.d.iter_mut().enumerate() {
                *d = 1e4 * (1.0 + 10f64.powf(4.0 * i as f64 / n as f64) + rnd());
            }
            for x in inp.u.iter_mut().chain(inp.w.iter_mut()) {
                *x = 30.0 * rnd();
            }
            for x in inp.b.iter_mut().chain(inp.c.iter_mut()) {
                *x = 100.0 * rnd();
            }
            for (i, x) in inp.e.iter_mut().enumerate() {
                *x = rnd() + if i % (o + 1) == 0 { 1e4 } else { 0.0 };
            }
            // the dense matrix
            let k = n + o;
            let mut a = vec![0.0; k * k];
            {
                let inp = lu.inputs(n, o, r);
                for i in 0..n {
                    a[i * k + i] = inp.d[i];
                    for j in 0..n {
                        for t in 0..r {
                            a[i * k + j] += inp.u[t * n + i] * inp.w[t * n + j];
                        }
                    }
                    for c in 0..o {
                        a[i * k + n + c] = inp.b[c * n + i];
                    }
                }
                for i in 0..o {
                    for j in 0..n {
                        a[(n + i) * k + j] = inp.c[i * n + j];
                    }
                    for c in 0..o {
                        a[(n + i) * k + n + c] = inp.e[i * o + c];
                    }
                }
            }
            let rhs: Vec<f64> = (0..k).map(|_| rnd()).collect();
            let mut dense = SmallLu::new(k);
            dense.matrix_mut().copy_from_slice(&a);
            dense.factor().unwrap();
            let mut x_dense = rhs.clone();
            dense.solve_in_place(&mut x_dense);
            lu.factor().unwrap();
            let mut x = rhs.clone();
            lu.solve_in_place(&mut x);
            let size = x_dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..k {
                assert!(
                    (x[i] - x_dense[i]).abs() <= 1e-11 * size,
                    "n {n}, o {o}, r {r}, entry {i}: {} against {}",
                    x[i],
                    x_dense[i]
                );
            }
            // a second right-hand side on the same factorisation
            let mut x2 = rhs.iter().map(|v| 2.0 * v).collect::<Vec<_>>();
            lu.solve_in_place(&mut x2);
            for i in 0..k {
                assert!((x2[i] - 2.0 * x_dense[i]).abs() <= 2e-11 * size);
            }
        }
    }

    #[test]
    fn a_zero_diagonal_entry_is_named() {
        let mut lu = BorderedLu::default();
        let inp = lu.inputs(3, 0, 0);
        inp.d.copy_from_slice(&[1.0, 0.0, 2.0]);
        assert_eq!(lu.factor(), Err(SingularPivot { index: 1 }));
    }
}
