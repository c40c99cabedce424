//! External loads on the rotor (load sharing between AMB and backup bearing, section 8.2.1).

/// A static force on the rotor at a node, in the machine frame (x, y), N: e.g. a process
/// load. It acts throughout the run.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticLoad {
    /// Node index.
    pub node: usize,
    /// Force (x, y), N.
    pub force: [f64; 2],
}
