//! Complex modal analysis at a spin speed.
//!
//! The state-space form of M q̈ + (C + ΩG) q̇ + K q = 0 with x = (q, q̇):
//!
//!   ẋ = A x,   A = [[0, I], [−M⁻¹K, −M⁻¹(C + ΩG)]]
//!
//! gives eigenvalues λ = −ζωn ± i ωd. Large rotors are first projected (Ritz) onto their
//! undamped non-rotating modes, which keeps the low modes accurate (checked against the full
//! problem in the tests) and makes a Campbell diagram of a 100-element rotor fast.

use faer::{c64, Mat};

use crate::error::AnalysisError;
use crate::linalg::symmetric_generalized_eigen;
use crate::model::rotor::{Attachment, RotorMatrices};

/// Whirl direction of a mode relative to the spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Whirl {
    /// The orbit turns with the spin.
    Forward,
    /// The orbit turns against the spin.
    Backward,
    /// No spin, or a straight-line (planar) orbit.
    None,
}

impl Whirl {
    pub fn as_str(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::None => "none",
        }
    }
}

/// Complex amplitudes of a mode at each node (x and y), largest translation scaled to 1.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    pub x: Vec<c64>,
    pub y: Vec<c64>,
}

/// One mode at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Eigenvalue λ (1/s).
    pub eigenvalue: c64,
    /// Undamped natural frequency ωn = |λ|, rad/s (0 for a rigid-body mode).
    pub natural_frequency: f64,
    /// Damped natural frequency ωd = Im λ, rad/s.
    pub damped_frequency: f64,
    /// ζ = −Re λ / |λ| (`None` for rigid-body modes).
    pub damping_ratio: Option<f64>,
    /// Logarithmic decrement 2πζ/√(1 − ζ²) (`None` for rigid-body and overdamped modes).
    pub log_dec: Option<f64>,
    /// Whirl direction.
    pub whirl: Whirl,
    /// A zero-frequency rigid-body mode of a free (unsupported) rotor.
    pub rigid_body: bool,
    /// A real (non-oscillating) eigenvalue.
    pub overdamped: bool,
    /// Mode shape, when asked for.
    pub shape: Option<ModeShape>,
}

/// How much of the rotor enters the eigenproblem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    /// The full state-space problem (2·n_dof states).
    Full,
    /// Ritz projection on the lowest `modes` undamped modes (non-rotating, supports at the
    /// reference speed).
    Modal { modes: usize },
    /// Full up to 200 DOF, else the lowest max(60, 4·requested) modes.
    Auto,
}

/// Settings of a modal analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSettings {
    /// Number of modes to report (lowest natural frequencies, rigid-body modes included). Default 12.
    pub num_modes: usize,
    /// Reduction. Default `Auto`.
    pub reduction: Reduction,
    /// Compute mode shapes. Default false.
    pub shapes: bool,
    /// Speed at which the supports enter the Ritz basis, rad/s. Default 0.
    pub reference_speed: f64,
}

impl Default for ModalSettings {
    fn default() -> Self {
        ModalSettings { num_modes: 12, reduction: Reduction::Auto, shapes: false, reference_speed: 0.0 }
    }
}

/// Modes at one speed, sorted by natural frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalResult {
    /// Spin speed Ω, rad/s (signed: negative for clockwise spin).
    pub speed: f64,
    pub modes: Vec<Mode>,
}

/// A prepared modal analysis of one rotor: reduction done once, then any number of speeds.
pub struct ModalAnalysis {
    system: RotorMatrices,
    settings: ModalSettings,
    /// Scale of the largest frequency, √max(Kᵢᵢ/Mᵢᵢ), rad/s (for the rigid-body threshold).
    omega_max: f64,
}

impl ModalAnalysis {
    /// Prepares the analysis (assembling the Ritz basis if the settings ask for one).
    pub fn new(matrices: &RotorMatrices, settings: ModalSettings) -> Result<Self, AnalysisError> {
        let n = matrices.n_dof();
        let reduce_to = match settings.reduction {
            Reduction::Full => None,
            Reduction::Modal { modes } => Some(modes),
            Reduction::Auto if n <= 200 => None,
            Reduction::Auto => Some((4 * settings.num_modes).max(60)),
        };
        let system = match reduce_to {
            Some(modes) if modes < n => {
                let k = matrices.stiffness_at(settings.reference_speed);
                let ksym = Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
                let m = matrices.mass_at(settings.reference_speed);
                let (_, phi) = symmetric_generalized_eigen(ksym.as_ref(), m.as_ref())?;
                let basis = phi.subcols(0, modes).to_owned();
                matrices.reduce(basis)
            }
            _ => matrices.clone(),
        };
        let n = system.n_dof();
        let k = system.stiffness_at(settings.reference_speed);
        let m = system.mass_at(settings.reference_speed);
        let ratio = (0..n).map(|i| k[(i, i)].abs() / m[(i, i)]).fold(0.0f64, f64::max);
        Ok(ModalAnalysis { system, settings, omega_max: ratio.sqrt() })
    }

    /// Size of the eigenproblem (generalised coordinates).
    pub fn n_coordinates(&self) -> usize {
        self.system.n_dof()
    }

    /// Modes at spin speed Ω (rad/s).
    ///
    /// The state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] (C including ΩG and the supports) is
    /// balanced by a diagonal similarity (Parlett–Reinsch, powers of two, as LAPACK's `gebal`)
    /// before the eigen-solve: unbalanced, the low modes of a fine mesh lose digits to the
    /// large entries of M⁻¹K. Checked against 40-digit arithmetic and ROSS in the tests.
    pub fn at_speed(&self, speed: f64) -> Result<ModalResult, AnalysisError> {
        use faer::linalg::solvers::Solve;
        let sys = &self.system;
        let n = sys.n_dof();
        let k = sys.stiffness_at(speed);
        let mut c = sys.damping_at(speed);
        for i in 0..n {
            for j in 0..n {
                c[(i, j)] += speed * sys.gyroscopic[(i, j)];
            }
        }
        let llt = crate::linalg::mass_cholesky(sys.mass_at(speed).as_ref())?;
        let mut mk = k;
        let mut mc = c;
        llt.solve_in_place(mk.as_mut());
        llt.solve_in_place(mc.as_mut());
        let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mc[(i, j)];
            }
        }
        if (0..2 * n).any(|i| (0..2 * n).any(|j| !a[(i, j)].is_finite())) {
            return Err(AnalysisError::Invalid(format!("the state matrix is not finite at speed {speed} rad/s")));
        }
        let d = crate::linalg::balance(&mut a);
        let evd = a.eigen().map_err(|_| AnalysisError::EigenNoConvergence { what: "state-space eigenproblem" })?;
        let s = evd.S().column_vector();
        let u = evd.U();

        // rigid-body modes of a free rotor come out at |λ| ~ √ε·ω_max; only as many as the
        // supports leave free are accepted as such
        let free = self.free_rigid_dofs(speed);
        let zero_tol = 1e-5 * self.omega_max;
        let mut candidates: Vec<(f64, usize)> = Vec::new();
        let mut lams: Vec<Option<c64>> = Vec::with_capacity(2 * n);
        for i in 0..2 * n {
            let lam = s[i];
            if lam.norm() <= zero_tol {
                candidates.push((lam.norm(), i));
            }
            lams.push(Some(lam));
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let rigid_idx: Vec<usize> = candidates.iter().take(2 * free).map(|c| c.1).collect();
        let mut modes = Vec::new();
        for (i, lam) in lams.iter().enumerate() {
            let Some(lam) = *lam else { continue };
            if rigid_idx.contains(&i) || lam.im < 0.0 {
                continue;
            }
            // undo the balancing: x = D y
            let q: Vec<c64> = (0..n).map(|r| u[(r, i)] * d[r]).collect();
            modes.push(self.make_mode(lam, &q, speed));
        }
        for _ in 0..rigid_idx.len().div_ceil(2) {
            modes.push(Mode {
                eigenvalue: c64::new(0.0, 0.0),
                natural_frequency: 0.0,
                damped_frequency: 0.0,
                damping_ratio: None,
                log_dec: None,
                whirl: Whirl::None,
                rigid_body: true,
                overdamped: false,
                shape: None,
            });
        }
        modes.sort_by(|a, b| {
            a.natural_frequency
                .total_cmp(&b.natural_frequency)
                .then(a.damped_frequency.total_cmp(&b.damped_frequency))
                .then(a.eigenvalue.re.total_cmp(&b.eigenvalue.re))
        });
        modes.truncate(self.settings.num_modes);
        Ok(ModalResult { speed, modes })
    }

    /// Rigid-body DOF that the supports leave free: the nullity of Tᵀ K_s,sym T, with T the
    /// rigid-body motions of the shaft (x, y, θx, θy about mid-length) and the translations of
    /// each pedestal, and K_s the supports alone (the shaft's own stiffness has these motions in
    /// its null space exactly).
    fn free_rigid_dofs(&self, speed: f64) -> usize {
        let sys = &self.system;
        let z = &sys.node_z;
        let zc = 0.5 * (z[0] + z[z.len() - 1]);
        let len = (z[z.len() - 1] - z[0]).max(1e-3);
        let nr = 4 + 2 * sys.n_pedestals;
        // motion of an attachment's (x, y) for each rigid/pedestal coordinate
        let rows = |a: Attachment| -> [Vec<f64>; 2] {
            let mut rx = vec![0.0; nr];
            let mut ry = vec![0.0; nr];
            match a {
                Attachment::Node(n) => {
                    let d = (z[n] - zc) / len;
                    rx[0] = 1.0;
                    rx[3] = d;
                    ry[1] = 1.0;
                    ry[2] = -d;
                }
                Attachment::Pedestal(p) => {
                    rx[4 + 2 * p] = 1.0;
                    ry[4 + 2 * p + 1] = 1.0;
                }
            }
            [rx, ry]
        };
        let mut r = Mat::<f64>::zeros(nr, nr);
        for s in &sys.supports {
            let k = s.stiffness(speed);
            let ks = [[k[0][0], 0.5 * (k[0][1] + k[1][0])], [0.5 * (k[0][1] + k[1][0]), k[1][1]]];
            let mut t = rows(s.at);
            if let Some(p) = s.to {
                let tb = rows(Attachment::Pedestal(p));
                for axis in 0..2 {
                    for j in 0..nr {
                        t[axis][j] -= tb[axis][j];
                    }
                }
            }
            for i in 0..nr {
                for j in 0..nr {
                    for a in 0..2 {
                        for b in 0..2 {
                            r[(i, j)] += t[a][i] * ks[a][b] * t[b][j];
                        }
                    }
                }
            }
        }
        let Ok((w, _)) = crate::linalg::symmetric_eigen(r.as_ref()) else { return 0 };
        let wmax = w.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        if wmax == 0.0 {
            return nr;
        }
        w.iter().filter(|v| v.abs() <= 1e-12 * wmax).count()
    }

    fn make_mode(&self, lam: c64, q: &[c64], speed: f64) -> Mode {
        let sys = &self.system;
        let nn = sys.node_z.len();
        // physical translations at each node
        let phys = |dof: usize| -> c64 {
            let row = sys.basis_row(dof);
            row.iter().zip(q).fold(c64::new(0.0, 0.0), |acc, (t, v)| acc + *v * *t)
        };
        let x: Vec<c64> = (0..nn).map(|i| phys(4 * i)).collect();
        let y: Vec<c64> = (0..nn).map(|i| phys(4 * i + 1)).collect();
        // orbit angular momentum x ẏ − y ẋ averages to −ωd Im(conj(X) Y) per node
        let mut h = 0.0;
        let mut scale = 0.0;
        for i in 0..nn {
            h += -(x[i].conj() * y[i]).im;
            scale += x[i].norm() * y[i].norm() + 0.5 * (x[i].norm_sqr() + y[i].norm_sqr()) * 1e-3;
        }
        let whirl = if speed == 0.0 || scale == 0.0 || h.abs() <= 1e-3 * scale {
            Whirl::None
        } else if h * speed > 0.0 {
            Whirl::Forward
        } else {
            Whirl::Backward
        };
        let wn = lam.norm();
        let overdamped = lam.im <= 1e-12 * wn;
        let zeta = -lam.re / wn;
        let log_dec = if overdamped || zeta >= 1.0 {
            None
        } else {
            Some(2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt())
        };
        let shape = if self.settings.shapes {
            let amax = x.iter().chain(y.iter()).map(|v| v.norm()).fold(0.0f64, f64::max);
            let (xs, ys) = if amax > 0.0 {
                // rotate so the largest component is real and positive
                let big = *x
                    .iter()
                    .chain(y.iter())
                    .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                    .unwrap_or(&c64::new(1.0, 0.0));
                let f = big.conj() / (big.norm() * amax);
                (x.iter().map(|v| *v * f).collect(), y.iter().map(|v| *v * f).collect())
            } else {
                (x.clone(), y.clone())
            };
            Some(ModeShape { x: xs, y: ys })
        } else {
            None
        };
        Mode {
            eigenvalue: lam,
            natural_frequency: wn,
            damped_frequency: lam.im.max(0.0),
            damping_ratio: Some(if overdamped { zeta.max(1.0) } else { zeta }),
            log_dec,
            whirl,
            rigid_body: false,
            overdamped,
            shape,
        }
    }
}
