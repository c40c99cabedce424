//! A small matrix by rows, for the reduced rotor's M⁻¹K, M⁻¹C and M⁻¹G in the right-hand side:
//! stored dense, or by its kept entries when most are negligible. On mass-normalised undamped
//! modes of a rotor without linear supports M⁻¹K = diag(ω²) and a modal damping is diagonal
//! (n entries of n²), while M⁻¹G is full; a right-hand side then costs n + n + n² products
//! instead of 3·n².

use faer::Mat;

/// Entries at most this fraction of the matrix's largest magnitude are negligible: the round-off
/// of the eigen-decomposition (a zero computed as ~1e-17 of the largest entry). A kept stiffness
/// such as a 1 Hz mode's ω² = 39 s⁻² beside a 30 kHz mode's 3.6e10 s⁻² is 1e-9 of it.
pub const NEGLIGIBLE: f64 = 1e-13;

/// A matrix is stored by its kept entries when they are at most this fraction of all entries.
pub const SPARSE_BELOW: f64 = 0.25;

/// A row-major matrix, dense or by its kept entries (this module's `NEGLIGIBLE` and `SPARSE_BELOW`).
#[derive(Debug, Clone, PartialEq)]
pub struct RowMatrix {
    rows: usize,
    cols: usize,
    storage: Storage,
}

#[derive(Debug, Clone, PartialEq)]
enum Storage {
    /// All entries, row-major.
    Dense(Vec<f64>),
    /// Row i's kept entries (column, value) are `entries[start[i]..start[i + 1]]`.
    Sparse { start: Vec<usize>, entries: Vec<(usize, f64)> },
}

impl RowMatrix {
    /// `m`, its negligible entries dropped when that leaves few.
    pub fn new(m: &Mat<f64>) -> Self {
        let (rows, cols) = (m.nrows(), m.ncols());
        let largest = (0..rows).flat_map(|i| (0..cols).map(move |j| (i, j))).fold(0.0f64, |a, (i, j)| a.max(m[(i, j)].abs()));
        let kept = |i: usize, j: usize| m[(i, j)].abs() > NEGLIGIBLE * largest;
        let nnz = (0..rows).flat_map(|i| (0..cols).map(move |j| (i, j))).filter(|&(i, j)| kept(i, j)).count();
        let storage = if (nnz as f64) <= SPARSE_BELOW * (rows * cols) as f64 {
            let mut start = vec![0];
            let mut entries = Vec::with_capacity(nnz);
            for i in 0..rows {
                entries.extend((0..cols).filter(|&j| kept(i, j)).map(|j| (j, m[(i, j)])));
                start.push(entries.len());
            }
            Storage::Sparse { start, entries }
        } else {
            Storage::Dense((0..rows).flat_map(|i| (0..cols).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).collect())
        };
        RowMatrix { rows, cols, storage }
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// Whether it is stored by its kept entries.
    pub fn is_sparse(&self) -> bool {
        matches!(self.storage, Storage::Sparse { .. })
    }

    /// Σ_j a_ij·x_j.
    #[inline]
    pub fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        match &self.storage {
            Storage::Dense(a) => dot(&a[i * self.cols..(i + 1) * self.cols], x),
            Storage::Sparse { start, entries } => entries[start[i]..start[i + 1]].iter().map(|&(j, a)| a * x[j]).sum(),
        }
    }

    /// Calls `f(j, a_ij)` for each stored entry of row i.
    #[inline]
    pub fn for_row(&self, i: usize, mut f: impl FnMut(usize, f64)) {
        match &self.storage {
            Storage::Dense(a) => a[i * self.cols..(i + 1) * self.cols].iter().enumerate().for_each(|(j, &v)| f(j, v)),
            Storage::Sparse { start, entries } => entries[start[i]..start[i + 1]].iter().for_each(|&(j, v)| f(j, v)),
        }
    }

    /// Diagonal entry (i, i) (0 where left out): by index when dense.
    #[inline]
    pub fn diagonal(&self, i: usize) -> f64 {
        match &self.storage {
            Storage::Dense(a) => a[i * self.cols + i],
            Storage::Sparse { .. } => self.get(i, i),
        }
    }

    /// Entry (i, j) (0 where left out).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let mut v = 0.0;
        self.for_row(i, |c, a| {
            if c == j {
                v = a;
            }
        });
        v
    }
}

/// a·x in four independent sums (the additions of one long chain would wait on each other).
#[inline]
pub fn dot(a: &[f64], x: &[f64]) -> f64 {
    let n = a.len().min(x.len());
    let (a, x) = (&a[..n], &x[..n]);
    let mut s = [0.0; 4];
    // chunks of one length: no bounds checks, the same sums in the same order
    let (ca, cx) = (a.chunks_exact(4), x.chunks_exact(4));
    let (ra, rx) = (ca.remainder(), cx.remainder());
    for (p, q) in ca.zip(cx) {
        for k in 0..4 {
            s[k] += p[k] * q[k];
        }
    }
    for (p, q) in ra.iter().zip(rx) {
        s[0] += p * q;
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_what_matters_and_multiplies_as_the_dense_matrix() {
        let diag = Mat::from_fn(5, 5, |i, j| match (i, j) {
            (0, 0) => 4.0e8,
            (1, 1) => -2.5,
            (2, 1) => 1e-9, // 2.5e-18 of the largest: round-off, left out
            (4, 4) => 39.0,
            _ => 0.0,
        });
        let s = RowMatrix::new(&diag);
        assert!(s.is_sparse());
        assert_eq!((s.nrows(), s.ncols()), (5, 5));
        assert_eq!(s.get(1, 1), -2.5);
        assert_eq!(s.get(2, 1), 0.0);
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(s.row_dot(0, &x), 4.0e8);
        assert_eq!(s.row_dot(1, &x), -5.0);
        assert_eq!(s.row_dot(2, &x), 0.0);
        assert_eq!(s.row_dot(4, &x), 195.0);
        let full = Mat::from_fn(5, 5, |i, j| (i * 5 + j) as f64 - 3.0);
        let d = RowMatrix::new(&full);
        assert!(!d.is_sparse());
        for i in 0..5 {
            let expected: f64 = (0..5).map(|j| full[(i, j)] * x[j]).sum();
            assert_eq!(d.row_dot(i, &x), expected);
            assert_eq!(d.get(i, 3), full[(i, 3)]);
        }
    }
}
