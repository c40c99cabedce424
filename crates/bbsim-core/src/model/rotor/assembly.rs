//! Assembly of the global matrices M, C, K, G (thesis 3.6) and the rigid-rotor reduction.
//!
//! Equation of motion, for DOF vector q (x, y, θx, θy per node):
//!
//!   (M + M_s(Ω)) q̈ + (C + C_s(Ω) + Ω G) q̇ + (K + K_s(Ω)) q = f
//!
//! with K, C the shaft stiffness and damping, K_s, C_s, M_s the linear supports at speed Ω
//! (M_s their added mass).

use faer::Mat;

use super::SetupCost;
use super::{Attachment, LinearSupport, Rotor, RotorKind, ShaftDamping};
use crate::error::AnalysisError;
use crate::linalg::{congruence, symmetric_generalized_eigen_with};
use crate::progress::Progress;

/// Lateral DOF per node: x, y, θx, θy.
pub const DOF_PER_NODE: usize = 4;

/// Assembled rotor matrices in generalised coordinates q, with q_phys = T q (T = identity for the
/// flexible rotor, the rigid-body modes for the rigid rotor).
#[derive(Debug, Clone)]
pub struct RotorMatrices {
    /// Mass M (without the supports' added mass: [`RotorMatrices::mass_at`]).
    pub mass: Mat<f64>,
    /// Shaft stiffness K (without supports).
    pub stiffness: Mat<f64>,
    /// Shaft damping C (without supports).
    pub damping: Mat<f64>,
    /// Gyroscopic matrix G (multiplied by Ω).
    pub gyroscopic: Mat<f64>,
    /// Linear supports, added at each speed.
    pub supports: Vec<LinearSupport>,
    /// T: physical DOF from generalised coordinates; `None` for identity.
    pub basis: Option<Mat<f64>>,
    /// Axial positions of the shaft nodes, m.
    pub node_z: Vec<f64>,
    /// Number of pedestals (2 DOF each, after the 4 DOF per shaft node).
    pub n_pedestals: usize,
    /// Tᵀ M r for a unit translation r in x and in y (for gravity and other inertial loads).
    pub translation_load: [Vec<f64>; 2],
}

fn add_block(target: &mut Mat<f64>, dofs: &[usize], block: &[[f64; 8]; 8]) {
    for (r, &i) in dofs.iter().enumerate() {
        for (c, &j) in dofs.iter().enumerate() {
            target[(i, j)] += block[r][c];
        }
    }
}

impl RotorMatrices {
    /// Assembles the rotor (and reduces it to rigid-body motion if `rotor.kind` is `Rigid`).
    pub fn assemble(rotor: &Rotor) -> Result<RotorMatrices, AnalysisError> {
        crate::progress::unreported(|p| Self::assemble_with(rotor, p))
    }

    /// [`RotorMatrices::assemble`], reporting the fraction done to `progress` (the shaft's
    /// modal damping is the part that takes time). A rotor whose matrices need more memory than
    /// can be allocated is refused first ([`SetupCost::reserve`]).
    pub fn assemble_with(rotor: &Rotor, progress: &mut Progress<'_>) -> Result<RotorMatrices, AnalysisError> {
        let cost = SetupCost::of(rotor);
        cost.reserve()?;
        // the modal damping's eigenproblem, then its sum: their shares of this assembly's time
        let [eigen_end, sum_end] = cost.shares();
        let eigen_share = if sum_end > 0.0 { eigen_end / sum_end } else { 0.5 };
        let nn = rotor.n_nodes();
        let ns = nn * DOF_PER_NODE;
        let np = rotor.pedestals.len();
        let n = ns + 2 * np;
        let mut m = Mat::<f64>::zeros(ns, ns);
        let mut k = Mat::<f64>::zeros(ns, ns);
        let mut g = Mat::<f64>::zeros(n, n);
        let mut c_el = Mat::<f64>::zeros(ns, ns);
        rotor.check_chain().map_err(AnalysisError::Invalid)?;
        let nodes = rotor.element_nodes();
        let mut laid = Vec::with_capacity(rotor.layers.len());
        for (k, l) in rotor.layers.iter().enumerate() {
            let node = nodes.get(l.element).ok_or_else(|| {
                AnalysisError::Invalid(format!("layer {k} lies on element {}, which does not exist", l.element))
            })?;
            laid.push((*node, &l.shaft));
        }
        for (e, el) in nodes.iter().copied().zip(&rotor.elements).chain(laid) {
            let mats = el.matrices();
            let dofs: Vec<usize> = (4 * e..4 * e + 8).collect();
            add_block(&mut m, &dofs, &mats.mass);
            add_block(&mut k, &dofs, &mats.stiffness);
            add_block(&mut g, &dofs, &mats.gyroscopic);
            if el.damping_alpha != 0.0 || el.damping_beta != 0.0 {
                let ce: [[f64; 8]; 8] = std::array::from_fn(|r| {
                    std::array::from_fn(|c| el.damping_alpha * mats.mass[r][c] + el.damping_beta * mats.stiffness[r][c])
                });
                add_block(&mut c_el, &dofs, &ce);
            }
        }
        for cp in &rotor.couplings {
            let mats = cp.matrices();
            let dofs: Vec<usize> = (4 * cp.node..4 * cp.node + 8).collect();
            add_block(&mut m, &dofs, &mats.mass);
            add_block(&mut k, &dofs, &mats.stiffness);
            add_block(&mut g, &dofs, &mats.gyroscopic);
            add_block(&mut c_el, &dofs, &mats.damping);
        }
        for d in &rotor.disks {
            let (dm, dg) = (d.mass_matrix(), d.gyroscopic_matrix());
            for r in 0..4 {
                for c in 0..4 {
                    m[(4 * d.node + r, 4 * d.node + c)] += dm[r][c];
                    g[(4 * d.node + r, 4 * d.node + c)] += dg[r][c];
                }
            }
        }
        for p in &rotor.point_masses {
            m[(4 * p.node, 4 * p.node)] += p.mass_x;
            m[(4 * p.node + 1, 4 * p.node + 1)] += p.mass_y;
        }
        let node_z = rotor.node_positions();
        // shaft damping acts on the rotor only, not on pedestals
        let rotor_damping = match &rotor.damping {
            ShaftDamping::None => Mat::zeros(ns, ns),
            ShaftDamping::Rayleigh { alpha, beta } => Mat::from_fn(ns, ns, |i, j| alpha * m[(i, j)] + beta * k[(i, j)]),
            ShaftDamping::Modal { zeta } => modal_damping(&m, &k, zeta, eigen_share, progress)?,
            ShaftDamping::Supported { .. } => Mat::zeros(ns, ns), // below, with the supports
        };
        let embed = |a: &Mat<f64>| Mat::from_fn(n, n, |i, j| if i < ns && j < ns { a[(i, j)] } else { 0.0 });
        let damping = embed(&(rotor_damping + c_el));
        let mut mass = embed(&m);
        for (i, p) in rotor.pedestals.iter().enumerate() {
            mass[(ns + 2 * i, ns + 2 * i)] += p.mass_x;
            mass[(ns + 2 * i + 1, ns + 2 * i + 1)] += p.mass_y;
        }
        let stiffness = embed(&k);
        let unit = |dir: usize| -> Vec<f64> {
            let cols: Vec<usize> = (0..nn).map(|j| 4 * j + dir).chain((0..np).map(|p| ns + 2 * p + dir)).collect();
            (0..n).map(|i| cols.iter().map(|&j| mass[(i, j)]).sum()).collect()
        };
        let translation_load = [unit(0), unit(1)];
        let mut full = RotorMatrices {
            mass,
            stiffness,
            damping,
            gyroscopic: g,
            supports: rotor.supports.clone(),
            basis: None,
            node_z,
            n_pedestals: np,
            translation_load,
        };
        if let ShaftDamping::Supported { zeta, default } = &rotor.damping {
            let ks = full.stiffness_at(0.0);
            let asym = (0..n)
                .flat_map(|i| (0..i).map(move |j| (i, j)))
                .any(|(i, j)| (ks[(i, j)] - ks[(j, i)]).abs() > 1e-12 * (ks[(i, i)].abs() + ks[(j, j)].abs()));
            if asym {
                return Err(AnalysisError::Invalid(
                    "shaft_damping type = \"modal-supported\" needs a symmetric support stiffness at speed 0 (kxy = kyx)".into(),
                ));
            }
            full.damping = &full.damping
                + supported_modal_damping(&full.mass_at(0.0), &ks, (zeta, *default), eigen_share, progress)?;
        }
        progress.set(1.0);
        Ok(match rotor.kind {
            RotorKind::Flexible => full,
            RotorKind::Rigid => {
                let rb = rigid_body_basis(&full.node_z, rotor.centre_of_mass());
                let t = Mat::from_fn(n, 4 + 2 * np, |i, j| match (i < ns, j < 4) {
                    (true, true) => rb[(i, j)],
                    (false, false) => f64::from(i - ns == j - 4),
                    _ => 0.0,
                });
                full.reduce(t)
            }
        })
    }

    /// Physical DOF (x, y) of an attachment.
    pub fn attachment_dofs(&self, a: Attachment) -> [usize; 2] {
        match a {
            Attachment::Node(n) => [4 * n, 4 * n + 1],
            Attachment::Pedestal(p) => {
                let base = self.node_z.len() * DOF_PER_NODE + 2 * p;
                [base, base + 1]
            }
        }
    }

    /// Number of generalised coordinates.
    pub fn n_dof(&self) -> usize {
        self.mass.nrows()
    }

    /// Number of physical DOF (4 per shaft node, 2 per pedestal).
    pub fn n_physical(&self) -> usize {
        self.node_z.len() * DOF_PER_NODE + 2 * self.n_pedestals
    }

    /// Projects onto q_phys = T q: M → TᵀMT etc. (composes with an existing basis).
    pub fn reduce(&self, t: Mat<f64>) -> RotorMatrices {
        let basis = match &self.basis {
            Some(b) => b * &t,
            None => t.clone(),
        };
        RotorMatrices {
            mass: congruence(t.as_ref(), self.mass.as_ref()),
            stiffness: congruence(t.as_ref(), self.stiffness.as_ref()),
            damping: congruence(t.as_ref(), self.damping.as_ref()),
            gyroscopic: congruence(t.as_ref(), self.gyroscopic.as_ref()),
            supports: self.supports.clone(),
            basis: Some(basis),
            node_z: self.node_z.clone(),
            n_pedestals: self.n_pedestals,
            translation_load: self
                .translation_load
                .clone()
                .map(|f| (0..t.ncols()).map(|j| (0..t.nrows()).map(|i| t[(i, j)] * f[i]).sum()).collect()),
        }
    }

    /// Row `dof` of T (the physical DOF as a combination of generalised coordinates).
    pub fn basis_row(&self, dof: usize) -> Vec<f64> {
        match &self.basis {
            Some(b) => (0..b.ncols()).map(|j| b[(dof, j)]).collect(),
            None => {
                let mut r = vec![0.0; self.n_dof()];
                r[dof] = 1.0;
                r
            }
        }
    }

    /// Adds each support's S(Ω) (stiffness, damping or added mass, as `which` picks it) on the
    /// relative motion of its two ends, [[S, −S], [−S, S]], projected on the generalised
    /// coordinates: Σ Tᵀ S T.
    fn add_supports(&self, target: &mut Mat<f64>, speed: f64, which: fn(&LinearSupport, f64) -> [[f64; 2]; 2]) {
        for s in &self.supports {
            let kk = which(s, speed);
            if kk.iter().flatten().all(|v| *v == 0.0) {
                continue;
            }
            // relative displacement d = (rows of the first end) − (rows of the second end)
            let a = self.attachment_dofs(s.at);
            let b = s.to.map(|p| self.attachment_dofs(Attachment::Pedestal(p)));
            let rel_row = |axis: usize| -> Vec<f64> {
                let mut r = self.basis_row(a[axis]);
                if let Some(b) = b {
                    for (x, y) in r.iter_mut().zip(self.basis_row(b[axis])) {
                        *x -= y;
                    }
                }
                r
            };
            let rows = [rel_row(0), rel_row(1)];
            let nz: Vec<usize> = (0..self.n_dof()).filter(|&i| rows[0][i] != 0.0 || rows[1][i] != 0.0).collect();
            for &i in &nz {
                for &j in &nz {
                    let mut v = 0.0;
                    for r in 0..2 {
                        for c in 0..2 {
                            v += rows[r][i] * kk[r][c] * rows[c][j];
                        }
                    }
                    target[(i, j)] += v;
                }
            }
        }
    }

    /// Gravity load vector f = Tᵀ M r, r the rigid translation (gx, gy) at every node (the exact
    /// consistent load of a uniform acceleration field), in generalised coordinates.
    pub fn gravity_load(&self, g: [f64; 3]) -> Vec<f64> {
        self.translation_load[0].iter().zip(&self.translation_load[1]).map(|(fx, fy)| g[0] * fx + g[1] * fy).collect()
    }

    /// Total stiffness K + K_s(Ω).
    pub fn stiffness_at(&self, speed: f64) -> Mat<f64> {
        let mut k = self.stiffness.clone();
        self.add_supports(&mut k, speed, LinearSupport::stiffness);
        k
    }

    /// Total mass M + M_s(Ω) (the supports' added mass at speed Ω).
    pub fn mass_at(&self, speed: f64) -> Mat<f64> {
        let mut m = self.mass.clone();
        self.add_supports(&mut m, speed, LinearSupport::added_mass);
        m
    }

    /// Whether any support has an added mass.
    pub fn has_added_mass(&self) -> bool {
        self.supports.iter().any(LinearSupport::has_added_mass)
    }

    /// Total non-gyroscopic damping C + C_s(Ω).
    pub fn damping_at(&self, speed: f64) -> Mat<f64> {
        let mut c = self.damping.clone();
        self.add_supports(&mut c, speed, LinearSupport::damping);
        c
    }
}

/// T for rigid-body motion about the centre of mass z_c: x = x_c + θy (z − z_c),
/// y = y_c − θx (z − z_c), rotations equal at every node.
pub fn rigid_body_basis(node_z: &[f64], zc: f64) -> Mat<f64> {
    let n = node_z.len() * DOF_PER_NODE;
    let mut t = Mat::<f64>::zeros(n, 4);
    for (i, &z) in node_z.iter().enumerate() {
        let d = z - zc;
        t[(4 * i, 0)] = 1.0;
        t[(4 * i, 3)] = d;
        t[(4 * i + 1, 1)] = 1.0;
        t[(4 * i + 1, 2)] = -d;
        t[(4 * i + 2, 2)] = 1.0;
        t[(4 * i + 3, 3)] = 1.0;
    }
    t
}

/// 1 rpm in rad/s: ROSS's threshold of the modes [`ShaftDamping::Supported`] leaves undamped.
const ONE_RPM: f64 = std::f64::consts::PI / 30.0;

/// [`ShaftDamping::Supported`]: C = M Φ diag(2 ζᵢ ωᵢ) Φᵀ M over the modes of (K, M).
fn supported_modal_damping(
    m: &Mat<f64>,
    k: &Mat<f64>,
    (zeta, default): (&[f64], f64),
    eigen_share: f64,
    progress: &mut Progress<'_>,
) -> Result<Mat<f64>, AnalysisError> {
    let (w2, phi) = symmetric_generalized_eigen_with(k.as_ref(), m.as_ref(), &mut progress.part(0.0, eigen_share))?;
    let w: Vec<f64> = w2.iter().map(|v| v.max(0.0).sqrt()).collect();
    let counted = w.iter().filter(|v| **v >= ONE_RPM);
    let d: Vec<f64> = counted.enumerate().map(|(i, wi)| 2.0 * zeta.get(i).copied().unwrap_or(default) * wi).collect();
    let below = w.len() - d.len();
    let d = (0..w.len()).map(|i| if i < below { 0.0 } else { d[i - below] });
    Ok(modal_sum(m, &phi, d, &mut progress.part(eigen_share, 1.0)))
}

/// M Φ diag(d) Φᵀ M, reporting the share of the modes summed to `progress`.
fn modal_sum(m: &Mat<f64>, phi: &Mat<f64>, d: impl Iterator<Item = f64>, progress: &mut Progress<'_>) -> Mat<f64> {
    let n = m.nrows();
    let mut c = Mat::<f64>::zeros(n, n);
    let mp = m * phi; // M Φ
    let d: Vec<f64> = d.collect();
    // Cᵣₛ = Σᵢ (MΦ)ᵣᵢ dᵢ (MΦ)ₛᵢ, summed over the modes i in ascending order for every entry, as
    // the loop over i, r, s it replaces did, bit for bit. Here by blocks of columns of C (faer's
    // matrices are column-major), which stay in the cache while every mode adds to them; the
    // loop over s innermost strode through C by rows and took 5× as long (4.8 s against 1.0 s
    // at 1 348 DOF). A product with a zero factor adds ±0 to an entry, which leaves it unchanged
    // (it is finite, and never −0: it starts at +0), so zero factors need no skip, and the
    // innermost loop, without a branch, is vectorised.
    const BLOCK: usize = 16;
    let mut a = vec![0.0; n];
    for s0 in (0..n).step_by(BLOCK) {
        progress.set(s0 as f64 / n as f64);
        for (i, &di) in d.iter().enumerate() {
            if di == 0.0 {
                continue;
            }
            let col = mp.col_as_slice(i);
            for (a, &mr) in a.iter_mut().zip(col) {
                *a = mr * di;
            }
            for s in s0..(s0 + BLOCK).min(n) {
                let b = col[s];
                for (cr, &ar) in c.col_as_slice_mut(s).iter_mut().zip(&a) {
                    *cr += ar * b;
                }
            }
        }
    }
    progress.set(1.0);
    c
}

/// C = M Φ diag(2 ζᵢ ωᵢ) Φᵀ M over the free–free shaft modes (Φᵀ M Φ = I).
fn modal_damping(
    m: &Mat<f64>,
    k: &Mat<f64>,
    zeta: &[f64],
    eigen_share: f64,
    progress: &mut Progress<'_>,
) -> Result<Mat<f64>, AnalysisError> {
    let (w2, phi) = symmetric_generalized_eigen_with(k.as_ref(), m.as_ref(), &mut progress.part(0.0, eigen_share))?;
    let wmax = w2.last().copied().unwrap_or(0.0).max(0.0);
    // rigid-body modes: ω² below 1e-10 of the largest
    let mut flexible = 0usize;
    let d = w2.iter().map(|&w2i| {
        if w2i <= 1e-10 * wmax {
            return 0.0;
        }
        let z = zeta.get(flexible / 2).or(zeta.last()).copied().unwrap_or(0.0);
        flexible += 1;
        2.0 * z * w2i.sqrt()
    });
    Ok(modal_sum(m, &phi, d, &mut progress.part(eigen_share, 1.0)))
}
