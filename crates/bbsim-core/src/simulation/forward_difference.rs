//! A forward-difference Jacobian of a small fixed-size function, for the sub-models whose
//! derivatives are differenced ([`super::placed_amb`]). Its own module, so that the sub-models
//! need not import the drop system's Jacobian assembly ([`super::jacobian`]), which imports them.

/// Forward-difference Jacobian ∂g/∂x (M×N) of `g` at `x0`, with `g0 = g(x0)` and per-input
/// steps `dx` (a zero step leaves its column zero).
pub(super) fn forward_jacobian<const N: usize, const M: usize>(
    x0: [f64; N],
    dx: [f64; N],
    g0: [f64; M],
    mut g: impl FnMut(&[f64; N]) -> [f64; M],
) -> [[f64; N]; M] {
    let mut d = [[0.0; N]; M];
    for j in 0..N {
        if dx[j] == 0.0 {
            continue; // not wanted: left zero
        }
        let mut x = x0;
        x[j] += dx[j];
        let h = x[j] - x0[j];
        let gj = g(&x);
        for i in 0..M {
            d[i][j] = (gj[i] - g0[i]) / h;
        }
    }
    d
}
