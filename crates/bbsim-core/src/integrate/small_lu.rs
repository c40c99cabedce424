//! LU factorisation with partial pivoting of a small dense matrix, in place, on buffers the
//! caller owns (the iteration matrix of a linearly implicit step: tens of rows, refactored at
//! every step, where a general library's setup costs more than the arithmetic).

/// A zero (or non-finite) pivot: the matrix is singular to working precision at this column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("singular matrix: no usable pivot in column {index}")]
pub struct SingularPivot {
    pub index: usize,
}

/// PA = LU of a k×k row-major matrix, stored in place (unit lower L below the diagonal).
#[derive(Debug, Clone, Default)]
pub struct SmallLu {
    k: usize,
    lu: Vec<f64>,
    pivots: Vec<usize>,
    /// 1/U_ii.
    inv_diag: Vec<f64>,
}

impl SmallLu {
    /// Room for k×k matrices.
    pub fn new(k: usize) -> Self {
        SmallLu { k, lu: vec![0.0; k * k], pivots: vec![0; k], inv_diag: vec![0.0; k] }
    }

    /// Order k.
    pub fn order(&self) -> usize {
        self.k
    }

    /// The matrix buffer (row-major k×k) to fill before [`factor`](Self::factor).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.lu
    }

    /// Factors the matrix in the buffer (Doolittle, partial pivoting by rows).
    pub fn factor(&mut self) -> Result<(), SingularPivot> {
        let k = self.k;
        let a = &mut self.lu;
        for col in 0..k {
            let mut p = col;
            let mut best = a[col * k + col].abs();
            for r in col + 1..k {
                let v = a[r * k + col].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(SingularPivot { index: col });
            }
            self.pivots[col] = p;
            if p != col {
                for j in 0..k {
                    a.swap(col * k + j, p * k + j);
                }
            }
            let inv = 1.0 / a[col * k + col];
            self.inv_diag[col] = inv;
            let (upper, lower) = a.split_at_mut((col + 1) * k);
            let pivot_row = &upper[col * k + col + 1..col * k + k];
            for r in 0..k - col - 1 {
                let row = &mut lower[r * k..(r + 1) * k];
                let l = row[col] * inv;
                row[col] = l;
                if l != 0.0 {
                    for (x, u) in row[col + 1..].iter_mut().zip(pivot_row) {
                        *x -= l * u;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place (`b` becomes x), with A as last factored.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let k = self.k;
        let a = &self.lu;
        for i in 0..k {
            b.swap(i, self.pivots[i]);
        }
        for i in 0..k {
            let s = dot(&a[i * k..i * k + i], &b[..i]);
            b[i] -= s;
        }
        for i in (0..k).rev() {
            let s = dot(&a[i * k + i + 1..(i + 1) * k], &b[i + 1..]);
            b[i] = (b[i] - s) * self.inv_diag[i];
        }
    }
}

/// Dot product with four partial sums (vectorisable; a fixed order, so deterministic).
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // zero leading pivot: fails without row exchanges
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0];
        let x = [1.0, -2.0, 0.5];
        let b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum()).collect();
        let mut lu = SmallLu::new(3);
        lu.matrix_mut().copy_from_slice(&a);
        lu.factor().unwrap();
        let mut s = b.clone();
        lu.solve_in_place(&mut s);
        for i in 0..3 {
            assert!((s[i] - x[i]).abs() < 1e-14, "{s:?}");
        }
    }

    #[test]
    fn every_order_matches_faer() {
        for k in 1..=40 {
            check_against_faer(k, 99 + k as u64);
        }
    }

    fn check_against_faer(k: usize, seed0: u64) {
        let mut seed = seed0;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let a: Vec<f64> = (0..k * k).map(|_| rnd()).collect();
        let b: Vec<f64> = (0..k).map(|_| rnd()).collect();
        let mut lu = SmallLu::new(k);
        lu.matrix_mut().copy_from_slice(&a);
        lu.factor().unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x);
        let m = faer::Mat::from_fn(k, k, |i, j| a[i * k + j]);
        let rhs = faer::Mat::from_fn(k, 1, |i, _| b[i]);
        use faer::linalg::solvers::Solve;
        let xf = m.partial_piv_lu().solve(&rhs);
        // residual of our solution, relative to |A|·|x| + |b|
        for i in 0..k {
            let r: f64 = (0..k).map(|j| a[i * k + j] * x[j]).sum::<f64>() - b[i];
            let scale: f64 = (0..k).map(|j| (a[i * k + j] * x[j]).abs()).sum::<f64>() + b[i].abs();
            assert!(r.abs() < 1e-12 * scale, "order {k}, row {i}: residual {r}");
            assert!((x[i] - xf[(i, 0)]).abs() < 1e-8 * (1.0 + xf[(i, 0)].abs()), "order {k}, row {i}");
        }
    }

    #[test]
    fn singular_matrix_names_the_column() {
        let mut lu = SmallLu::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert_eq!(lu.factor(), Err(SingularPivot { index: 1 }));
    }
}
