//! Time integration: the explicit adaptive Dormand–Prince 5(4) method and the linearly
//! implicit Rosenbrock-W method ROS34PW2, both with dense output, behind one [`Stepper`]
//! interface, and [`Switching`], which runs whichever of the two does less work; event
//! location on the dense output.

mod bordered_lu;
mod dopri5;
mod rosw;
mod second_order_block;
mod small_lu;
mod step_control;
mod switching;

pub use dopri5::Dopri5;
pub use bordered_lu::{BorderedInputs, BorderedLu};
pub use rosw::RosW;
pub use second_order_block::SecondOrderBlock;
pub use small_lu::{SingularPivot, SmallLu};
pub use switching::Switching;

/// A first-order system ẏ = f(t, y).
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dy`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// Settings of the integrator: tolerances, step bounds and the step-size controller.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSettings {
    /// Relative tolerance (dimensionless). Default 1e-6.
    pub rtol: f64,
    /// Absolute tolerance per state (same length as the state; the unit of each state).
    /// `f64::INFINITY` carries a state without controlling its error (a slow sub-model's, so
    /// that it does not change the steps). Default empty: filled by the caller.
    pub atol: Vec<f64>,
    /// Largest step, s. Default 1e-3.
    pub h_max: f64,
    /// Smallest step before the integration is declared stuck, s. Default 1e-14.
    pub h_min: f64,
    /// First trial step, s. Default 1e-6.
    pub h_initial: f64,
    /// Safety factor on the optimal step size h·err^(−1/q) (dimensionless). Default 0.9.
    pub safety: f64,
    /// Smallest factor by which one step may shrink the next (dimensionless). Default 0.2.
    pub min_factor: f64,
    /// Largest factor by which one step may grow the next (dimensionless). Default 5.0.
    pub max_factor: f64,
    /// Factor the step shrinks by after a NaN or infinity in a step (dimensionless).
    /// Default 0.1.
    pub nonfinite_shrink: f64,
    /// Factor the step shrinks by when RosW's iteration matrix I/(hγ) − A is singular
    /// (dimensionless). Default 0.25.
    pub singular_shrink: f64,
}

impl Default for StepSettings {
    fn default() -> Self {
        StepSettings {
            rtol: 1e-6,
            atol: Vec::new(),
            h_max: 1e-3,
            h_min: 1e-14,
            h_initial: 1e-6,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 5.0,
            nonfinite_shrink: 0.1,
            singular_shrink: 0.25,
        }
    }
}

/// Counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepStats {
    pub accepted: u64,
    pub rejected: u64,
    pub rhs_evaluations: u64,
    /// Located events (counted by the run loop; the integrators leave it at 0).
    pub events: u64,
    /// Approximate Jacobians formed (linearly implicit methods only).
    pub jacobians: u64,
    /// LU factorisations of the iteration matrix (linearly implicit methods only).
    pub factorisations: u64,
}

/// Where an accepted step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepEnd {
    /// Before the limit, at t.
    Accepted { t: f64 },
    /// Exactly at the limit `t_limit` (= t).
    ReachedLimit { t: f64 },
}

impl StepEnd {
    /// The time the step ended at.
    pub fn t(&self) -> f64 {
        match *self {
            StepEnd::Accepted { t } | StepEnd::ReachedLimit { t } => t,
        }
    }
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step size h fell below `h_min` at time t.
    StepTooSmall { t: f64, h: f64 },
    /// A state or derivative became NaN or infinite at time t (index of the first one).
    NotFinite { t: f64, index: usize },
}

/// The part of a system's Jacobian that a linearly implicit method treats implicitly: the
/// states listed by [`implicit_states`](LinearlyImplicit::implicit_states) (rows and columns);
/// every other entry of the approximate Jacobian is taken as zero. Any approximation keeps a
/// W-method's order; how close it is to the true Jacobian decides its stability.
pub trait LinearlyImplicit: OdeSystem {
    /// Indices of the implicit states, fixed for the life of the system.
    fn implicit_states(&self) -> Vec<usize>;
    /// Second-order structure: the number m of leading implicit states that are positions
    /// whose derivatives are exactly the next m implicit states (q̇ = v). Their rows of the
    /// Jacobian are then known ([0 I]): the integrator eliminates them, solving a system of
    /// order k − m, and never reads them (`jacobian` need not write them). Default 0.
    fn second_order(&self) -> usize {
        0
    }
    /// Writes the approximate Jacobian ∂f/∂y at (t, y) restricted to the implicit states,
    /// row-major k×k (k = `implicit_states().len()`), into `jac`. `f` is f(t, y).
    fn jacobian(&mut self, t: f64, y: &[f64], f: &[f64], jac: &mut [f64]);
    /// The velocity rows of the last [`jacobian`](Self::jacobian) at the position and velocity
    /// columns in structured form, when the system offers one: the integrator then solves
    /// with it (a different approximation of the same Jacobian, [`SecondOrderBlock`]) and does
    /// not read those entries of `jac`, which `jacobian` need not write. Default `None`: the
    /// dense `jac` alone.
    fn second_order_block(&self) -> Option<&SecondOrderBlock> {
        None
    }
}

/// What a run loop needs from an integrator: steps, dense output, restarts.
pub trait Stepper<S> {
    /// Current time.
    fn t(&self) -> f64;
    /// Current state.
    fn y(&self) -> &[f64];
    /// Counters so far.
    fn stats(&self) -> StepStats;
    /// Takes one accepted step of at most `t_limit − t`; says where it ended.
    fn step(&mut self, sys: &mut S, t_limit: f64) -> Result<StepEnd, StepError>;
    /// The state at `t` inside the last accepted step, from the dense output.
    fn dense(&self, t: f64, out: &mut [f64]);
    /// Restarts from a new point (after an event or a change of the equations of `sys`).
    fn reset(&mut self, sys: &S, t: f64, y: &[f64]);
    /// Start of the last accepted step.
    fn last_step_start(&self) -> f64;
}

/// Finds t in [t0, t1] where `g` changes sign (g(t0)·g(t1) < 0), by the Illinois variant of
/// regula falsi, to |Δt| ≤ `tol`. `g` is evaluated on the dense output.
pub fn locate_root(mut g: impl FnMut(f64) -> f64, t0: f64, t1: f64, g0: f64, g1: f64, tol: f64) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (t0, g0, t1, g1);
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = b - fb * (b - a) / (fb - fa);
        if !(c.is_finite() && c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let fc = g(c);
        if fc == 0.0 {
            return c;
        }
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5; // Illinois: halve the retained end
        }
        b = c;
        fb = fc;
    }
    // the end on the positive side of the crossing (the event has happened there)
    if fb >= 0.0 {
        b
    } else {
        a
    }
}
