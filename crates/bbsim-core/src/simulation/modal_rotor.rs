//! The rotor reduced for time integration: q_phys = Φ q with Φ the undamped modes of the rotor
//! on its linear supports (free–free if it has none) below a cutoff frequency, or the four
//! rigid-body coordinates of a rigid rotor. The supports' coefficients and added mass are
//! those at the speed the rotor is built for (the drop speed).
//!
//!   q̈ = −M⁻¹K q − M⁻¹(C + Ω G) q̇ + M⁻¹Φᵀ f,   M, K, C, G projected on Φ.
//!
//! All matrices are premultiplied by M⁻¹ once, so a right-hand side costs a few small
//! matrix–vector products; forces act at "probes" (nodes where components attach).

use faer::Mat;

use crate::error::AnalysisError;
use crate::linalg::symmetric_generalized_eigen_with;
use crate::model::rotor::RotorMatrices;
use crate::progress::Progress;

use super::row_matrix::{dot, RowMatrix};

/// Reduced rotor matrices, n×n, already multiplied by M⁻¹, by their kept entries
/// ([`RowMatrix`]: dense, or by their entries, as M⁻¹K and a modal M⁻¹C without linear supports).
#[derive(Debug, Clone)]
pub struct ModalRotor {
    /// Number of generalised coordinates.
    pub n: usize,
    /// M⁻¹K (with the linear supports at the speed the rotor was built for).
    pub mk: RowMatrix,
    /// M⁻¹C (shaft damping and supports).
    pub mc: RowMatrix,
    /// M⁻¹G.
    pub mg: RowMatrix,
    /// M⁻¹Φᵀ M r g: the generalised acceleration of gravity.
    pub gravity: Vec<f64>,
    /// Coordinates of a unit rigid translation of the rotor in x and in y (M⁻¹ΦᵀM r).
    pub translation: [Vec<f64>; 2],
    /// Undamped natural frequencies of the kept modes, rad/s (0 for rigid-body modes).
    pub frequencies: Vec<f64>,
    /// Physical (x, y) of each probe node as rows of Φ: `probe_rows[p] = [φx, φy]`.
    pub probe_rows: Vec<[Vec<f64>; 2]>,
    /// M⁻¹Φᵀ for a unit force in x and in y at each probe.
    pub probe_forces: Vec<[Vec<f64>; 2]>,
}

/// Settings of the reduction.
#[derive(Debug, Clone, PartialEq)]
pub struct ReductionSettings {
    /// Keep modes below this frequency, Hz. Default 3000.
    pub max_frequency_hz: f64,
    /// Keep at least this many modes. Default 8.
    pub min_modes: usize,
}

impl Default for ReductionSettings {
    fn default() -> Self {
        ReductionSettings { max_frequency_hz: 3000.0, min_modes: 8 }
    }
}

impl ModalRotor {
    /// Reduces assembled rotor matrices (flexible: modal basis; rigid: already 4 coordinates).
    /// `probes` are the shaft nodes where forces act and positions are read. Linear supports
    /// are included at `speed` (rad/s).
    pub fn new(
        matrices: &RotorMatrices,
        probes: &[usize],
        settings: &ReductionSettings,
        gravity: [f64; 3],
        speed: f64,
    ) -> Result<ModalRotor, AnalysisError> {
        crate::progress::unreported(|p| Self::new_with(matrices, probes, settings, (gravity, speed), p))
    }

    /// [`ModalRotor::new`] (with `gravity` and `speed` as a pair), reporting the fraction done
    /// to `progress` (the eigenproblem is the part that takes time).
    pub fn new_with(
        matrices: &RotorMatrices,
        probes: &[usize],
        settings: &ReductionSettings,
        (gravity, speed): ([f64; 3], f64),
        progress: &mut Progress<'_>,
    ) -> Result<ModalRotor, AnalysisError> {
        let k_full = matrices.stiffness_at(speed);
        let n_full = matrices.n_dof();
        let rigid = matrices.basis.is_some() && n_full <= 4 + 2 * matrices.n_pedestals;
        let (reduced, frequencies) = if rigid {
            (matrices.clone(), vec![0.0; n_full])
        } else {
            let ksym = Mat::from_fn(n_full, n_full, |i, j| 0.5 * (k_full[(i, j)] + k_full[(j, i)]));
            let (w2, phi) =
                symmetric_generalized_eigen_with(ksym.as_ref(), matrices.mass_at(speed).as_ref(), progress)?;
            let wmax = 2.0 * std::f64::consts::PI * settings.max_frequency_hz;
            let keep = w2.iter().filter(|w| **w <= wmax * wmax).count().max(settings.min_modes).min(n_full);
            let freqs: Vec<f64> = w2[..keep].iter().map(|w| w.max(0.0).sqrt()).collect();
            (matrices.reduce(phi.subcols(0, keep).to_owned()), freqs)
        };
        let n = reduced.n_dof();
        let llt = crate::linalg::mass_cholesky(reduced.mass_at(speed).as_ref())?;
        // a rigid translation is found with the structural mass (the supports' added mass acts
        // on the motion relative to their other end, not on the rotor's own weight)
        let llt_structure =
            if reduced.has_added_mass() { Some(crate::linalg::mass_cholesky(reduced.mass.as_ref())?) } else { None };
        use faer::linalg::solvers::Solve;
        let solve = |m: Mat<f64>| -> Mat<f64> {
            let mut x = m;
            llt.solve_in_place(x.as_mut());
            x
        };
        let mk = solve(reduced.stiffness_at(speed));
        let mc = solve(reduced.damping_at(speed));
        let mg = solve(reduced.gyroscopic.clone());
        let g_load = reduced.gravity_load(gravity);
        let gravity_acc = solve(Mat::from_fn(n, 1, |i, _| g_load[i]));
        let unit = |dir: usize| -> Vec<f64> {
            let mut g = [0.0; 3];
            g[dir] = 1.0;
            let l = reduced.gravity_load(g);
            let mut x = Mat::from_fn(n, 1, |i, _| l[i]);
            llt_structure.as_ref().unwrap_or(&llt).solve_in_place(x.as_mut());
            (0..n).map(|i| x[(i, 0)]).collect()
        };
        let translation = [unit(0), unit(1)];
        let mut probe_rows = Vec::new();
        let mut probe_forces = Vec::new();
        for &node in probes {
            let rx = reduced.basis_row(4 * node);
            let ry = reduced.basis_row(4 * node + 1);
            let fx = solve(Mat::from_fn(n, 1, |i, _| rx[i]));
            let fy = solve(Mat::from_fn(n, 1, |i, _| ry[i]));
            probe_forces.push([(0..n).map(|i| fx[(i, 0)]).collect(), (0..n).map(|i| fy[(i, 0)]).collect()]);
            probe_rows.push([rx, ry]);
        }
        progress.set(1.0);
        Ok(ModalRotor {
            n,
            mk: RowMatrix::new(&mk),
            mc: RowMatrix::new(&mc),
            mg: RowMatrix::new(&mg),
            gravity: (0..n).map(|i| gravity_acc[(i, 0)]).collect(),
            translation,
            frequencies,
            probe_rows,
            probe_forces,
        })
    }

    /// Position (x, y) of probe `p` from the coordinates q.
    #[inline]
    pub fn probe_position(&self, p: usize, q: &[f64]) -> [f64; 2] {
        let [rx, ry] = &self.probe_rows[p];
        [dot(rx, q), dot(ry, q)]
    }

    /// Generalised accelerations q̈ for forces already accumulated in `f` (M⁻¹Φᵀf), written
    /// into `acc`: acc = f + gravity − M⁻¹K q − M⁻¹(C + ΩG) q̇.
    #[inline]
    pub fn accelerations(&self, q: &[f64], v: &[f64], spin: f64, acc: &mut [f64]) {
        for (i, a) in acc[..self.n].iter_mut().enumerate() {
            *a += self.gravity[i] - self.mk.row_dot(i, q) - self.mc.row_dot(i, v) - spin * self.mg.row_dot(i, v);
        }
    }

    /// Adds the generalised effect of a force (fx, fy) at probe `p` to `acc`.
    #[inline]
    pub fn add_force(&self, p: usize, f: [f64; 2], acc: &mut [f64]) {
        let [bx, by] = &self.probe_forces[p];
        for i in 0..self.n {
            acc[i] += bx[i] * f[0] + by[i] * f[1];
        }
    }
}

