//! The contract every part of the drop equations keeps ([`SubModel`]), the state layout that
//! hands out its states ([`StateLayout`]), and the buffers it works on: [`Stage`] for the
//! right-hand side, [`Jac`] for the Jacobian, [`Channels`] for the sampled outputs.
//!
//! A sub-model owns its states (named ranges from the layout, never offset arithmetic
//! elsewhere), writes their derivatives and adds its forces on the rotor, adds its block of
//! the Jacobian, and names and fills its output channels from one function, so that the names
//! and the values cannot drift apart; its summary figures likewise ([`SubModel::record`] keeps
//! what they need during the run, [`SubModel::figures`] names and writes them). ROSS's element contract (`M()`, `C()`, `K()`, `G()`,
//! `dof_mapping()`) is the model for the idea; here it is for the transient's states.

use std::ops::Range;

use super::ModalRotor;
use crate::contact::BearingHeat;
use crate::figures::Figures;
use crate::integrate::SecondOrderBlock;

/// Hands out the states of the flat state vector: q (n), q̇ (n), Ω, θ first, then each
/// sub-model's states in the order they are taken.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateLayout {
    n: usize,
    dim: usize,
}

impl StateLayout {
    /// The rotor's states for `n` modal coordinates (q, q̇, Ω, θ).
    pub fn new(n: usize) -> Self {
        StateLayout { n, dim: 2 * n + 2 }
    }

    /// The modal coordinates q.
    pub fn rotor_position(&self) -> Range<usize> {
        0..self.n
    }

    /// The modal velocities q̇.
    pub fn rotor_velocity(&self) -> Range<usize> {
        self.n..2 * self.n
    }

    /// The rotor speed Ω (rad/s) and angle θ (rad).
    pub fn spin_and_angle(&self) -> Range<usize> {
        2 * self.n..2 * self.n + 2
    }

    /// Takes the next `count` states for a sub-model.
    pub fn take(&mut self, count: usize) -> Range<usize> {
        let r = self.dim..self.dim + count;
        self.dim += count;
        r
    }

    /// Number of states taken so far.
    pub fn dim(&self) -> usize {
        self.dim
    }
}

/// The scales the absolute tolerances are made of: atol = rtol × the scale of each state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToleranceScales {
    /// Relative tolerance of the solver.
    pub rtol: f64,
    /// Displacement scale, m: the smallest backup-bearing clearance.
    pub clearance: f64,
    /// Frequency scale of velocities, rad/s (2π·1 kHz).
    pub frequency: f64,
    /// Speed scale, rad/s: the drop speed (at least 1).
    pub spin: f64,
}

/// A point of the trajectory as the sub-models read it.
#[derive(Clone, Copy)]
pub struct Point<'a> {
    pub t: f64,
    pub y: &'a [f64],
    pub rotor: &'a ModalRotor,
    /// Whether the AMBs have failed.
    pub failed: bool,
    /// Whether Ω is free (its equation 3.19) rather than set by the drive.
    pub spin_free: bool,
}

impl Point<'_> {
    /// Rotor speed Ω, rad/s.
    #[inline]
    pub fn spin(&self) -> f64 {
        self.y[2 * self.rotor.n]
    }

    /// Rotor angle θ, rad.
    #[inline]
    pub fn angle(&self) -> f64 {
        self.y[2 * self.rotor.n + 1]
    }
}

/// What the stages offer to the later ones, beside the rotor's forces and the spin: per backup
/// bearing (in their order) the heat its contact and race produce. Written by each bearing in
/// its `rhs` and `observe`, read by the sub-models that come after ([`DropSystem`]'s later
/// sub-models, such as a thermal network).
///
/// [`DropSystem`]: super::system::DropSystem
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Offered {
    /// Per backup bearing, its heat, W.
    pub bearings: Vec<BearingHeat>,
}

/// What a sub-model changes in a backup bearing between steps: a slow coupling (thermal
/// growth) that holds for the next step. Zero by default; the bearing applies the sum of every
/// sub-model's ([`SubModel::adjust`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BearingAdjustment {
    /// Change of the radial clearance the contact law sees, m (negative: it closes).
    pub clearance: f64,
    /// Change of the axial preload of an angular-contact pair, N: the F_pre of the Palmgren
    /// drag (3.18); other drag laws do not read it.
    pub preload: f64,
}

/// The right-hand side being assembled: the point, its derivative, and what the stages pass
/// on (the torque on the rotor's spin, the spin acceleration, [`Offered`]).
pub struct Stage<'a> {
    pub at: Point<'a>,
    /// The whole derivative ẏ; the rotor's accelerations (M⁻¹Φᵀf, forces so far) at
    /// [`StateLayout::rotor_velocity`].
    pub dy: &'a mut [f64],
    /// Torque on the rotor's spin so far, N·m (the contacts add theirs).
    pub spin_torque: f64,
    /// Ω̇, rad/s², once the rotor-speed stage has run (the unbalance reads it).
    pub spin_acceleration: f64,
    /// What the stages so far offer ([`Offered`]).
    pub offered: &'a mut Offered,
}

impl Stage<'_> {
    /// Adds a force (x, y), N, at probe `p` to the rotor's accelerations.
    #[inline]
    pub fn add_force(&mut self, p: usize, f: [f64; 2]) {
        let n = self.at.rotor.n;
        self.at.rotor.add_force(p, f, &mut self.dy[n..2 * n]);
    }
}

/// Marker for a state outside the implicit set.
pub const EXPLICIT: usize = usize::MAX;

/// The row-major k×k Jacobian over the implicit states, addressed by state index, and a
/// scratch row of the rotor's length. The layout starts with q (n), q̇ (n), Ω, so these states
/// are their own positions.
pub struct Jac<'a> {
    /// Number of implicit states.
    pub k: usize,
    /// Number of modal coordinates.
    pub n: usize,
    /// Per state, its position among the implicit states ([`EXPLICIT`] if none).
    pub pos: &'a [usize],
    /// The matrix.
    pub a: &'a mut [f64],
    /// A scratch row of length n.
    pub p: &'a mut Vec<f64>,
    /// 1/Ip, 1/(kg·m²): the scale of the spin row (torques) after the failure.
    pub inverse_polar_inertia: f64,
    /// The structured velocity rows, when the system offers them: the rank-one terms of
    /// [`add_rotor_outer`](Self::add_rotor_outer) are kept there instead of in `a`, whose
    /// rotor rows at the rotor's columns are then not read.
    pub block: Option<&'a mut SecondOrderBlock>,
}

impl Jac<'_> {
    /// Whether state `i` is implicit.
    #[inline]
    pub fn implicit(&self, i: usize) -> bool {
        self.pos[i] != EXPLICIT
    }

    /// Adds `v` at (row state i, column state j) when both are implicit.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (r, c) = (self.pos[i], self.pos[j]);
        if r != EXPLICIT && c != EXPLICIT {
            self.a[r * self.k + c] += v;
        }
    }

    /// Adds the rank-one block u·pᵀ to the rotor acceleration rows at the columns of q
    /// (`velocity` false) or q̇ (true).
    #[inline]
    pub fn add_rotor_outer(&mut self, u: &[f64], velocity: bool, p: &[f64]) {
        if let Some(b) = self.block.as_deref_mut() {
            b.push(u, velocity, p);
            return;
        }
        let (k, n) = (self.k, self.n);
        let c0 = if velocity { n } else { 0 };
        for (i, ui) in u.iter().enumerate() {
            if *ui == 0.0 {
                continue;
            }
            let row = &mut self.a[(n + i) * k + c0..(n + i) * k + c0 + n];
            for (x, pj) in row.iter_mut().zip(p) {
                *x += ui * pj;
            }
        }
    }

    /// Adds the scratch row (scaled by `scale`) to one row (state i, if implicit) at the
    /// columns of q (`velocity` false) or q̇.
    #[inline]
    pub fn add_row(&mut self, i: usize, velocity: bool, scale: f64, p: &[f64]) {
        let r = self.pos[i];
        if r == EXPLICIT || scale == 0.0 {
            return;
        }
        let c0 = if velocity { self.n } else { 0 };
        let row = &mut self.a[r * self.k + c0..r * self.k + c0 + self.n];
        for (x, pj) in row.iter_mut().zip(p) {
            *x += scale * pj;
        }
    }
}

/// p = a·x + b·y, elementwise into `out`.
#[inline]
pub fn combine(out: &mut [f64], a: f64, x: &[f64], b: f64, y: &[f64]) {
    for ((o, xi), yi) in out.iter_mut().zip(x).zip(y) {
        *o = a * xi + b * yi;
    }
}

/// The sampled channels, written by the sub-models in order: either their names
/// (`<prefix>_<suffix>`) or their values, from the same calls.
pub struct Channels<'a> {
    mode: Mode<'a>,
    prefix: String,
}

enum Mode<'a> {
    Names(&'a mut Vec<String>),
    Values { out: &'a mut [f64], k: usize },
}

impl<'a> Channels<'a> {
    /// Collects the channel names into `names`.
    pub fn names(names: &'a mut Vec<String>) -> Self {
        Channels { mode: Mode::Names(names), prefix: String::new() }
    }

    /// Writes the channel values into `out` (one per channel).
    pub fn values(out: &'a mut [f64]) -> Self {
        Channels { mode: Mode::Values { out, k: 0 }, prefix: String::new() }
    }

    /// Prefixes the names that follow with `prefix_` (a sub-model's name; empty for none).
    pub fn prefix(&mut self, prefix: &str) {
        self.prefix.clear();
        self.prefix.push_str(prefix);
    }

    /// One channel: its name (with unit) and its value.
    #[inline]
    pub fn put(&mut self, suffix: &str, value: f64) {
        match &mut self.mode {
            Mode::Names(names) => {
                if self.prefix.is_empty() {
                    names.push(suffix.to_string());
                } else {
                    names.push(format!("{}_{suffix}", self.prefix));
                }
            }
            Mode::Values { out, k } => {
                out[*k] = value;
                *k += 1;
            }
        }
    }
}

/// One part of the drop equations (a backup bearing, an AMB, the rotor speed, the forcing).
///
/// The system calls each stage in a fixed order (see `DropSystem`'s `rhs` and `jacobian`);
/// the bookkeeping (initial state, tolerances, implicit states, channels, what a state is
/// called in an error) goes through this trait for every sub-model alike.
pub trait SubModel {
    /// What it is, for messages: "backup bearing bb1".
    fn label(&self) -> String;
    /// Its states in the flat state vector (empty for none).
    fn states(&self) -> Range<usize>;
    /// What its `i`-th state is, for messages ("race", "housing"); empty for no detail.
    fn state_name(&self, _i: usize) -> &'static str {
        ""
    }
    /// Writes its initial states into the full initial state `y0`.
    fn initial_state(&self, _y0: &mut [f64]) {}
    /// Writes the absolute tolerances of its states into the full `atol`.
    fn atol(&self, _scales: &ToleranceScales, _atol: &mut [f64]) {}
    /// Appends its states that the linearly implicit integrator treats implicitly, before
    /// (`failed` false) or after the failure.
    fn implicit_states(&self, _failed: bool, _out: &mut Vec<usize>) {}
    /// Evaluates only what its channels show at `at`, as `rhs` would (the contact forces,
    /// the AMB force), offering what its `rhs` offers.
    fn observe(&mut self, _at: &Point<'_>, _offered: &mut Offered) {}
    /// Adds its terms to the right-hand side: its states' derivatives, its forces on the
    /// rotor, its torque on the spin.
    fn rhs(&mut self, x: &mut Stage<'_>);
    /// Adds its terms to the Jacobian at state `y`.
    fn jacobian(&self, _at: &Point<'_>, _jac: &mut Jac<'_>) {}
    /// Names or fills its sampled channels at `at` (after `rhs` or `observe` there).
    /// `spin_sign` is +1 for counter-clockwise spin (speeds are recorded in its direction).
    fn channels(&self, _at: &Point<'_>, _spin_sign: f64, _out: &mut Channels<'_>) {}
    /// Keeps what its figures need of the run so far (a peak, a sum), after each accepted
    /// step and each sample at `t`, with the values of its last evaluation (`rhs` at the
    /// step's end, or `observe` at the sample). It must not change the trajectory.
    fn record(&mut self, _t: f64) {}
    /// Adds what it changes in each backup bearing for the steps that follow (`out`, one per
    /// bearing, in their order), after its [`record`](Self::record): a slow coupling such as
    /// thermal growth.
    fn adjust(&self, _out: &mut [BearingAdjustment]) {}
    /// Why the run stops after the step that ended at `t`, if it must: an event the sub-model
    /// owns, such as a seizure ("its thermal growth closed the clearance …"), reported with the
    /// time and the sub-model's label and the output so far kept.
    fn stop(&self, _t: f64) -> Option<String> {
        None
    }
    /// Writes its summary figures ([`Figures`]) at the run's final point `at`, under its
    /// owner: every figure always, with no value when the run gave none, so that the names
    /// are known before a run.
    fn figures(&self, _at: &Point<'_>, _spin_sign: f64, _out: &mut Figures) {}
}
